#include "core/raster.h"

#include "core/field_cache.h"
#include "core/parallel.h"
#include "core/raster_kernel.h"

#include <algorithm>
#include <emmintrin.h>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <span>

namespace simplicia {

namespace detail {

void planSampler(const MipTexture& texture, TextureFilter filter, Vec2 a, Vec2 b, detail::SpanSampler& s)
{
    FootprintPlan plan;
    if (filter == TextureFilter::Footprint) {
        plan = planFootprint(a, b, texture.levelCount());
    }
    // (i + 0.5) / n - 0.5 for n = 1..4 taps.
    static constexpr double kOffset[5][4] = {{0, 0, 0, 0},
                                             {0, 0, 0, 0},
                                             {-0.25, 0.25, 0, 0},
                                             {-1.0 / 3.0, 0, 1.0 / 3.0, 0},
                                             {-0.375, -0.125, 0.125, 0.375}};
    s.taps = plan.nx * plan.ny;
    for (int j = 0, k = 0; j < plan.ny; ++j) {
        const double oy = kOffset[plan.ny][j];
        for (int i = 0; i < plan.nx; ++i, ++k) {
            const double ox = kOffset[plan.nx][i];
            s.ox[k] = plan.spread * static_cast<float>(ox * a.x + oy * b.x);
            s.oy[k] = plan.spread * static_cast<float>(ox * a.y + oy * b.y);
        }
    }
    s.levels = plan.blend > 0.0f ? 2 : 1;
    const float norm = (texture.eightBit() ? 1.0f / 255.0f : 1.0f) / static_cast<float>(s.taps);
    s.weight[0] = (1.0f - plan.blend) * norm;
    s.weight[1] = plan.blend * norm;
    for (int l = 0; l < s.levels; ++l) {
        const MipLevel& m = texture.level(plan.level + l);
        detail::SpanLevel& d = s.level[l];
        d.texels8 = m.texels8;
        d.texelsF = m.texelsF;
        d.rowStep = m.stride * 4;
        d.scaleX = m.scaleX;
        d.scaleY = m.scaleY;
        d.maxX = static_cast<float>(m.width - 1);
        d.maxY = static_cast<float>(m.height - 1);
    }
}

} // namespace detail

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
    double k0 = 0.0, k1 = 0.0; ///< where the edge's value crosses 0 on the line at height py: x = k0 + k1 py
    explicit EdgeCrossing(const Edge& e)
    {
        if (e.a != 0.0) { // an estimate (clipSpan finds the exact pixel): one division, not two
            const double r = 1.0 / e.a;
            k0 = -e.c * r;
            k1 = -e.b * r;
        }
    }
};

