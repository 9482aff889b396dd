#pragma once
// The model of ARCHITECTURE.md §2; its file form is project-format.md (version 1) and docs/project-format.md.
#include "core/point_keys.h"
#include "core/simplex.h"
#include "core/weight_kernel.h"

#include <glm/vec4.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace simplicia {

/// Longest clip a project may describe, in frames (just under 2 hours at 30 fps).
inline constexpr std::int64_t kMaxFrames = 216000;

// Limits of a project's values beyond the sizes of image.h, checked by the loader and by the editor's commands
// (docs/project-format.md lists them).
inline constexpr double kMaxCoordinate = 1e9;   ///< |x|, |y| of any coordinate and translate, px; scale, |rotate|
inline constexpr double kMaxBlendWeight = 1e9;  ///< a blend weight: keeps the sum of a key's weights finite
inline constexpr double kMinGridSpacing = 0.25; ///< px
inline constexpr int kMaxSpin = 1000000;        ///< whole turns of a rigid key, either way

/// A similarity with its rotation precomputed: p -> (c p.x - s p.y, s p.x + c p.y) + t, c = scale cos, s = scale sin.
struct Similarity {
    double c = 1.0, s = 0.0;
    Vec2 t{0.0};

    Vec2 apply(Vec2 p) const { return Vec2(c * p.x - s * p.y + t.x, s * p.x + c * p.y + t.y); }
    /// The inverse map (scale must not be 0).
    Similarity inverse() const
    {
        const double d = c * c + s * s;
        const double ic = c / d, is = -s / d;
        return Similarity{ic, is, -Vec2(ic * t.x - is * t.y, is * t.x + ic * t.y)};
    }
};

/// canvas point = R(rotate) * scale * image point + translate; rotate in degrees, clockwise on screen (y down).
struct Placement {
    double scale = 1.0;
    double rotate = 0.0;
    Vec2 translate{0.0};

    Vec2 apply(Vec2 p) const { return forward().apply(p); }
    Vec2 applyInverse(Vec2 p) const { return inverse().apply(p); }
    Similarity forward() const; ///< image -> canvas, for loops over many points
    Similarity inverse() const; ///< canvas -> image
    bool isIdentity() const { return scale == 1.0 && rotate == 0.0 && translate == Vec2(0.0); }
    bool operator==(const Placement&) const = default;
};

/// What a video image's footage is, as the file was when the project was made: its rate, frame count and displayed
/// size (rotation applied). Kept in the project so that the model knows its frames without decoding; the footage
/// is checked against it when it is opened. Frame k of the clip is shown from t = k / fps.
struct VideoClip {
    double fps = 0.0;
    std::int64_t frames = 0;
    int width = 0;
    int height = 0;
    /// Frames [first, last] where a tracked face was lost (written by `simplicia landmarks`; informative).
    std::vector<std::pair<std::int64_t, std::int64_t>> lost;

    /// The frame shown at project time t: floor(t * fps) (to within 1e-6 frames), clamped to the clip.
    std::int64_t frameAt(double t) const;
    bool operator==(const VideoClip&) const = default;
};

struct ProjectImage {
    std::string id;
    std::string path; ///< as written in the file (relative to the project's folder, or absolute)
    std::optional<Placement> placement;
    std::vector<Vec2> landmarks;    ///< image pixels, iBUG 68 order; empty when none
    std::optional<VideoClip> video; ///< set: the image is footage, and its picture at t is the clip's frame at t
    /// The landmarks keyed over time (footage tracked by `simplicia landmarks`), image pixels, linear between keys;
    /// `landmarks` holds the first key's.
    PointKeys landmarkKeys;

    bool operator==(const ProjectImage&) const = default;
};

enum class Interp { Linear, Smooth, Ease, Hold };
enum class Motion { Vertex, Rigid };

/// One key of a feature's target track: canvas `points`, or `from` an image's source geometry.
struct GeometryKey {
    double t = 0.0;
    std::vector<Vec2> points;
    std::string from; ///< image id; empty when `points` is used
    Interp interp = Interp::Linear;
    Motion motion = Motion::Vertex;
    int spin = 0;

    bool operator==(const GeometryKey&) const = default;
};

