#include "export/frame_renderer.h"

#ifdef SIMPLICIA_HAVE_GL
#include "render/gl_renderer.h"
#include "render/headless_context.h"
#endif

#include <cstdio>
#include <string>
#include <utility>

namespace simplicia {

namespace {

class CpuFrameRenderer final : public FrameRenderer {
public:
    explicit CpuFrameRenderer(bool clip, std::string why = {})
        : m_clip(clip)
        , m_cache(GridKind::Adaptive, 0.25, clip)
        , m_why(std::move(why))
    {}
    Image render(const Project& project, const ProjectImages& images, double t, FrameStats* stats) override
    {
        // A still takes the one-off path (no cache to keep); a clip keeps its grids and field caches.
        return renderFrameCpu(project, images, t, RasterOptions{}, stats, m_clip ? &m_cache : nullptr, &m_textures);
    }
    const char* name() const override { return "cpu"; }
    std::string describe() const override { return m_why.empty() ? "cpu" : "cpu (" + m_why + ")"; }

private:
    bool m_clip = false;
    WarpCache m_cache;       // grids and field caches reused from frame to frame
    TextureCache m_textures; // the images' mip chains
    std::string m_why;
};

#ifdef SIMPLICIA_HAVE_GL
class GlFrameRenderer final : public FrameRenderer {
public:
    GlFrameRenderer(std::unique_ptr<GlRenderer> gl, bool quiet, bool clip)
        : m_gl(std::move(gl))
        , m_cpu(clip)
        , m_quiet(quiet)
    {}

    Image render(const Project& project, const ProjectImages& images, double t, FrameStats* stats) override
    {
        if (!m_useCpu) {
            auto frame = m_gl->render(project, images, t, stats);
            if (frame) {
                return std::move(*frame);
            }
            // Only sizes beyond the GL's limits fail here, and they fail for every frame: stay on the CPU.
            if (!m_quiet) {
                std::fprintf(stderr, "simplicia: notice: GL cannot render this project (%s); using the CPU renderer\n",
                             frame.error().message.c_str());
            }
            m_useCpu = true;
        }
        return m_cpu.render(project, images, t, stats);
    }
    const char* name() const override { return m_useCpu ? "cpu" : "gl"; }
    std::string describe() const override
    {
        return m_useCpu ? "cpu (GL could not render this project)" : "gl (" + m_gl->description() + ")";
    }

private:
    std::unique_ptr<GlRenderer> m_gl;
    CpuFrameRenderer m_cpu;
    bool m_quiet = false;
    bool m_useCpu = false;
};
#endif

} // namespace

Expected<std::unique_ptr<FrameRenderer>> makeFrameRenderer(const std::string& backend, bool quiet, bool floatOutput,
                                                           bool clip)
{
    if (backend == "cpu") {
        return std::unique_ptr<FrameRenderer>(std::make_unique<CpuFrameRenderer>(clip));
    }
#ifdef SIMPLICIA_HAVE_GL
    GlOptions options;
    if (floatOutput) {
        options.format = FramebufferFormat::Rgba32F;
    }
    options.clipGrid = clip;
    if (backend == "auto") {
        // A bare context says what GL_RENDERER is, without the renderer's shaders (which llvmpipe compiles with LLVM).
        Expected<HeadlessContext> probe = HeadlessContext::create();
        if (probe && isSoftwareOpenGl(probe->description())) {
            // The same picture from the CPU twin, which is the faster on these cores (bench/README.md).
            return std::unique_ptr<FrameRenderer>(
                std::make_unique<CpuFrameRenderer>(clip, "auto: " + probe->description() + " is a software OpenGL"));
        }
    }
    auto gl = GlRenderer::createHeadless(options);
    if (gl) {
        return std::unique_ptr<FrameRenderer>(std::make_unique<GlFrameRenderer>(std::move(*gl), quiet, clip));
    }
    if (backend == "gl") {
        return fail("--backend gl: no OpenGL context (" + gl.error().message + "); use --backend cpu");
    }
    if (!quiet) {
        std::fprintf(stderr, "simplicia: notice: no OpenGL context (%s); rendering on the CPU\n",
                     gl.error().message.c_str());
    }
#else
    if (backend == "gl") {
        return fail("--backend gl: this build has no GL renderer (use --backend cpu)");
    }
    if (!quiet) {
        std::fprintf(stderr, "simplicia: notice: this build has no GL renderer; rendering on the CPU\n");
    }
#endif
    return std::unique_ptr<FrameRenderer>(std::make_unique<CpuFrameRenderer>(clip));
}

} // namespace simplicia
