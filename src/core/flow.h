#pragma once
// The flow mapping of ARCHITECTURE.md §1 ("Flow mapping"): the log-Euclidean polyaffine warp. Each pair's map is
// affine, y = A x + t, written M_k = [A t; 0 1]; its principal logarithm L_k = log M_k gives the pair's velocity
// x -> L_k [x; 1]; the velocity of the blend is v(x) = sum_k w_k(x) L_k [x; 1] / sum_k w_k(x) with the weights on
// the source simplices; the warp is the flow of v at time 1, phi = exp(v), computed by scaling and squaring on a
// rectilinear lattice. Canvas pixels throughout.
#include "core/field_cache.h"
#include "core/forward_grid.h"
#include "core/translation_field.h"

#include <glm/mat2x2.hpp>

#include <optional>
#include <span>
#include <vector>

namespace simplicia {

/// y = A x + t, canvas pixels.
struct Affine2 {
    glm::dmat2 A{1.0};
    Vec2 t{0.0};

    Vec2 apply(Vec2 x) const { return A * x + t; }
};

/// The pair's own map as an affine map: a point's translation, a line's Beier–Neely map, a triangle's affine map.
/// Equal to mapPair(source, target, x) for every x.
Affine2 pairAffine(const SimplexPair& pair);

/// The principal logarithm of [A t; 0 1], returned as its top rows (L, b): the velocity x -> L x + b. Empty when
/// A has no real logarithm: det A <= 0 (a mirror) or a negative real eigenvalue (other than A = -s I, a half
/// turn). When A is a similarity (scale s, rotation theta) and `turn` is given, the rotation part is taken as
/// the angle congruent to theta (mod 2 pi) nearest to *turn, so a spun pair keeps its whole turns; when that
/// angle cannot carry the translation (a whole number of turns with no scale change and t != 0) the principal
/// one is used.
std::optional<Affine2> logAffine(const Affine2& m, std::optional<double> turn = std::nullopt);

/// exp of the velocity L x + b as an affine map (the inverse of logAffine).
Affine2 expAffine(const Affine2& velocity);

/// True when A is a similarity (A = s R(theta)) to relative precision 1e-9.
bool isSimilarity(const glm::dmat2& A);

/// The flow's per-pair terms for one frame: the pairs that take part and, for each, the target frame of the map
/// x -> x + L_k [x; 1], so that the blended field of these frames (FieldCache::evaluateFrames, evaluateFrames
/// below) is x + v(x). Pairs whose map has no real logarithm drop out; `dropped` lists their indices in the input.
struct FlowTerms {
    std::vector<SimplexPair> pairs;   ///< the pairs that take part, in input order
    std::vector<TargetFrame> frames;  ///< per kept pair: x + L_k [x; 1] as t0 + u t1 + v t2 (points: x + t0)
    std::vector<std::size_t> dropped; ///< indices of the input pairs without a real logarithm
};
FlowTerms flowTerms(const std::vector<SimplexPair>& pairs);

/// The velocity field v(x) in double precision (the reference: TranslationField's blend of the velocity maps).
class VelocityField {
public:
    explicit VelocityField(const std::vector<SimplexPair>& pairs);
    Vec2 operator()(Vec2 x) const;
    const std::vector<std::size_t>& dropped() const { return m_dropped; }

private:
    std::vector<SimplexPair> m_pairs;
    std::vector<Affine2> m_logs;
    std::vector<std::size_t> m_dropped;
    TranslationField m_weights; // the kept pairs with identity targets: only its weights are used
};

/// Number of squarings for a velocity whose largest magnitude is maxSpeed px: enough that one step moves at most
/// kFlowStepPx, at most kMaxFlowSquarings.
inline constexpr double kFlowStepPx = 0.5;
inline constexpr int kMaxFlowSquarings = 14;
int flowSquarings(double maxSpeed);

/// Scaling and squaring on a rectilinear lattice. The lattice is the tensor product of `xs` and `ys` (strictly
/// increasing, in image pixels), vertex (i, j) at index j * xs.size() + i, carried onto the canvas by `toCanvas`
/// (`placed` holds those canvas points). In: `velocity[i]` = v(placed[i]). Out: `moved[i]` = phi(placed[i]).
/// Starts from a midpoint step, d_0(x) = v(x + v(x) / 2^(N+1)) / 2^N (v looked up bilinearly), then composes
/// d_{j+1}(x) = d_j(x) + d_j(x + d_j(x)) N times with bilinear lookups (clamped at the lattice's edge).
/// Threaded. Returns N.
int flowOnLattice(std::span<const double> xs, std::span<const double> ys, const Placement& placement,
                  std::span<const Vec2> placed, std::span<const Vec2> velocity, std::span<Vec2> moved,
                  int squarings = -1);

/// The flow of a uniform (tensor-product) ForwardGrid: grid.moved = phi(placement(grid.rest)) for the pairs.
/// Evaluates the velocity directly (evaluateFieldFast of the flow terms). Returns the flow terms used.
FlowTerms moveGridByFlow(ForwardGrid& grid, const Placement& placement, const std::vector<SimplexPair>& pairs);

/// The flow's lattice for one image: the uniform lattice of `options` (makeGridLattice) with lines added where the
/// flow bends: every round, for each of `pairSets` (the pairs of one sampled frame each), the displacement is
/// computed on the lattice (flowOnLattice) and each interval between two lines whose second difference of the
/// displacement says that a bilinear lookup across it misses by more than options.tolerance / 4 is halved, down to
/// options.spacing / 8; a cell one of whose triangles the flow flips (a sliver bent by extreme shear) has both its
/// intervals halved, down to options.spacing / 32. Only intervals over the canvas's preimage count for the
/// bends. At most kFlowRefineRounds rounds.
inline constexpr int kFlowRefineRounds = 7;
ForwardGrid makeFlowLattice(int imageW, int imageH, int canvasW, int canvasH, const Placement& placement,
                            const GridOptions& options, int marginLevel,
                            const std::vector<std::vector<SimplexPair>>& pairSets);

/// Reference integration of dx/ds = v(x) from s = 0 to 1 by classical RK4 with `steps` steps.
Vec2 integrateFlowRk4(const VelocityField& v, Vec2 x, int steps);

/// The lines of a uniform lattice grid (ForwardGrid from makeGridLattice): xs from row 0, ys from column 0.
void latticeAxes(const ForwardGrid& grid, std::vector<double>& xs, std::vector<double>& ys);

} // namespace simplicia
