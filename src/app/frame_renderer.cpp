#include "app/frame_renderer.h"

#include <cstdio>

namespace simplicia::app {

namespace {

class CpuFrameRenderer final : public FrameRenderer {
public:
    Image render(const Project& project, const ProjectImages& images, double t, FrameStats* stats) override
    {
        return renderFrameCpu(project, images, t, stats, &m_cache);
    }
    const char* name() const override { return "cpu"; }

private:
    WarpCache m_cache; // grids and field caches reused from frame to frame
};

} // namespace

Expected<std::unique_ptr<FrameRenderer>> makeFrameRenderer(const std::string& backend, bool quiet)
{
    if (backend == "gl") {
        return fail("--backend gl: this build has no GL renderer (use --backend cpu)");
    }
    (void)quiet;
    return std::unique_ptr<FrameRenderer>(std::make_unique<CpuFrameRenderer>());
}

} // namespace simplicia::app
