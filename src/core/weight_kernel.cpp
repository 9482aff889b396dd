#include "core/weight_kernel.h"

#include <algorithm>
#include <cmath>

namespace simplicia {

WeightKernel defaultKernel(KernelKind kind)
{
    WeightKernel k;
    k.kind = kind;
    switch (kind) {
    case KernelKind::Exp:
        k.mu = 40.0;
        break;
    case KernelKind::Hermite:
        k.mu = 120.0;
        k.a = 0.05;
        break;
    case KernelKind::BeierNeely:
        k.a = 4.0;
        k.b = 2.0;
        k.p = 0.0;
        k.l = 1.0;
        break;
    }
    return k;
}

WeightKernel defaultProjectKernel()
{
    return defaultKernel(KernelKind::Exp);
}

std::string_view kernelName(KernelKind kind)
{
    switch (kind) {
    case KernelKind::Exp:
        return "exp";
    case KernelKind::Hermite:
        return "hermite";
    case KernelKind::BeierNeely:
        return "beier-neely";
    }
    return "?";
}

bool parseKernelKind(std::string_view name, KernelKind& out)
{
    if (name == "exp") {
        out = KernelKind::Exp;
    } else if (name == "hermite") {
        out = KernelKind::Hermite;
    } else if (name == "beier-neely") {
        out = KernelKind::BeierNeely;
    } else {
        return false;
    }
    return true;
}

double logWeight(const WeightKernel& k, double d, double length)
{
    switch (k.kind) {
    case KernelKind::Exp:
        return -d / k.mu;
    case KernelKind::Hermite: {
        // h(s) = 1 - (1-a) H1(s) with H1 = s^2 (3-2s): decreasing from 1 to a, so its log is finite.
        const double s = std::min(d / k.mu, 1.0);
        const double h1 = s * s * (3.0 - 2.0 * s);
        return std::log1p(-(1.0 - k.a) * h1);
    }
    case KernelKind::BeierNeely:
        return k.b * (std::log(k.l) + k.p * std::log(length) - std::log(k.a + d));
    }
    return 0.0;
}

double weight(const WeightKernel& k, double d, double length)
{
    switch (k.kind) {
    case KernelKind::Exp:
        return std::exp(-d / k.mu);
    case KernelKind::Hermite: {
        const double s = std::min(d / k.mu, 1.0);
        return (1.0 - s) * (1.0 - s) * (1.0 + 2.0 * s) + k.a * s * s * (3.0 - 2.0 * s);
    }
    case KernelKind::BeierNeely: {
        const double base = k.l * (k.p == 0.0 ? 1.0 : std::pow(length, k.p)) / (k.a + d);
        return k.b == 2.0 ? base * base : std::pow(base, k.b);
    }
    }
    return 0.0;
}

std::string_view validateKernel(const WeightKernel& k)
{
    auto finite = [](double v) { return std::isfinite(v); };
    switch (k.kind) {
    case KernelKind::Exp:
        if (!finite(k.mu) || !(k.mu > 0.0)) {
            return "mu must be a finite number > 0";
        }
        break;
    case KernelKind::Hermite:
        if (!finite(k.mu) || !(k.mu > 0.0)) {
            return "mu must be a finite number > 0";
        }
        if (!finite(k.a) || !(k.a > 0.0 && k.a < 1.0)) {
            return "a must lie strictly between 0 and 1";
        }
        break;
    case KernelKind::BeierNeely:
        if (!finite(k.a) || !(k.a > 0.0)) {
            return "a must be a finite number > 0";
        }
        if (!finite(k.b) || !(k.b > 0.0)) {
            return "b must be a finite number > 0";
        }
        if (!finite(k.p) || !(k.p >= 0.0)) {
            return "p must be a finite number >= 0";
        }
        if (!finite(k.l) || !(k.l > 0.0)) {
            return "l must be a finite number > 0";
        }
        break;
    }
    return {};
}

} // namespace simplicia
