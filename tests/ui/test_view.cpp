// The canvas view transform: zoom about the cursor keeps the point under it, fit centres the canvas.
#include "ui/view.h"

#include <gtest/gtest.h>

namespace simplicia::ui {
namespace {

constexpr double kTol = 1e-9; // px

TEST(View, ScreenAndCanvasAreInverse)
{
    View v;
    v.offset = Vec2(-12.5, 30.0);
    v.zoom = 1.75;
    const Vec2 rectMin(200.0, 40.0);
    const Vec2 c(123.25, -7.5);
    const Vec2 back = v.toCanvas(rectMin, v.toScreen(rectMin, c));
    EXPECT_NEAR(back.x, c.x, kTol);
    EXPECT_NEAR(back.y, c.y, kTol);
}

TEST(View, ZoomAboutKeepsThePointUnderTheCursor)
{
    View v;
    v.offset = Vec2(10.0, 20.0);
    v.zoom = 0.8;
    const Vec2 cursor(311.0, 127.0);
    const Vec2 before = v.toCanvas(Vec2(0.0), cursor);
    const View z = zoomAbout(v, cursor, 1.15);
    EXPECT_NEAR(z.zoom, 0.92, kTol);
    const Vec2 after = z.toCanvas(Vec2(0.0), cursor);
    EXPECT_NEAR(after.x, before.x, kTol);
    EXPECT_NEAR(after.y, before.y, kTol);
    EXPECT_NEAR(zoomAbout(v, cursor, 1e9).zoom, kMaxZoom, kTol);
}

TEST(View, FitCentresTheCanvasAndActualSizeIsOneToOne)
{
    const Vec2 rect(800.0, 600.0);
    const View v = fitView(rect, 512, 600);
    EXPECT_NEAR(v.zoom, 0.96, kTol);
    const Vec2 centre = v.toScreen(Vec2(0.0), Vec2(256.0, 300.0));
    EXPECT_NEAR(centre.x, 400.0, kTol);
    EXPECT_NEAR(centre.y, 300.0, kTol);
    const View one = actualSizeView(v, rect);
    EXPECT_NEAR(one.zoom, 1.0, kTol);
    const Vec2 c1 = one.toScreen(Vec2(0.0), Vec2(256.0, 300.0));
    EXPECT_NEAR(c1.x, 400.0, kTol);
    EXPECT_NEAR(c1.y, 300.0, kTol);
}

TEST(View, FitRectCentresAndFillsTheRectangle)
{
    const Vec2 rect(800.0, 600.0);
    const View v = fitRectView(rect, Vec2(100.0, 50.0), Vec2(300.0, 350.0)); // 200 x 300: the height binds
    EXPECT_NEAR(v.zoom, 0.96 * 2.0, kTol);
    const Vec2 centre = v.toScreen(Vec2(0.0), Vec2(200.0, 200.0));
    EXPECT_NEAR(centre.x, 400.0, kTol);
    EXPECT_NEAR(centre.y, 300.0, kTol);
    EXPECT_EQ(fitRectView(rect, Vec2(5.0), Vec2(5.0)).zoom, 1.0) << "an empty rectangle keeps the identity view";
}

} // namespace
} // namespace simplicia::ui
