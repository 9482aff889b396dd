#pragma once
// Distance-based weights of ARCHITECTURE.md §1. Each is strictly positive and non-increasing in d.
#include <string_view>

namespace simplicia {

enum class KernelKind { Exp, Hermite, BeierNeely };

/// w(d) for one simplex pair. Units: d and mu, a (beier-neely) in canvas pixels.
///   exp:          exp(-d/mu)
///   hermite:      s = min(d/mu, 1): (1-s)^2 (1+2s) + a s^2 (3-2s)      (0 < a < 1)
///   beier-neely:  (l * L^p / (a + d))^b, L = simplex length (line length, triangle's longest edge, 1 for a point)
struct WeightKernel {
    KernelKind kind = KernelKind::Exp;
    double mu = 40.0; ///< exp, hermite: falloff distance in pixels
    double a = 0.5;   ///< hermite: weight at d >= mu; beier-neely: softening distance in pixels
    double b = 2.0;   ///< beier-neely: exponent
    double p = 0.0;   ///< beier-neely: emphasis on long simplices (0 = the paper's form)
    double l = 1.0;   ///< beier-neely: per-pair importance

    bool operator==(const WeightKernel&) const = default;
};

/// The documented defaults for each kind's parameters (docs/math.md says why).
WeightKernel defaultKernel(KernelKind kind);
/// The project-wide default kernel when a project names none.
WeightKernel defaultProjectKernel();

std::string_view kernelName(KernelKind kind);
bool parseKernelKind(std::string_view name, KernelKind& out);

/// Natural log of w(d). Finite for finite d >= 0 and valid parameters.
double logWeight(const WeightKernel& k, double d, double length);
/// w(d) itself (may underflow to 0 far away; use logWeight where that matters).
double weight(const WeightKernel& k, double d, double length);

/// Empty when the parameters are valid; otherwise what is wrong, e.g. "mu must be > 0".
std::string_view validateKernel(const WeightKernel& k);

} // namespace simplicia
