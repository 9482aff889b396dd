// The GLFW window context (for the editor). Needs a display: run under xvfb-run; without DISPLAY it is skipped,
// and says so. The same renderer in the window's context gives the same picture as the CPU twin.
#include "gl_test_util.h"

#ifdef SIMPLICIA_HAVE_GLFW
#include "core/frame.h"
#include "render/gl.h"
#include "render/window_context.h"

#include <cstdlib>

using namespace simplicia;

TEST(GlWindow, HiddenWindowRendersLikeTheCpuTwin)
{
    const char* display = std::getenv("DISPLAY");
    if (display == nullptr || display[0] == '\0') {
        // ctest runs this test a second time under Xvfb (gl.window_under_xvfb), where it must run.
        if (std::getenv("SIMPLICIA_REQUIRE_WINDOW")) {
            FAIL() << "SIMPLICIA_REQUIRE_WINDOW is set but there is no DISPLAY";
        }
        GTEST_SKIP() << "no DISPLAY: the window context needs one (ctest's gl.window_under_xvfb runs it)";
    }
    test::enableGlChecks();
    WindowOptions options;
    options.width = 64;
    options.height = 48;
    options.visible = false;
    auto window = WindowContext::create(options);
    ASSERT_TRUE(window) << window.error().message;
    std::printf("[ context  ] %s\n", window->description().c_str());
    GLint profile = 0;
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    EXPECT_NE(profile & GL_CONTEXT_CORE_PROFILE_BIT, 0);

    GlOptions exact;
    exact.mipmaps = false;
    exact.msaaSamples = 0;
    auto renderer = GlRenderer::createInCurrentContext(exact);
    ASSERT_TRUE(renderer) << renderer.error().message;
    Project p;
    p.canvas = Canvas{64, 48, {0.2, 0.3, 0.4, 1.0}};
    ProjectImage img;
    img.id = "a";
    img.path = "synthetic";
    p.images = {img};
    Feature f;
    f.id = "pt";
    f.kind = SimplexKind::Point;
    f.source = {{"a", {Vec2(30, 20)}}};
    GeometryKey k;
    k.points = {Vec2(36, 24)};
    f.target = {k};
    p.features = {f};
    ProjectImages images{{test::coordinateImage(50, 40)}, *p.canvas, {}};
    auto gl = (*renderer)->render(p, images, 0.0);
    ASSERT_TRUE(gl) << gl.error().message;
    EXPECT_GE(test::psnr(*gl, renderFrameCpu(p, images, 0.0)), 40.0);
    EXPECT_NE((*renderer)->canvasTexture(), 0u);
    renderer->reset(); // its GL objects go while the window's context is current
    WindowContext moved(std::move(*window));
    EXPECT_EQ(window->window(), nullptr); // NOLINT(bugprone-use-after-move): empty after the move
    EXPECT_NE(moved.window(), nullptr);
}
#endif
