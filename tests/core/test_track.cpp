// Track evaluation for targets and blend weights, and the frame rule of project-format.md.
#include "core/frame.h"
#include "core/track.h"

#include <gtest/gtest.h>

using namespace simplicia;

namespace {

Project pointProject(std::vector<GeometryKey> keys)
{
    Project p;
    ProjectImage a;
    a.id = "a";
    a.path = "a.png";
    ProjectImage b;
    b.id = "b";
    b.path = "b.png";
    b.placement = Placement{2.0, 0.0, Vec2(10, 0)};
    p.images = {a, b};
    Feature f;
    f.id = "f";
    f.kind = SimplexKind::Point;
    f.source = {{"a", {Vec2(1, 2)}}, {"b", {Vec2(3, 4)}}};
    f.target = std::move(keys);
    p.features = {f};
    return p;
}

GeometryKey key(double t, Vec2 p, Interp interp = Interp::Linear)
{
    GeometryKey k;
    k.t = t;
    k.points = {p};
    k.interp = interp;
    return k;
}

constexpr double kTol = 1e-12;

} // namespace

TEST(Track, LinearAtAndBetweenKeysAndHoldsOutside)
{
    Project p = pointProject({key(1, {0, 0}), key(3, {10, 20})});
    const Feature& f = p.features[0];
    EXPECT_NEAR(evaluateTarget(p, f, 0.0)[0].x, 0.0, kTol); // before the first key: hold
    EXPECT_NEAR(evaluateTarget(p, f, 1.0)[0].x, 0.0, kTol);
    EXPECT_NEAR(evaluateTarget(p, f, 2.0)[0].x, 5.0, kTol);
    EXPECT_NEAR(evaluateTarget(p, f, 2.5)[0].y, 15.0, kTol);
    EXPECT_NEAR(evaluateTarget(p, f, 3.0)[0].y, 20.0, kTol);
    EXPECT_NEAR(evaluateTarget(p, f, 9.0)[0].y, 20.0, kTol); // after the last: hold
}

TEST(Track, EaseIsSmoothstep)
{
    Project p = pointProject({key(0, {0, 0}), key(2, {8, 0}, Interp::Ease)});
    const Feature& f = p.features[0];
    EXPECT_NEAR(evaluateTarget(p, f, 0.5)[0].x, 8.0 * (3 * 0.0625 - 2 * 0.015625), kTol); // s = 0.25
    EXPECT_NEAR(evaluateTarget(p, f, 1.0)[0].x, 4.0, kTol);
}

TEST(Track, HoldStepsAtTheKey)
{
    Project p = pointProject({key(0, {0, 0}), key(1, {5, 5}, Interp::Hold)});
    const Feature& f = p.features[0];
    EXPECT_NEAR(evaluateTarget(p, f, 0.999)[0].x, 0.0, kTol);
    EXPECT_NEAR(evaluateTarget(p, f, 1.0)[0].x, 5.0, kTol);
}

TEST(Track, SmoothIsNonUniformCatmullRom)
{
    // Keys at t = 0, 1, 3 with values 0, 10, 0. Tangent at the middle key: (0 - 0) / (3 - 0) = 0;
    // one-sided at the first: (10 - 0) / 1 = 10. On [0, 1] with h = 1, s = 0.5:
    // h00 0.5, h10 0.125, h01 0.5, h11 -0.125 -> 0.5*0 + 0.125*10 + 0.5*10 - 0.125*0 = 6.25
    Project p = pointProject({key(0, {0, 0}), key(1, {10, 0}, Interp::Smooth), key(3, {0, 0}, Interp::Smooth)});
    const Feature& f = p.features[0];
    EXPECT_NEAR(evaluateTarget(p, f, 0.5)[0].x, 6.25, kTol);
    EXPECT_NEAR(evaluateTarget(p, f, 1.0)[0].x, 10.0, kTol);
    // The curve passes through its keys and is continuous in slope at the middle key (tangent 0 there).
    const double left = evaluateTarget(p, f, 1.0 - 1e-6)[0].x, right = evaluateTarget(p, f, 1.0 + 1e-6)[0].x;
    EXPECT_NEAR((right - left) / 2e-6, 0.0, 1e-4);
}

TEST(Track, FromKeysCarryPlacementAndAnchorsHold)
{
    GeometryKey fromB;
    fromB.t = 2;
    fromB.from = "b";
    GeometryKey fromA;
    fromA.t = 0;
    fromA.from = "a";
    Project p = pointProject({fromA, fromB});
    const Feature& f = p.features[0];
    EXPECT_NEAR(evaluateTarget(p, f, 0)[0].x, 1.0, kTol);
    EXPECT_NEAR(evaluateTarget(p, f, 2)[0].x, 16.0, kTol); // 2 * 3 + 10
    EXPECT_NEAR(evaluateTarget(p, f, 2)[0].y, 8.0, kTol);
    Project anchor = pointProject({});
    EXPECT_NEAR(evaluateTarget(anchor, anchor.features[0], 5)[0].y, 2.0, kTol);
}

TEST(Track, BlendWeightsClampAndNormalise)
{
    Project p = pointProject({});
    EXPECT_EQ(blendWeights(p, 0), (std::vector<double>{1.0, 0.0})); // no blend: the first image only
    BlendKey k0;
    k0.t = 0;
    k0.weights = {{"a", 2.0}};
    BlendKey k1;
    k1.t = 1;
    k1.weights = {{"a", 0.0}, {"b", 3.0}};
    p.blend = {k0, k1};
    const auto w = blendWeights(p, 0.5); // a = 1, b = 1.5 -> 0.4, 0.6
    EXPECT_NEAR(w[0], 0.4, kTol);
    EXPECT_NEAR(w[1], 0.6, kTol);
    const auto end = blendWeights(p, 1.0);
    EXPECT_NEAR(end[0], 0.0, kTol);
    EXPECT_NEAR(end[1], 1.0, kTol);
}

TEST(Frames, CountAndTimesFollowTheFormat)
{
    Project p;
    p.fps = 24;
    p.duration = 2;
    EXPECT_EQ(p.frameCount(), 49);
    EXPECT_DOUBLE_EQ(p.frameTime(0), 0.0);
    EXPECT_DOUBLE_EQ(p.frameTime(48), 2.0);
    p.duration = 0;
    EXPECT_EQ(p.frameCount(), 1);
    p.fps = 30;
    p.duration = 1.01; // 30.3 -> 30 frames after the first; the last is clamped to the duration
    EXPECT_EQ(p.frameCount(), 31);
    EXPECT_DOUBLE_EQ(p.frameTime(30), 1.0);
}
