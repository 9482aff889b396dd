// `motion: rigid` with `spin` for lines and triangles (project-format.md, "How a track arrives at a key").
#include "core/track.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace simplicia;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTol = 1e-9; // px / rad: a few hundred ulps of the trigonometry at these magnitudes

Project lineProject(std::vector<GeometryKey> keys, SimplexKind kind = SimplexKind::Line)
{
    Project p;
    ProjectImage a;
    a.id = "a";
    a.path = "a.png";
    p.images = {a};
    Feature f;
    f.id = "f";
    f.kind = kind;
    if (kind == SimplexKind::Line) {
        f.source = {{"a", {Vec2(0, 0), Vec2(10, 0)}}};
    } else {
        f.source = {{"a", {Vec2(0, 0), Vec2(10, 0), Vec2(0, 10)}}};
    }
    f.target = std::move(keys);
    p.features = {f};
    return p;
}

GeometryKey key(double t, std::vector<Vec2> pts, Motion motion = Motion::Vertex, int spin = 0,
                Interp interp = Interp::Linear)
{
    GeometryKey k;
    k.t = t;
    k.points = std::move(pts);
    k.motion = motion;
    k.spin = spin;
    k.interp = interp;
    return k;
}

double angleOf(const std::vector<Vec2>& line)
{
    const Vec2 d = line[1] - line[0];
    return std::atan2(d.y, d.x);
}

} // namespace

TEST(TrackRigid, TurnIsShortestAndHalfTurnGoesPositive)
{
    EXPECT_NEAR(rigidTurn(0.0, kPi / 2, 0), kPi / 2, kTol);
    EXPECT_NEAR(rigidTurn(kPi * 0.9, -kPi * 0.9, 0), 0.2 * kPi, kTol); // across the +-pi seam
    EXPECT_NEAR(rigidTurn(0.0, kPi, 0), kPi, kTol);
    EXPECT_NEAR(rigidTurn(0.0, -kPi, 0), kPi, kTol);
    EXPECT_NEAR(rigidTurn(kPi / 2, -kPi / 2, 0), kPi, kTol);
    EXPECT_NEAR(rigidTurn(0.0, 0.0, 2), 4 * kPi, kTol);
    EXPECT_NEAR(rigidTurn(0.0, kPi / 2, -1), kPi / 2 - 2 * kPi, kTol);
}

TEST(TrackRigid, LineWithSpinTwoAndNoNetTurnEndsWhereItStarted)
{
    const std::vector<Vec2> line{Vec2(100, 50), Vec2(140, 50)};
    Project p = lineProject({key(0, line), key(8, line, Motion::Rigid, 2)});
    const Feature& f = p.features[0];
    const Vec2 mid(120, 50);
    // Two whole turns over 8 s, linearly: 90 degrees at 1 s (1/8), 180 at 2 s (1/4), 270 at 3 s.
    for (double t : {0.5, 1.0, 2.0, 3.0, 5.5, 7.9}) {
        const std::vector<Vec2> v = evaluateTarget(p, f, t);
        EXPECT_NEAR(glm::length(v[1] - v[0]), 40.0, kTol) << "t=" << t; // length kept
        EXPECT_NEAR(glm::length(0.5 * (v[0] + v[1]) - mid), 0.0, kTol) << "t=" << t;
    }
    const std::vector<Vec2> q1 = evaluateTarget(p, f, 1.0);
    EXPECT_NEAR(angleOf(q1), kPi / 2, kTol); // +90 degrees: y-down, so clockwise on screen
    EXPECT_NEAR(q1[1].x, 120.0, kTol);
    EXPECT_NEAR(q1[1].y, 70.0, kTol); // the end that was on the right now points down
    const std::vector<Vec2> q2 = evaluateTarget(p, f, 2.0);
    EXPECT_NEAR(q2[1].x, 100.0, kTol); // half a turn: the ends have swapped
    EXPECT_NEAR(q2[1].y, 50.0, kTol);
    const std::vector<Vec2> end = evaluateTarget(p, f, 8.0);
    EXPECT_NEAR(end[0].x, 100.0, kTol);
    EXPECT_NEAR(end[1].x, 140.0, kTol);
    const std::vector<Vec2> nearEnd = evaluateTarget(p, f, 8.0 - 1e-7);
    EXPECT_NEAR(nearEnd[1].x, 140.0, 1e-4); // continuous into the key
}

