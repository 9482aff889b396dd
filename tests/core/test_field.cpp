// The per-pair maps and the blended field (ARCHITECTURE.md §1). Field values to 1e-9 px in double.
#include "core/translation_field.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <random>

using namespace simplicia;

namespace {

constexpr double kTol = 1e-9; // px

std::vector<Vec2> samplePoints(unsigned seed, int n = 500, double range = 600)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-range, range);
    std::vector<Vec2> pts;
    for (int i = 0; i < n; ++i) {
        pts.emplace_back(u(rng), u(rng));
    }
    return pts;
}

SimplexPair linePair(Vec2 p, Vec2 q, Vec2 p2, Vec2 q2, WeightKernel w = defaultKernel(KernelKind::Exp))
{
    return {Simplex{SimplexKind::Line, {p, q}}, Simplex{SimplexKind::Line, {p2, q2}}, w};
}

} // namespace

TEST(Field, NoPairsIsIdentity)
{
    TranslationField f;
    EXPECT_EQ(f(Vec2(3.25, -7.5)), Vec2(3.25, -7.5));
}

TEST(Field, SinglePointIsExactTranslation)
{
    TranslationField f({{Simplex{SimplexKind::Point, {Vec2(10, 20)}}, Simplex{SimplexKind::Point, {Vec2(13.5, 16)}},
                         defaultKernel(KernelKind::Exp)}});
    for (Vec2 x : samplePoints(1)) {
        const Vec2 y = f(x);
        EXPECT_NEAR(y.x, x.x + 3.5, kTol);
        EXPECT_NEAR(y.y, x.y - 4.0, kTol);
    }
}

TEST(Field, SingleLineIsBeierNeelyEverywhere)
{
    const Vec2 P(100, 120), Q(180, 90), P2(60, 200), Q2(150, 260);
    TranslationField f({linePair(P, Q, P2, Q2)});
    for (Vec2 x : samplePoints(2)) {
        // Beier–Neely written out independently: u along, v across in pixels.
        const Vec2 d = Q - P;
        const double u = ((x.x - P.x) * d.x + (x.y - P.y) * d.y) / (d.x * d.x + d.y * d.y);
        const double v = ((x.x - P.x) * -d.y + (x.y - P.y) * d.x) / std::hypot(d.x, d.y);
        const Vec2 d2 = Q2 - P2;
        const Vec2 expected = P2 + u * d2 + v * Vec2(-d2.y, d2.x) / std::hypot(d2.x, d2.y);
        const Vec2 y = f(x);
        EXPECT_NEAR(y.x, expected.x, kTol);
        EXPECT_NEAR(y.y, expected.y, kTol);
    }
}

TEST(Field, LineOfEqualLengthIsRigid)
{
    // Rotate a 50 px line by 30 degrees about its start and move it: distances between points are kept.
    const double a = 30.0 * 3.14159265358979323846 / 180.0;
    const Vec2 P(200, 200), Q(250, 200);
    const Vec2 P2(300, 180), Q2 = P2 + 50.0 * Vec2(std::cos(a), std::sin(a));
    TranslationField f({linePair(P, Q, P2, Q2)});
    const auto pts = samplePoints(3, 100);
    for (std::size_t i = 1; i < pts.size(); ++i) {
        EXPECT_NEAR(glm::length(f(pts[i]) - f(pts[i - 1])), glm::length(pts[i] - pts[i - 1]), 1e-8);
    }
}

TEST(Field, LongerLineStretchesAlongOnly)
{
    // Target twice as long on the same axis: x doubles about P along the line, y (across) is unchanged.
    TranslationField f({linePair({0, 0}, {100, 0}, {0, 0}, {200, 0})});
    for (Vec2 x : samplePoints(4)) {
        const Vec2 y = f(x);
        EXPECT_NEAR(y.x, 2.0 * x.x, kTol);
        EXPECT_NEAR(y.y, x.y, kTol);
    }
}

TEST(Field, SingleTriangleIsExactAffineMapWithShear)
{
    // A pure shear x' = x + 0.5 y, plus a translation.
    auto affine = [](Vec2 p) { return Vec2(p.x + 0.5 * p.y + 7.0, p.y - 3.0); };
    const Vec2 a(50, 60), b(150, 70), c(90, 160);
    TranslationField f(
        {{Simplex{SimplexKind::Triangle, {a, b, c}}, Simplex{SimplexKind::Triangle, {affine(a), affine(b), affine(c)}},
          defaultKernel(KernelKind::Exp)}});
    for (Vec2 x : samplePoints(5)) {
        const Vec2 y = f(x);
        const Vec2 e = affine(x);
        EXPECT_NEAR(y.x, e.x, kTol);
        EXPECT_NEAR(y.y, e.y, kTol);
    }
}

TEST(Field, MapPairAgreesWithCachedField)
{
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(0, 400);
    for (SimplexKind kind : {SimplexKind::Point, SimplexKind::Line, SimplexKind::Triangle}) {
        Simplex s{kind, {Vec2(u(rng), u(rng)), Vec2(u(rng), u(rng)), Vec2(u(rng), u(rng))}};
        Simplex t{kind, {Vec2(u(rng), u(rng)), Vec2(u(rng), u(rng)), Vec2(u(rng), u(rng))}};
        TranslationField f({{s, t, defaultKernel(KernelKind::Exp)}});
        for (Vec2 x : samplePoints(10, 50)) {
            const Vec2 a = f(x), b = mapPair(s, t, x);
            EXPECT_NEAR(a.x, b.x, 1e-9 * std::max(1.0, glm::length(b)));
            EXPECT_NEAR(a.y, b.y, 1e-9 * std::max(1.0, glm::length(b)));
        }
    }
}

