// Face features from landmarks, alignment and exaggeration (docs/faces.md).
#include "faces/face_features.h"

#include "core/footage.h"
#include "core/track.h"
#include "faces/landmarks.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <span>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace simplicia::faces {

namespace {

/// One face feature: its id, kind, group and the landmark id of each vertex. "left" and "right" are as seen in
/// the image (the subject's right eye is the image-left one, iBUG 36-41).
struct FeatureSpec {
    const char* id;
    SimplexKind kind;
    const char* group;
    std::array<int, 3> ids;
};

constexpr FeatureSpec kFaceFeatures[] = {
    // Brows: two lines each, outer to the arch and arch to the inner end.
    {"left-brow-outer", SimplexKind::Line, "brows", {17, 19, 0}},
    {"left-brow-inner", SimplexKind::Line, "brows", {19, 21, 0}},
    {"right-brow-inner", SimplexKind::Line, "brows", {22, 24, 0}},
    {"right-brow-outer", SimplexKind::Line, "brows", {24, 26, 0}},
    // Eyes: the line through the corners, a point at the centre (the pupil).
    {"left-eye", SimplexKind::Line, "eyes", {36, 39, 0}},
    {"right-eye", SimplexKind::Line, "eyes", {42, 45, 0}},
    {"left-pupil", SimplexKind::Point, "eyes", {kDerivedLeftEye, 0, 0}},
    {"right-pupil", SimplexKind::Point, "eyes", {kDerivedRightEye, 0, 0}},
    // Nose: the bridge, the tip, the width at the nostrils.
    {"nose-bridge", SimplexKind::Line, "nose", {27, 29, 0}},
    {"nose-tip", SimplexKind::Point, "nose", {30, 0, 0}},
    {"nostrils", SimplexKind::Line, "nose", {31, 35, 0}},
    // Mouth: the corners, the top of the upper lip, the bottom of the lower lip.
    {"mouth-corners", SimplexKind::Line, "mouth", {48, 54, 0}},
    {"upper-lip", SimplexKind::Line, "mouth", {50, 52, 0}},
    {"lower-lip", SimplexKind::Line, "mouth", {58, 56, 0}},
    // Jaw: four segments along the jaw line; the chin: a triangle from the lower lip to the chin's sides (a tall
    // one: a thin triangle along the jaw flips under strong exaggeration, and its affine map carries the flip far
    // into the neck) and a point at the bottom.
    {"jaw-left-upper", SimplexKind::Line, "jaw", {0, 3, 0}},
    {"jaw-left-lower", SimplexKind::Line, "jaw", {3, 6, 0}},
    {"jaw-right-lower", SimplexKind::Line, "jaw", {10, 13, 0}},
    {"jaw-right-upper", SimplexKind::Line, "jaw", {13, 16, 0}},
    {"chin", SimplexKind::Triangle, "jaw", {57, 7, 9}},
    {"chin-tip", SimplexKind::Point, "jaw", {8, 0, 0}},
    // Cheeks: jaw, nostril and mouth corner, where shear matters.
    {"left-cheek", SimplexKind::Triangle, "cheeks", {1, 31, 48}},
    {"right-cheek", SimplexKind::Triangle, "cheeks", {15, 35, 54}},
    // Forehead: the outer brow ends and a point above the nose bridge.
    {"forehead", SimplexKind::Triangle, "forehead", {17, 26, kDerivedForehead}},
};

Vec2 meanOf(const std::vector<Vec2>& p, int first, int last)
{
    Vec2 s(0.0);
    for (int i = first; i <= last; ++i) {
        s += p[static_cast<std::size_t>(i)];
    }
    return s / static_cast<double>(last - first + 1);
}

std::string formatNumber(double v)
{
    std::ostringstream os;
    os << v;
    return os.str();
}

} // namespace

Vec2 landmarkPoint(const std::vector<Vec2>& landmarks, int id)
{
    switch (id) {
    case kDerivedLeftEye:
        return meanOf(landmarks, 36, 41);
    case kDerivedRightEye:
        return meanOf(landmarks, 42, 47);
    case kDerivedForehead:
        return 1.5 * landmarks[27] - 0.5 * landmarks[8];
    default:
        return landmarks[static_cast<std::size_t>(id)];
    }
}

