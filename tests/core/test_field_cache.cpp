// The source-only cache against direct evaluation of the field (ARCHITECTURE.md §4).
#include "core/field_cache.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cstdio>
#include <random>
#include <span>

using namespace simplicia;

namespace {

std::vector<SimplexPair> mixedPairs(int count, unsigned seed, double size)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.1 * size, 0.9 * size);
    std::uniform_real_distribution<double> j(-20, 20);
    const WeightKernel kernels[] = {WeightKernel{KernelKind::Exp, 30.0}, defaultKernel(KernelKind::Hermite),
                                    defaultKernel(KernelKind::BeierNeely),
                                    WeightKernel{KernelKind::BeierNeely, 40.0, 2.0, 1.5, 0.5, 2.0}};
    std::vector<SimplexPair> pairs;
    while (static_cast<int>(pairs.size()) < count) {
        SimplexPair p;
        const auto kind = static_cast<SimplexKind>(1 + pairs.size() % 3);
        p.source.kind = p.target.kind = kind;
        const Vec2 c(u(rng), u(rng));
        for (int v = 0; v < vertexCount(kind); ++v) {
            p.source.v[v] = c + Vec2(j(rng) * 2, j(rng) * 2);
            p.target.v[v] = p.source.v[v] + Vec2(j(rng), j(rng));
        }
        p.weight = kernels[pairs.size() % 4];
        if (validateSource(p.source).empty()) {
            pairs.push_back(p);
        }
    }
    return pairs;
}

std::vector<Vec2> gridPoints(double size, double step, double margin)
{
    std::vector<Vec2> pts;
    for (double y = -margin; y <= size + margin; y += step) {
        for (double x = -margin; x <= size + margin; x += step) {
            pts.emplace_back(x, y);
        }
    }
    return pts;
}

} // namespace

TEST(FieldCache, EqualsDirectEvaluationWithinAHundredthOfAPixel)
{
    const auto pairs = mixedPairs(60, 1, 1000);
    const auto pts = gridPoints(1000, 7.3, 300);
    const TranslationField field(pairs);
    const FieldCache cache(pts, pairs);
    std::vector<Vec2> cached(pts.size());
    cache.evaluate(pairs, cached);
    double worst = 0.0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        worst = std::max(worst, glm::length(cached[i] - field(pts[i])));
    }
    EXPECT_LT(worst, 0.01); // px: the cache's stated bound (float columns, dropped weights)
}

TEST(FieldCache, FastDirectEvaluationEqualsTheDoubleField)
{
    const auto pairs = mixedPairs(40, 4, 900);
    const auto pts = gridPoints(900, 5.1, 200);
    const TranslationField field(pairs);
    std::vector<Vec2> fast(pts.size());
    evaluateFieldFast(pts, pairs, fast);
    double worst = 0.0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        worst = std::max(worst, glm::length(fast[i] - field(pts[i])));
    }
    EXPECT_LT(worst, 0.01); // px: float arithmetic of the vectorised path against the double reference
    // In place (out aliases in) gives the same answer.
    std::vector<Vec2> inPlace = pts;
    evaluateFieldFast(inPlace, pairs, inPlace);
    for (std::size_t i = 0; i < pts.size(); i += 7) {
        ASSERT_EQ(inPlace[i], fast[i]);
    }
}

