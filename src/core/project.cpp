#include "core/project.h"

#include <algorithm>

#include <cmath>
#include <numbers>

namespace simplicia {

Similarity Placement::forward() const
{
    const double r = rotate * std::numbers::pi / 180.0;
    return Similarity{scale * std::cos(r), scale * std::sin(r), translate};
}

Similarity Placement::inverse() const
{
    // p = S R q + t  =>  q = R^-1 (p - t) / S
    const double r = rotate * std::numbers::pi / 180.0;
    const double c = std::cos(r) / scale;
    const double s = -std::sin(r) / scale;
    return Similarity{c, s, -Vec2(c * translate.x - s * translate.y, s * translate.x + c * translate.y)};
}

const std::vector<Vec2>* Feature::sourceOn(const std::string& imageId) const
{
    for (const auto& [name, verts] : source) {
        if (name == imageId) {
            return &verts;
        }
    }
    return nullptr;
}

const PointKeys* Feature::sourceKeysOn(const std::string& imageId) const
{
    for (const auto& [name, keys] : sourceKeys) {
        if (name == imageId) {
            return &keys;
        }
    }
    return nullptr;
}

std::vector<Vec2> Feature::sourceAt(const std::string& imageId, double t) const
{
    const PointKeys* keys = sourceKeysOn(imageId);
    if (keys == nullptr || keys->empty()) {
        const std::vector<Vec2>* s = sourceOn(imageId);
        return s != nullptr ? *s : std::vector<Vec2>{};
    }
    return keys->at(t);
}

void Feature::setSourceKeys(const std::string& imageId, PointKeys keys)
{
    std::vector<Vec2> first = keys.pointsCopy(0);
    auto keyed = std::find_if(sourceKeys.begin(), sourceKeys.end(), [&](const auto& e) { return e.first == imageId; });
    if (keyed != sourceKeys.end()) {
        keyed->second = std::move(keys);
    } else {
        sourceKeys.emplace_back(imageId, std::move(keys));
    }
    auto rest = std::find_if(source.begin(), source.end(), [&](const auto& e) { return e.first == imageId; });
    if (rest != source.end()) {
        rest->second = std::move(first);
    } else {
        source.emplace_back(imageId, std::move(first));
    }
}

std::int64_t VideoClip::frameAt(double t) const
{
    if (frames <= 1 || !(t > 0.0)) {
        return 0;
    }
    const double k = std::floor(t * fps + 1e-6);
    return k >= static_cast<double>(frames - 1) ? frames - 1 : static_cast<std::int64_t>(k);
}

const ProjectImage* Project::image(const std::string& id) const
{
    for (const auto& img : images) {
        if (img.id == id) {
            return &img;
        }
    }
    return nullptr;
}

int Project::imageIndex(const std::string& id) const
{
    for (std::size_t i = 0; i < images.size(); ++i) {
        if (images[i].id == id) {
            return static_cast<int>(i);
        }
    }
    return -1;
}

std::string uniqueId(const std::string& base, const std::function<bool(const std::string&)>& taken)
{
    if (!taken(base)) {
        return base;
    }
    for (int n = 2;; ++n) {
        std::string candidate = base + "-" + std::to_string(n);
        if (!taken(candidate)) {
            return candidate;
        }
    }
}

std::string uniqueFeatureId(const Project& project, const std::string& base)
{
    return uniqueId(base.empty() ? std::string("feature") : base, [&](const std::string& id) {
        return std::any_of(project.features.begin(), project.features.end(),
                           [&](const Feature& f) { return f.id == id; });
    });
}

std::filesystem::path Project::resolvedImagePath(const ProjectImage& img) const
{
    std::filesystem::path p(img.path);
    if (p.is_absolute() || baseDir.empty()) {
        return p;
    }
    return baseDir / p;
}

std::int64_t Project::frameCount() const
{
    return static_cast<std::int64_t>(std::llround(duration * fps)) + 1;
}

double Project::frameTime(std::int64_t k) const
{
    return std::min(static_cast<double>(k) / fps, duration);
}

std::string_view interpName(Interp i)
{
    switch (i) {
    case Interp::Linear:
        return "linear";
    case Interp::Smooth:
        return "smooth";
    case Interp::Ease:
        return "ease";
    case Interp::Hold:
        return "hold";
    }
    return "?";
}

std::string_view motionName(Motion m)
{
    return m == Motion::Rigid ? "rigid" : "vertex";
}

std::string_view mappingName(Mapping m)
{
    switch (m) {
    case Mapping::Inverse:
        return "inverse";
    case Mapping::Flow:
        return "flow";
    case Mapping::Forward:
        break;
    }
    return "forward";
}

std::string_view borderName(Border b)
{
    return b == Border::Transparent ? "transparent" : "clamp";
}

} // namespace simplicia