Similarity fitSimilarity(const std::vector<Vec2>& from, const std::vector<Vec2>& to)
{
    const std::size_t n = std::min(from.size(), to.size());
    Vec2 mf(0.0);
    Vec2 mt(0.0);
    for (std::size_t i = 0; i < n; ++i) {
        mf += from[i];
        mt += to[i];
    }
    mf /= static_cast<double>(n);
    mt /= static_cast<double>(n);
    // In complex numbers: a = sum conj(z - mz) (w - mw) / sum |z - mz|^2, then w = a (z - mz) + mw.
    double re = 0.0;
    double im = 0.0;
    double norm = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2 z = from[i] - mf;
        const Vec2 w = to[i] - mt;
        re += z.x * w.x + z.y * w.y;
        im += z.x * w.y - z.y * w.x;
        norm += z.x * z.x + z.y * z.y;
    }
    Similarity s;
    if (norm <= 0.0) {
        s.t = mt - mf;
        return s;
    }
    s.c = re / norm;
    s.s = im / norm;
    s.t = mt - Vec2(s.c * mf.x - s.s * mf.y, s.s * mf.x + s.c * mf.y);
    return s;
}

Placement toPlacement(const Similarity& s)
{
    Placement p;
    p.scale = std::hypot(s.c, s.s);
    p.rotate = std::atan2(s.s, s.c) * 180.0 / std::numbers::pi;
    p.translate = s.t;
    return p;
}

std::vector<Vec2> alignMean(const std::vector<Vec2>& mean, const std::vector<Vec2>& landmarks)
{
    const Similarity s = fitSimilarity(mean, landmarks);
    std::vector<Vec2> out;
    out.reserve(mean.size());
    for (const Vec2& p : mean) {
        out.push_back(s.apply(p));
    }
    return out;
}

double faceWidth(const std::vector<Vec2>& landmarks)
{
    double lo = landmarks.empty() ? 0.0 : landmarks[0].x;
    double hi = lo;
    for (const Vec2& p : landmarks) {
        lo = std::min(lo, p.x);
        hi = std::max(hi, p.x);
    }
    return hi - lo;
}

WeightKernel faceKernel(double faceWidthPx)
{
    WeightKernel k = defaultKernel(KernelKind::Exp);
    k.mu = std::max(2.0, std::round(0.15 * faceWidthPx * 10.0) / 10.0);
    return k;
}

std::vector<Feature> buildFaceFeatures(const std::vector<std::string>& imageIds,
                                       const std::vector<std::vector<Vec2>>& landmarks)
{
    std::vector<Feature> out;
    for (const FeatureSpec& spec : kFaceFeatures) {
        Feature f;
        f.id = spec.id;
        f.kind = spec.kind;
        f.group = spec.group;
        const int n = vertexCount(spec.kind);
        f.landmarkIds.assign(spec.ids.begin(), spec.ids.begin() + n);
        for (std::size_t i = 0; i < imageIds.size(); ++i) {
            std::vector<Vec2> v;
            for (int id : f.landmarkIds) {
                v.push_back(landmarkPoint(landmarks[i], id));
            }
            f.source.emplace_back(imageIds[i], std::move(v));
        }
        out.push_back(std::move(f));
    }
    return out;
}

std::vector<Feature> buildBorderAnchors(const Project& project, int canvasWidth, int canvasHeight)
{
    const double w = canvasWidth;
    const double h = canvasHeight;
    const double ix = 0.02 * w;
    const double iy = 0.02 * h;
    const std::array<std::pair<const char*, std::array<Vec2, 2>>, 4> lines = {{
        {"anchor-top", {Vec2(ix, iy), Vec2(w - ix, iy)}},
        {"anchor-right", {Vec2(w - ix, iy), Vec2(w - ix, h - iy)}},
        {"anchor-bottom", {Vec2(w - ix, h - iy), Vec2(ix, h - iy)}},
        {"anchor-left", {Vec2(ix, h - iy), Vec2(ix, iy)}},
    }};
    std::vector<Feature> out;
    for (const auto& [id, ends] : lines) {
        Feature f;
        f.id = id;
        f.kind = SimplexKind::Line;
        f.group = "anchors";
        for (const ProjectImage& img : project.images) {
            const Similarity inv = img.placement.value_or(Placement{}).inverse();
            f.source.emplace_back(img.id, std::vector<Vec2>{inv.apply(ends[0]), inv.apply(ends[1])});
        }
        out.push_back(std::move(f));
    }
    return out;
}

