#include "core/raster.h"

#include "core/field_cache.h"
#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <span>

namespace simplicia {

namespace {

void storePixel(Image& layer, int x, int y, glm::vec4 c)
{
    float* p = &layer.rgba[layer.index(x, y)];
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
    p[3] = c.a;
}

// Edge function E(p) = A p.x + B p.y + C of the directed edge u -> v (cross(v - u, p - u)), with its coefficients
// computed from the endpoints in a canonical order, so that the two triangles sharing an edge get exactly opposite
// values at every pixel centre: none falls through the crack between them.
struct Edge {
    double a, b, c;
    double at(double x, double y) const { return a * x + b * y + c; }
};

inline Edge makeEdge(Vec2 u, Vec2 v)
{
    const bool canonical = u.x < v.x || (u.x == v.x && u.y < v.y);
    const Vec2 p = canonical ? u : v;
    const Vec2 q = canonical ? v : u;
    Edge e{-(q.y - p.y), q.x - p.x, 0.0};
    e.c = -(e.a * p.x + e.b * p.y);
    if (!canonical) {
        e = {-e.a, -e.b, -e.c};
    }
    return e;
}

struct EdgeCrossing {
    double k0 = 0.0, k1 = 0.0; ///< the pixel index where the edge's value crosses 0 on row py: k0 + k1 py
    explicit EdgeCrossing(const Edge& e)
    {
        if (e.a != 0.0) {
            k0 = -e.c / e.a - 0.5;
            k1 = -e.b / e.a;
        }
    }
};

// The pixels x in [x0, x1] of the row at height py where the edge's value is >= 0: an interval, because
// fl(fl(fl(a x) + fl(b y)) + c) is monotone in x. `lo`/`hi` narrow to it. The boundary's estimate comes
// from solving the line in double; it is then moved to the exact boundary by evaluating the edge itself, so
// the covered pixels are exactly those whose three edge values are >= 0, whatever the estimate's error.
inline void clipSpan(const Edge& e, const EdgeCrossing& cross, double py, int x0, int x1, int& lo, int& hi)
{
    const auto inside = [&](int x) { return e.at(x + 0.5, py) >= 0.0; };
    if (e.a == 0.0) {
        if (!inside(x0)) {
            lo = x1 + 1;
        }
        return;
    }
    const double xs = cross.k0 + cross.k1 * py; // an estimate: the loops below find the exact pixel
    double guess = std::isfinite(xs) ? std::clamp(xs, x0 - 1.0, x1 + 1.0) : (e.a > 0.0 ? x0 : x1);
    if (e.a > 0.0) {                     // holds from some pixel on: the first pixel where it holds
        int t = static_cast<int>(guess); // ceil of a small value, without libm
        t += static_cast<double>(t) < guess ? 1 : 0;
        t = std::clamp(t, x0, x1 + 1);
        while (t > x0 && inside(t - 1)) {
            --t;
        }
        while (t <= x1 && !inside(t)) {
            ++t;
        }
        lo = std::max(lo, t);
    } else {                             // holds up to some pixel: the last pixel where it holds
        int t = static_cast<int>(guess); // floor of a small value, without libm
        t -= static_cast<double>(t) > guess ? 1 : 0;
        t = std::clamp(t, x0 - 1, x1);
        while (t < x1 && inside(t + 1)) {
            ++t;
        }
        while (t >= x0 && !inside(t)) {
            --t;
        }
        hi = std::min(hi, t);
    }
}

void rasterizeBand(const ForwardGrid& grid, std::span<const std::uint32_t> triangles, const Image& texture,
                   Image& layer, int bandY0, int bandY1)
{
    for (const std::uint32_t t : triangles) { // binned: each reaches the band
        const std::uint32_t ia = grid.indices[3 * t], ib = grid.indices[3 * t + 1], ic = grid.indices[3 * t + 2];
        Vec2 a = grid.moved[ia], b = grid.moved[ib], c = grid.moved[ic];
        const double minY = std::min({a.y, b.y, c.y});
        const double maxY = std::max({a.y, b.y, c.y});
        Vec2 ua = grid.uv[ia], ub = grid.uv[ib], uc = grid.uv[ic];
        const double area = signedArea2(a, b, c);
        if (area == 0.0 || !std::isfinite(area)) {
            continue;
        }
        if (area < 0.0) { // a folded triangle is drawn too, like GL without culling
            std::swap(b, c);
            std::swap(ub, uc);
        }
        // Pixel rows whose centre y + 0.5 lies in [minY, maxY].
        const int y0 = std::max(bandY0, static_cast<int>(std::ceil(std::max(minY - 0.5, -1.0))));
        const int y1 =
            std::min(bandY1 - 1, static_cast<int>(std::floor(std::min(maxY - 0.5, static_cast<double>(bandY1)))));
        const double minX = std::min({a.x, b.x, c.x});
        const double maxX = std::max({a.x, b.x, c.x});
        const int x0 = std::max(0, static_cast<int>(std::ceil(std::max(minX - 0.5, -1.0))));
        const int x1 = std::min(layer.width - 1,
                                static_cast<int>(std::floor(std::min(maxX - 0.5, static_cast<double>(layer.width)))));
        if (x0 > x1 || y0 > y1) {
            continue;
        }
        const Edge e0 = makeEdge(b, c); // weight of a
        const Edge e1 = makeEdge(c, a); // weight of b
        const Edge e2 = makeEdge(a, b); // weight of c
        const EdgeCrossing c0(e0), c1(e1), c2(e2);
        // The texture coordinate is affine over the triangle: (w0 ua + w1 ub + w2 uc) / (w0 + w1 + w2), where the
        // weights' sum is the constant 2 |area| (their x and y coefficients cancel), so uv = g0 + gx px + gy py.
        const double inv = 1.0 / (e0.c + e1.c + e2.c + (e0.a + e1.a + e2.a) * a.x + (e0.b + e1.b + e2.b) * a.y);
        const Vec2 gx = (e0.a * ua + e1.a * ub + e2.a * uc) * inv;
        const Vec2 gy = (e0.b * ua + e1.b * ub + e2.b * uc) * inv;
        const Vec2 g0 = (e0.c * ua + e1.c * ub + e2.c * uc) * inv;
        for (int y = y0; y <= y1; ++y) {
            const double py = y + 0.5;
            int lo = x0, hi = x1;
            clipSpan(e0, c0, py, x0, x1, lo, hi);
            clipSpan(e1, c1, py, x0, x1, lo, hi);
            clipSpan(e2, c2, py, x0, x1, lo, hi);
            const Vec2 row = g0 + gy * py;
            float* out = &layer.rgba[layer.index(0, y)];
            for (int x = lo; x <= hi; ++x) {
                const double px = x + 0.5;
                texture.sampleBilinearInto(row.x + gx.x * px, row.y + gx.y * px, out + static_cast<std::size_t>(x) * 4);
            }
        }
    }
}

} // namespace

void rasterizeGrid(const ForwardGrid& grid, const Image& texture, Image& layer)
{
    // Bands of 32 rows, each with the triangles that reach it, in index order (so folds resolve as in one pass);
    // workers take the next band as they finish one, since a warp spreads its triangles unevenly.
    constexpr int kBandHeight = 32;
    const int bandCount = (layer.height + kBandHeight - 1) / kBandHeight;
    if (bandCount <= 0) {
        return;
    }
    std::vector<std::vector<std::uint32_t>> bins(static_cast<std::size_t>(bandCount));
    const std::size_t triangles = grid.triangleCount();
    for (std::size_t t = 0; t < triangles; ++t) {
        const Vec2 a = grid.moved[grid.indices[3 * t]], b = grid.moved[grid.indices[3 * t + 1]],
                   c = grid.moved[grid.indices[3 * t + 2]];
        // Rows whose centre lies in [minY, maxY], as rasterizeBand counts them; a non-finite triangle is skipped.
        const double lo = std::ceil(std::min({a.y, b.y, c.y}) - 0.5);
        const double hi = std::floor(std::max({a.y, b.y, c.y}) - 0.5);
        if (!(lo <= hi) || hi < 0.0 || lo > layer.height - 1) {
            continue;
        }
        const int first = static_cast<int>(std::max(lo, 0.0)) / kBandHeight;
        const int last = static_cast<int>(std::min(hi, layer.height - 1.0)) / kBandHeight;
        for (int band = first; band <= last; ++band) {
            bins[static_cast<std::size_t>(band)].push_back(static_cast<std::uint32_t>(t));
        }
    }
    std::atomic<int> next{0};
    parallelFor(static_cast<std::size_t>(workerCount()), [&](std::size_t, std::size_t) {
        for (int band = next++; band < bandCount; band = next++) {
            const int y0 = band * kBandHeight;
            rasterizeBand(grid, bins[static_cast<std::size_t>(band)], texture, layer, y0,
                          std::min(layer.height, y0 + kBandHeight));
        }
    });
}

void inverseWarp(const TranslationField& inverseField, const Image& texture, const Placement& placement, Border border,
                 Image& layer)
{
    const Similarity toImage = placement.inverse();
    parallelFor(
        static_cast<std::size_t>(layer.height),
        [&](std::size_t begin, std::size_t end) {
            std::vector<Vec2> row(static_cast<std::size_t>(layer.width));
            for (std::size_t yy = begin; yy < end; ++yy) {
                const int y = static_cast<int>(yy);
                for (int x = 0; x < layer.width; ++x) {
                    row[static_cast<std::size_t>(x)] = Vec2(x + 0.5, y + 0.5);
                }
                // One row at a time through the vectorised evaluator (float, within 0.01 px of the double field).
                evaluateFieldFast(row, inverseField.pairs(), row);
                for (int x = 0; x < layer.width; ++x) {
                    const Vec2 p = toImage.apply(row[static_cast<std::size_t>(x)]);
                    if (border == Border::Transparent &&
                        !(p.x >= 0.0 && p.y >= 0.0 && p.x <= texture.width && p.y <= texture.height)) {
                        storePixel(layer, x, y, glm::vec4(0.0f));
                        continue;
                    }
                    texture.sampleBilinearInto(p.x, p.y, &layer.rgba[layer.index(x, y)]);
                }
            }
        },
        8);
}

} // namespace simplicia