TEST(FieldCache, VectorLanesEqualTheScalarPath)
{
    // The fast evaluator's inner loops vectorise (AVX2 on this machine, target_clones); a block shorter than a
    // vector runs the scalar remainder code. Each point evaluated alone (scalar) must give what it gives inside
    // full blocks (vector lanes), within 1e-4 px (float arithmetic); likewise the cache built per point vs built
    // for all. The same point set is also evaluated at offsets 1..7 into the array so that every lane position
    // and alignment is taken. (gcc -fopt-info-vec: the kernel loops vectorise with 32- and 16-byte vectors; the
    // remainder is scalar. Measured: bit-identical, as the clones use no FMA contraction.)
    const auto pairs = mixedPairs(40, 5, 800);
    const auto pts = gridPoints(800, 13.7, 120);
    ASSERT_GT(pts.size(), 3000u);
    std::vector<Vec2> together(pts.size());
    evaluateFieldFast(pts, pairs, together);
    double worst = 0.0;
    for (std::size_t i = 0; i < pts.size(); i += 7) {
        std::vector<Vec2> one(1);
        evaluateFieldFast(std::span<const Vec2>(&pts[i], 1), pairs, one);
        worst = std::max(worst, glm::length(one[0] - together[i]));
    }
    for (std::size_t offset = 1; offset < 8; ++offset) {
        std::vector<Vec2> shifted(offset, Vec2(5.0, 5.0));
        shifted.insert(shifted.end(), pts.begin(), pts.begin() + 1000);
        std::vector<Vec2> out(shifted.size());
        evaluateFieldFast(shifted, pairs, out);
        for (std::size_t i = 0; i < 1000; ++i) {
            worst = std::max(worst, glm::length(out[offset + i] - together[i]));
        }
    }
    std::vector<Vec2> cachedAll(pts.size());
    FieldCache(pts, pairs).evaluate(pairs, cachedAll);
    for (std::size_t i = 0; i < pts.size(); i += 97) {
        std::vector<Vec2> one(1);
        FieldCache(std::span<const Vec2>(&pts[i], 1), pairs).evaluate(pairs, one);
        worst = std::max(worst, glm::length(one[0] - cachedAll[i]));
    }
    std::printf("[ lanes    ] worst |vector - scalar| = %.3g px over %zu points\n", worst, pts.size());
    EXPECT_LT(worst, 1e-4);
}

TEST(FieldCache, ReusedForNewTargetsAndOnePairUpdates)
{
    auto pairs = mixedPairs(30, 2, 800);
    const auto pts = gridPoints(800, 9.0, 100);
    const FieldCache cache(pts, pairs);
    // New targets for every pair: same sources, so the cache still applies.
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> j(-15, 15);
    for (auto& p : pairs) {
        for (int v = 0; v < 3; ++v) {
            p.target.v[v] += Vec2(j(rng), j(rng));
        }
    }
    ASSERT_TRUE(cache.matches(pairs));
    std::vector<Vec2> out(pts.size());
    cache.evaluate(pairs, out);
    const TranslationField field(pairs);
    for (std::size_t i = 0; i < pts.size(); i += 13) {
        ASSERT_LT(glm::length(out[i] - field(pts[i])), 0.01) << i;
    }
    // Drag one target: the one-column update equals a full re-evaluation.
    const SimplexPair before = pairs[7];
    pairs[7].target.v[0] += Vec2(25, -10);
    pairs[7].target.v[1] += Vec2(-5, 12);
    cache.updatePair(7, before, pairs[7], out);
    std::vector<Vec2> full(pts.size());
    cache.evaluate(pairs, full);
    for (std::size_t i = 0; i < pts.size(); ++i) {
        ASSERT_LT(glm::length(out[i] - full[i]), 1e-3) << i; // px: float columns, summed in a different order
    }
    // A changed source or kernel no longer matches.
    auto moved = pairs;
    moved[3].source.v[0].x += 1.0;
    EXPECT_FALSE(cache.matches(moved));
    auto rekerneled = pairs;
    rekerneled[4].weight.mu += 1.0;
    EXPECT_FALSE(cache.matches(rekerneled));
}

namespace {

// Worst distance between the cache's field and (a) a cache built afresh for the same pairs, (b) the double field.
struct Worst {
    double fresh = 0.0;
    double direct = 0.0;
};
Worst compareWithFresh(const FieldCache& cache, std::span<const Vec2> pts, const std::vector<SimplexPair>& pairs)
{
    std::vector<Vec2> updated(pts.size()), fresh(pts.size());
    cache.evaluate(pairs, updated);
    FieldCache(pts, pairs).evaluate(pairs, fresh);
    const TranslationField field(pairs);
    Worst w;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        w.fresh = std::max(w.fresh, glm::length(updated[i] - fresh[i]));
        w.direct = std::max(w.direct, glm::length(updated[i] - field(pts[i])));
    }
    return w;
}

} // namespace

