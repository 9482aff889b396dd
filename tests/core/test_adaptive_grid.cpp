// The error-bounded adaptive grid: within 0.25 px of the exact field everywhere in the image, crack-free, and
// far fewer triangles than the uniform lattice on a real caricature.
#include "core/forward_grid.h"
#include "core/frame.h"
#include "core/project_io.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <map>

using namespace simplicia;

namespace {

// Walks every triangle in rest space and, at each sample of a regular lattice (step h) inside it, compares the
// linearly interpolated moved position with the exact field. Returns the worst deviation; counts the samples.
double worstDeviation(const ForwardGrid& g, const TranslationField& field, const Placement& placement, int imageW,
                      int imageH, double h, std::size_t& samples)
{
    double worst = 0.0;
    samples = 0;
    for (std::size_t t = 0; t < g.triangleCount(); ++t) {
        const Vec2 a = g.rest[g.indices[3 * t]], b = g.rest[g.indices[3 * t + 1]], c = g.rest[g.indices[3 * t + 2]];
        const Vec2 ma = g.moved[g.indices[3 * t]], mb = g.moved[g.indices[3 * t + 1]],
                   mc = g.moved[g.indices[3 * t + 2]];
        const double area = cross(b - a, c - a);
        const double x0 = std::max(0.0, std::min({a.x, b.x, c.x})),
                     x1 = std::min<double>(imageW, std::max({a.x, b.x, c.x}));
        const double y0 = std::max(0.0, std::min({a.y, b.y, c.y})),
                     y1 = std::min<double>(imageH, std::max({a.y, b.y, c.y}));
        for (double y = std::ceil(y0 / h) * h; y <= y1; y += h) {
            for (double x = std::ceil(x0 / h) * h; x <= x1; x += h) {
                const Vec2 p(x, y);
                const double wa = cross(c - b, p - b) / area, wb = cross(a - c, p - c) / area,
                             wc = cross(b - a, p - a) / area;
                if (wa < -1e-12 || wb < -1e-12 || wc < -1e-12) {
                    continue;
                }
                const Vec2 interpolated = wa * ma + wb * mb + wc * mc;
                worst = std::max(worst, glm::length(interpolated - field(placement.apply(p))));
                ++samples;
            }
        }
    }
    return worst;
}

} // namespace

TEST(AdaptiveGrid, WithinQuarterPixelAndAQuarterOfTheTrianglesOnTheCaricature)
{
    auto loaded = loadProject(std::string(SIMPLICIA_SOURCE_DIR) + "/examples/hopper_caricature.simplicia.json");
    ASSERT_TRUE(loaded) << loaded.error().message;
    const Project& p = loaded->project;
    const std::vector<SimplexPair> pairs = imagePairs(p, 0, 0.0);
    const TranslationField field(pairs);
    GridOptions uniformOptions{p.defaults.gridSpacing, p.defaults.border, GridKind::Uniform, 0.25};
    GridOptions adaptiveOptions = uniformOptions;
    adaptiveOptions.kind = GridKind::Adaptive;
    ForwardGrid uniform = makeGridLattice(512, 600, 512, 600, Placement{}, uniformOptions, 0);
    moveGrid(uniform, Placement{}, field);
    ForwardGrid adaptive = makeAdaptiveLattice(512, 600, 512, 600, Placement{}, adaptiveOptions, 0, {&field});
    moveGrid(adaptive, Placement{}, field);
    const double ratio = static_cast<double>(adaptive.triangleCount()) / static_cast<double>(uniform.triangleCount());
    std::printf("[ adaptive ] %zu triangles vs %zu uniform (%.1f%%)\n", adaptive.triangleCount(),
                uniform.triangleCount(), 100.0 * ratio);
    EXPECT_LE(ratio, 0.25);
    std::size_t samples = 0;
    const double worst = worstDeviation(adaptive, field, Placement{}, 512, 600, 0.5, samples);
    std::printf("[ adaptive ] worst deviation %.4f px over %zu samples\n", worst, samples);
    EXPECT_GT(samples, 512u * 600u * 3u); // every 0.5 px across the image (some samples lie on shared edges)
    EXPECT_LE(worst, 0.25);               // px: the grid's guarantee
    EXPECT_EQ(countFoldedTriangles(adaptive), 0);
}

TEST(AdaptiveGrid, CrackFreeEveryInteriorEdgeSharedByTwoTriangles)
{
    // A sharp point feature forces deep refinement next to coarse cells: hanging vertices must be fanned in.
    std::vector<SimplexPair> pairs = {{Simplex{SimplexKind::Point, {Vec2(100, 90)}},
                                       Simplex{SimplexKind::Point, {Vec2(112, 80)}},
                                       WeightKernel{KernelKind::Exp, 6.0}},
                                      {Simplex{SimplexKind::Point, {Vec2(20, 20)}},
                                       Simplex{SimplexKind::Point, {Vec2(20, 20)}},
                                       WeightKernel{KernelKind::Exp, 6.0}}};
    const TranslationField field(pairs);
    const ForwardGrid g =
        makeAdaptiveLattice(256, 200, 256, 200, Placement{},
                            GridOptions{4.0, Border::Transparent, GridKind::Adaptive, 0.25}, 0, {&field});
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    double area = 0.0;
    for (std::size_t t = 0; t < g.triangleCount(); ++t) {
        const std::uint32_t v[3] = {g.indices[3 * t], g.indices[3 * t + 1], g.indices[3 * t + 2]};
        const double a2 = cross(g.rest[v[1]] - g.rest[v[0]], g.rest[v[2]] - g.rest[v[0]]);
        ASSERT_GT(a2, 0.0) << "triangle " << t << " is not positively oriented at rest";
        area += 0.5 * a2;
        for (int e = 0; e < 3; ++e) {
            const std::uint32_t p = v[e], q = v[(e + 1) % 3];
            ++edges[{std::min(p, q), std::max(p, q)}];
        }
    }
    EXPECT_NEAR(area, 256.0 * 200.0, 1e-6); // the triangles tile the image exactly: no gaps, no overlaps
    int boundaryEdges = 0;
    for (const auto& [edge, count] : edges) {
        ASSERT_LE(count, 2);
        boundaryEdges += count == 1 ? 1 : 0;
        if (count == 1) {
            const Vec2 a = g.rest[edge.first], b = g.rest[edge.second];
            const bool onBorder = (a.x == b.x && (a.x == 0 || a.x == 256)) || (a.y == b.y && (a.y == 0 || a.y == 200));
            ASSERT_TRUE(onBorder) << "an interior edge is used once: a crack at (" << a.x << "," << a.y << ")-(" << b.x
                                  << "," << b.y << ")";
        }
    }
    EXPECT_GT(boundaryEdges, 0);
}
