#include "core/raster.h"

#include "core/field_cache.h"
#include "core/parallel.h"

#include <algorithm>
#include <cmath>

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

void rasterizeBand(const ForwardGrid& grid, const Image& texture, Image& layer, int bandY0, int bandY1)
{
    const std::size_t triangles = grid.triangleCount();
    const double bandTop = bandY0 + 0.5, bandBottom = bandY1 - 0.5;
    for (std::size_t t = 0; t < triangles; ++t) {
        const std::uint32_t ia = grid.indices[3 * t], ib = grid.indices[3 * t + 1], ic = grid.indices[3 * t + 2];
        Vec2 a = grid.moved[ia], b = grid.moved[ib], c = grid.moved[ic];
        const double minY = std::min({a.y, b.y, c.y});
        const double maxY = std::max({a.y, b.y, c.y});
        if (maxY < bandTop || minY > bandBottom) {
            continue;
        }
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
        const int y1 = std::min(bandY1 - 1, static_cast<int>(std::floor(std::min(maxY - 0.5, static_cast<double>(bandY1)))));
        const double minX = std::min({a.x, b.x, c.x});
        const double maxX = std::max({a.x, b.x, c.x});
        const int x0 = std::max(0, static_cast<int>(std::ceil(std::max(minX - 0.5, -1.0))));
        const int x1 =
            std::min(layer.width - 1, static_cast<int>(std::floor(std::min(maxX - 0.5, static_cast<double>(layer.width)))));
        if (x0 > x1 || y0 > y1) {
            continue;
        }
        const Edge e0 = makeEdge(b, c); // weight of a
        const Edge e1 = makeEdge(c, a); // weight of b
        const Edge e2 = makeEdge(a, b); // weight of c
        for (int y = y0; y <= y1; ++y) {
            const double py = y + 0.5;
            for (int x = x0; x <= x1; ++x) {
                const double px = x + 0.5;
                const double w0 = e0.at(px, py);
                const double w1 = e1.at(px, py);
                const double w2 = e2.at(px, py);
                if (w0 < 0.0 || w1 < 0.0 || w2 < 0.0) {
                    continue;
                }
                const double inv = 1.0 / (w0 + w1 + w2);
                const Vec2 uv = (w0 * ua + w1 * ub + w2 * uc) * inv;
                storePixel(layer, x, y, texture.sampleBilinear(uv.x, uv.y));
            }
        }
    }
}

} // namespace

void rasterizeGrid(const ForwardGrid& grid, const Image& texture, Image& layer)
{
    const int bands = std::max(1, workerCount());
    const int bandHeight = std::max(1, (layer.height + bands - 1) / bands);
    const int bandCount = (layer.height + bandHeight - 1) / bandHeight;
    parallelFor(static_cast<std::size_t>(bandCount), [&](std::size_t begin, std::size_t end) {
        for (std::size_t band = begin; band < end; ++band) {
            const int y0 = static_cast<int>(band) * bandHeight;
            rasterizeBand(grid, texture, layer, y0, std::min(layer.height, y0 + bandHeight));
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
                    storePixel(layer, x, y, texture.sampleBilinear(p.x, p.y));
                }
            }
        },
        8);
}

} // namespace simplicia
