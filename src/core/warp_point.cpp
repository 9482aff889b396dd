#include "core/warp_point.h"

#include "core/frame.h"
#include "core/translation_field.h"

namespace simplicia {

std::vector<Vec2> warpPoints(const Project& project, std::size_t imageIndex, double t, std::span<const Vec2> points)
{
    std::vector<Vec2> out(points.begin(), points.end());
    if (imageIndex >= project.images.size()) {
        return out;
    }
    const TranslationField field(imagePairs(project, imageIndex, t));
    for (Vec2& p : out) {
        p = field(p);
    }
    return out;
}

} // namespace simplicia
