#include "core/field_cache.h"

#include "core/parallel.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>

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

// The squared distance from r to the segment from 0 to d (invLen2 = 1 / |d|^2).
inline float segmentDistance2(float rx, float ry, float dx, float dy, float invLen2)
{
    const float u = std::min(std::max((rx * dx + ry * dy) * invLen2, 0.0f), 1.0f);
    const float ex = rx - u * dx;
    const float ey = ry - u * dy;
    return ex * ex + ey * ey;
}

inline float segmentDistance(float rx, float ry, float dx, float dy, float invLen2)
{
    return std::sqrt(segmentDistance2(rx, ry, dx, dy, invLen2));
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
    f.logConst =
        static_cast<float>(std::clamp(k.b * (std::log(k.l) + k.p * std::log(simplexLength(p.source))), -1e30, 1e30));
    return f;
}

namespace {

std::vector<SourceFrame> sourceFrames(const std::vector<SimplexPair>& pairs)
{
    std::vector<SourceFrame> frames;
    frames.reserve(pairs.size());
    for (const SimplexPair& p : pairs) {
        frames.push_back(sourceFrame(p));
    }
    return frames;
}

// One pair over a block of n vertices: log-weights and local coordinates.
__attribute__((target_clones("avx2", "default"))) void
pairBlock(const SourceFrame& f, const double* px, const double* py, std::size_t n, float* logw, float* uo, float* vo)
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
            // The nearest edge's squared distance, then one square root: sqrt is correctly rounded and monotonic,
            // so this is the least of the three edges' distances exactly.
            const float d1 = segmentDistance2(rx, ry, f.e1x, f.e1y, f.invE1);
            const float d2 = segmentDistance2(rx, ry, f.e2x, f.e2y, f.invE2);
            const float d3 = segmentDistance2(rx - f.e1x, ry - f.e1y, f.e2x - f.e1x, f.e2y - f.e1y, f.invE3);
            const bool inside = u >= 0.0f && v >= 0.0f && u + v <= 1.0f;
            d[i] = inside ? 0.0f : std::sqrt(std::min(std::min(d1, d2), d3));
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

// Stores one pair's weights of a block with the drop applied, and adds the stored weights to the block's sums.
__attribute__((target_clones("avx2", "default"))) void storeDropped(const float* w, const float* u, const float* v,
                                                                    const float* floor, std::size_t n, float* wo,
                                                                    float* wuo, float* wvo, float* stored)
{
    for (std::size_t i = 0; i < n; ++i) {
        const float wd = w[i] < floor[i] ? 0.0f : w[i];
        wo[i] = wd;
        wuo[i] = wd * u[i];
        wvo[i] = wd * v[i];
        stored[i] += wd;
    }
}

// A new pair's weights of a block on the rows' existing scale (shift), with the rows' drop floor; a weight beyond
// e^overflowLog times the row's old largest is flagged (its row is rebuilt) and stored as 0 meanwhile.
__attribute__((target_clones("avx2", "default"))) void
addColumnBlock(const float* logw, const float* u, const float* v, const float* shift, const float* floor,
               float overflowLog, std::size_t n, float* wo, float* wuo, float* wvo, double* sum, std::uint8_t* over)
{
    for (std::size_t i = 0; i < n; ++i) {
        const float d = logw[i] - shift[i];
        const bool big = d > overflowLog;
        float w = fastExp(std::min(d, overflowLog));
        w = (big || w < floor[i]) ? 0.0f : w;
        wo[i] = w;
        wuo[i] = w * u[i];
        wvo[i] = w * v[i];
        sum[i] += static_cast<double>(w);
        over[i] |= big ? 1 : 0;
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

} // namespace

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

bool sameSources(const std::vector<SimplexPair>& a, const std::vector<SimplexPair>& b)
{
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), sameSource);
}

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
    std::vector<TargetFrame> targets;
    targets.reserve(pairs.size());
    for (const SimplexPair& p : pairs) {
        targets.push_back(targetFrame(p));
    }
    evaluateFieldFast(points, pairs, targets, out);
}

