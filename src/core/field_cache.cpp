#include "core/field_cache.h"

#include "core/parallel.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <new>

#include <sys/mman.h>

#include <glm/geometric.hpp>

namespace simplicia {

namespace {

constexpr std::size_t kBlock = 256; // vertices per block: the block's temporaries stay in L1/L2

// exp and log in float, branch-free so that the loops around them vectorise. Relative error under 2e-7 (exp on
// [-87, 88]) and 1e-7 (log on normal floats), far below what the 0.01 px bound of the cache needs.
inline float fastExp(float x)
{
    x = std::min(std::max(x, -87.0f), 88.0f);
    const float t = x * 1.44269504088896341f;
    const int n = static_cast<int>(t + (t >= 0.0f ? 0.5f : -0.5f));
    const float fn = static_cast<float>(n);
    const float r = (x - fn * 0.693145751953125f) - fn * 1.428606820309417e-06f;
    float p = 1.0f / 5040.0f;
    p = p * r + 1.0f / 720.0f;
    p = p * r + 1.0f / 120.0f;
    p = p * r + 1.0f / 24.0f;
    p = p * r + 1.0f / 6.0f;
    p = p * r + 0.5f;
    p = p * r + 1.0f;
    p = p * r + 1.0f;
    const float scale = std::bit_cast<float>(static_cast<std::int32_t>((n + 127) << 23));
    return p * scale;
}

inline float fastLog(float x)
{
    const std::int32_t bits = std::bit_cast<std::int32_t>(x);
    std::int32_t e = ((bits >> 23) & 0xFF) - 127;
    float m = std::bit_cast<float>((bits & 0x007FFFFF) | 0x3F800000); // [1, 2)
    const bool big = m > 1.41421356f;
    m = big ? m * 0.5f : m;
    e = big ? e + 1 : e;
    const float f = m - 1.0f;
    const float s = f / (2.0f + f);
    const float s2 = s * s;
    float q = 1.0f / 9.0f;
    q = q * s2 + 1.0f / 7.0f;
    q = q * s2 + 1.0f / 5.0f;
    q = q * s2 + 1.0f / 3.0f;
    q = q * s2 + 1.0f;
    return static_cast<float>(e) * 0.693147180559945f + 2.0f * s * q;
}

inline float segmentDistance(float rx, float ry, float dx, float dy, float invLen2)
{
    const float u = std::min(std::max((rx * dx + ry * dy) * invLen2, 0.0f), 1.0f);
    const float ex = rx - u * dx;
    const float ey = ry - u * dy;
    return std::sqrt(ex * ex + ey * ey);
}

} // namespace

SourceFrame sourceFrame(const SimplexPair& p)
{
    SourceFrame f{};
    f.kind = p.source.kind;
    f.s0x = p.source.v[0].x;
    f.s0y = p.source.v[0].y;
    const Vec2 e1 = p.source.v[1] - p.source.v[0];
    const Vec2 e2 = p.source.v[2] - p.source.v[0];
    const Vec2 e3 = p.source.v[2] - p.source.v[1];
    f.e1x = static_cast<float>(e1.x);
    f.e1y = static_cast<float>(e1.y);
    f.e2x = static_cast<float>(e2.x);
    f.e2y = static_cast<float>(e2.y);
    if (f.kind == SimplexKind::Line) {
        const double len2 = glm::dot(e1, e1);
        const double len = std::sqrt(len2);
        f.dux = static_cast<float>(e1.x / len2);
        f.duy = static_cast<float>(e1.y / len2);
        f.dvx = static_cast<float>(-e1.y / len);
        f.dvy = static_cast<float>(e1.x / len);
        f.invE1 = static_cast<float>(1.0 / len2);
    } else if (f.kind == SimplexKind::Triangle) {
        const double det = cross(e1, e2);
        f.dux = static_cast<float>(e2.y / det);
        f.duy = static_cast<float>(-e2.x / det);
        f.dvx = static_cast<float>(-e1.y / det);
        f.dvy = static_cast<float>(e1.x / det);
        f.invE1 = static_cast<float>(1.0 / glm::dot(e1, e1));
        f.invE2 = static_cast<float>(1.0 / glm::dot(e2, e2));
        f.invE3 = static_cast<float>(1.0 / glm::dot(e3, e3));
    }
    const WeightKernel& k = p.weight;
    f.kernel = k.kind;
    // Extreme kernels the loader accepts (mu = 1e-300, b = 1e300, a = 1e300, ...) must not overflow float: 1/mu
    // and b are capped at 1e29 and a kept within [1e-30, 1e30], so that a log-weight (|d| < 3e9 px) stays finite
    // and 0 * (1/mu) at d = 0 is 0, not NaN. Such kernels are winner-take-all already; the caps keep the winner.
    constexpr double kCap = 1e29;
    f.invMu = static_cast<float>(std::min(1.0 / k.mu, kCap));
    f.oneMinusA = static_cast<float>(1.0 - k.a);
    f.a = static_cast<float>(std::clamp(k.a, 1e-30, 1e30));
    f.b = static_cast<float>(std::min(k.b, kCap));
    f.logConst = static_cast<float>(
        std::clamp(k.b * (std::log(k.l) + k.p * std::log(simplexLength(p.source))), -1e30, 1e30));
    return f;
}

namespace {

// One pair over a block of n vertices: log-weights and local coordinates.
__attribute__((target_clones("avx2", "default"))) void pairBlock(const SourceFrame& f, const double* px,
                                                                   const double* py, std::size_t n, float* logw,
                                                                   float* uo, float* vo)
{
    float d[kBlock];
    if (f.kind == SimplexKind::Point) {
        for (std::size_t i = 0; i < n; ++i) {
            const float rx = static_cast<float>(px[i] - f.s0x);
            const float ry = static_cast<float>(py[i] - f.s0y);
            d[i] = std::sqrt(rx * rx + ry * ry);
            uo[i] = 0.0f;
            vo[i] = 0.0f;
        }
    } else if (f.kind == SimplexKind::Line) {
        for (std::size_t i = 0; i < n; ++i) {
            const float rx = static_cast<float>(px[i] - f.s0x);
            const float ry = static_cast<float>(py[i] - f.s0y);
            uo[i] = rx * f.dux + ry * f.duy;
            vo[i] = rx * f.dvx + ry * f.dvy;
            d[i] = segmentDistance(rx, ry, f.e1x, f.e1y, f.invE1);
        }
    } else {
        for (std::size_t i = 0; i < n; ++i) {
            const float rx = static_cast<float>(px[i] - f.s0x);
            const float ry = static_cast<float>(py[i] - f.s0y);
            const float u = rx * f.dux + ry * f.duy;
            const float v = rx * f.dvx + ry * f.dvy;
            uo[i] = u;
            vo[i] = v;
            const float d1 = segmentDistance(rx, ry, f.e1x, f.e1y, f.invE1);
            const float d2 = segmentDistance(rx, ry, f.e2x, f.e2y, f.invE2);
            const float d3 = segmentDistance(rx - f.e1x, ry - f.e1y, f.e2x - f.e1x, f.e2y - f.e1y, f.invE3);
            const bool inside = u >= 0.0f && v >= 0.0f && u + v <= 1.0f;
            d[i] = inside ? 0.0f : std::min(std::min(d1, d2), d3);
        }
    }
    switch (f.kernel) {
    case KernelKind::Exp:
        for (std::size_t i = 0; i < n; ++i) {
            logw[i] = -d[i] * f.invMu;
        }
        break;
    case KernelKind::Hermite:
        for (std::size_t i = 0; i < n; ++i) {
            const float s = std::min(d[i] * f.invMu, 1.0f);
            logw[i] = fastLog(1.0f - f.oneMinusA * s * s * (3.0f - 2.0f * s));
        }
        break;
    case KernelKind::BeierNeely:
        for (std::size_t i = 0; i < n; ++i) {
            logw[i] = f.logConst - f.b * fastLog(f.a + d[i]);
        }
        break;
    }
}

__attribute__((target_clones("avx2", "default"))) void maxInto(const float* x, std::size_t n, float* m)
{
    for (std::size_t i = 0; i < n; ++i) {
        m[i] = std::max(m[i], x[i]);
    }
}

__attribute__((target_clones("avx2", "default"))) void expShifted(float* x, const float* m, std::size_t n, float* sum)
{
    for (std::size_t i = 0; i < n; ++i) {
        const float w = fastExp(x[i] - m[i]);
        x[i] = w;
        sum[i] += w;
    }
}

__attribute__((target_clones("avx2", "default"))) void normaliseStore(const float* w, const float* u, const float* v,
                                                                        const float* invSum, std::size_t n, float* wo,
                                                                        float* wuo, float* wvo)
{
    for (std::size_t i = 0; i < n; ++i) {
        float wn = w[i] * invSum[i];
        wn = wn < FieldCache::kDropWeight ? 0.0f : wn;
        wo[i] = wn;
        wuo[i] = wn * u[i];
        wvo[i] = wn * v[i];
    }
}

__attribute__((target_clones("avx2", "default"))) void accumulate(const float* w, const float* wu, const float* wv,
                                                                    std::size_t n, float t0x, float t0y, float t1x,
                                                                    float t1y, float t2x, float t2y, float* ax, float* ay)
{
    for (std::size_t i = 0; i < n; ++i) {
        ax[i] += w[i] * t0x + wu[i] * t1x + wv[i] * t2x;
        ay[i] += w[i] * t0y + wu[i] * t1y + wv[i] * t2y;
    }
}

__attribute__((target_clones("avx2", "default"))) void accumulateWeight(const float* w, std::size_t n, float* sw)
{
    for (std::size_t i = 0; i < n; ++i) {
        sw[i] += w[i];
    }
}

bool sameSource(const SimplexPair& a, const SimplexPair& b)
{
    if (a.source.kind != b.source.kind || !(a.weight == b.weight)) {
        return false;
    }
    for (int v = 0; v < vertexCount(a.source.kind); ++v) {
        if (a.source.v[v] != b.source.v[v]) {
            return false;
        }
    }
    return true;
}

} // namespace

TargetFrame targetFrame(const SimplexPair& pair)
{
    TargetFrame f;
    const Simplex& s = pair.source;
    const Simplex& t = pair.target;
    switch (s.kind) {
    case SimplexKind::Point:
        f.t0 = t.v[0] - s.v[0];
        break;
    case SimplexKind::Line: {
        const Vec2 dt = t.v[1] - t.v[0];
        const double lenT = glm::length(dt);
        const Vec2 d = s.v[1] - s.v[0];
        f.t0 = t.v[0];
        f.t1 = dt;
        f.t2 = lenT >= kMinLineLength ? perp(dt) / lenT : perp(d) / glm::length(d);
        break;
    }
    case SimplexKind::Triangle:
        f.t0 = t.v[0];
        f.t1 = t.v[1] - t.v[0];
        f.t2 = t.v[2] - t.v[0];
        break;
    }
    return f;
}

void evaluateFieldFast(std::span<const Vec2> points, const std::vector<SimplexPair>& pairs, std::span<Vec2> out)
{
    const std::size_t n = points.size();
    const std::size_t k = pairs.size();
    if (k == 0) {
        std::copy(points.begin(), points.end(), out.begin());
        return;
    }
    std::vector<SourceFrame> frames;
    std::vector<TargetFrame> targets;
    frames.reserve(k);
    targets.reserve(k);
    for (const SimplexPair& p : pairs) {
        frames.push_back(sourceFrame(p));
        targets.push_back(targetFrame(p));
    }
    std::vector<float> logw(k * kBlock), u(k * kBlock), v(k * kBlock);
    double px[kBlock], py[kBlock];
    float maxLog[kBlock], sum[kBlock], ax[kBlock], ay[kBlock], sw[kBlock];
    for (std::size_t b = 0; b < n; b += kBlock) {
        const std::size_t m = std::min(kBlock, n - b);
        for (std::size_t i = 0; i < m; ++i) {
            px[i] = points[b + i].x;
            py[i] = points[b + i].y;
            maxLog[i] = -3.0e38f;
            sum[i] = 0.0f;
            ax[i] = ay[i] = sw[i] = 0.0f;
        }
        for (std::size_t j = 0; j < k; ++j) {
            pairBlock(frames[j], px, py, m, &logw[j * kBlock], &u[j * kBlock], &v[j * kBlock]);
            maxInto(&logw[j * kBlock], m, maxLog);
        }
        for (std::size_t j = 0; j < k; ++j) {
            expShifted(&logw[j * kBlock], maxLog, m, sum);
        }
        for (std::size_t j = 0; j < k; ++j) {
            // In place: W*u, W*v from the unnormalised weights; normalised once at the end.
            float* w = &logw[j * kBlock];
            float* wu = &u[j * kBlock];
            float* wv = &v[j * kBlock];
            for (std::size_t i = 0; i < m; ++i) {
                wu[i] *= w[i];
                wv[i] *= w[i];
            }
            const TargetFrame& f = targets[j];
            accumulate(w, wu, wv, m, static_cast<float>(f.t0.x), static_cast<float>(f.t0.y), static_cast<float>(f.t1.x),
                       static_cast<float>(f.t1.y), static_cast<float>(f.t2.x), static_cast<float>(f.t2.y), ax, ay);
            if (frames[j].kind == SimplexKind::Point) {
                accumulateWeight(w, m, sw);
            }
        }
        for (std::size_t i = 0; i < m; ++i) {
            const double inv = 1.0 / static_cast<double>(sum[i]);
            out[b + i] = (Vec2(ax[i], ay[i]) + static_cast<double>(sw[i]) * points[b + i]) * inv;
        }
    }
}

FieldCache::FieldCache(std::span<const Vec2> points, const std::vector<SimplexPair>& pairs)
    : m_points(points.begin(), points.end())
    , m_sources(pairs)
{
    for (SimplexPair& p : m_sources) {
        p.target = Simplex{};
    }
    const std::size_t n = m_points.size();
    const std::size_t k = pairs.size();
    m_kinds.reserve(k);
    for (const SimplexPair& p : pairs) {
        m_kinds.push_back(p.source.kind);
    }
    m_columnFloats = 3 * n * k;
    if (m_columnFloats > 0) {
        constexpr std::size_t kHuge = 2u << 20;
        const std::size_t bytes = (m_columnFloats * sizeof(float) + kHuge - 1) / kHuge * kHuge;
        void* mem = std::aligned_alloc(kHuge, bytes);
        if (!mem) {
            throw std::bad_alloc();
        }
        ::madvise(mem, bytes, MADV_HUGEPAGE);
        m_columns.reset(static_cast<float*>(mem));
        m_w = m_columns.get();
        m_wu = m_w + n * k;
        m_wv = m_wu + n * k;
    }
    const std::size_t blocks = (n + kBlock - 1) / kBlock;
    parallelFor(blocks, [&](std::size_t b0, std::size_t b1) { buildRange(b0 * kBlock, std::min(n, b1 * kBlock), pairs); });
}

void FieldCache::buildRange(std::size_t begin, std::size_t end, const std::vector<SimplexPair>& pairs)
{
    const std::size_t n = m_points.size();
    const std::size_t k = pairs.size();
    std::vector<SourceFrame> frames;
    frames.reserve(k);
    for (const SimplexPair& p : pairs) {
        frames.push_back(sourceFrame(p));
    }
    std::vector<float> logw(k * kBlock), u(k * kBlock), v(k * kBlock);
    double px[kBlock], py[kBlock];
    float maxLog[kBlock], sum[kBlock];
    for (std::size_t b = begin; b < end; b += kBlock) {
        const std::size_t m = std::min(kBlock, end - b);
        for (std::size_t i = 0; i < m; ++i) {
            px[i] = m_points[b + i].x;
            py[i] = m_points[b + i].y;
            maxLog[i] = -3.0e38f;
            sum[i] = 0.0f;
        }
        for (std::size_t j = 0; j < k; ++j) {
            pairBlock(frames[j], px, py, m, &logw[j * kBlock], &u[j * kBlock], &v[j * kBlock]);
            maxInto(&logw[j * kBlock], m, maxLog);
        }
        // Normalised weights in log space: the largest is exp(0) = 1, so the sum is >= 1 and never 0/0.
        for (std::size_t j = 0; j < k; ++j) {
            expShifted(&logw[j * kBlock], maxLog, m, sum);
        }
        for (std::size_t i = 0; i < m; ++i) {
            sum[i] = 1.0f / sum[i];
        }
        for (std::size_t j = 0; j < k; ++j) {
            normaliseStore(&logw[j * kBlock], &u[j * kBlock], &v[j * kBlock], sum, m, &m_w[j * n + b], &m_wu[j * n + b],
                           &m_wv[j * n + b]);
        }
    }
}

bool FieldCache::matches(const std::vector<SimplexPair>& pairs) const
{
    if (pairs.size() != m_sources.size()) {
        return false;
    }
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        if (!sameSource(pairs[k], m_sources[k])) {
            return false;
        }
    }
    return true;
}

