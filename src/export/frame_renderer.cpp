#include "export/frame_renderer.h"

#ifdef SIMPLICIA_HAVE_GL
#include "render/gl_renderer.h"
#include "render/headless_context.h"
#endif

#include "video/frame_ops.h"

#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <utility>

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
    void renderRgba8(const Project& project, const ProjectImages& images, double t, FrameStats* stats,
                     std::span<std::uint8_t> out) override
    {
        if (!renderFrameCpuRgba8(project, images, t, out, stats, m_clip ? &m_cache : nullptr, &m_textures)) {
            FrameRenderer::renderRgba8(project, images, t, stats, out);
        }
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
    std::string describe() const override
    {
        return m_useCpu ? "cpu (GL cannot render this project)" : "gl (" + m_gl->description() + ")";
    }

private:
    std::unique_ptr<GlRenderer> m_gl;
    CpuFrameRenderer m_cpu;
    bool m_quiet = false;
    bool m_useCpu = false;
};

// Whether the machine shows a GPU to render with: a DRM render node (Mesa's hardware drivers, the surfaceless platform's
// devices) or NVIDIA's device. Without one, starting Mesa only to learn that it is llvmpipe costs 0.2-0.4 s here.
bool hasGpuDevice()
{
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator("/dev/dri", ec)) {
        if (entry.path().filename().string().starts_with("renderD")) {
            return true;
        }
    }
    return std::filesystem::exists("/dev/nvidia0", ec) || std::filesystem::exists("/dev/nvidiactl", ec);
}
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
        // The CPU twin draws on the same cores as a software OpenGL, and faster (bench/README.md).
        if (!hasGpuDevice()) {
            return std::unique_ptr<FrameRenderer>(std::make_unique<CpuFrameRenderer>(
                clip, "auto: no GPU device (/dev/dri/renderD*, /dev/nvidia*), so any OpenGL here is a software one"));
        }
        // A bare context says what GL_RENDERER is, before the renderer's shaders are compiled.
        Expected<HeadlessContext> probe = HeadlessContext::create();
        if (probe && isSoftwareOpenGl(probe->description())) {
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