TEST(TrackRigid, NegativeSpinTurnsCounterClockwise)
{
    const std::vector<Vec2> line{Vec2(0, 0), Vec2(20, 0)};
    Project p = lineProject({key(0, line), key(4, line, Motion::Rigid, -1)});
    const std::vector<Vec2> v = evaluateTarget(p, p.features[0], 1.0); // a quarter of -360
    EXPECT_NEAR(angleOf(v), -kPi / 2, kTol);
}

TEST(TrackRigid, LineMovesByMidpointLogLengthAndAngle)
{
    // From horizontal length 10 at (5, 0) to vertical length 40 at (105, 20): half a turn of +90 degrees.
    Project p = lineProject({key(0, {Vec2(0, 0), Vec2(10, 0)}), key(2, {Vec2(105, 0), Vec2(105, 40)}, Motion::Rigid)});
    const std::vector<Vec2> v = evaluateTarget(p, p.features[0], 1.0);
    const Vec2 mid = 0.5 * (v[0] + v[1]);
    EXPECT_NEAR(mid.x, 55.0, kTol);
    EXPECT_NEAR(mid.y, 10.0, kTol);
    EXPECT_NEAR(glm::length(v[1] - v[0]), 20.0, kTol); // geometric mean of 10 and 40: log length is linear
    EXPECT_NEAR(angleOf(v), kPi / 4, kTol);
}

TEST(TrackRigid, ExactHalfTurnGoesClockwise)
{
    Project p = lineProject({key(0, {Vec2(0, 0), Vec2(10, 0)}), key(1, {Vec2(10, 0), Vec2(0, 0)}, Motion::Rigid)});
    const std::vector<Vec2> v = evaluateTarget(p, p.features[0], 0.5);
    EXPECT_NEAR(angleOf(v), kPi / 2, kTol);
    EXPECT_NEAR(glm::length(v[1] - v[0]), 10.0, kTol);
}

TEST(TrackRigid, EaseAndHoldFollowTheKeysInterp)
{
    const std::vector<Vec2> line{Vec2(0, 0), Vec2(10, 0)};
    Project ease = lineProject({key(0, line), key(1, line, Motion::Rigid, 1, Interp::Ease)});
    const double s = 0.25, e = s * s * (3 - 2 * s);
    EXPECT_NEAR(std::remainder(angleOf(evaluateTarget(ease, ease.features[0], s)) - 2 * kPi * e, 2 * kPi), 0.0, kTol);
    Project hold = lineProject({key(0, line), key(1, {Vec2(0, 0), Vec2(0, 10)}, Motion::Rigid, 1, Interp::Hold)});
    EXPECT_NEAR(angleOf(evaluateTarget(hold, hold.features[0], 0.99)), 0.0, kTol);
    EXPECT_NEAR(angleOf(evaluateTarget(hold, hold.features[0], 1.0)), kPi / 2, kTol);
}

TEST(TrackRigid, SmoothInterpolatesTheParametersThroughTheKeys)
{
    // Three rigid keys, each a quarter turn further, length kept: a smooth rigid track keeps the length everywhere
    // and its angle is the Catmull–Rom curve of the unwrapped angles 0, pi/2, pi (a straight line here: uniform keys).
    Project p = lineProject({key(0, {Vec2(0, 0), Vec2(10, 0)}),
                             key(1, {Vec2(5, -5), Vec2(5, 5)}, Motion::Rigid, 0, Interp::Smooth),
                             key(2, {Vec2(10, 0), Vec2(0, 0)}, Motion::Rigid, 0, Interp::Smooth)});
    for (double t : {0.25, 0.5, 1.5, 1.75}) {
        const std::vector<Vec2> v = evaluateTarget(p, p.features[0], t);
        EXPECT_NEAR(glm::length(v[1] - v[0]), 10.0, kTol) << "t=" << t;
    }
    // On [1, 2]: tangents (pi - 0)/2 at t = 1 and one-sided (pi - pi/2)/1 at t = 2, so the angle is linear.
    EXPECT_NEAR(angleOf(evaluateTarget(p, p.features[0], 1.5)), 0.75 * kPi, kTol);
    // The midpoint stays at (5, 0) at every key, so it stays there.
    const std::vector<Vec2> v = evaluateTarget(p, p.features[0], 0.3);
    EXPECT_NEAR(0.5 * (v[0].x + v[1].x), 5.0, kTol);
    EXPECT_NEAR(0.5 * (v[0].y + v[1].y), 0.0, kTol);
}

