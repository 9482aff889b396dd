#pragma once
// Editable features built from 68 face landmarks, similarity alignment of landmark sets, and exaggeration from
// the mean face (docs/faces.md). No dlib here: this works on stored landmarks only.
#include "core/expected.h"
#include "core/project.h"

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace simplicia::faces {

/// Landmark ids at and above 68 name points derived from the 68 (docs/faces.md): 68 the image-left eye's centre
/// (mean of 36-41), 69 the image-right eye's centre (mean of 42-47), 70 the top of the forehead
/// (27 + 0.5 (27 - 8)). Each is an affine combination of landmarks, so it moves with them under exaggeration.
inline constexpr int kDerivedLeftEye = 68;
inline constexpr int kDerivedRightEye = 69;
inline constexpr int kDerivedForehead = 70;
inline constexpr int kLandmarkIdCount = 71;

/// The point a landmark id stands for, on a set of 68 landmarks.
Vec2 landmarkPoint(const std::vector<Vec2>& landmarks, int id);

/// The least-squares similarity (scale, rotation, translation; no reflection) carrying `from` onto `to`
/// (equal sizes, at least 2 distinct points).
Similarity fitSimilarity(const std::vector<Vec2>& from, const std::vector<Vec2>& to);

/// The same similarity as a project placement (scale, rotate in degrees clockwise on screen, translate).
Placement toPlacement(const Similarity& s);

/// The mean shape carried onto a face by the least-squares similarity of the 68 points.
std::vector<Vec2> alignMean(const std::vector<Vec2>& mean, const std::vector<Vec2>& landmarks);

/// A face's size for choosing kernels: the width of its landmarks' bounding box, in pixels.
double faceWidth(const std::vector<Vec2>& landmarks);

/// The kernel the face features use: exp with mu = 0.15 face widths (30 px for Grace Hopper's 199 px face: no fold
/// at 5x exaggeration, where 0.12 folds the mouth).
WeightKernel faceKernel(double faceWidthPx);

/// The face features (brows, eyes, nose, mouth, jaw, cheeks, forehead) with a source on every image listed,
/// taken from that image's landmarks, and `landmark_ids` per vertex. Targets are left empty for the caller.
std::vector<Feature> buildFaceFeatures(const std::vector<std::string>& imageIds,
                                       const std::vector<std::vector<Vec2>>& landmarks);

/// Anchors (no target, group "anchors") that hold the canvas border still: four lines along the canvas edges,
/// inset by 2 %, with a source on every image of the project (the canvas lines carried into each image's pixels
/// by the inverse of its placement).
std::vector<Feature> buildBorderAnchors(const Project& project, int canvasWidth, int canvasHeight);

/// A one-image project from detected landmarks: the image, its landmarks, face features whose targets are
/// `from` the image (so the picture is unchanged), border anchors, the face kernel, the flow mapping.
Project landmarkProject(const std::string& imagePath, const std::string& imageId, int width, int height,
                        const std::vector<Vec2>& landmarks);

/// A morph or chain: image 0 unplaced (its size is the canvas), each later image placed so its landmarks fit the
/// first face's by least-squares similarity; matching face features on every image, targets keyed `from` each
/// image in turn at i * duration / (n - 1), the blend likewise (both `ease`); border anchors; the flow mapping.
Project morphProject(const std::vector<std::string>& imagePaths, const std::vector<std::string>& imageIds,
                     int canvasWidth, int canvasHeight, const std::vector<std::vector<Vec2>>& landmarks,
                     double duration, double fps);

/// A one-image project on footage from landmarks tracked on every frame (`frames[k]`, 68 points, frame k of
/// `clip`): the image with its VideoClip (makeFootage: fps and duration the clip's) and addTrackedFace's features,
/// landmark keys and lost frames (`clip.lost`).
Project footageProject(const std::string& videoPath, const std::string& imageId, const VideoClip& clip,
                       const std::vector<std::vector<Vec2>>& frames);

struct ExaggerateOptions {
    double factor = 1.0;
    double expression = 1.0;               ///< footage: scales each frame's deviation from the clip's own average face
    std::map<std::string, double> regions; ///< group -> factor, overriding `factor`
    std::set<std::string> keepGroups;      ///< groups left as they are (the editor's locked groups)
    std::string imageId;                   ///< the face to exaggerate; empty: the first image with landmarks
    std::optional<double> at;              ///< write a key at this time; none: the target becomes that one key
    Interp interp = Interp::Ease;          ///< how the track arrives at the new key
};

/// On footage (an image with landmarks keyed over time) a target key per landmark key instead: each frame's
/// landmarks L_f are carried by the similarity T_f that fits their brows, nose and eyes (17-47, which speech
/// moves least) to the first key's, their average A is the
/// person's clip-average shape, and frame f's target is T_f^-1 (M + K (A - M) + E (T_f L_f - A)), M the mean face
/// aligned to A, E = `expression`: K exaggerates identity, E expression; with one frame this is the still formula.
/// targets = mean + K (source - mean) for every feature vertex with a landmark id (K by the feature's group),
/// where mean is `mean` (68 points, any frame) aligned to the image's landmarks by least-squares similarity;
/// carried onto the canvas by the image's placement. Features without landmark ids or without a source on the
/// image are left alone. Fails when the image has no landmarks, or a region names no group of the project.
Expected<void> exaggerate(Project& project, const std::vector<Vec2>& mean, const ExaggerateOptions& options);

/// Adds face features for detected landmarks to an existing project (the editor's "Detect face"). `imageIds` are
/// images of the project (at least one), `landmarks` their 68 points each. The images get those landmarks; face
/// features already in the project (features with landmark ids) are replaced; the new ones have a source on each
/// listed image, and their targets are `from` the first listed image. With several images it is a morph, like
/// `morphProject`: targets keyed `from` each image in turn at i * duration / (n - 1) (a project without a duration
/// gets 3 s per step), and, when the project has no blend keys, a blend keyed the same way (all of image i at its
/// key, ease). A later listed image without a placement is placed so its face fits the first one's on the canvas. Border anchors are added when the project
/// has no feature in group "anchors". The face kernel and the flow mapping become the project's defaults
/// when it had no other features, else the kernel is set on each new feature. Ids taken by other features get a suffix ("brow-left-2").
Expected<void> addFaceFeatures(Project& project, const std::vector<std::string>& imageIds,
                               const std::vector<std::vector<Vec2>>& landmarks, int canvasWidth, int canvasHeight);

/// Adds the face features of a face tracked through footage (faces::trackClip) to the project, as addFaceFeatures
/// does for image `imageId` alone with `frames[0]`, but keyed: the image's landmarks keyed at t = k / fps on every
/// frame (`landmarks` the first key's), each face feature's source keyed likewise, and `video.lost` set to `lost`;
/// the kernel from the median face width over the clip. The image must be footage of `frames.size()` frames.
/// `simplicia landmarks VIDEO` and the editor's Detect face on footage both build their projects with it.
Expected<void> addTrackedFace(Project& project, const std::string& imageId,
                              const std::vector<std::vector<Vec2>>& frames,
                              const std::vector<std::pair<std::int64_t, std::int64_t>>& lost, int canvasWidth,
                              int canvasHeight);

/// The exaggeration factor of each group of face features at time t (and "" for all of them together): the
/// least-squares K of target = mean + K (source - mean) over the group's landmark vertices, on the canvas, with
/// the mean aligned as in `exaggerate`. Groups whose sources coincide with the mean are left out. Empty when the
/// image has no 68 landmarks.
std::map<std::string, double> estimateFactors(const Project& project, const std::vector<Vec2>& mean,
                                              const std::string& imageId, double t);

/// The factor options of `exaggerate` and `landmarks` (--factor K, --region G=K,...): K (default 1) must be
/// finite, and the regions parse (parseRegions). An error is one line naming the bad option.
Expected<ExaggerateOptions> exaggerateFactors(std::optional<double> factor, const std::string& regions);

/// "eyes=2,nose=1.5" -> {eyes: 2, nose: 1.5}; an error names the bad item.
Expected<std::map<std::string, double>> parseRegions(const std::string& text);

} // namespace simplicia::faces
