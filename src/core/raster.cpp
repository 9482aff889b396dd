#include "core/raster.h"

#include "core/field_cache.h"
#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstring>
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

// ceil and floor of a finite value clamped into [lo, hi] (small integers), without libm: the baseline x86-64 has
// no rounding instruction, and these run several times a triangle.
inline int ceilWithin(double v, int lo, int hi)
{
    const double c = v > lo ? (v < hi ? v : hi) : lo;
    const int t = static_cast<int>(c); // truncation: equal to floor for c >= 0, to ceil for c <= 0
    return t + (static_cast<double>(t) < c ? 1 : 0);
}

inline int floorWithin(double v, int lo, int hi)
{
    const double c = v > lo ? (v < hi ? v : hi) : lo;
    const int t = static_cast<int>(c);
    return t - (static_cast<double>(t) > c ? 1 : 0);
}

struct EdgeCrossing {
    double k0 = 0.0, k1 = 0.0; ///< the pixel index where the edge's value crosses 0 on row py: k0 + k1 py
    explicit EdgeCrossing(const Edge& e)
    {
        if (e.a != 0.0) { // an estimate (clipSpan finds the exact pixel): one division, not two
            const double r = 1.0 / e.a;
            k0 = -e.c * r - 0.5;
            k1 = -e.b * r;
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

// Where rasterizeBand puts a pixel's sample: the float layer as it is, or composited and quantised to 8 bits.
struct FloatSink {
    Image& layer;
    int width() const { return layer.width; }
    void prepareRows(int, int) const {}
    template <bool kInterior>
    void shadeRow(const Image& texture, int y, int lo, int hi, Vec2 row, Vec2 gx) const
    {
        float* out = &layer.rgba[layer.index(0, y)];
#if defined(__SSE2__)
        const TexelView t{texture.rgba.data(), texture.width, texture.height};
        for (int x = lo; x <= hi; ++x) {
            const double px = x + 0.5;
            const double u = row.x + gx.x * px, v = row.y + gx.y * px;
            _mm_storeu_ps(out + static_cast<std::size_t>(x) * 4,
                          kInterior ? sampleBilinearInteriorPs(t, u, v) : sampleBilinearPs(t, u, v));
        }
#else
        for (int x = lo; x <= hi; ++x) {
            const double px = x + 0.5;
            texture.sampleBilinearInto(row.x + gx.x * px, row.y + gx.y * px, out + static_cast<std::size_t>(x) * 4);
        }
#endif
    }
};

struct Rgba8Sink {
    std::uint8_t* out;
    int w;
    glm::vec4 background; ///< premultiplied
    int width() const { return w; }
    // The band's rows start as the background alone: what the float path's uncovered (zero) pixels become.
    void prepareRows(int y0, int y1) const
    {
        const std::uint8_t bg[4] = {quantizeUnit8(background.r), quantizeUnit8(background.g),
                                    quantizeUnit8(background.b), 255};
        for (int y = y0; y < y1; ++y) {
            std::uint8_t* row = out + static_cast<std::size_t>(y) * w * 4;
            for (int x = 0; x < w; ++x) {
                std::memcpy(row + 4 * x, bg, 4);
            }
        }
    }
    // The float path's composite, out = layer + (1 - layer.a) * background, then toRgba8's quantisation
    // (quantizeUnit8) with an opaque alpha: the same operations in the same order, so the same bytes.
    template <bool kInterior>
    void shadeRow(const Image& texture, int y, int lo, int hi, Vec2 row, Vec2 gx) const
    {
        // Locals only in the loop: a store of bytes may alias anything reached through a reference.
        std::uint8_t* const rowOut = out + static_cast<std::size_t>(y) * w * 4;
#if defined(__SSE2__)
        const TexelView t{texture.rgba.data(), texture.width, texture.height};
        const __m128 bg = _mm_loadu_ps(&background.r);
        for (int x = lo; x <= hi; ++x) {
            const double px = x + 0.5;
            const double u = row.x + gx.x * px, v = row.y + gx.y * px;
            const __m128 s = kInterior ? sampleBilinearInteriorPs(t, u, v) : sampleBilinearPs(t, u, v);
            const __m128 k = _mm_sub_ps(_mm_set1_ps(1.0f), _mm_shuffle_ps(s, s, _MM_SHUFFLE(3, 3, 3, 3)));
            const __m128 c = _mm_add_ps(s, _mm_mul_ps(k, bg));
            const __m128 q = _mm_min_ps(_mm_max_ps(_mm_add_ps(_mm_mul_ps(c, _mm_set1_ps(255.0f)), _mm_set1_ps(0.5f)),
                                                   _mm_setzero_ps()),
                                        _mm_set1_ps(255.0f));
            const __m128i i32 = _mm_cvttps_epi32(q); // truncation, as the cast to an integer
            const __m128i i16 = _mm_packs_epi32(i32, i32);
            const std::uint32_t rgba = static_cast<std::uint32_t>(_mm_cvtsi128_si32(_mm_packus_epi16(i16, i16)));
            const std::uint32_t opaque = rgba | 0xff000000u; // little-endian: byte 3 is alpha
            std::memcpy(rowOut + static_cast<std::size_t>(x) * 4, &opaque, 4);
        }
#else
        const glm::vec4 bg = background;
        for (int x = lo; x <= hi; ++x) {
            const double px = x + 0.5;
            float s[4];
            texture.sampleBilinearInto(row.x + gx.x * px, row.y + gx.y * px, s);
            const float k = 1.0f - s[3];
            std::uint8_t* p = rowOut + static_cast<std::size_t>(x) * 4;
            p[0] = quantizeUnit8(s[0] + k * bg.r);
            p[1] = quantizeUnit8(s[1] + k * bg.g);
            p[2] = quantizeUnit8(s[2] + k * bg.b);
            p[3] = 255;
        }
#endif
    }
};

// Triangles whose bounding box is at most this many pixels wide find each row's run from a bit mask.
constexpr int kMaskWidth = 32;

template <typename Sink>
void rasterizeBand(const ForwardGrid& grid, std::span<const std::uint32_t> triangles, const Image& texture,
                   const Sink& sink, int bandY0, int bandY1)
{
    sink.prepareRows(bandY0, bandY1);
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
        const int y0 = ceilWithin(minY - 0.5, bandY0, bandY1);
        const int y1 = floorWithin(maxY - 0.5, bandY0 - 1, bandY1 - 1);
        const double minX = std::min({a.x, b.x, c.x});
        const double maxX = std::max({a.x, b.x, c.x});
        const int x0 = ceilWithin(minX - 0.5, 0, sink.width());
        const int x1 = floorWithin(maxX - 0.5, -1, sink.width() - 1);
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
        // Texture coordinates that stay strictly inside the texel centres' box (with an inset far above the
        // rounding of a covered pixel's coordinate, which the gradient bound keeps small: slivers go the general
        // way) are sampled without the clamps, which change nothing there.
        constexpr double kInset = 1e-3;
        const double uMin = std::min({ua.x, ub.x, uc.x}), uMax = std::max({ua.x, ub.x, uc.x});
        const double vMin = std::min({ua.y, ub.y, uc.y}), vMax = std::max({ua.y, ub.y, uc.y});
        const bool interior = uMin > 0.5 + kInset && uMax < texture.width - 0.5 - kInset && vMin > 0.5 + kInset &&
                              vMax < texture.height - 0.5 - kInset &&
                              std::abs(gx.x) + std::abs(gx.y) + std::abs(gy.x) + std::abs(gy.y) < 1e3;
        const int boxWidth = x1 - x0 + 1;
        for (int y = y0; y <= y1; ++y) {
            const double py = y + 0.5;
            int lo = x0, hi = x1;
            if (boxWidth <= kMaskWidth) {
                // A small triangle (the usual, a lattice cell's half): every pixel of the box's row tested against
                // the three edges, exactly the values clipSpan tests ((a px + b py) + c, b py made once), into a
                // mask. The covered pixels are one run (each edge holds on an interval), so the mask's lowest and
                // highest bits bound it: no data-dependent loop to mispredict.
                const double b0 = e0.b * py, b1 = e1.b * py, b2 = e2.b * py;
                std::uint32_t mask = 0;
                for (int i = 0; i < boxWidth; ++i) {
                    const double px = (x0 + i) + 0.5;
                    const bool in = (e0.a * px + b0 + e0.c >= 0.0) & (e1.a * px + b1 + e1.c >= 0.0) &
                                    (e2.a * px + b2 + e2.c >= 0.0);
                    mask |= static_cast<std::uint32_t>(in) << i;
                }
                if (mask == 0) {
                    continue;
                }
                lo = x0 + std::countr_zero(mask);
                hi = x0 + 31 - std::countl_zero(mask);
            } else {
                clipSpan(e0, c0, py, x0, x1, lo, hi);
                clipSpan(e1, c1, py, x0, x1, lo, hi);
                clipSpan(e2, c2, py, x0, x1, lo, hi);
            }
            const Vec2 row = g0 + gy * py;
            if (interior) {
                sink.template shadeRow<true>(texture, y, lo, hi, row, gx);
            } else {
                sink.template shadeRow<false>(texture, y, lo, hi, row, gx);
            }
        }
    }
}

template <typename Sink>
void rasterizeBands(const ForwardGrid& grid, const Image& texture, const Sink& sink, int height)
{
    // Bands of 32 rows, each with the triangles that reach it, in index order (so folds resolve as in one pass);
    // workers take the next band as they finish one, since a warp spreads its triangles unevenly.
    constexpr int kBandHeight = 32;
    const int bandCount = (height + kBandHeight - 1) / kBandHeight;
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
        if (!(lo <= hi) || hi < 0.0 || lo > height - 1) {
            continue;
        }
        const int first = static_cast<int>(std::max(lo, 0.0)) / kBandHeight;
        const int last = static_cast<int>(std::min(hi, height - 1.0)) / kBandHeight;
        for (int band = first; band <= last; ++band) {
            bins[static_cast<std::size_t>(band)].push_back(static_cast<std::uint32_t>(t));
        }
    }
    std::atomic<int> next{0};
    parallelFor(static_cast<std::size_t>(workerCount()), [&](std::size_t, std::size_t) {
        for (int band = next++; band < bandCount; band = next++) {
            const int y0 = band * kBandHeight;
            rasterizeBand(grid, bins[static_cast<std::size_t>(band)], texture, sink, y0,
                          std::min(height, y0 + kBandHeight));
        }
    });
}

} // namespace

void rasterizeGrid(const ForwardGrid& grid, const Image& texture, Image& layer)
{
    rasterizeBands(grid, texture, FloatSink{layer}, layer.height);
}

void rasterizeGridRgba8(const ForwardGrid& grid, const Image& texture, glm::vec4 background, int width, int height,
                        std::span<std::uint8_t> out)
{
    if (width <= 0 || height <= 0 || out.size() < static_cast<std::size_t>(width) * height * 4) {
        return;
    }
    rasterizeBands(grid, texture, Rgba8Sink{out.data(), width, background}, height);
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