struct Feature {
    std::string id;
    SimplexKind kind = SimplexKind::Point;
    std::string group;
    std::vector<int> landmarkIds;
    /// image id -> vertices, in file order. For a source keyed over time, the vertices of its first key.
    std::vector<std::pair<std::string, std::vector<Vec2>>> source;
    /// image id -> keys (strictly increasing t), for the sources keyed over time; at most one entry per image, each
    /// with an entry in `source` holding its first key's points.
    /// Image pixels, linear between keys.
    std::vector<std::pair<std::string, PointKeys>> sourceKeys;
    std::vector<GeometryKey> target; ///< empty (and plainTarget empty): an anchor
    /// The target track held flat for rendering: set by compactTargets (track.h) in place of `target` when every key
    /// is plain (canvas points, linear, vertex motion, no spin), as `exaggerate` writes footage. Never in a file
    /// and never in the editor's model. plainTurns[k] is the turn of the track from key 0 to key k (targetTurn).
    PointKeys plainTarget;
    std::vector<double> plainTurns;
    std::optional<WeightKernel> weight;

    /// The source on the image (the first key's for a keyed one); nullptr if none.
    const std::vector<Vec2>* sourceOn(const std::string& imageId) const;
    /// The keys of the source on the image; nullptr when that source is not keyed (or absent).
    const PointKeys* sourceKeysOn(const std::string& imageId) const;
    /// The source on the image at time t: linear between keys, held before the first and after the last; a source
    /// that is not keyed at every t. Empty if none.
    std::vector<Vec2> sourceAt(const std::string& imageId, double t) const;
    /// Sets the keys of the source on `imageId` (non-empty), and its `source` entry to the first key's points.
    void setSourceKeys(const std::string& imageId, PointKeys keys);
    bool operator==(const Feature&) const = default;
};

struct BlendKey {
    double t = 0.0;
    std::vector<std::pair<std::string, double>> weights;
    Interp interp = Interp::Linear;

    bool operator==(const BlendKey&) const = default;
};

/// forward: the blended field moves the grid (the paper's); inverse: FBIM per pixel; flow: the grid is moved by
/// the flow of the blended velocities (log-Euclidean polyaffine, fold-free; core/flow.h).
enum class Mapping { Forward, Inverse, Flow };
enum class Border { Clamp, Transparent };

struct Defaults {
    WeightKernel weight = defaultProjectKernel();
    Mapping mapping = Mapping::Forward;
    double gridSpacing = 4.0;
    Border border = Border::Clamp;

    bool operator==(const Defaults&) const = default;
};

struct Canvas {
    int width = 0;
    int height = 0;
    glm::dvec4 background{0.0, 0.0, 0.0, 1.0};

    bool operator==(const Canvas&) const = default;
};

struct Project {
    std::optional<Canvas> canvas; ///< absent: the first image's size, opaque black
    double fps = 30.0;
    double duration = 0.0;
    std::vector<ProjectImage> images;
    Defaults defaults;
    std::vector<Feature> features;
    std::vector<BlendKey> blend; ///< empty: only the first image is drawn

    /// Folder that relative image paths are resolved against (the project file's folder). Not saved.
    std::filesystem::path baseDir;

    const ProjectImage* image(const std::string& id) const;
    int imageIndex(const std::string& id) const;
    std::filesystem::path resolvedImagePath(const ProjectImage& img) const;

    /// N = round(duration * fps) + 1 and t_k = min(k / fps, duration) (project-format.md, "Frames").
    std::int64_t frameCount() const;
    double frameTime(std::int64_t k) const;

    bool operator==(const Project& o) const
    {
        return canvas == o.canvas && fps == o.fps && duration == o.duration && images == o.images &&
               defaults == o.defaults && features == o.features && blend == o.blend;
    }
};

/// `base` when `taken(base)` is false, else the first of base-2, base-3, ... that is not taken.
std::string uniqueId(const std::string& base, const std::function<bool(const std::string&)>& taken);
/// An id no feature of `project` has: uniqueId of `base` ("feature" when empty).
std::string uniqueFeatureId(const Project& project, const std::string& base);

std::string_view interpName(Interp i);
std::string_view motionName(Motion m);
std::string_view mappingName(Mapping m);
std::string_view borderName(Border b);

} // namespace simplicia
