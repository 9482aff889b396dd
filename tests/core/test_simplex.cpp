// Distances, pair maps and weight kernels (ARCHITECTURE.md §1).
#include "core/simplex.h"
#include "core/weight_kernel.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <random>

using namespace simplicia;

namespace {

// Brute force: the smallest distance to 20001 evenly spaced points of the segment. Its error is at most half
// the sample spacing, |q - p| / 40000.
double bruteSegment(Vec2 p, Vec2 q, Vec2 x)
{
    double best = 1e300;
    for (int i = 0; i <= 20000; ++i) {
        const double s = i / 20000.0;
        best = std::min(best, glm::length(x - (p + s * (q - p))));
    }
    return best;
}

// Brute force inside test by barycentric coordinates from a 3x3 solve (independent of the edge-function test).
bool insideTriangle(Vec2 a, Vec2 b, Vec2 c, Vec2 x)
{
    const double det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
    const double l1 = ((x.x - a.x) * (c.y - a.y) - (c.x - a.x) * (x.y - a.y)) / det;
    const double l2 = ((b.x - a.x) * (x.y - a.y) - (x.x - a.x) * (b.y - a.y)) / det;
    return l1 >= 0 && l2 >= 0 && l1 + l2 <= 1;
}

} // namespace

TEST(Distance, SegmentMatchesBruteForceIncludingBothEnds)
{
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-100, 100);
    int beforeStart = 0, afterEnd = 0, between = 0;
    for (int i = 0; i < 300; ++i) {
        const Vec2 p(u(rng), u(rng)), q(u(rng), u(rng)), x(u(rng), u(rng));
        const double s = glm::dot(x - p, q - p) / glm::dot(q - p, q - p);
        (s < 0 ? beforeStart : s > 1 ? afterEnd : between)++;
        const double tol = glm::length(q - p) / 40000.0 + 1e-9;
        EXPECT_NEAR(distanceToSegment(p, q, x), bruteSegment(p, q, x), tol);
    }
    // The random cases cover both end regions and the middle.
    EXPECT_GT(beforeStart, 20);
    EXPECT_GT(afterEnd, 20);
    EXPECT_GT(between, 20);
}

TEST(Distance, TriangleIsZeroInsideAndEdgeDistanceOutside)
{
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-100, 100);
    int inside = 0, outside = 0;
    for (int i = 0; i < 300; ++i) {
        Vec2 a(u(rng), u(rng)), b(u(rng), u(rng)), c(u(rng), u(rng));
        if (i % 2) {
            std::swap(b, c); // both orientations
        }
        const Vec2 x(u(rng) * 0.5, u(rng) * 0.5);
        const double d = distanceToTriangle(a, b, c, x);
        if (insideTriangle(a, b, c, x)) {
            ++inside;
            EXPECT_EQ(d, 0.0);
        } else {
            ++outside;
            const double brute = std::min({bruteSegment(a, b, x), bruteSegment(b, c, x), bruteSegment(c, a, x)});
            EXPECT_NEAR(d, brute, 300.0 / 40000.0 + 1e-9);
        }
    }
    EXPECT_GT(inside, 20);
    EXPECT_GT(outside, 20);
}

TEST(Distance, PointIsEuclidean)
{
    EXPECT_DOUBLE_EQ(distanceToPoint({1, 2}, {4, 6}), 5.0);
    Simplex s{SimplexKind::Point, {Vec2(1, 2)}};
    EXPECT_DOUBLE_EQ(distanceToSimplex(s, {4, 6}), 5.0);
}

