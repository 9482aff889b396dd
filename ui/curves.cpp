// The timeline's curve view (curves.h).
#include "ui/curves.h"

#include "core/frame.h"
#include "core/track.h"

#include <algorithm>
#include <cmath>

namespace simplicia::ui {

TimelineCurves timelineCurves(const Project& project, const std::vector<std::string>& features, int samples)
{
    TimelineCurves c;
    samples = std::max(samples, 2);
    const double duration = std::max(project.duration, 0.0);
    std::vector<const Feature*> covered;
    for (const Feature& f : project.features) {
        const bool wanted = features.empty() || std::find(features.begin(), features.end(), f.id) != features.end();
        if (wanted && !f.target.empty()) {
            covered.push_back(&f);
            for (const GeometryKey& k : f.target) {
                c.warpKeys.push_back(k.t);
            }
        }
    }
    std::sort(c.warpKeys.begin(), c.warpKeys.end());
    c.warpKeys.erase(std::unique(c.warpKeys.begin(), c.warpKeys.end()), c.warpKeys.end());
    for (const BlendKey& k : project.blend) {
        c.blendKeys.push_back(k.t);
    }
    std::vector<std::vector<Vec2>> start;
    for (const Feature* f : covered) {
        start.push_back(evaluateTarget(project, *f, 0.0));
    }
    c.blend.assign(project.images.size(), {});
    for (int i = 0; i < samples; ++i) {
        const double t = duration * static_cast<double>(i) / static_cast<double>(samples - 1);
        c.times.push_back(t);
        double sum = 0.0;
        std::size_t count = 0;
        for (std::size_t j = 0; j < covered.size(); ++j) {
            const std::vector<Vec2> now = evaluateTarget(project, *covered[j], t);
            for (std::size_t v = 0; v < now.size() && v < start[j].size(); ++v) {
                const Vec2 d = now[v] - start[j][v];
                sum += d.x * d.x + d.y * d.y;
                ++count;
            }
        }
        c.warp.push_back(count > 0 ? std::sqrt(sum / static_cast<double>(count)) : 0.0);
        const std::vector<double> w = blendWeights(project, t);
        for (std::size_t k = 0; k < c.blend.size(); ++k) {
            c.blend[k].push_back(k < w.size() ? w[k] : 0.0);
        }
    }
    c.warpMaxPixels = c.warp.empty() ? 0.0 : *std::max_element(c.warp.begin(), c.warp.end());
    for (double& v : c.warp) {
        v = c.warpMaxPixels > 1e-9 ? v / c.warpMaxPixels : 0.0;
    }
    return c;
}

} // namespace simplicia::ui