TEST(FieldCache, SourceEditsTouchOnlyTheChangedFeatures)
{
    auto pairs = mixedPairs(40, 5, 900);
    const auto pts = gridPoints(900, 6.1, 150);
    FieldCache cache(pts, pairs);
    const std::size_t n = pts.size();
    Worst worst;
    auto check = [&](const char* what, const FieldCache::SourceUpdate& u, std::size_t columns, std::size_t removed) {
        EXPECT_FALSE(u.full) << what;
        EXPECT_EQ(u.columns, columns) << what;
        EXPECT_EQ(u.removed, removed) << what;
        EXPECT_TRUE(cache.matches(pairs)) << what;
        const Worst w = compareWithFresh(cache, pts, pairs);
        std::printf(
            "[ edit     ] %-28s rows rebuilt %6zu of %zu, |updated - fresh| %.2g px, |updated - field| %.2g px\n", what,
            u.rows, n, w.fresh, w.direct);
        EXPECT_LT(w.fresh, 2e-3) << what;  // px: both caches are float columns (~1e-3 px of rounding at 1000 px)
        EXPECT_LT(w.direct, 0.01) << what; // px: the cache's stated bound
        worst.fresh = std::max(worst.fresh, w.fresh);
        worst.direct = std::max(worst.direct, w.direct);
    };
    // A drag of one source vertex in small steps: one column each time, few or no rows.
    for (int step = 0; step < 8; ++step) {
        pairs[7].source.v[1] += Vec2(3.0, -2.0);
        const auto u = cache.updateSources(pairs);
        check("drag a line's source vertex", u, 1, 1);
        EXPECT_LT(u.rows, n / 20);
    }
    pairs[12].weight.mu *= 1.7;
    check("change a kernel", cache.updateSources(pairs), 1, 1);
    pairs.erase(pairs.begin() + 20);
    check("delete a feature", cache.updateSources(pairs), 0, 1);
    {
        auto extra = mixedPairs(3, 9, 900);
        pairs.insert(pairs.begin() + 5, extra[0]);
        check("insert a feature", cache.updateSources(pairs), 1, 0);
        pairs.push_back(extra[2]);
        check("append a feature", cache.updateSources(pairs), 1, 0);
    }
    // Most features changed: a full build.
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        pairs[k].source.v[0] += Vec2(0.5, 0.25);
    }
    const auto u = cache.updateSources(pairs);
    EXPECT_TRUE(u.full);
    EXPECT_LT(compareWithFresh(cache, pts, pairs).fresh, 1e-9);
    std::printf("[ edits    ] worst over the edits: %.2g px against a fresh cache, %.2g px against the field\n",
                worst.fresh, worst.direct);
}

TEST(FieldCache, SourceEditsRebuildTheRowsAMovedFeatureDominated)
{
    // Sharp point features (exp, mu = 6 px) on a 5 x 5 lattice: each one dominates its neighbourhood, so moving
    // one away leaves the rows around its old place with a tiny fraction of their weight: those rows, and only
    // those, are rebuilt.
    std::vector<SimplexPair> pairs;
    for (int y = 0; y < 5; ++y) {
        for (int x = 0; x < 5; ++x) {
            SimplexPair p;
            p.source.kind = p.target.kind = SimplexKind::Point;
            p.source.v[0] = Vec2(100.0 + 150.0 * x, 100.0 + 150.0 * y);
            p.target.v[0] = p.source.v[0] + Vec2(3.0 * x - 6.0, 2.0 * y - 4.0);
            p.weight = WeightKernel{KernelKind::Exp, 6.0};
            pairs.push_back(p);
        }
    }
    const auto pts = gridPoints(800, 4.0, 0);
    FieldCache cache(pts, pairs);
    const std::size_t n = pts.size();
    auto check = [&](const char* what, const FieldCache::SourceUpdate& u) {
        EXPECT_FALSE(u.full) << what;
        const Worst w = compareWithFresh(cache, pts, pairs);
        std::printf(
            "[ edit     ] %-28s rows rebuilt %6zu of %zu, |updated - fresh| %.2g px, |updated - field| %.2g px\n", what,
            u.rows, n, w.fresh, w.direct);
        EXPECT_LT(w.fresh, 2e-3) << what;
        EXPECT_LT(w.direct, 0.01) << what;
        EXPECT_GT(u.rows, 0u) << what;
        EXPECT_LT(u.rows, n / 4) << what; // one point's neighbourhood among 25
    };
    pairs[12].source.v[0] = Vec2(720.0, 40.0); // the centre point jumps to a corner
    check("move a sharp point far", cache.updateSources(pairs));
    pairs.erase(pairs.begin() + 6);
    check("delete a sharp point", cache.updateSources(pairs));
}

