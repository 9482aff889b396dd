// The GLFW window context (for the editor). Needs a display: run under xvfb-run; without DISPLAY it is skipped,
// and says so. The same renderer in the window's context gives the same picture as the CPU twin.
#include "gl_test_util.h"

#ifdef SIMPLICIA_HAVE_GLFW
#include "core/frame.h"
#include "render/display.h"
#include "render/gl.h"
#include "render/window_context.h"

#include <cstdlib>
#include <memory>

using namespace simplicia;

// Skips without a DISPLAY, and says so; ctest runs these tests a second time under Xvfb (gl.window_under_xvfb),
// where SIMPLICIA_REQUIRE_WINDOW makes a missing display a failure.
#define SIMPLICIA_NEED_DISPLAY()                                                                                       \
    do {                                                                                                               \
        const char* display = std::getenv("DISPLAY");                                                                  \
        if (display == nullptr || display[0] == '\0') {                                                                \
            if (std::getenv("SIMPLICIA_REQUIRE_WINDOW")) {                                                             \
                FAIL() << "SIMPLICIA_REQUIRE_WINDOW is set but there is no DISPLAY";                                   \
            }                                                                                                          \
            GTEST_SKIP() << "no DISPLAY: the window context needs one (ctest's gl.window_under_xvfb runs it)";         \
        }                                                                                                              \
    } while (0)

namespace {

Expected<WindowContext> hiddenWindow(int width, int height)
{
    WindowOptions options;
    options.width = width;
    options.height = height;
    options.visible = false;
    return WindowContext::create(options);
}

} // namespace

// A hidden window held from the suite's start to its end, so that the X server keeps a client between the tests:
// Xvfb resets when its last client leaves, and a window opened while it resets finds no display ("X11: Failed to
// open display"), which made the second test fail now and then.
class GlWindow : public ::testing::Test {
protected:
    static void SetUpTestSuite()
    {
        const char* display = std::getenv("DISPLAY");
        if (display != nullptr && display[0] != '\0') {
            if (auto window = hiddenWindow(1, 1)) {
                s_keeper = std::make_unique<WindowContext>(std::move(*window));
            }
        }
    }
    static void TearDownTestSuite() { s_keeper.reset(); }

private:
    static inline std::unique_ptr<WindowContext> s_keeper;
};

TEST_F(GlWindow, HiddenWindowRendersLikeTheCpuTwin)
{
    SIMPLICIA_NEED_DISPLAY();
    test::enableGlChecks();
    auto window = hiddenWindow(64, 48);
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
    // Against the CPU twin with the same options: one bilinear tap, coverage at the pixel centre.
    EXPECT_GE(test::psnr(*gl, renderFrameCpu(p, images, 0.0, RasterOptions{TextureFilter::Bilinear, 1})), 40.0);
    EXPECT_NE((*renderer)->canvasTexture(), 0u);
    renderer->reset(); // its GL objects go while the window's context is current
    WindowContext moved(std::move(*window));
    EXPECT_EQ(window->window(), nullptr); // NOLINT(bugprone-use-after-move): empty after the move
    EXPECT_NE(moved.window(), nullptr);
}

// The editor's display calls (render/display.h): with another framebuffer bound, the default one is bound again,
// with the viewport, and cleared to the colour asked for; an opaque image is drawn with blending off.
TEST_F(GlWindow, DisplayBindsAndClearsTheDefaultFramebuffer)
{
    SIMPLICIA_NEED_DISPLAY();
    test::enableGlChecks();
    auto window = hiddenWindow(32, 24);
    ASSERT_TRUE(window) << window.error().message;
    int width = 0;
    int height = 0;
    window->framebufferSize(width, height);
    GLuint fbo = 0;
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glEnable(GL_BLEND);

    display::bindDefaultFramebuffer(width, height, 1.0f, 0.5f, 0.0f);
    GLint bound = -1;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &bound);
    EXPECT_EQ(bound, 0);
    GLint viewport[4] = {};
    glGetIntegerv(GL_VIEWPORT, viewport);
    EXPECT_EQ(viewport[2], width);
    EXPECT_EQ(viewport[3], height);
    display::finish();
    unsigned char pixel[4] = {};
    glReadBuffer(GL_BACK);
    glReadPixels(width / 2, height / 2, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, pixel);
    EXPECT_EQ(pixel[0], 255);
    EXPECT_NEAR(pixel[1], 128, 1); // 0.5 in 8 bits, either rounding
    EXPECT_EQ(pixel[2], 0);

    display::beginOpaqueImage();
    EXPECT_EQ(glIsEnabled(GL_BLEND), GL_FALSE);
    glDeleteFramebuffers(1, &fbo);
}
#endif
