#include "core/track.h"

#include <algorithm>
#include <cmath>

namespace simplicia {

std::vector<Vec2> sourceOnCanvas(const Project& project, const Feature& feature, const std::string& imageId)
{
    const std::vector<Vec2>* src = feature.sourceOn(imageId);
    const ProjectImage* img = project.image(imageId);
    if (!src || !img) {
        return {};
    }
    std::vector<Vec2> out;
    out.reserve(src->size());
    const Placement placement = img->placement.value_or(Placement{});
    for (const Vec2& p : *src) {
        out.push_back(placement.apply(p));
    }
    return out;
}

std::vector<Vec2> keyGeometry(const Project& project, const Feature& feature, const GeometryKey& key)
{
    if (!key.from.empty()) {
        return sourceOnCanvas(project, feature, key.from);
    }
    return key.points;
}

double easeProfile(Interp interp, double s)
{
    switch (interp) {
    case Interp::Linear:
    case Interp::Smooth:
        return s;
    case Interp::Ease:
        return s * s * (3.0 - 2.0 * s);
    case Interp::Hold:
        return s >= 1.0 ? 1.0 : 0.0;
    }
    return s;
}

std::vector<double> interpolateValues(const std::vector<double>& times, const std::vector<std::vector<double>>& values,
                                      const std::vector<Interp>& interps, double t)
{
    const std::size_t n = times.size();
    if (n == 0) {
        return {};
    }
    if (n == 1 || t <= times.front()) {
        return values.front();
    }
    if (t >= times.back()) {
        return values.back();
    }
    // Segment i-1 -> i with times[i-1] <= t < times[i].
    const std::size_t i = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
    const double t0 = times[i - 1];
    const double t1 = times[i];
    const double h = t1 - t0;
    const double s = (t - t0) / h;
    const Interp interp = interps[i];
    const std::vector<double>& p0 = values[i - 1];
    const std::vector<double>& p1 = values[i];
    std::vector<double> out(p0.size());
    if (interp != Interp::Smooth) {
        const double e = easeProfile(interp, s);
        for (std::size_t c = 0; c < out.size(); ++c) {
            out[c] = p0[c] + (p1[c] - p0[c]) * e;
        }
        return out;
    }
    // Cubic Hermite with non-uniform Catmull–Rom tangents (per unit time), one-sided at the ends.
    auto tangent = [&](std::size_t k, std::size_t c) {
        if (k == 0) {
            return (values[1][c] - values[0][c]) / (times[1] - times[0]);
        }
        if (k == n - 1) {
            return (values[n - 1][c] - values[n - 2][c]) / (times[n - 1] - times[n - 2]);
        }
        return (values[k + 1][c] - values[k - 1][c]) / (times[k + 1] - times[k - 1]);
    };
    const double s2 = s * s;
    const double s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1;
    const double h10 = s3 - 2 * s2 + s;
    const double h01 = -2 * s3 + 3 * s2;
    const double h11 = s3 - s2;
    for (std::size_t c = 0; c < out.size(); ++c) {
        out[c] = h00 * p0[c] + h10 * h * tangent(i - 1, c) + h01 * p1[c] + h11 * h * tangent(i, c);
    }
    return out;
}

std::vector<Vec2> evaluateTarget(const Project& project, const Feature& feature, double t)
{
    if (feature.target.empty()) {
        for (const ProjectImage& img : project.images) {
            if (feature.sourceOn(img.id)) {
                return sourceOnCanvas(project, feature, img.id);
            }
        }
        return {};
    }
    const std::size_t n = feature.target.size();
    std::vector<double> times(n);
    std::vector<std::vector<double>> values(n);
    std::vector<Interp> interps(n);
    for (std::size_t k = 0; k < n; ++k) {
        const GeometryKey& key = feature.target[k];
        times[k] = key.t;
        interps[k] = key.interp;
        for (const Vec2& p : keyGeometry(project, feature, key)) {
            values[k].push_back(p.x);
            values[k].push_back(p.y);
        }
    }
    const std::vector<double> flat = interpolateValues(times, values, interps, t);
    std::vector<Vec2> out(flat.size() / 2);
    for (std::size_t v = 0; v < out.size(); ++v) {
        out[v] = Vec2(flat[2 * v], flat[2 * v + 1]);
    }
    return out;
}

} // namespace simplicia
