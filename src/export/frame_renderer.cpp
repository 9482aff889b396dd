#include "export/frame_renderer.h"

#ifdef SIMPLICIA_HAVE_GL
#include "render/gl_renderer.h"
#endif

#include "video/frame_ops.h"

#include <cstdio>

namespace simplicia {

void FrameRenderer::renderRgba8(const Project& project, const ProjectImages& images, double t, FrameStats* stats,
                                std::span<std::uint8_t> out)
{
    const Image frame = render(project, images, t, stats);
    video::toRgba8(frame, false, frame.width, frame.height, out);
}

namespace {

class CpuFrameRenderer final : public FrameRenderer {
public:
    explicit CpuFrameRenderer(bool clip)
        : m_cache(GridKind::Adaptive, 0.25, clip)
    {}
    Image render(const Project& project, const ProjectImages& images, double t, FrameStats* stats) override
    {
        return renderFrameCpu(project, images, t, stats, &m_cache);
    }
    void renderRgba8(const Project& project, const ProjectImages& images, double t, FrameStats* stats,
                     std::span<std::uint8_t> out) override
    {
        if (!renderFrameCpuRgba8(project, images, t, out, stats, &m_cache)) {
            FrameRenderer::renderRgba8(project, images, t, stats, out);
        }
    }
    const char* name() const override { return "cpu"; }

private:
    WarpCache m_cache; // grids and field caches reused from frame to frame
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
    void renderRgba8(const Project& project, const ProjectImages& images, double t, FrameStats* stats,
                     std::span<std::uint8_t> out) override
    {
        if (m_useCpu) {
            m_cpu.renderRgba8(project, images, t, stats, out);
        } else {
            FrameRenderer::renderRgba8(project, images, t, stats, out);
        }
    }
    const char* name() const override { return m_useCpu ? "cpu" : "gl"; }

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