Project landmarkProject(const std::string& imagePath, const std::string& imageId, int width, int height,
                        const std::vector<Vec2>& landmarks)
{
    Project p;
    p.fps = 30.0;
    p.duration = 0.0;
    ProjectImage img;
    img.id = imageId;
    img.path = imagePath;
    img.landmarks = landmarks;
    p.images.push_back(img);
    p.defaults.weight = faceKernel(faceWidth(landmarks));
    p.defaults.mapping = Mapping::Flow; // fold-free at any exaggeration
    p.defaults.gridSpacing = 4.0;
    p.features = buildFaceFeatures({imageId}, {landmarks});
    for (Feature& f : p.features) {
        GeometryKey k;
        k.t = 0.0;
        k.from = imageId;
        f.target.push_back(k);
    }
    for (Feature& a : buildBorderAnchors(p, width, height)) {
        p.features.push_back(std::move(a));
    }
    return p;
}

Project footageProject(const std::string& videoPath, const std::string& imageId, const VideoClip& clip,
                       const std::vector<std::vector<Vec2>>& frames)
{
    Project p;
    ProjectImage img;
    img.id = imageId;
    img.path = videoPath;
    p.images.push_back(std::move(img));
    makeFootage(p, 0, clip);
    if (auto ok = addTrackedFace(p, imageId, frames, clip.lost, clip.width, clip.height); !ok) {
        throw std::invalid_argument("footageProject: " + ok.error().message);
    }
    return p;
}