void evaluateFieldFast(std::span<const Vec2> points, const std::vector<SimplexPair>& pairs,
                       std::span<const TargetFrame> targets, std::span<Vec2> out)
{
    const std::size_t n = points.size();
    const std::size_t k = pairs.size();
    if (k == 0) {
        std::copy(points.begin(), points.end(), out.begin());
        return;
    }
    const std::vector<SourceFrame> frames = sourceFrames(pairs);
    // Every value a block reads is written first (pairBlock, for its m vertices): no need to zero them.
    const auto logw = std::make_unique_for_overwrite<float[]>(k * kBlock);
    const auto u = std::make_unique_for_overwrite<float[]>(k * kBlock);
    const auto v = std::make_unique_for_overwrite<float[]>(k * kBlock);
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

struct FieldCache::Scratch {
    explicit Scratch(std::size_t k)
        : logw(k * kBlock)
        , u(k * kBlock)
        , v(k * kBlock)
    {}
    std::vector<float> logw, u, v;
    std::vector<float> ow, owu, owv; // gathered rows: the block's columns before they are scattered
};

FieldCache::FieldCache(std::span<const Vec2> points, const std::vector<SimplexPair>& pairs)
    : m_points(points.begin(), points.end())
{
    build(pairs);
}

void FieldCache::build(const std::vector<SimplexPair>& pairs)
{
    const std::size_t n = m_points.size();
    const std::size_t k = pairs.size();
    setSources(pairs);
    m_columns.clear();
    m_slab.reset();
    m_slabFloats = 3 * n * k;
    m_shift.assign(n, 0.0f);
    m_sum.assign(n, 1.0);
    m_invSum.assign(n, 1.0);
    m_floor.assign(n, 0.0f);
    m_columns.resize(k);
    if (m_slabFloats == 0) {
        return;
    }
    m_slab.reset(static_cast<float*>(allocateBuffer(m_slabFloats * sizeof(float))));
    for (std::size_t j = 0; j < k; ++j) {
        float* base = m_slab.get() + 3 * n * j;
        m_columns[j].w = base;
        m_columns[j].wu = base + n;
        m_columns[j].wv = base + 2 * n;
    }
    const std::vector<SourceFrame> frames = sourceFrames(pairs);
    const std::size_t blocks = (n + kBlock - 1) / kBlock;
    parallelFor(blocks, [&](std::size_t b0, std::size_t b1) {
        buildRows(frames, nullptr, b0 * kBlock, std::min(n, b1 * kBlock));
    });
}

void FieldCache::setSources(const std::vector<SimplexPair>& pairs)
{
    m_sources = pairs;
    m_kinds.clear();
    m_kinds.reserve(pairs.size());
    for (SimplexPair& p : m_sources) {
        p.target = Simplex{};
        m_kinds.push_back(p.source.kind);
    }
}

FieldCache::Column FieldCache::allocateColumn() const
{
    const std::size_t n = m_points.size();
    Column c;
    c.own.reset(static_cast<float*>(allocateBuffer(3 * n * sizeof(float))));
    c.w = c.own.get();
    c.wu = c.w + n;
    c.wv = c.w + 2 * n;
    return c;
}

void FieldCache::buildRows(const std::vector<SourceFrame>& frames, const std::uint32_t* rows, std::size_t begin,
                           std::size_t end)
{
    const std::size_t k = frames.size();
    Scratch s(k);
    if (rows != nullptr) {
        s.ow.resize(k * kBlock);
        s.owu.resize(k * kBlock);
        s.owv.resize(k * kBlock);
    }
    double px[kBlock], py[kBlock];
    float maxLog[kBlock], sum[kBlock], floor[kBlock], stored[kBlock];
    for (std::size_t b = begin; b < end; b += kBlock) {
        const std::size_t m = std::min(kBlock, end - b);
        for (std::size_t i = 0; i < m; ++i) {
            const std::size_t r = rows != nullptr ? rows[b + i] : b + i;
            px[i] = m_points[r].x;
            py[i] = m_points[r].y;
            maxLog[i] = -3.0e38f;
            sum[i] = 0.0f;
            stored[i] = 0.0f;
        }
        for (std::size_t j = 0; j < k; ++j) {
            pairBlock(frames[j], px, py, m, &s.logw[j * kBlock], &s.u[j * kBlock], &s.v[j * kBlock]);
            maxInto(&s.logw[j * kBlock], m, maxLog);
        }
        // Weights in log space relative to the row's largest: that one is exp(0) = 1, so the sum is >= 1.
        for (std::size_t j = 0; j < k; ++j) {
            expShifted(&s.logw[j * kBlock], maxLog, m, sum);
        }
        for (std::size_t i = 0; i < m; ++i) {
            floor[i] = kDropWeight * sum[i];
        }
        for (std::size_t j = 0; j < k; ++j) {
            const Column& c = m_columns[j];
            if (rows == nullptr) {
                storeDropped(&s.logw[j * kBlock], &s.u[j * kBlock], &s.v[j * kBlock], floor, m, c.w + b, c.wu + b,
                             c.wv + b, stored);
            } else {
                const std::size_t o = j * kBlock;
                storeDropped(&s.logw[o], &s.u[o], &s.v[o], floor, m, &s.ow[o], &s.owu[o], &s.owv[o], stored);
                for (std::size_t i = 0; i < m; ++i) {
                    const std::uint32_t r = rows[b + i];
                    c.w[r] = s.ow[o + i];
                    c.wu[r] = s.owu[o + i];
                    c.wv[r] = s.owv[o + i];
                }
            }
        }
        for (std::size_t i = 0; i < m; ++i) {
            const std::size_t r = rows != nullptr ? rows[b + i] : b + i;
            m_shift[r] = maxLog[i];
            m_sum[r] = static_cast<double>(stored[i]);
            m_invSum[r] = 1.0 / m_sum[r];
            m_floor[r] = floor[i];
        }
    }
}

FieldCache::SourceUpdate FieldCache::updateSources(const std::vector<SimplexPair>& pairs)
{
    const std::size_t n = m_points.size();
    const std::size_t kOld = m_sources.size();
    const std::size_t kNew = pairs.size();
    std::size_t first = 0;
    while (first < kOld && first < kNew && sameSource(m_sources[first], pairs[first])) {
        ++first;
    }
    std::size_t last = 0; // unchanged pairs at the end
    while (last < kOld - first && last < kNew - first &&
           sameSource(m_sources[kOld - 1 - last], pairs[kNew - 1 - last])) {
        ++last;
    }
    SourceUpdate report;
    report.removed = kOld - first - last;
    report.columns = kNew - first - last;
    if (report.removed == 0 && report.columns == 0) {
        return report;
    }
    if (n == 0 || kOld == 0 || kNew == 0 || 2 * report.columns > kNew) {
        build(pairs);
        report.rows = n;
        report.full = true;
        return report;
    }

    // The changed range's new columns: the old ones' storage where there is one (each block reads the old
    // weights before it writes the new ones), fresh allocations for the rest.
    std::vector<SourceFrame> addedFrames;
    addedFrames.reserve(report.columns);
    for (std::size_t a = 0; a < report.columns; ++a) {
        addedFrames.push_back(sourceFrame(pairs[first + a]));
    }
    const float overflowLog = 40.0f; // a new weight above e^40 times the row's old largest: rebuild the row
    const double rebuildBelow = kRowRebuildRatio / static_cast<double>(kDropWeight);
    std::vector<std::uint8_t> rebuild(n, 0);
    std::vector<Column> fresh;
    for (std::size_t a = report.removed; a < report.columns; ++a) {
        fresh.push_back(allocateColumn());
    }
    // Pointers for the block loop: removed[r] is old column first + r; target[a] the storage of new column a.
    std::vector<const Column*> removedCols;
    for (std::size_t r = 0; r < report.removed; ++r) {
        removedCols.push_back(&m_columns[first + r]);
    }
    std::vector<Column*> targets;
    for (std::size_t a = 0; a < report.columns; ++a) {
        targets.push_back(a < report.removed ? &m_columns[first + a] : &fresh[a - report.removed]);
    }
    const std::size_t blocks = (n + kBlock - 1) / kBlock;
    parallelFor(blocks, [&](std::size_t b0, std::size_t b1) {
        double px[kBlock], py[kBlock], sum[kBlock];
        float logw[kBlock], u[kBlock], v[kBlock];
        for (std::size_t b = b0 * kBlock; b < std::min(n, b1 * kBlock); b += kBlock) {
            const std::size_t m = std::min(kBlock, n - b);
            for (std::size_t i = 0; i < m; ++i) {
                px[i] = m_points[b + i].x;
                py[i] = m_points[b + i].y;
                sum[i] = m_sum[b + i];
            }
            for (const Column* c : removedCols) {
                for (std::size_t i = 0; i < m; ++i) {
                    sum[i] -= static_cast<double>(c->w[b + i]);
                }
            }
            for (std::size_t a = 0; a < addedFrames.size(); ++a) {
                pairBlock(addedFrames[a], px, py, m, logw, u, v);
                Column& c = *targets[a];
                addColumnBlock(logw, u, v, &m_shift[b], &m_floor[b], overflowLog, m, c.w + b, c.wu + b, c.wv + b, sum,
                               &rebuild[b]);
            }
            for (std::size_t i = 0; i < m; ++i) {
                m_sum[b + i] = sum[i];
                if (!(sum[i] >= rebuildBelow * static_cast<double>(m_floor[b + i]))) {
                    rebuild[b + i] = 1; // the row's kept weights no longer bound its dropped ones (or it is empty)
                } else {
                    m_invSum[b + i] = 1.0 / sum[i];
                }
            }
        }
    });

    // Splice: the unchanged head, the new range, the unchanged tail.
    std::vector<Column> columns;
    columns.reserve(kNew);
    for (std::size_t j = 0; j < first; ++j) {
        columns.push_back(std::move(m_columns[j]));
    }
    for (std::size_t a = 0; a < report.columns; ++a) {
        columns.push_back(a < report.removed ? std::move(m_columns[first + a]) : std::move(fresh[a - report.removed]));
    }
    for (std::size_t j = kOld - last; j < kOld; ++j) {
        columns.push_back(std::move(m_columns[j]));
    }
    m_columns = std::move(columns); // the removed range's own columns are freed here
    setSources(pairs);

    std::vector<std::uint32_t> rows;
    for (std::size_t i = 0; i < n; ++i) {
        if (rebuild[i] != 0) {
            rows.push_back(static_cast<std::uint32_t>(i));
        }
    }
    report.rows = rows.size();
    if (!rows.empty()) {
        const std::vector<SourceFrame> frames = sourceFrames(pairs);
        const std::size_t chunks = (rows.size() + kBlock - 1) / kBlock;
        parallelFor(chunks, [&](std::size_t c0, std::size_t c1) {
            buildRows(frames, rows.data(), c0 * kBlock, std::min(rows.size(), c1 * kBlock));
        });
    }
    return report;
}

bool FieldCache::matches(const std::vector<SimplexPair>& pairs) const
{
    return sameSources(pairs, m_sources);
}

void FieldCache::evaluate(const std::vector<SimplexPair>& pairs, std::span<Vec2> out) const
{
    std::vector<TargetFrame> frames;
    frames.reserve(pairs.size());
    for (const SimplexPair& p : pairs) {
        frames.push_back(targetFrame(p));
    }
    evaluateFrames(frames, out);
}

void FieldCache::evaluateFrames(std::span<const TargetFrame> frames, std::span<Vec2> out) const
{
    const std::size_t n = m_points.size();
    const std::size_t k = frames.size();
    if (k == 0) {
        std::copy(m_points.begin(), m_points.end(), out.begin());
        return;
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
                const Column& col = m_columns[j];
                accumulate(col.w + b, col.wu + b, col.wv + b, m, static_cast<float>(f.t0.x), static_cast<float>(f.t0.y),
                           static_cast<float>(f.t1.x), static_cast<float>(f.t1.y), static_cast<float>(f.t2.x),
                           static_cast<float>(f.t2.y), ax, ay);
                if (m_kinds[j] == SimplexKind::Point) {
                    accumulateWeight(col.w + b, m, sw); // the "+ w x" of a point's translation
                }
            }
            for (std::size_t i = 0; i < m; ++i) {
                out[b + i] = (Vec2(ax[i], ay[i]) + static_cast<double>(sw[i]) * m_points[b + i]) * m_invSum[b + i];
            }
        }
    });
}

void FieldCache::updatePair(std::size_t k, const SimplexPair& before, const SimplexPair& after,
                            std::span<Vec2> out) const
{
    const TargetFrame a = targetFrame(before);
    const TargetFrame b = targetFrame(after);
    const Vec2 d0 = b.t0 - a.t0, d1 = b.t1 - a.t1, d2 = b.t2 - a.t2;
    const std::size_t n = m_points.size();
    const Column& c = m_columns[k];
    for (std::size_t i = 0; i < n; ++i) {
        out[i] +=
            (static_cast<double>(c.w[i]) * d0 + static_cast<double>(c.wu[i]) * d1 + static_cast<double>(c.wv[i]) * d2) *
            m_invSum[i];
    }
}

std::size_t FieldCache::bytes() const
{
    std::size_t own = 0;
    for (const Column& c : m_columns) {
        own += c.own ? 3 * m_points.size() * sizeof(float) : 0;
    }
    return m_slabFloats * sizeof(float) + own + m_points.capacity() * sizeof(Vec2) +
           m_sources.capacity() * sizeof(SimplexPair) +
           m_shift.capacity() * (sizeof(float) + sizeof(double) + sizeof(double) + sizeof(float));
}

} // namespace simplicia
