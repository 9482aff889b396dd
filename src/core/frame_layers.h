#pragma once
// What a frame is made of: the project's decoded images and, at t, each image's pairs and blend weight
// (ARCHITECTURE.md §2, §4).
#include "core/expected.h"
#include "core/image.h"
#include "core/project.h"
#include "core/translation_field.h"

#include <string>
#include <vector>

namespace simplicia {

/// The frames of a project's video images. Core decodes no footage: the video library gives one of these
/// (video/clip_frames.h).
class VideoFrameSource {
public:
    virtual ~VideoFrameSource() = default;
    /// Frame k of image `imageIndex`'s footage into `into` (its buffer reused when the size is the same):
    /// premultiplied RGBA at the size its VideoClip records. On failure `into` holds no particular picture.
    virtual Expected<void> readFrame(std::size_t imageIndex, std::int64_t k, Image& into) = 0;
};

/// The decoded images of a project, in project order, and the canvas they are drawn on.
struct ProjectImages {
    std::vector<Image> images;
    Canvas canvas;
    std::vector<std::int64_t> frames; ///< by image: the footage frame a video image holds; -1 for a still
};

/// Decodes every image (checking each against kMaxPixels first) and resolves the canvas. Video images take
/// their frame at t = 0 from `videos`; without one, a project with footage is an error naming the image.
Expected<ProjectImages> loadProjectImages(const Project& project, VideoFrameSource* videos = nullptr);
/// Brings every video image to its frame at t (VideoClip::frameAt), decoding only those whose frame changes.
Expected<void> showFramesAt(const Project& project, ProjectImages& images, double t, VideoFrameSource& videos);
/// The canvas without decoding pixels (reads image headers only when the project has no `canvas`; a video
/// image's size is its VideoClip's).
Expected<Canvas> resolveCanvas(const Project& project);

/// What one image contributes to a frame: its pairs in canvas space and its blend weight.
struct ImageLayer {
    int imageIndex = 0;
    double weight = 0.0;            ///< normalised blend weight at t, > 0
    std::vector<SimplexPair> pairs; ///< sources carried onto the canvas by the placement, targets at t
};

/// Tracks at t -> the layers with non-zero weight (ARCHITECTURE.md §2).
std::vector<ImageLayer> frameLayers(const Project& project, double t);

/// Image `imageIndex`'s pairs at t (sources on the canvas, targets at t), whatever its blend weight.
std::vector<SimplexPair> imagePairs(const Project& project, std::size_t imageIndex, double t);

/// The features that drop out of the flow mapping at t because their map has no real logarithm (a mirrored
/// triangle, det <= 0), by id, once each, in project order. Empty unless the project's mapping is flow.
std::vector<std::string> flowDroppedFeatures(const Project& project, double t);

/// True when some feature's source on image `imageIndex` is keyed with more than one key (it moves with footage).
bool sourcesMove(const Project& project, std::size_t imageIndex);

/// Times a clip-wide grid is built from: every key time of the project and up to 4 evenly spaced frame times.
std::vector<double> clipSampleTimes(const Project& project);

/// The normalised blend weights of all images at t (project-format.md `blend`).
std::vector<double> blendWeights(const Project& project, double t);

} // namespace simplicia