Project morphProject(const std::vector<std::string>& imagePaths, const std::vector<std::string>& imageIds,
                     int canvasWidth, int canvasHeight, const std::vector<std::vector<Vec2>>& landmarks,
                     double duration, double fps)
{
    Project p;
    p.fps = fps;
    p.duration = duration;
    p.canvas = Canvas{canvasWidth, canvasHeight, glm::dvec4(0.0, 0.0, 0.0, 1.0)};
    const std::size_t n = imagePaths.size();
    for (std::size_t i = 0; i < n; ++i) {
        ProjectImage img;
        img.id = imageIds[i];
        img.path = imagePaths[i];
        img.landmarks = landmarks[i];
        if (i > 0) {
            img.placement = toPlacement(fitSimilarity(landmarks[i], landmarks[0]));
        }
        p.images.push_back(img);
    }
    p.defaults.weight = faceKernel(faceWidth(landmarks[0]));
    p.defaults.mapping = Mapping::Flow;
    p.features = buildFaceFeatures(imageIds, landmarks);
    const auto keyTime = [&](std::size_t i) {
        return n > 1 ? duration * static_cast<double>(i) / static_cast<double>(n - 1) : 0.0;
    };
    for (Feature& f : p.features) {
        for (std::size_t i = 0; i < n; ++i) {
            GeometryKey k;
            k.t = keyTime(i);
            k.from = imageIds[i];
            k.interp = Interp::Ease;
            f.target.push_back(k);
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        BlendKey b;
        b.t = keyTime(i);
        b.interp = Interp::Ease;
        for (std::size_t j = 0; j < n; ++j) {
            b.weights.emplace_back(imageIds[j], i == j ? 1.0 : 0.0);
        }
        p.blend.push_back(b);
    }
    for (Feature& a : buildBorderAnchors(p, canvasWidth, canvasHeight)) {
        p.features.push_back(std::move(a));
    }
    return p;
}

namespace {

double groupFactor(const Feature& f, const ExaggerateOptions& options)
{
    auto it = options.regions.find(f.group);
    return it != options.regions.end() ? it->second : options.factor;
}

// The footage form of `exaggerate` (face_features.h): a target key per landmark key.
void exaggerateClip(Project& project, const ProjectImage& image, const std::vector<Vec2>& mean,
                    const ExaggerateOptions& options)
{
    const PointKeys& keys = image.landmarkKeys;
    const std::size_t n = keys.size();
    const std::vector<Vec2> reference = keys.pointsCopy(0);
    // The head's pose comes from the points that expressions move least: brows, nose and eyes (17-47). The jaw and
    // the mouth (0-16, 48-67) open and close with speech, and fitted with them the pose would take up part of it.
    const auto stable = [](std::span<const Vec2> l) { return std::vector<Vec2>(l.begin() + 17, l.begin() + 48); };
    const std::vector<Vec2> referenceStable = stable(reference);
    // Each frame carried onto the first by that similarity, and the clip-average face A.
    std::vector<Similarity> toReference(n);
    std::vector<std::vector<Vec2>> aligned(n);
    std::vector<Vec2> average(reference.size(), Vec2(0.0));
    for (std::size_t f = 0; f < n; ++f) {
        toReference[f] = fitSimilarity(stable(keys.points(f)), referenceStable);
        for (std::size_t i = 0; i < reference.size(); ++i) {
            aligned[f].push_back(toReference[f].apply(keys.points(f)[i]));
            average[i] += aligned[f][i] / static_cast<double>(n);
        }
    }
    const std::vector<Vec2> meanOnAverage = alignMean(mean, average);
    std::vector<Similarity> fromReference(n);
    for (std::size_t f = 0; f < n; ++f) {
        fromReference[f] = toReference[f].inverse();
    }
    const Similarity toCanvas = image.placement.value_or(Placement{}).forward();
    for (Feature& feature : project.features) {
        if (feature.landmarkIds.empty() || options.keepGroups.count(feature.group) > 0 ||
            feature.sourceOn(image.id) == nullptr) {
            continue;
        }
        const double k = groupFactor(feature, options);
        feature.target.clear();
        feature.target.reserve(n);
        for (std::size_t f = 0; f < n; ++f) {
            // M + K (A - M) + E (a_f - A) per landmark id (landmarkPoint is affine in the 68 points).
            const Similarity& back = fromReference[f];
            GeometryKey key;
            key.t = keys.time(f);
            key.points.reserve(feature.landmarkIds.size());
            for (int id : feature.landmarkIds) {
                const Vec2 m = landmarkPoint(meanOnAverage, id);
                const Vec2 a = landmarkPoint(average, id);
                const Vec2 own = landmarkPoint(aligned[f], id);
                key.points.push_back(toCanvas.apply(back.apply(m + k * (a - m) + options.expression * (own - a))));
            }
            feature.target.push_back(std::move(key));
        }
    }
}

} // namespace

Expected<void> exaggerate(Project& project, const std::vector<Vec2>& mean, const ExaggerateOptions& options)
{
    const ProjectImage* image = nullptr;
    for (const ProjectImage& img : project.images) {
        if (options.imageId.empty() ? !img.landmarks.empty() : img.id == options.imageId) {
            image = &img;
            break;
        }
    }
    if (image == nullptr) {
        return fail(options.imageId.empty() ? std::string("no image of the project has landmarks (make the project "
                                                          "with `simplicia landmarks`)")
                                            : "no image '" + options.imageId + "' in the project");
    }
    if (image->landmarks.size() != static_cast<std::size_t>(kLandmarkCount)) {
        return fail("image '" + image->id + "' has " + std::to_string(image->landmarks.size()) +
                    " landmarks, expected 68");
    }
    if (mean.size() != static_cast<std::size_t>(kLandmarkCount)) {
        return fail("the mean face has " + std::to_string(mean.size()) + " points, expected 68");
    }
    for (const auto& [group, k] : options.regions) {
        const bool found = std::any_of(project.features.begin(), project.features.end(),
                                       [&](const Feature& f) { return f.group == group; });
        if (!found) {
            return fail("--region " + group + "=" + formatNumber(k) + ": no feature of the project is in group '" +
                        group + "'");
        }
    }
    if (options.at && (!std::isfinite(*options.at) || *options.at < 0.0)) {
        return fail("--at must be a time >= 0");
    }
    if (!image->landmarkKeys.empty()) {
        if (options.at) {
            return fail("--at is for stills: on footage every frame gets its own key");
        }
        exaggerateClip(project, *image, mean, options);
        return {};
    }
    if (options.expression != 1.0) {
        return fail("--expression is for footage (a still has one expression: use --factor or --region)");
    }
    const std::vector<Vec2> aligned = alignMean(mean, image->landmarks);
    const Similarity toCanvas = image->placement.value_or(Placement{}).forward();
    const std::string imageId = image->id;
    for (Feature& f : project.features) {
        if (f.landmarkIds.empty() || options.keepGroups.count(f.group) > 0) {
            continue;
        }
        const std::vector<Vec2>* src = f.sourceOn(imageId);
        if (src == nullptr) {
            continue;
        }
        double k = options.factor;
        if (auto it = options.regions.find(f.group); it != options.regions.end()) {
            k = it->second;
        }
        std::vector<Vec2> points;
        for (std::size_t v = 0; v < src->size(); ++v) {
            const int id = f.landmarkIds[v];
            Vec2 p = (*src)[v];
            if (id >= 0 && id < kLandmarkIdCount) {
                const Vec2 m = landmarkPoint(aligned, id);
                p = m + k * (p - m);
            }
            points.push_back(toCanvas.apply(p));
        }
        GeometryKey key;
        key.points = std::move(points);
        if (!options.at) {
            key.t = 0.0;
            f.target.assign(1, key);
            continue;
        }
        key.t = *options.at;
        key.interp = options.interp;
        if (f.target.empty() || f.target.front().t > key.t) {
            // Keep the face itself before the new key when the track had nothing earlier.
            GeometryKey start;
            start.t = 0.0;
            start.from = imageId;
            if (key.t > 0.0) {
                f.target.insert(f.target.begin(), start);
            }
        }
        auto it =
            std::find_if(f.target.begin(), f.target.end(), [&](const GeometryKey& g) { return g.t >= key.t - 1e-9; });
        if (it != f.target.end() && std::abs(it->t - key.t) <= 1e-9) {
            key.t = it->t;
            key.motion = it->motion;
            key.spin = it->spin;
            *it = key;
        } else {
            f.target.insert(it, key);
        }
    }
    if (options.at && *options.at > project.duration) {
        project.duration = *options.at;
    }
    return {};
}

namespace {

/// addFaceFeatures with the kernel's face width given (in the first image's pixels; < 0: its landmarks' width).
Expected<void> addFaceFeaturesSized(Project& project, const std::vector<std::string>& imageIds,
                                    const std::vector<std::vector<Vec2>>& landmarks, int canvasWidth, int canvasHeight,
                                    double faceWidthPx)
{
    if (imageIds.empty() || imageIds.size() != landmarks.size()) {
        return fail("no face to add");
    }
    std::vector<ProjectImage*> images;
    for (std::size_t i = 0; i < imageIds.size(); ++i) {
        auto it = std::find_if(project.images.begin(), project.images.end(),
                               [&](const ProjectImage& img) { return img.id == imageIds[i]; });
        if (it == project.images.end()) {
            return fail("no image '" + imageIds[i] + "' in the project");
        }
        if (landmarks[i].size() != static_cast<std::size_t>(kLandmarkCount)) {
            return fail("image '" + imageIds[i] + "': " + std::to_string(landmarks[i].size()) +
                        " landmarks, expected 68");
        }
        images.push_back(&*it);
    }
    if (canvasWidth <= 0 || canvasHeight <= 0) {
        return fail("the canvas has no size");
    }
    // Place later faces on the first one as the canvas shows it.
    const Similarity firstToCanvas = images[0]->placement.value_or(Placement{}).forward();
    std::vector<Vec2> firstOnCanvas;
    for (const Vec2& p : landmarks[0]) {
        firstOnCanvas.push_back(firstToCanvas.apply(p));
    }
    for (std::size_t i = 0; i < images.size(); ++i) {
        images[i]->landmarks = landmarks[i];
        if (i > 0 && !images[i]->placement) {
            images[i]->placement = toPlacement(fitSimilarity(landmarks[i], firstOnCanvas));
        }
    }
    std::erase_if(project.features, [](const Feature& f) { return !f.landmarkIds.empty(); });
    const bool alone = project.features.empty();
    const bool haveAnchors = std::any_of(project.features.begin(), project.features.end(),
                                         [](const Feature& f) { return f.group == "anchors"; });
    const double width = faceWidthPx >= 0.0 ? faceWidthPx : faceWidth(landmarks[0]);
    const WeightKernel kernel = faceKernel(width * std::hypot(firstToCanvas.c, firstToCanvas.s));
    if (alone) {
        project.defaults.weight = kernel;
        project.defaults.mapping = Mapping::Flow;
    }
    const std::size_t n = imageIds.size();
    const bool keyed = n > 1;
    if (keyed && !(project.duration > 0.0)) {
        project.duration = 3.0 * static_cast<double>(n - 1); // a morph needs time: 3 s per face-to-face step
    }
    if (keyed && project.blend.empty()) {
        // The dissolve follows the warp: all of image i at its key, eased, as `morphProject` does.
        for (std::size_t i = 0; i < n; ++i) {
            BlendKey b;
            b.t = project.duration * static_cast<double>(i) / static_cast<double>(n - 1);
            b.interp = Interp::Ease;
            for (std::size_t j = 0; j < n; ++j) {
                b.weights.emplace_back(imageIds[j], i == j ? 1.0 : 0.0);
            }
            project.blend.push_back(b);
        }
    }
    for (Feature& f : buildFaceFeatures(imageIds, landmarks)) {
        f.id = uniqueFeatureId(project, f.id);
        if (!alone) {
            f.weight = kernel;
        }
        for (std::size_t i = 0; i < (keyed ? n : 1); ++i) {
            GeometryKey k;
            k.t = keyed ? project.duration * static_cast<double>(i) / static_cast<double>(n - 1) : 0.0;
            k.from = imageIds[i];
            k.interp = keyed ? Interp::Ease : Interp::Linear;
            f.target.push_back(k);
        }
        project.features.push_back(std::move(f));
    }
    if (!haveAnchors) {
        for (Feature& a : buildBorderAnchors(project, canvasWidth, canvasHeight)) {
            a.id = uniqueFeatureId(project, a.id);
            project.features.push_back(std::move(a));
        }
    }
    return {};
}

} // namespace

Expected<void> addFaceFeatures(Project& project, const std::vector<std::string>& imageIds,
                               const std::vector<std::vector<Vec2>>& landmarks, int canvasWidth, int canvasHeight)
{
    return addFaceFeaturesSized(project, imageIds, landmarks, canvasWidth, canvasHeight, -1.0);
}

Expected<void> addTrackedFace(Project& project, const std::string& imageId,
                              const std::vector<std::vector<Vec2>>& frames,
                              const std::vector<std::pair<std::int64_t, std::int64_t>>& lost, int canvasWidth,
                              int canvasHeight)
{
    const int index = project.imageIndex(imageId);
    if (index < 0) {
        return fail("no image '" + imageId + "' in the project");
    }
    ProjectImage* img = &project.images[static_cast<std::size_t>(index)];
    if (!img->video || img->video->frames != static_cast<std::int64_t>(frames.size()) || frames.empty()) {
        return fail("image '" + imageId + "' is not footage of " + std::to_string(frames.size()) + " frames");
    }
    const VideoClip clip = *img->video;
    std::vector<double> widths;
    for (const std::vector<Vec2>& l : frames) {
        if (l.size() != static_cast<std::size_t>(kLandmarkCount)) {
            return fail("image '" + imageId + "': a frame with " + std::to_string(l.size()) +
                        " landmarks, expected 68");
        }
        widths.push_back(faceWidth(l));
    }
    std::nth_element(widths.begin(), widths.begin() + static_cast<std::ptrdiff_t>(widths.size() / 2), widths.end());
    if (auto ok = addFaceFeaturesSized(project, {imageId}, {frames.front()}, canvasWidth, canvasHeight,
                                       widths[widths.size() / 2]);
        !ok) {
        return ok;
    }
    // `img` still points at the image: adding features leaves the image list as it is.
    img->video->lost = lost;
    img->landmarkKeys.clear();
    img->landmarkKeys.reserve(frames.size(), frames.front().size());
    for (std::size_t k = 0; k < frames.size(); ++k) {
        img->landmarkKeys.push(static_cast<double>(k) / clip.fps, frames[k]);
    }
    for (Feature& f : project.features) {
        if (f.landmarkIds.empty() || f.sourceOn(imageId) == nullptr) {
            continue;
        }
        PointKeys keys;
        keys.reserve(frames.size(), f.landmarkIds.size());
        std::vector<Vec2> points(f.landmarkIds.size());
        for (std::size_t k = 0; k < frames.size(); ++k) {
            for (std::size_t i = 0; i < points.size(); ++i) {
                points[i] = landmarkPoint(frames[k], f.landmarkIds[i]);
            }
            keys.push(static_cast<double>(k) / clip.fps, points);
        }
        f.setSourceKeys(imageId, std::move(keys));
    }
    return {};
}

std::map<std::string, double> estimateFactors(const Project& project, const std::vector<Vec2>& mean,
                                              const std::string& imageId, double t)
{
    std::map<std::string, double> out;
    auto it = std::find_if(project.images.begin(), project.images.end(),
                           [&](const ProjectImage& img) { return img.id == imageId; });
    if (it == project.images.end() || it->landmarks.size() != static_cast<std::size_t>(kLandmarkCount) ||
        mean.size() != static_cast<std::size_t>(kLandmarkCount)) {
        return out;
    }
    const std::vector<Vec2> aligned = alignMean(mean, it->landmarks);
    const Similarity toCanvas = it->placement.value_or(Placement{}).forward();
    std::map<std::string, std::pair<double, double>> sums; // group -> (sum d.(t - m), sum |d|^2), d = s - m
    for (const Feature& f : project.features) {
        const std::vector<Vec2>* src = f.sourceOn(imageId);
        if (f.landmarkIds.empty() || src == nullptr || f.target.empty()) {
            continue;
        }
        const std::vector<Vec2> target = evaluateTarget(project, f, t);
        for (std::size_t v = 0; v < src->size() && v < target.size() && v < f.landmarkIds.size(); ++v) {
            const int id = f.landmarkIds[v];
            if (id < 0 || id >= kLandmarkIdCount) {
                continue;
            }
            const Vec2 m = toCanvas.apply(landmarkPoint(aligned, id));
            const Vec2 d = toCanvas.apply((*src)[v]) - m;
            const Vec2 e = target[v] - m;
            for (const std::string& g : {f.group, std::string()}) {
                sums[g].first += glm::dot(d, e);
                sums[g].second += glm::dot(d, d);
            }
        }
    }
    for (const auto& [group, s] : sums) {
        if (s.second > 1e-9) {
            out[group] = s.first / s.second;
        }
    }
    return out;
}

Expected<ExaggerateOptions> exaggerateFactors(std::optional<double> factor, const std::string& regions)
{
    ExaggerateOptions options;
    options.factor = factor.value_or(1.0);
    if (!std::isfinite(options.factor)) {
        return fail("--factor must be a finite number");
    }
    if (!regions.empty()) {
        auto parsed = parseRegions(regions);
        if (!parsed) {
            return fail(parsed.error().message);
        }
        options.regions = std::move(*parsed);
    }
    return options;
}

Expected<std::map<std::string, double>> parseRegions(const std::string& text)
{
    std::map<std::string, double> out;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t comma = text.find(',', start);
        const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        const std::size_t eq = item.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 >= item.size()) {
            return fail("--region '" + item + "': expected GROUP=FACTOR, e.g. eyes=2,nose=1.5");
        }
        const std::string value = item.substr(eq + 1);
        char* end = nullptr;
        const double k = std::strtod(value.c_str(), &end);
        if (end == value.c_str() || *end != '\0' || !std::isfinite(k)) {
            return fail("--region '" + item + "': '" + value + "' is not a number");
        }
        out[item.substr(0, eq)] = k;
        if (comma == std::string::npos) {
            break;
        }
        start = comma + 1;
    }
    return out;
}

} // namespace simplicia::faces