TEST(FieldCache, FarFromEveryFeatureStaysFinite)
{
    std::vector<SimplexPair> pairs = {{Simplex{SimplexKind::Point, {Vec2(0, 0)}},
                                       Simplex{SimplexKind::Point, {Vec2(10, 0)}}, WeightKernel{KernelKind::Exp, 5.0}},
                                      {Simplex{SimplexKind::Point, {Vec2(0, 3)}},
                                       Simplex{SimplexKind::Point, {Vec2(0, 20)}}, WeightKernel{KernelKind::Exp, 5.0}}};
    const std::vector<Vec2> pts = {Vec2(1e6, 1e6), Vec2(-3e5, 2e5)};
    const FieldCache cache(pts, pairs);
    std::vector<Vec2> out(pts.size());
    cache.evaluate(pairs, out);
    const TranslationField field(pairs);
    for (std::size_t i = 0; i < pts.size(); ++i) {
        ASSERT_TRUE(std::isfinite(out[i].x) && std::isfinite(out[i].y));
        // Float columns carry ~6e-8 relative error, i.e. ~0.06 px per term at 1e6 px from the origin.
        EXPECT_LT(glm::length(out[i] - field(pts[i])), 0.5) << glm::length(out[i] - field(pts[i]));
    }
}

#include "core/frame.h"

TEST(WarpCache, BuildsOncePerClipAndMatchesTheDirectGrid)
{
    Project p;
    p.canvas = Canvas{300, 200, {0, 0, 0, 1}};
    ProjectImage img;
    img.id = "a";
    img.path = "unused";
    p.images = {img};
    Feature f;
    f.id = "l";
    f.kind = SimplexKind::Line;
    f.source = {{"a", {Vec2(100, 80), Vec2(200, 90)}}};
    GeometryKey k0;
    k0.t = 0;
    k0.from = "a";
    GeometryKey k1;
    k1.t = 1;
    k1.points = {Vec2(90, 60), Vec2(215, 100)};
    f.target = {k0, k1};
    Feature anchor;
    anchor.id = "anchor";
    anchor.kind = SimplexKind::Point;
    anchor.source = {{"a", {Vec2(10, 10)}}};
    p.features = {f, anchor};
    p.duration = 1;
    const ProjectImages images{{Image(300, 200, glm::vec4(1.0f))}, *p.canvas, {}};
    WarpCache cache(GridKind::Uniform);
    for (double t : {0.0, 0.25, 0.5, 1.0}) {
        const auto layers = frameLayers(p, t);
        ASSERT_EQ(layers.size(), 1u);
        const ForwardGrid& cached = cache.grid(p, images, layers[0]);
        const ForwardGrid direct = buildForwardGrid(300, 200, 300, 200, Placement{}, TranslationField(layers[0].pairs),
                                                    GridOptions{p.defaults.gridSpacing, p.defaults.border});
        ASSERT_EQ(cached.moved.size(), direct.moved.size()) << "t=" << t;
        for (std::size_t i = 0; i < direct.moved.size(); ++i) {
            ASSERT_LT(glm::length(cached.moved[i] - direct.moved[i]), 0.01) << "t=" << t << " vertex " << i; // px
        }
    }
    // Targets changed every frame, sources never did: one lattice and one cache.
    EXPECT_EQ(cache.builds(), 2);
    // A changed source builds a new cache (the uniform lattice stays).
    p.features[0].source[0].second[0].x += 2.0;
    for (double t : {0.5, 0.75}) {
        const auto layers = frameLayers(p, t);
        const ForwardGrid& cached = cache.grid(p, images, layers[0]);
        const ForwardGrid direct = buildForwardGrid(300, 200, 300, 200, Placement{}, TranslationField(layers[0].pairs),
                                                    GridOptions{p.defaults.gridSpacing, p.defaults.border});
        for (std::size_t i = 0; i < direct.moved.size(); ++i) {
            ASSERT_LT(glm::length(cached.moved[i] - direct.moved[i]), 0.01) << "t=" << t << " vertex " << i; // px
        }
    }
    EXPECT_EQ(cache.builds(), 2); // the cache was updated for the edited feature, not built again
    EXPECT_EQ(cache.updates(), 1);
}
