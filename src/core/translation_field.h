#pragma once
// The blended translation field of ARCHITECTURE.md §1:  x'(x) = sum_k w_k(d_k(x)) x'_k(x) / sum_k w_k(d_k(x)).
#include "core/simplex.h"
#include "core/weight_kernel.h"

#include <span>
#include <vector>

namespace simplicia {

/// One source/target pair with its weight kernel, all in canvas pixels.
struct SimplexPair {
    Simplex source;
    Simplex target;
    WeightKernel weight;
    /// The target's rotation from the source along its track, whole turns included (radians; y down, so positive
    /// is clockwise on screen). Only the flow mapping reads it, for pairs whose map is a similarity: it picks the
    /// rotation angle of the pair's logarithm (flow.h). 0 means the principal angle.
    double turn = 0.0;

    bool operator==(const SimplexPair&) const = default;
};

/// The forward field of a set of pairs. Sources must be valid (validateSource); targets may be degenerate.
/// With no pairs the field is the identity. Evaluation never returns NaN or Inf for finite input: weights
/// are used directly while their sum is safely representable, and recomputed in log space (the largest
/// log-weight subtracted before exponentiating) when it is not, e.g. 1e6 px from every `exp` feature.
class TranslationField {
public:
    TranslationField() = default;
    explicit TranslationField(std::vector<SimplexPair> pairs);

    /// The field for inverse mapping (FBIM): roles swapped, distances, local coordinates and L taken against
    /// the targets and mapped back onto the sources. Pairs whose target is degenerate (a line shorter than
    /// 1e-6 px, a triangle of area under 1e-6 px^2) drop out for this evaluation.
    static TranslationField inverseOf(const std::vector<SimplexPair>& pairs);

    /// x'(x): where the field carries x. Canvas pixels in, canvas pixels out.
    Vec2 operator()(Vec2 x) const;
    Vec2 translation(Vec2 x) const { return (*this)(x)-x; }

    /// out[i] = x'(in[i]), threaded over both cores. in and out may be the same span.
    void evaluate(std::span<const Vec2> in, std::span<Vec2> out) const;

    bool empty() const { return m_maps.empty(); }
    const std::vector<SimplexPair>& pairs() const { return m_pairs; }

private:
    // Per pair, what the map and the distance need, precomputed once from the two simplices.
    struct PairMap {
        SimplexKind kind;
        WeightKernel weight;
        double length;   // L of the weight
        double logConst; // beier-neely: b * (log l + p log L); unused otherwise
        double wConst;   // beier-neely: l * L^p
        Vec2 s0, s1, s2; // source vertices (for distances)
        // point: offset = t0 - s0
        // line: u = (x-s0)·du, v = (x-s0)·dv; x' = t0 + u * t1 + v * t2
        // triangle: lx = (x-s0)·du, ly = (x-s0)·dv; x' = t0 + lx * t1 + ly * t2
        Vec2 du, dv;
        Vec2 t0, t1, t2;
    };

    static PairMap makeMap(const SimplexPair& pair);
    static double distance(const PairMap& m, Vec2 x);
    static Vec2 mapped(const PairMap& m, Vec2 x);

    std::vector<SimplexPair> m_pairs;
    std::vector<PairMap> m_maps;
};

} // namespace simplicia