void FieldCache::evaluate(const std::vector<SimplexPair>& pairs, std::span<Vec2> out) const
{
    const std::size_t n = m_points.size();
    const std::size_t k = pairs.size();
    if (k == 0) {
        std::copy(m_points.begin(), m_points.end(), out.begin());
        return;
    }
    std::vector<TargetFrame> frames;
    frames.reserve(k);
    for (const SimplexPair& p : pairs) {
        frames.push_back(targetFrame(p));
    }
    const std::size_t blocks = (n + 4 * kBlock - 1) / (4 * kBlock);
    parallelFor(blocks, [&](std::size_t b0, std::size_t b1) {
        constexpr std::size_t kB = 4 * kBlock;
        float ax[kB], ay[kB], sw[kB];
        for (std::size_t b = b0 * kB; b < std::min(n, b1 * kB); b += kB) {
            const std::size_t m = std::min(kB, n - b);
            std::fill(ax, ax + m, 0.0f);
            std::fill(ay, ay + m, 0.0f);
            std::fill(sw, sw + m, 0.0f);
            for (std::size_t j = 0; j < k; ++j) {
                const TargetFrame& f = frames[j];
                const std::size_t o = j * n + b;
                accumulate(&m_w[o], &m_wu[o], &m_wv[o], m, static_cast<float>(f.t0.x), static_cast<float>(f.t0.y),
                           static_cast<float>(f.t1.x), static_cast<float>(f.t1.y), static_cast<float>(f.t2.x),
                           static_cast<float>(f.t2.y), ax, ay);
                if (m_kinds[j] == SimplexKind::Point) {
                    accumulateWeight(&m_w[o], m, sw); // the "+ W x" of a point's translation
                }
            }
            for (std::size_t i = 0; i < m; ++i) {
                out[b + i] = Vec2(ax[i], ay[i]) + static_cast<double>(sw[i]) * m_points[b + i];
            }
        }
    });
}

void FieldCache::updatePair(std::size_t k, const SimplexPair& before, const SimplexPair& after, std::span<Vec2> out) const
{
    const TargetFrame a = targetFrame(before);
    const TargetFrame b = targetFrame(after);
    const Vec2 d0 = b.t0 - a.t0, d1 = b.t1 - a.t1, d2 = b.t2 - a.t2;
    const std::size_t n = m_points.size();
    const float* w = &m_w[k * n];
    const float* wu = &m_wu[k * n];
    const float* wv = &m_wv[k * n];
    for (std::size_t i = 0; i < n; ++i) {
        out[i] += static_cast<double>(w[i]) * d0 + static_cast<double>(wu[i]) * d1 + static_cast<double>(wv[i]) * d2;
    }
}

std::size_t FieldCache::bytes() const
{
    return m_columnFloats * sizeof(float) + m_points.capacity() * sizeof(Vec2) +
           m_sources.capacity() * sizeof(SimplexPair);
}

} // namespace simplicia