TEST(Simplex, DegenerateSourcesAreRejected)
{
    EXPECT_TRUE(validateSource({SimplexKind::Line, {Vec2(0, 0), Vec2(1, 0)}}).empty());
    EXPECT_FALSE(validateSource({SimplexKind::Line, {Vec2(5, 5), Vec2(5, 5 + 1e-7)}}).empty());
    EXPECT_FALSE(validateSource({SimplexKind::Triangle, {Vec2(0, 0), Vec2(1, 1), Vec2(2, 2)}}).empty());
    EXPECT_FALSE(validateSource({SimplexKind::Point, {Vec2(0, std::nan(""))}}).empty());
    EXPECT_TRUE(validateSource({SimplexKind::Triangle, {Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)}}).empty());
}

TEST(Simplex, LengthForBeierNeely)
{
    EXPECT_DOUBLE_EQ(simplexLength({SimplexKind::Point, {Vec2(3, 3)}}), 1.0);
    EXPECT_DOUBLE_EQ(simplexLength({SimplexKind::Line, {Vec2(0, 0), Vec2(3, 4)}}), 5.0);
    EXPECT_DOUBLE_EQ(simplexLength({SimplexKind::Triangle, {Vec2(0, 0), Vec2(6, 0), Vec2(0, 8)}}), 10.0);
}

TEST(Kernel, ValuesAtZeroAndBeyondMu)
{
    const WeightKernel e = defaultKernel(KernelKind::Exp);
    EXPECT_DOUBLE_EQ(weight(e, 0.0, 1.0), 1.0);
    WeightKernel h = defaultKernel(KernelKind::Hermite);
    h.mu = 10;
    h.a = 0.3;
    EXPECT_DOUBLE_EQ(weight(h, 0.0, 1.0), 1.0);
    EXPECT_NEAR(weight(h, 10.0, 1.0), 0.3, 1e-15);
    EXPECT_NEAR(weight(h, 1e6, 1.0), 0.3, 1e-15);
    WeightKernel bn = defaultKernel(KernelKind::BeierNeely);
    bn.a = 1.0;
    bn.b = 2.0;
    bn.l = 1.0;
    bn.p = 0.0;
    EXPECT_DOUBLE_EQ(weight(bn, 0.0, 7.0), 1.0); // (l / (a + 0))^b with l = a = 1
    bn.p = 1.0;
    EXPECT_DOUBLE_EQ(weight(bn, 0.0, 7.0), 49.0); // (l L^p / a)^b = 7^2
}

TEST(Kernel, PositiveNonIncreasingAndLogConsistent)
{
    std::vector<WeightKernel> kernels = {defaultKernel(KernelKind::Exp), defaultKernel(KernelKind::Hermite),
                                         defaultKernel(KernelKind::BeierNeely)};
    WeightKernel bn = defaultKernel(KernelKind::BeierNeely);
    bn.b = 0.5;
    bn.p = 1.5;
    kernels.push_back(bn);
    for (const WeightKernel& k : kernels) {
        double prev = weight(k, 0.0, 30.0);
        for (double d = 0.25; d < 2000.0; d *= 1.1) {
            const double w = weight(k, d, 30.0);
            EXPECT_GT(w, 0.0) << kernelName(k.kind) << " d=" << d;
            EXPECT_LE(w, prev) << kernelName(k.kind) << " d=" << d;
            // logWeight is the log of weight to 1e-12 relative.
            EXPECT_NEAR(logWeight(k, d, 30.0), std::log(w), 1e-12 * std::max(1.0, std::abs(std::log(w))));
            prev = w;
        }
    }
}

TEST(Kernel, ValidationNamesTheParameter)
{
    WeightKernel k = defaultKernel(KernelKind::Hermite);
    k.a = 1.0;
    EXPECT_NE(std::string(validateKernel(k)).find("a must"), std::string::npos);
    k = defaultKernel(KernelKind::Exp);
    k.mu = 0.0;
    EXPECT_NE(std::string(validateKernel(k)).find("mu"), std::string::npos);
    k = defaultKernel(KernelKind::BeierNeely);
    k.p = -1.0;
    EXPECT_NE(std::string(validateKernel(k)).find("p must"), std::string::npos);
}