TEST(Field, BlendIsWeightedMean)
{
    const WeightKernel k{KernelKind::Exp, 30.0};
    const SimplexPair p1{Simplex{SimplexKind::Point, {Vec2(0, 0)}}, Simplex{SimplexKind::Point, {Vec2(10, 0)}}, k};
    const SimplexPair p2 = linePair({100, 0}, {100, 50}, {90, 10}, {95, 70}, k);
    TranslationField f({p1, p2});
    for (Vec2 x : samplePoints(6, 100, 200)) {
        const double w1 = std::exp(-distanceToSimplex(p1.source, x) / 30.0);
        const double w2 = std::exp(-distanceToSimplex(p2.source, x) / 30.0);
        const Vec2 e = (w1 * mapPair(p1.source, p1.target, x) + w2 * mapPair(p2.source, p2.target, x)) / (w1 + w2);
        const Vec2 y = f(x);
        EXPECT_NEAR(y.x, e.x, kTol);
        EXPECT_NEAR(y.y, e.y, kTol);
    }
}

TEST(Field, FarFromEveryFeatureStillWeightedMeanNotNaN)
{
    // exp with mu = 5 at 1e6 px: every weight underflows to 0 in double (exp(-2e5)), so 0/0 unless the blend
    // works in log space. Expected: the weighted mean by log-weights, computed here in long double.
    const WeightKernel k{KernelKind::Exp, 5.0};
    const SimplexPair p1{Simplex{SimplexKind::Point, {Vec2(0, 0)}}, Simplex{SimplexKind::Point, {Vec2(10, 0)}}, k};
    const SimplexPair p2{Simplex{SimplexKind::Point, {Vec2(0, 3)}}, Simplex{SimplexKind::Point, {Vec2(0, 20)}}, k};
    TranslationField f({p1, p2});
    const Vec2 x(1e6, 1e6);
    const Vec2 y = f(x);
    ASSERT_TRUE(std::isfinite(y.x) && std::isfinite(y.y));
    const long double d1 = glm::length(x - Vec2(0, 0)), d2 = glm::length(x - Vec2(0, 3));
    const long double r = std::exp(-(d2 - d1) / 5.0L); // w2 / w1
    const long double ex = x.x + (10.0L * 1 + 0.0L * r) / (1 + r);
    const long double ey = x.y + (0.0L * 1 + 17.0L * r) / (1 + r);
    EXPECT_NEAR(y.x, static_cast<double>(ex), 1e-6);
    EXPECT_NEAR(y.y, static_cast<double>(ey), 1e-6);
    // Between the two translations, not at either: both still count.
    EXPECT_GT(y.x - x.x, 0.1);
    EXPECT_GT(y.y - x.y, 0.1);
}

TEST(Field, DegenerateTargetLineKeepsSourceDirectionAndStaysFinite)
{
    TranslationField f({linePair({0, 0}, {100, 0}, {50, 50}, {50, 50})});
    const Vec2 y = f(Vec2(20, 10));
    EXPECT_TRUE(std::isfinite(y.x) && std::isfinite(y.y));
    // u = 0.2 collapses onto the point; v = 10 px across along the source's perpendicular (0, 1).
    EXPECT_NEAR(y.x, 50.0, kTol);
    EXPECT_NEAR(y.y, 60.0, kTol);
}

TEST(Field, InverseDropsNonInvertibleTargets)
{
    const SimplexPair tri{Simplex{SimplexKind::Triangle, {Vec2(0, 0), Vec2(10, 0), Vec2(0, 10)}},
                          Simplex{SimplexKind::Triangle, {Vec2(0, 0), Vec2(5, 5), Vec2(10, 10)}},
                          defaultKernel(KernelKind::Exp)};
    const SimplexPair pt{Simplex{SimplexKind::Point, {Vec2(0, 0)}}, Simplex{SimplexKind::Point, {Vec2(4, 0)}},
                         defaultKernel(KernelKind::Exp)};
    const TranslationField inv = TranslationField::inverseOf({tri, pt});
    ASSERT_EQ(inv.pairs().size(), 1u);
    const Vec2 y = inv(Vec2(30, 30));
    EXPECT_NEAR(y.x, 26.0, kTol);
    EXPECT_NEAR(y.y, 30.0, kTol);
}

TEST(Field, EvaluateMatchesPointwise)
{
    std::vector<SimplexPair> pairs = {linePair({10, 10}, {80, 30}, {12, 5}, {90, 40}),
                                      {Simplex{SimplexKind::Point, {Vec2(50, 90)}},
                                       Simplex{SimplexKind::Point, {Vec2(55, 80)}},
                                       defaultKernel(KernelKind::BeierNeely)}};
    TranslationField f(pairs);
    const auto pts = samplePoints(8, 20000, 300);
    std::vector<Vec2> out(pts.size());
    f.evaluate(pts, out);
    for (std::size_t i = 0; i < pts.size(); i += 97) {
        EXPECT_EQ(out[i], f(pts[i]));
    }
}
