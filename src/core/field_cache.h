#pragma once
// The source-only cache of ARCHITECTURE.md §4. Distances, weights and local coordinates depend on the source
// simplices, their kernels and the points (grid vertices), never on the targets. With them cached, the moved
// position of point i is
//     x'_i = sum_k W_ki (t0_k + u_ki t1_k + v_ki t2_k)      (lines, triangles)
//     x'_i = sum_k W_ki (x_i + t0_k)                          (points)
// where W are the normalised weights and (t0, t1, t2) depend on the target only (see TargetFrame). Playing an
// animation or dragging a target is then a weighted sum over cached numbers; dragging one target changes one
// term, so only that feature's column is visited. The columns hold unnormalised weights w_ki on a per-vertex
// scale, with the per-vertex sum S_i = sum_k w_ki kept beside them (W_ki = w_ki / S_i), so that editing one
// source replaces one column and adjusts the sums, and only the vertices that feature dominated are rebuilt.
#include "core/image.h"
#include "core/translation_field.h"

#include <cstdint>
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

/// True when the pairs have the same sources and kernels in the same order (targets do not count): what a field
/// cache, and an adaptive lattice refined for the field, depend on.
bool sameSource(const SimplexPair& a, const SimplexPair& b);
bool sameSources(const std::vector<SimplexPair>& a, const std::vector<SimplexPair>& b);

/// Direct evaluation of the field without keeping a cache: the same vectorised float arithmetic as FieldCache
/// (so the same 0.01 px bound against TranslationField), block by block, on the calling thread.
void evaluateFieldFast(std::span<const Vec2> points, const std::vector<SimplexPair>& pairs, std::span<Vec2> out);
/// The same with each pair's map given as a target frame (frames[k] for pairs[k]) instead of the pair's targets: any
/// affine map per pair, such as the flow mapping's x + L_k [x; 1] (flow.h).
void evaluateFieldFast(std::span<const Vec2> points, const std::vector<SimplexPair>& pairs,
                       std::span<const TargetFrame> frames, std::span<Vec2> out);

class FieldCache {
public:
    /// A weight below this fraction of its vertex's weight sum (when the vertex's row was last built) is stored
    /// as 0. A row is rebuilt whenever a source edit brings its sum below kRowRebuildRatio of that sum, so the
    /// dropped weights of a vertex are always under K * kDropWeight / kRowRebuildRatio = K * 1e-9 of its sum, and the
    /// position error they cause is at most K * 1e-9 * D, where K is the number of features and D the largest
    /// distance between two pairs' mapped positions of a point: for D < 10^4 px and up to 1000 features, under
    /// 0.01 px.
    static constexpr float kDropWeight = 1e-10f;
    static constexpr double kRowRebuildRatio = 0.1;

    FieldCache() = default;
    /// Builds the cache for `points` (canvas pixels) against the pairs' sources and kernels; targets are ignored.
    /// Threaded over both cores; the inner loops are written for the vector units (float, branch-free).
    FieldCache(std::span<const Vec2> points, const std::vector<SimplexPair>& pairs);

    /// True when `pairs` have the same sources and kernels (in the same order) as the cache was built for.
    bool matches(const std::vector<SimplexPair>& pairs) const;

    /// out[i] = x'(points[i]) for the pairs' current targets.
    void evaluate(const std::vector<SimplexPair>& pairs, std::span<Vec2> out) const;
    /// The same with each pair's map given as a target frame (one per pair the cache was built for).
    void evaluateFrames(std::span<const TargetFrame> frames, std::span<Vec2> out) const;

    /// Updates `out` (the result of evaluate for the old targets) after pair k's target changed: visits only
    /// feature k's column.
    void updatePair(std::size_t k, const SimplexPair& before, const SimplexPair& after, std::span<Vec2> out) const;

    /// What updateSources did.
    struct SourceUpdate {
        std::size_t columns = 0; ///< feature columns computed (added or changed pairs)
        std::size_t removed = 0; ///< feature columns dropped (removed or changed pairs)
        std::size_t rows = 0;    ///< vertices whose whole row was rebuilt
        bool full = false;       ///< the whole cache was rebuilt (most pairs changed)
    };
    /// Brings the cache to `pairs` after an edit of sources or kernels, touching only what changed: the pairs
    /// before the first changed one and after the last changed one keep their columns; the changed range's old
    /// columns leave the weight sums, its new columns are computed (one pass over the points per column), and
    /// only the vertices whose weight sum fell below kRowRebuildRatio of its value at their last build (the
    /// changed feature dominated them) or whose new weight would overflow the row's scale are rebuilt across all
    /// pairs. The result equals a fresh FieldCache(points, pairs) within float rounding (tested to 2e-3 px).
    /// When more than half of the pairs changed, it simply rebuilds.
    SourceUpdate updateSources(const std::vector<SimplexPair>& pairs);

    std::size_t pointCount() const { return m_points.size(); }
    std::size_t pairCount() const { return m_kinds.size(); }
    /// Memory held by the cache, in bytes.
    std::size_t bytes() const;

private:
    struct BufferDeleter {
        void operator()(float* p) const { freeBuffer(p); }
    };
    // One feature's three float columns, m_points.size() entries each: w, w*u, w*v, where w = exp(logw - shift)
    // is the unnormalised weight on the vertex's row scale. A column lives in the slab of the last full build or
    // in its own allocation (added by updateSources).
    struct Column {
        float* w = nullptr;
        float* wu = nullptr;
        float* wv = nullptr;
        std::unique_ptr<float[], BufferDeleter> own;
    };
    struct Scratch;

    void build(const std::vector<SimplexPair>& pairs);
    // m_sources (targets cleared) and m_kinds for `pairs`.
    void setSources(const std::vector<SimplexPair>& pairs);
    // Rebuilds rows [begin, end) (rows == nullptr) or rows[begin, end) across every pair.
    void buildRows(const std::vector<SourceFrame>& frames, const std::uint32_t* rows, std::size_t begin,
                   std::size_t end);
    Column allocateColumn() const;

    std::vector<Vec2> m_points;
    std::vector<SimplexPair> m_sources; // targets cleared: what the cache depends on
    std::vector<SimplexKind> m_kinds;
    std::vector<Column> m_columns;
    // Per vertex: the row's log-weight scale (the largest log-weight at its last build), the weight sum of the
    // stored weights (double: source edits add and remove columns), its inverse, and the drop floor.
    std::vector<float> m_shift;
    std::vector<double> m_sum;
    std::vector<double> m_invSum;
    std::vector<float> m_floor;
    // The columns of the last full build, in one allocation (allocateBuffer: not zero-filled, huge pages): at
    // hundreds of MB, page faults otherwise cost more than the arithmetic.
    std::unique_ptr<float[], BufferDeleter> m_slab;
    std::size_t m_slabFloats = 0;
};

} // namespace simplicia
