#include "core/warp_point.h"

#include "core/flow.h"
#include "core/frame.h"
#include "core/translation_field.h"

namespace simplicia {

std::vector<Vec2> warpPoints(const Project& project, std::size_t imageIndex, double t, std::span<const Vec2> points)
{
    std::vector<Vec2> out(points.begin(), points.end());
    if (imageIndex >= project.images.size()) {
        return out;
    }
    const std::vector<SimplexPair> pairs = imagePairs(project, imageIndex, t);
    if (project.defaults.mapping == Mapping::Flow) {
        // The flow at these points alone: RK4 along the velocity (what the lattice's squaring approximates).
        const VelocityField velocity(pairs);
        for (Vec2& p : out) {
            p = integrateFlowRk4(velocity, p, 64);
        }
        return out;
    }
    const TranslationField field(pairs);
    for (Vec2& p : out) {
        p = field(p);
    }
    return out;
}

} // namespace simplicia
