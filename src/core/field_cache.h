#pragma once
// The source-only cache of ARCHITECTURE.md §4. Distances, weights and local coordinates depend on the source
// simplices, their kernels and the points (grid vertices), never on the targets. With them cached, the moved
// position of point i is
//     x'_i = sum_k W_ki (t0_k + u_ki t1_k + v_ki t2_k)      (lines, triangles)
//     x'_i = sum_k W_ki (x_i + t0_k)                          (points)
// where W are the normalised weights and (t0, t1, t2) depend on the target only (see TargetFrame). Playing an
// animation or dragging a target is then a weighted sum over cached numbers; dragging one target changes one
// term, so only that feature's column is visited.
#include "core/translation_field.h"

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <span>
#include <vector>

namespace simplicia {

/// The target-only part of a pair's map: x' = t0 + u t1 + v t2 (lines, triangles), x' = x + t0 (points).
struct TargetFrame {
    Vec2 t0{0.0}, t1{0.0}, t2{0.0};
};
TargetFrame targetFrame(const SimplexPair& pair);

/// What the float fast path computes with for one pair, relative to the source's first vertex: local coordinates
/// u = r·du, v = r·dv with r = x - s0, the source's edges for distances, and the kernel's parameters in float with
/// the caps for extreme kernels applied. Public so that other evaluators (the GL renderer's field shader) use the
/// very same constants.
struct SourceFrame {
    SimplexKind kind;
    double s0x, s0y;
    float dux, duy, dvx, dvy;  // local coordinates u = r·du, v = r·dv
    float e1x, e1y, e2x, e2y;  // triangle edges from s0 (lines: e1 = Q - P)
    float invE1, invE2, invE3; // inverse squared lengths of the edges s0s1, s0s2, s1s2
    KernelKind kernel;
    float invMu, oneMinusA, a, b, logConst;
};
SourceFrame sourceFrame(const SimplexPair& pair);

/// Direct evaluation of the field without keeping a cache: the same vectorised float arithmetic as FieldCache
/// (so the same 0.01 px bound against TranslationField), block by block, on the calling thread.
void evaluateFieldFast(std::span<const Vec2> points, const std::vector<SimplexPair>& pairs, std::span<Vec2> out);

class FieldCache {
public:
    /// Weights whose normalised value is below this are dropped (stored as 0). The position error this causes
    /// is at most kDropWeight * (number of features) * D, where D is the largest distance between two pairs'
    /// mapped positions of a point; for D < 10^4 px and up to 1000 features, under 0.01 px.
    static constexpr float kDropWeight = 1e-9f;

    FieldCache() = default;
    /// Builds the cache for `points` (canvas pixels) against the pairs' sources and kernels; targets are ignored.
    /// Threaded over both cores; the inner loops are written for the vector units (float, branch-free).
    FieldCache(std::span<const Vec2> points, const std::vector<SimplexPair>& pairs);

    /// True when `pairs` have the same sources and kernels (in the same order) as the cache was built for.
    bool matches(const std::vector<SimplexPair>& pairs) const;

    /// out[i] = x'(points[i]) for the pairs' current targets.
    void evaluate(const std::vector<SimplexPair>& pairs, std::span<Vec2> out) const;

    /// Updates `out` (the result of evaluate for the old targets) after pair k's target changed: visits only
    /// feature k's column.
    void updatePair(std::size_t k, const SimplexPair& before, const SimplexPair& after, std::span<Vec2> out) const;

    std::size_t pointCount() const { return m_points.size(); }
    std::size_t pairCount() const { return m_kinds.size(); }
    /// Memory held by the cache, in bytes.
    std::size_t bytes() const;

private:
    void buildRange(std::size_t begin, std::size_t end, const std::vector<SimplexPair>& pairs);

    struct FreeDeleter {
        void operator()(float* p) const { std::free(p); }
    };

    std::vector<Vec2> m_points;
    std::vector<SimplexPair> m_sources; // targets cleared: what the cache depends on
    std::vector<SimplexKind> m_kinds;
    // Feature-major columns, m_points.size() entries per pair: W, W*u, W*v (float), in one allocation that is not
    // zero-filled and asks for transparent huge pages: at hundreds of MB, page faults otherwise cost more than
    // the arithmetic.
    std::unique_ptr<float[], FreeDeleter> m_columns;
    std::size_t m_columnFloats = 0;
    float* m_w = nullptr;
    float* m_wu = nullptr;
    float* m_wv = nullptr;
};

} // namespace simplicia