// The pixels x in [x0, x1] whose sample point (x + ox, py) has the edge's value >= 0: an interval, because
// fl(fl(fl(a x) + fl(b y)) + c) is monotone in x. `lo`/`hi` narrow to it. The boundary's estimate comes
// from solving the line in double; it is then moved to the exact boundary by evaluating the edge itself, so
// the covered pixels are exactly those whose three edge values are >= 0, whatever the estimate's error.
inline void clipSpan(const Edge& e, const EdgeCrossing& cross, double ox, double py, int x0, int x1, int& lo, int& hi)
{
    const auto inside = [&](int x) { return e.at(x + ox, py) >= 0.0; };
    if (e.a == 0.0) {
        if (!inside(x0)) {
            lo = x1 + 1;
        }
        return;
    }
    const double xs = cross.k0 + cross.k1 * py - ox; // an estimate: the loops below find the exact pixel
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

// clipSpan without the exact walk where it cannot change the answer: when the estimated crossing lies farther from
// a pixel's sample point than its rounding error could move it (1e-9 of the magnitudes involved, far above double
// rounding), the sign of the edge function at every sample point of the row is the one the estimate gives.
inline void clipSpanFast(const Edge& e, const EdgeCrossing& cross, double ox, double py, int x0, int x1, int& lo,
                         int& hi)
{
    if (e.a != 0.0) {
        const double xs = cross.k0 + cross.k1 * py - ox;
        const double eps = 1e-9 * (std::abs(cross.k0) + std::abs(cross.k1 * py) + std::abs(ox) + 1.0);
        if (xs > x0 - 1.0 && xs < x1 + 1.0) {
            double f = static_cast<double>(static_cast<int>(xs)); // floor of a small value, without libm
            f -= f > xs ? 1.0 : 0.0;
            if (xs - f > eps && f + 1.0 - xs > eps) {
                const int t = static_cast<int>(f);
                if (e.a > 0.0) {
                    lo = std::max(lo, t + 1);
                } else {
                    hi = std::min(hi, t);
                }
                return;
            }
        }
    }
    clipSpan(e, cross, ox, py, x0, x1, lo, hi);
}

// Triangles whose bounding box is at most this many pixels wide find each row's run from a bit mask.
constexpr int kMaskWidth = detail::TriangleRows::kMaxBox; // the kernel finds a narrow triangle's rows alike

// The covered pixels [lo, hi] of the row at height py (pixel centres) of the triangle with edges e0, e1, e2 (and
// their crossings), within its box [x0, x1]; false when there are none. A box at most kMaskWidth wide (the usual: a
// lattice cell's half) tests every pixel of the row against the three edges, two at a time, with exactly the values
// the span search confirms with ((a px + b py) + c in that order), into a mask: the covered pixels are one run (each
// edge holds on an interval), so the mask's lowest and highest bits bound it, with no data-dependent loop. A wider
// box solves the edge lines (clipSpanFast). Both give exactly the pixels whose three edge values are >= 0.
inline bool rowRun(const Edge& e0, const Edge& e1, const Edge& e2, const EdgeCrossing& c0, const EdgeCrossing& c1,
                   const EdgeCrossing& c2, double py, int x0, int x1, int& lo, int& hi)
{
    lo = x0;
    hi = x1;
    const int boxWidth = x1 - x0 + 1;
    if (boxWidth > kMaskWidth) {
        clipSpanFast(e0, c0, 0.5, py, x0, x1, lo, hi);
        clipSpanFast(e1, c1, 0.5, py, x0, x1, lo, hi);
        clipSpanFast(e2, c2, 0.5, py, x0, x1, lo, hi);
        return lo <= hi;
    }
    const __m128d b0 = _mm_set1_pd(e0.b * py), b1 = _mm_set1_pd(e1.b * py), b2 = _mm_set1_pd(e2.b * py);
    const __m128d a0 = _mm_set1_pd(e0.a), a1 = _mm_set1_pd(e1.a), a2 = _mm_set1_pd(e2.a);
    const __m128d k0 = _mm_set1_pd(e0.c), k1 = _mm_set1_pd(e1.c), k2 = _mm_set1_pd(e2.c);
    const __m128d zero = _mm_setzero_pd(), two = _mm_set1_pd(2.0);
    __m128d px = _mm_setr_pd(x0 + 0.5, x0 + 1.5); // exact: small integers and halves
    std::uint64_t wide = 0;
    for (int i = 0; i < boxWidth; i += 2) {
        __m128d in = _mm_cmpge_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(a0, px), b0), k0), zero);
        in = _mm_and_pd(in, _mm_cmpge_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(a1, px), b1), k1), zero));
        in = _mm_and_pd(in, _mm_cmpge_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(a2, px), b2), k2), zero));
        wide |= static_cast<std::uint64_t>(_mm_movemask_pd(in)) << i;
        px = _mm_add_pd(px, two);
    }
    // A pixel past the box (an odd width's last lane) does not count.
    const std::uint32_t bits = static_cast<std::uint32_t>(wide & ((std::uint64_t{1} << boxWidth) - 1));
    if (bits == 0) {
        return false;
    }
    lo = x0 + std::countr_zero(bits);
    hi = x0 + 31 - std::countl_zero(bits);
    return true;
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
        for (int y = y0; y <= y1; ++y) {
            const double py = y + 0.5;
            int lo = 0, hi = -1;
            if (!rowRun(e0, e1, e2, c0, c1, c2, py, x0, x1, lo, hi)) {
                continue;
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

// Coverage samples of rasterizeGridFiltered: GL's standard 4x positions (0.375, 0.125), (0.875, 0.375),
// (0.125, 0.625), (0.625, 0.875) in window coordinates, whose y runs up; the canvas's runs down, so each is
// mirrored within its pixel. One sample at the centre without multisampling.
constexpr double kSampleX4[4] = {0.375, 0.875, 0.125, 0.625};
constexpr double kSampleY4[4] = {0.875, 0.625, 0.375, 0.125};
constexpr double kSampleX1[1] = {0.5};
constexpr double kSampleY1[1] = {0.5};

// Per pixel of a band: which samples hold a colour (bits 0-3), or kFull when all four hold the same one, which then
// lives in the layer itself. The four samples of a pixel that is neither kFull nor empty live in a block of the band's
// sample pool (`slot` says which), taken when a triangle first covers part of the pixel: only the outline's and the
// folds' pixels take one, so a band holds a few of them, not four colours for every pixel. A fully covered pixel costs
// one colour store, as without multisampling.
constexpr std::uint8_t kFull = 0x1F;

inline std::size_t area(int w, int rows)
{
    return static_cast<std::size_t>(w) * static_cast<std::size_t>(rows);
}

struct BandScratch {
    int width = 0;
    std::unique_ptr<std::uint8_t[]> mask;  // kBandHeight x width
    std::unique_ptr<std::uint32_t[]> slot; // kBandHeight x width: the pool block of a partly covered pixel
    std::vector<float> pool;               // blocks of 4 samples x RGBA
    std::unique_ptr<float[]> colours;      // kBandHeight x width x RGBA: one triangle's fragment colours
    std::unique_ptr<std::uint8_t[]> bits;  // width: one row's coverage of one triangle
    // One triangle's covered pixels in the band (at most the band's): index, samples mask, texture coordinate.
    std::unique_ptr<std::uint32_t[]> pixel;
    std::unique_ptr<std::uint8_t[]> pixelMask;
    std::unique_ptr<float[]> u, v;
    std::unique_ptr<float[]> output; // kBandHeight x width x RGBA: the band's rows when the output is not a float layer
    explicit BandScratch(int w, int rows)
        : width(w)
        , mask(new std::uint8_t[area(w, rows)])
        , slot(new std::uint32_t[area(w, rows)])
        , colours(new float[area(w, rows) * 4])
        , bits(new std::uint8_t[static_cast<std::size_t>(w)])
        , pixel(new std::uint32_t[area(w, rows)])
        , pixelMask(new std::uint8_t[area(w, rows)])
        , u(new float[area(w, rows)])
        , v(new float[area(w, rows)])
        , output(new float[area(w, rows) * 4])
    {}
};

// The x extent of triangle v within the rows [ylo, yhi]: the extent of its edges clipped to them. False when the
// triangle does not reach those rows.
inline bool bandExtent(const Vec2 v[3], double ylo, double yhi, double& xmin, double& xmax)
{
    xmin = std::numeric_limits<double>::infinity();
    xmax = -xmin;
    for (int j = 0; j < 3; ++j) {
        const Vec2 p = v[j], q = v[(j + 1) % 3];
        const double lo = std::min(p.y, q.y), hi = std::max(p.y, q.y);
        if (hi < ylo || lo > yhi) {
            continue;
        }
        if (p.y == q.y) {
            xmin = std::min({xmin, p.x, q.x});
            xmax = std::max({xmax, p.x, q.x});
            continue;
        }
        const double k = (q.x - p.x) / (q.y - p.y);
        const double xa = p.x + k * (std::max(lo, ylo) - p.y), xb = p.x + k * (std::min(hi, yhi) - p.y);
        xmin = std::min({xmin, xa, xb});
        xmax = std::max({xmax, xa, xb});
    }
    return xmin <= xmax;
}

// Writes colour c (RGBA) into the samples `bits` of a pixel (mask m, its layer colour p, its four samples q), without
// a branch per sample: each sample becomes c or stays, by a mask.
inline void storeSamples(std::uint8_t& m, const float* p, float* q, const float* c, unsigned bits)
{
    const __m128 colour = _mm_loadu_ps(c);
    if (m == kFull) { // all four samples hold p's colour: spread it before some are overwritten
        const __m128 old = _mm_loadu_ps(p);
        for (int k = 0; k < 4; ++k) {
            _mm_storeu_ps(q + 4 * k, old);
        }
        m = 0x0F;
    }
    for (int k = 0; k < 4; ++k) {
        const __m128 keep = _mm_castsi128_ps(_mm_set1_epi32((bits >> k) & 1u ? 0 : -1));
        const __m128 old = _mm_loadu_ps(q + 4 * k);
        _mm_storeu_ps(q + 4 * k, _mm_or_ps(_mm_and_ps(keep, old), _mm_andnot_ps(keep, colour)));
    }
    m = static_cast<std::uint8_t>(m | bits);
}

void rasterizeBandFiltered(const ForwardGrid& grid, const std::uint8_t* sharp, std::span<const std::uint32_t> triangles,
                           const MipTexture& texture, const RasterOptions& options, detail::ShadeFn shade,
                           detail::ShadeSpanFn shadeSpan, detail::ShadeTriangleFn shadeTriangle,
                           detail::CoverRowFn coverRow, BandScratch& scratch, int width, float* band,
                           const glm::vec4* over, int bandY0, int bandY1)
{
    // band: the band's rows of the output (row bandY0 first), width x 4 floats each.
    const int samples = options.samples == 4 ? 4 : 1;
    std::memset(scratch.mask.get(), 0, static_cast<std::size_t>(width) * static_cast<std::size_t>(bandY1 - bandY0));
    scratch.pool.clear();
    detail::SpanSampler sampler;
    if (over) {
        sampler.over = true;
        std::memcpy(sampler.background, &(*over)[0], sizeof sampler.background);
    }
    for (const std::uint32_t t : triangles) { // binned: each reaches the band
        std::uint32_t ia = grid.indices[3 * t], ib = grid.indices[3 * t + 1], ic = grid.indices[3 * t + 2];
        Vec2 a = grid.moved[ia], b = grid.moved[ib], c = grid.moved[ic];
        Vec2 ua = grid.uv[ia], ub = grid.uv[ib], uc = grid.uv[ic];
        const double area = signedArea2(a, b, c);
        if (area == 0.0 || !std::isfinite(area)) {
            continue;
        }
        if (area < 0.0) { // a folded triangle is drawn too, like GL without culling
            std::swap(b, c);
            std::swap(ub, uc);
            std::swap(ib, ic);
        }
        // Coverage samples where the picture can break: an edge between two vertices of the grid's boundary or of
        // folded triangles (the outline of the warped image, and fold creases). Elsewhere the neighbour across the
        // edge continues the same texture, the two colours at a pixel centre differ only by the jump of the Jacobian,
        // and the pixel centre decides (both triangles decide alike: the flags are the edge's own).
        const bool sharp0 = (sharp[ib] & sharp[ic]) != 0, sharp1 = (sharp[ic] & sharp[ia]) != 0,
                   sharp2 = (sharp[ia] & sharp[ib]) != 0;
        const int triangleSamples = samples == 4 && (sharp0 || sharp1 || sharp2) ? 4 : 1;
        const double* sampleX = triangleSamples == 4 ? kSampleX4 : kSampleX1;
        const double* sampleY = triangleSamples == 4 ? kSampleY4 : kSampleY1;
        const unsigned all = (1u << triangleSamples) - 1;
        // Rows and columns whose samples can lie in [min, max]: the samples span [lowest, highest] within a pixel. With
        // samples, an edge decided at the pixel centre lets the triangle claim a sample just outside it (the centre is
        // on its side of that edge, the sample on its side of the others): one pixel more each way.
        const double lowest = triangleSamples == 4 ? 0.125 - 1.0 : 0.5;
        const double highest = triangleSamples == 4 ? 0.875 + 1.0 : 0.5;
        const double minY = std::min({a.y, b.y, c.y}), maxY = std::max({a.y, b.y, c.y});
        const double minX = std::min({a.x, b.x, c.x}), maxX = std::max({a.x, b.x, c.x});
        const int y0 = ceilWithin(minY - highest, bandY0, bandY1);
        const int y1 = floorWithin(maxY - lowest, bandY0 - 1, bandY1 - 1);
        const int x0 = ceilWithin(minX - highest, 0, width);
        const int x1 = floorWithin(maxX - lowest, -1, width - 1);
        if (x0 > x1 || y0 > y1) {
            continue;
        }
        const Edge e0 = makeEdge(b, c), e1 = makeEdge(c, a), e2 = makeEdge(a, b);
        const detail::TriangleEdges edges{{e0.a, e1.a, e2.a},
                                          {e0.b, e1.b, e2.b},
                                          {e0.c, e1.c, e2.c},
                                          {sharp0, sharp1, sharp2}};
        // uv = g0 + gx px + gy py (see rasterizeBand); (gx, gy) is the Jacobian the filter plans with.
        const double inv = 1.0 / (e0.c + e1.c + e2.c + (e0.a + e1.a + e2.a) * a.x + (e0.b + e1.b + e2.b) * a.y);
        const Vec2 gx = (e0.a * ua + e1.a * ub + e2.a * uc) * inv;
        const Vec2 gy = (e0.b * ua + e1.b * ub + e2.b * uc) * inv;
        const Vec2 g0 = (e0.c * ua + e1.c * ub + e2.c * uc) * inv;
        detail::planSampler(texture, options.filter, gx, gy, sampler);
        if (triangleSamples == 1 && x1 - x0 < detail::TriangleRows::kMaxBox) {
            // Whole pixels of a narrow triangle (the usual: a lattice cell's half): its rows in the kernel, with the
            // plan's constants made once.
            const detail::TriangleRows rows{{e0.a, e1.a, e2.a},
                                            {e0.b, e1.b, e2.b},
                                            {e0.c, e1.c, e2.c},
                                            g0.x,
                                            g0.y,
                                            gx.x,
                                            gx.y,
                                            gy.x,
                                            gy.y,
                                            x0,
                                            x1,
                                            y0,
                                            y1};
            shadeTriangle(sampler, rows, bandY0, width, band, scratch.mask.get(), kFull);
            continue;
        }
        if (triangleSamples == 1) {
            // Whole pixels only: each row's covered run from the three edge lines (exact, as rasterizeBand finds it),
            // shaded straight into the layer and composited there.
            const EdgeCrossing c0(e0), c1(e1), c2(e2);
            std::uint8_t* maskBand = scratch.mask.get();
            for (int y = y0; y <= y1; ++y) {
                const double py = y + 0.5;
                int lo = 0, hi = -1;
                if (!rowRun(e0, e1, e2, c0, c1, c2, py, x0, x1, lo, hi)) {
                    continue;
                }
                const Vec2 start = g0 + gy * py + gx * (lo + 0.5);
                shadeSpan(sampler, start.x, start.y, gx.x, gx.y, hi - lo + 1,
                          band + (static_cast<std::size_t>(y - bandY0) * static_cast<std::size_t>(width) +
                                  static_cast<std::size_t>(lo)) *
                                     4);
                std::memset(maskBand + static_cast<std::size_t>(y - bandY0) * static_cast<std::size_t>(width) +
                                static_cast<std::size_t>(lo),
                            kFull, static_cast<std::size_t>(hi - lo + 1));
            }
            continue;
        }
        // The covered pixels of the triangle in this band, each with its samples' mask and texture coordinate, then
        // their colours in one go (one per pixel, at its centre, as GL shades a multisampled fragment).
        const Vec2 v[3] = {a, b, c};
        const bool narrow = x1 - x0 < 32; // a narrow triangle's rows are tested whole, a wide one's within its extent
        int n = 0;
        for (int y = y0; y <= y1; ++y) {
            int rx0 = x0, rx1 = x1;
            if (!narrow) {
                // The triangle's extent within the samples' band of rows, a pixel wider for its rounding; the exact
                // edge tests decide.
                double ex0 = 0.0, ex1 = 0.0;
                if (!bandExtent(v, y + lowest, y + highest, ex0, ex1)) {
                    continue;
                }
                rx0 = std::max(x0, ceilWithin(ex0 - highest, x0 - 1, x1 + 1) - 1);
                rx1 = std::min(x1, floorWithin(ex1 - lowest, x0 - 1, x1 + 1) + 1);
                if (rx0 > rx1) {
                    continue;
                }
            }
            std::uint8_t* bits = scratch.bits.get();
            coverRow(edges, sampleX, sampleY, triangleSamples, y, rx0, rx1, bits);
            const double py = y + 0.5;
            const Vec2 rowUv = g0 + gy * py;
            const std::uint32_t rowIndex = static_cast<std::uint32_t>(y - bandY0) * static_cast<std::uint32_t>(width);
            for (int x = rx0; x <= rx1; ++x) {
                const std::uint8_t m = bits[x - rx0];
                if (m == 0) {
                    continue;
                }
                const double px = x + 0.5;
                scratch.pixel[n] = rowIndex + static_cast<std::uint32_t>(x);
                scratch.pixelMask[n] = m;
                scratch.u[n] = static_cast<float>(rowUv.x + gx.x * px);
                scratch.v[n] = static_cast<float>(rowUv.y + gx.y * px);
                ++n;
            }
        }
        if (n == 0) {
            continue;
        }
        float* colours = scratch.colours.get();
        shade(sampler, scratch.u.get(), scratch.v.get(), n, colours);
        for (int i = 0; i < n; ++i) {
            const std::size_t p = scratch.pixel[i];
            const unsigned m = scratch.pixelMask[i];
            const float* cx = colours + static_cast<std::size_t>(i) * 4;
            if (m == all) { // covered whole: one store, composited (the resolve leaves kFull pixels as they are)
                __m128 colour = _mm_loadu_ps(cx);
                if (over) {
                    const __m128 alpha = _mm_shuffle_ps(colour, colour, _MM_SHUFFLE(3, 3, 3, 3));
                    colour =
                        _mm_add_ps(colour, _mm_mul_ps(_mm_sub_ps(_mm_set1_ps(1.0f), alpha), _mm_loadu_ps(&(*over)[0])));
                }
                _mm_storeu_ps(band + p * 4, colour);
                scratch.mask[p] = kFull;
            } else {
                std::uint8_t& pm = scratch.mask[p];
                if (pm == 0 || pm == kFull) { // the pixel's first partial cover: a block of its own
                    scratch.slot[p] = static_cast<std::uint32_t>(scratch.pool.size() / 16);
                    scratch.pool.resize(scratch.pool.size() + 16);
                }
                storeSamples(pm, band + p * 4, scratch.pool.data() + static_cast<std::size_t>(scratch.slot[p]) * 16, cx,
                             m);
            }
        }
    }
    // Resolve: a pixel is the mean of its four samples, an empty sample transparent; then over the background. A
    // whole pixel was composited as it was stored.
    const __m128 bg = over ? _mm_loadu_ps(&(*over)[0]) : _mm_setzero_ps();
    const __m128 one = _mm_set1_ps(1.0f), quarter = _mm_set1_ps(0.25f);
    for (int y = bandY0; y < bandY1; ++y) {
        float* row = band + static_cast<std::size_t>(y - bandY0) * static_cast<std::size_t>(width) * 4;
        const std::uint8_t* mask =
            scratch.mask.get() + static_cast<std::size_t>(y - bandY0) * static_cast<std::size_t>(width);
        const std::uint32_t* slot =
            scratch.slot.get() + static_cast<std::size_t>(y - bandY0) * static_cast<std::size_t>(width);
        for (int x = 0; x < width; ++x) {
            const unsigned m = mask[x];
            if (m == kFull) {
                continue;
            }
            float* p = row + static_cast<std::size_t>(x) * 4;
            if (m == 0) {
                _mm_storeu_ps(p, bg);
                continue;
            }
            const float* q = scratch.pool.data() + static_cast<std::size_t>(slot[x]) * 16;
            __m128 sum = _mm_setzero_ps();
            for (int k = 0; k < 4; ++k) {
                const __m128 valid = _mm_castsi128_ps(_mm_set1_epi32((m >> k) & 1u ? -1 : 0));
                sum = _mm_add_ps(sum, _mm_and_ps(valid, _mm_loadu_ps(q + 4 * k)));
            }
            __m128 c = _mm_mul_ps(sum, quarter);
            c = _mm_add_ps(c, _mm_mul_ps(_mm_sub_ps(one, _mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 3, 3, 3))), bg));
            _mm_storeu_ps(p, c);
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

namespace {

// rasterizeGridFiltered's bands, drawn by the workers; each band's rows go to out.rows(y0, scratch) and are handed
// to out.finish(y0, y1, rows) once resolved.
template <typename Out>
void rasterizeFilteredBands(const ForwardGrid& grid, const MipTexture& texture, const RasterOptions& options, int width,
                            int height, const glm::vec4* over, const Out& out)
{
    constexpr int kBandHeight = 32;
    const int bandCount = (height + kBandHeight - 1) / kBandHeight;
    const double lowest = options.samples == 4 ? 0.125 - 1.0 : 0.5; // as rasterizeBandFiltered's widest
    const double highest = options.samples == 4 ? 0.875 + 1.0 : 0.5;
    std::vector<std::vector<std::uint32_t>> bins(static_cast<std::size_t>(bandCount));
    const std::size_t triangles = grid.triangleCount();
    for (std::size_t t = 0; t < triangles; ++t) {
        const Vec2 a = grid.moved[grid.indices[3 * t]], b = grid.moved[grid.indices[3 * t + 1]],
                   c = grid.moved[grid.indices[3 * t + 2]];
        // Rows with a sample in [minY, maxY], as rasterizeBandFiltered counts them; a non-finite triangle is skipped.
        const double lo = std::ceil(std::min({a.y, b.y, c.y}) - highest);
        const double hi = std::floor(std::max({a.y, b.y, c.y}) - lowest);
        if (!(lo <= hi) || hi < 0.0 || lo > height - 1) {
            continue;
        }
        const int first = static_cast<int>(std::max(lo, 0.0)) / kBandHeight;
        const int last = static_cast<int>(std::min(hi, height - 1.0)) / kBandHeight;
        for (int band = first; band <= last; ++band) {
            bins[static_cast<std::size_t>(band)].push_back(static_cast<std::uint32_t>(t));
        }
    }
    // Vertices of the grid's boundary and of folded (or collapsed) triangles: an edge between two of them gets
    // coverage samples (rasterizeBandFiltered).
    std::vector<std::uint8_t> sharp(grid.vertexCount(), 0);
    if (options.samples == 4) {
        for (const std::uint32_t i : grid.boundary) {
            sharp[i] = 1;
        }
        for (std::size_t t = 0; t < triangles; ++t) {
            const std::uint32_t a = grid.indices[3 * t], b = grid.indices[3 * t + 1], c = grid.indices[3 * t + 2];
            if (!(signedArea2(grid.rest[a], grid.rest[b], grid.rest[c]) *
                      signedArea2(grid.moved[a], grid.moved[b], grid.moved[c]) >
                  0.0)) {
                sharp[a] = sharp[b] = sharp[c] = 1;
            }
        }
    }
    const detail::ShadeFn shade = detail::shadeFunction();
    const detail::ShadeSpanFn shadeSpan = detail::shadeSpanFunction();
    const detail::CoverRowFn coverRow = detail::coverRowFunction();
    const detail::ShadeTriangleFn shadeTriangle = detail::shadeTriangleFunction();
    // Each worker's scratch, made here on the calling thread and kept for the next frame of the same width: made
    // afresh in every worker, every frame's megabytes went to a short-lived thread's malloc arena, which keeps them.
    static std::mutex keptLock;
    static std::vector<std::unique_ptr<BandScratch>> kept;
    std::vector<std::unique_ptr<BandScratch>> scratches;
    {
        const std::lock_guard guard(keptLock);
        for (int w = 0; w < workerCount(); ++w) {
            auto it = std::find_if(kept.begin(), kept.end(), [&](const auto& k) { return k->width == width; });
            if (it != kept.end()) {
                scratches.push_back(std::move(*it));
                kept.erase(it);
            }
        }
    }
    while (scratches.size() < static_cast<std::size_t>(workerCount())) {
        scratches.push_back(std::make_unique<BandScratch>(width, kBandHeight));
    }
    std::atomic<int> next{0};
    std::atomic<std::size_t> nextScratch{0};
    parallelFor(static_cast<std::size_t>(workerCount()), [&](std::size_t, std::size_t) {
        BandScratch& scratch = *scratches[nextScratch++];
        for (int band = next++; band < bandCount; band = next++) {
            const int y0 = band * kBandHeight;
            const int y1 = std::min(height, y0 + kBandHeight);
            float* rows = out.rows(y0, scratch);
            rasterizeBandFiltered(grid, sharp.data(), bins[static_cast<std::size_t>(band)], texture, options, shade,
                                  shadeSpan, shadeTriangle, coverRow, scratch, width, rows, over, y0, y1);
            out.finish(y0, y1, rows);
        }
    });
    const std::lock_guard guard(keptLock);
    kept.clear(); // one width at a time: a new size replaces the old scratch
    for (auto& k : scratches) {
        kept.push_back(std::move(k));
    }
}

// The float layer itself holds each band's rows.
struct LayerRows {
    Image& layer;
    float* rows(int y0, BandScratch&) const { return &layer.rgba[layer.index(0, y0)]; }
    void finish(int, int, const float*) const {}
};

// A band's rows in the worker's scratch, then composited (they are, by the rasteriser) and quantised to opaque 8-bit
// RGBA as video::toRgba8 does (quantizeUnit8).
struct Rgba8Rows {
    std::uint8_t* out;
    int width;
    float* rows(int, BandScratch& scratch) const { return scratch.output.get(); }
    void finish(int y0, int y1, const float* rows) const
    {
        const std::size_t n = static_cast<std::size_t>(y1 - y0) * static_cast<std::size_t>(width);
        std::uint8_t* o = out + static_cast<std::size_t>(y0) * static_cast<std::size_t>(width) * 4;
        std::size_t i = 0;
        // Four pixels at a time, with quantizeUnit8's arithmetic (clamped with max first, so NaN goes to 0).
        const __m128 k255 = _mm_set1_ps(255.0f), half = _mm_set1_ps(0.5f), zero = _mm_setzero_ps();
        const __m128i opaque = _mm_set1_epi32(static_cast<int>(0xff000000u)); // little-endian: byte 3 is alpha
        for (; i + 4 <= n; i += 4) {
            __m128i q[4];
            for (int j = 0; j < 4; ++j) {
                const __m128 v =
                    _mm_add_ps(_mm_mul_ps(_mm_loadu_ps(rows + 4 * (i + static_cast<std::size_t>(j))), k255), half);
                q[j] = _mm_cvttps_epi32(_mm_min_ps(_mm_max_ps(v, zero), k255));
            }
            const __m128i bytes = _mm_packus_epi16(_mm_packs_epi32(q[0], q[1]), _mm_packs_epi32(q[2], q[3]));
            _mm_storeu_si128(reinterpret_cast<__m128i*>(o + 4 * i), _mm_or_si128(bytes, opaque));
        }
        for (; i < n; ++i) {
            const float* p = rows + 4 * i;
            o[4 * i] = quantizeUnit8(p[0]);
            o[4 * i + 1] = quantizeUnit8(p[1]);
            o[4 * i + 2] = quantizeUnit8(p[2]);
            o[4 * i + 3] = 255;
        }
    }
};

} // namespace

void rasterizeGridFiltered(const ForwardGrid& grid, const MipTexture& texture, const RasterOptions& options,
                           Image& layer, const glm::vec4* over)
{
    if (layer.height <= 0 || layer.width <= 0 || texture.empty()) {
        const glm::vec4 c = over ? *over : glm::vec4(0.0f);
        for (std::size_t i = 0; i < layer.rgba.size(); i += 4) {
            std::memcpy(&layer.rgba[i], &c[0], 4 * sizeof(float));
        }
        return;
    }
    rasterizeFilteredBands(grid, texture, options, layer.width, layer.height, over, LayerRows{layer});
}

void rasterizeGridFilteredRgba8(const ForwardGrid& grid, const MipTexture& texture, const RasterOptions& options,
                                glm::vec4 background, int width, int height, std::span<std::uint8_t> out)
{
    if (width <= 0 || height <= 0 || out.size() < static_cast<std::size_t>(width) * height * 4) {
        return;
    }
    if (texture.empty()) {
        const std::uint8_t bg[4] = {quantizeUnit8(background.r), quantizeUnit8(background.g),
                                    quantizeUnit8(background.b), 255};
        for (std::size_t i = 0; i + 4 <= out.size(); i += 4) {
            std::memcpy(&out[i], bg, 4);
        }
        return;
    }
    rasterizeFilteredBands(grid, texture, options, width, height, &background, Rgba8Rows{out.data(), width});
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
