// warpPoints: where a frame's warp carries canvas points, and why the editor starts a new pair's target there.
#include "core/flow.h"
#include "core/frame.h"
#include "core/track.h"
#include "core/translation_field.h"
#include "core/warp_point.h"

#include <gtest/gtest.h>

using namespace simplicia;

namespace {

GeometryKey key(double t, std::vector<Vec2> points)
{
    GeometryKey k;
    k.t = t;
    k.points = std::move(points);
    return k;
}

/// Two images (b placed by scale 2, shift 10), a line pulled right on both, a point pulled down on a only, keyed
/// from 0 to 2 s.
Project twoImageProject()
{
    Project p;
    ProjectImage a{"a", "a.png", std::nullopt, {}, std::nullopt, {}};
    ProjectImage b{"b", "b.png", Placement{2.0, 0.0, Vec2(10, 0)}, {}, std::nullopt, {}};
    p.images = {a, b};
    p.duration = 2.0;
    Feature line;
    line.id = "line";
    line.kind = SimplexKind::Line;
    line.source = {{"a", {Vec2(20, 20), Vec2(60, 20)}}, {"b", {Vec2(5, 10), Vec2(25, 10)}}};
    line.target = {key(0, {Vec2(20, 20), Vec2(60, 20)}), key(2, {Vec2(30, 20), Vec2(70, 24)})};
    Feature point;
    point.id = "point";
    point.source = {{"a", {Vec2(40, 80)}}};
    point.target = {key(0, {Vec2(40, 90)})};
    p.features = {line, point};
    return p;
}

constexpr double kTol = 1e-9; // px: the field is evaluated in doubles

} // namespace

TEST(WarpPoint, IsTheForwardFieldOfTheImagesPairsAtT)
{
    const Project p = twoImageProject();
    const std::vector<Vec2> in = {Vec2(10, 10), Vec2(40, 50), Vec2(90, 70)};
    for (std::size_t i = 0; i < 2; ++i) {
        for (double t : {0.0, 0.7, 2.0}) {
            const TranslationField field(imagePairs(p, i, t));
            const std::vector<Vec2> out = warpPoints(p, i, t, in);
            ASSERT_EQ(out.size(), in.size());
            for (std::size_t k = 0; k < in.size(); ++k) {
                EXPECT_NEAR(out[k].x, field(in[k]).x, kTol);
                EXPECT_NEAR(out[k].y, field(in[k]).y, kTol);
            }
        }
    }
    // A point pair alone carries its own source onto its target; image b (placed) sees only the line.
    const std::vector<Vec2> src = {Vec2(40, 80)};
    Project single = p;
    single.features.erase(single.features.begin());
    EXPECT_NEAR(warpPoints(single, 0, 1.0, src)[0].y, 90.0, kTol);
    EXPECT_NEAR(warpPoints(single, 1, 1.0, src)[0].y, 80.0, kTol); // no pair on b: the identity
}

TEST(WarpPoint, APairStartedThereLeavesTheWarpOfItsVerticesAsItWas)
{
    Project p = twoImageProject();
    const double t = 1.3;
    const std::vector<Vec2> source = {Vec2(35, 50), Vec2(55, 60)}; // canvas points on image a (unplaced)
    const std::vector<Vec2> before = warpPoints(p, 0, t, source);
    Feature added;
    added.id = "added";
    added.kind = SimplexKind::Line;
    added.source = {{"a", source}};
    added.target = {key(t, before)};
    p.features.push_back(added);
    const std::vector<Vec2> after = warpPoints(p, 0, t, source);
    for (std::size_t k = 0; k < source.size(); ++k) {
        EXPECT_NEAR(after[k].x, before[k].x, 1e-6);
        EXPECT_NEAR(after[k].y, before[k].y, 1e-6);
    }
    // Whereas a target equal to the source (the old start) pins the vertices back where the photo has them.
    p.features.back().target = {key(t, source)};
    EXPECT_GT(std::abs(warpPoints(p, 0, t, source)[0].x - before[0].x), 1.0);
}

TEST(WarpPoint, OutOfRangeImageIsTheIdentity)
{
    const Project p = twoImageProject();
    const std::vector<Vec2> in = {Vec2(1, 2)};
    EXPECT_EQ(warpPoints(p, 5, 0.0, in)[0], Vec2(1, 2));
}

TEST(WarpPoint, FollowsTheFlowInFlowMapping)
{
    Project p = twoImageProject();
    p.defaults.mapping = Mapping::Flow;
    const std::vector<Vec2> in = {Vec2(10, 10), Vec2(40, 50), Vec2(90, 70)};
    const std::vector<SimplexPair> pairs = imagePairs(p, 0, 2.0);
    const VelocityField velocity(pairs);
    const TranslationField forward(pairs);
    const std::vector<Vec2> out = warpPoints(p, 0, 2.0, in);
    for (std::size_t k = 0; k < in.size(); ++k) {
        const Vec2 rk4 = integrateFlowRk4(velocity, in[k], 256);
        EXPECT_NEAR(out[k].x, rk4.x, 1e-3); // px: RK4 with 64 steps against 256
        EXPECT_NEAR(out[k].y, rk4.y, 1e-3);
    }
    // Not the forward field: the two differ at second order, here by more than rounding.
    EXPECT_GT(std::abs(out[1].x - forward(in[1]).x) + std::abs(out[1].y - forward(in[1]).y), 1e-4);
}