TEST(TrackRigid, PolarDecompositionSplitsRotationAndStretch)
{
    // M = R(30 deg) * S with S = [[2, 0.5], [0.5, 1]].
    const double a = kPi / 6, c = std::cos(a), s = std::sin(a);
    const double m00 = c * 2 - s * 0.5, m01 = c * 0.5 - s * 1, m10 = s * 2 + c * 0.5, m11 = s * 0.5 + c * 1;
    PolarParts pp;
    ASSERT_TRUE(polarDecompose(m00, m01, m10, m11, pp));
    EXPECT_NEAR(pp.angle, a, kTol);
    EXPECT_NEAR(pp.s00, 2.0, kTol);
    EXPECT_NEAR(pp.s01, 0.5, kTol);
    EXPECT_NEAR(pp.s11, 1.0, kTol);
    EXPECT_FALSE(polarDecompose(-1, 0, 0, 1, pp)); // a reflection
}

TEST(TrackRigid, TriangleTurnsRigidlyAboutItsCentroid)
{
    // The same triangle turned by 90 degrees about its centroid, plus one spin: at 1/10 of the segment it has
    // turned by (90 + 360) / 10 = 45 degrees and kept its shape.
    const std::vector<Vec2> tri{Vec2(0, 0), Vec2(30, 0), Vec2(0, 30)};
    const Vec2 c(10, 10);
    std::vector<Vec2> turned;
    for (const Vec2& v : tri) {
        const Vec2 r = v - c;
        turned.push_back(c + Vec2(-r.y, r.x)); // +90 degrees, y-down
    }
    Project p = lineProject({key(0, tri), key(10, turned, Motion::Rigid, 1)}, SimplexKind::Triangle);
    const std::vector<Vec2> v = evaluateTarget(p, p.features[0], 1.0);
    const Vec2 d = v[1] - v[0];
    EXPECT_NEAR(std::atan2(d.y, d.x), kPi / 4, kTol);
    EXPECT_NEAR(glm::length(d), 30.0, kTol);
    EXPECT_NEAR(glm::length(v[2] - v[0]), 30.0, kTol);
    EXPECT_NEAR(glm::length((v[0] + v[1] + v[2]) / 3.0 - c), 0.0, kTol);
    const std::vector<Vec2> end = evaluateTarget(p, p.features[0], 10.0 - 1e-9);
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(glm::length(end[k] - turned[k]), 0.0, 1e-5);
    }
}

TEST(TrackRigid, TriangleStretchIsLinearFromIdentity)
{
    // A pure stretch by 3 along x about the centroid, moved by (60, 0): halfway the stretch is 2.
    const std::vector<Vec2> tri{Vec2(0, 0), Vec2(30, 0), Vec2(0, 30)};
    const std::vector<Vec2> wide{Vec2(40, 0), Vec2(130, 0), Vec2(40, 30)};
    Project p = lineProject({key(0, tri), key(2, wide, Motion::Rigid)}, SimplexKind::Triangle);
    const std::vector<Vec2> v = evaluateTarget(p, p.features[0], 1.0);
    EXPECT_NEAR(v[1].x - v[0].x, 60.0, kTol);
    EXPECT_NEAR(v[1].y - v[0].y, 0.0, kTol);
    EXPECT_NEAR(v[2].y - v[0].y, 30.0, kTol);
    EXPECT_NEAR((v[0].x + v[1].x + v[2].x) / 3.0, 40.0, kTol); // centroid 10 -> 70, halfway 40
}

TEST(TrackRigid, OppositeOrientationFallsBackToVertexMotion)
{
    const std::vector<Vec2> tri{Vec2(0, 0), Vec2(30, 0), Vec2(0, 30)};
    const std::vector<Vec2> mirrored{Vec2(0, 0), Vec2(-30, 0), Vec2(0, 30)};
    Project p = lineProject({key(0, tri), key(2, mirrored, Motion::Rigid, 3)}, SimplexKind::Triangle);
    const std::vector<Vec2> v = evaluateTarget(p, p.features[0], 1.0);
    EXPECT_NEAR(v[1].x, 0.0, kTol); // each vertex on its own, linearly
    EXPECT_NEAR(v[1].y, 0.0, kTol);
    EXPECT_NEAR(v[2].y, 30.0, kTol);
}
