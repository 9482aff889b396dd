#pragma once
// Tracking one face through footage (docs/faces.md, "Tracking footage"): frames are pushed in order, each gets the
// face's 68 landmarks, fitted by the shape predictor in a box carried over from the previous frame, checked now
// and then by the HOG detector around it, and filtered in time (One-Euro) to sub-pixel positions.
// No video here: the caller decodes the frames (trackClip asks for them one by one).
#include "core/expected.h"
#include "core/image.h"
#include "faces/landmarks.h"
#include "faces/one_euro.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

namespace simplicia::faces {

struct TrackOptions {
    /// The face followed: the faceIndex-th largest (0 = the largest) at the first frame where that many are found.
    int faceIndex = 0;
    /// The landmarks' filter, each point's cutoff driven by the speed of its part of the face (jaw, brows, nose,
    /// eyes, mouth). Defaults chosen by measurement on synthetic footage (docs/faces.md, "Tracking footage").
    OneEuroParams filter{0.5, 0.8, 1.0};
    /// The detector checks the tracked face every this many frames (besides whenever a fit looks implausible).
    int checkEvery = 10;
    /// Consecutive checks that miss the face (while its fits still look plausible) before it counts as lost.
    int missesToLose = 3;
    /// Shape-predictor fits a frame, in the tracked box and in boxes shifted by 3 % of its side around it, averaged
    /// (the cost of a fit is in bench/README.md, "Tracking a face").
    int fits = 13;
    /// A part of the face moving slower than this (face widths a second) counts as still for the filter: the speed
    /// that noise alone gives a part's centroid does not open the filter.
    double stillSpeed = 0.04;
};

struct TrackedFrame {
    /// 68 points, filtered, image pixels with pixel centres at i + 0.5 (as LandmarkDetector::detect). Empty
    /// before the face is first found; held at the last fit while it is lost.
    std::vector<Vec2> landmarks;
    bool found = false;      ///< the face was fitted in this frame (false: held, or not yet found)
    bool redetected = false; ///< the HOG detector ran on this frame
};

class FaceTracker {
public:
    /// `detector` must outlive the tracker; `fps` is the footage's rate (> 0), the filter's sampling rate.
    FaceTracker(const LandmarkDetector& detector, double fps, TrackOptions options = {});

    /// The next frame (0, 1, 2, ...), all of the same size.
    TrackedFrame push(const Image& frame);
    TrackedFrame push(const GreyFrame& frame);

    std::int64_t framesPushed() const { return m_frame; }
    /// Frames where the detector ran (the expensive part), for speed reports.
    std::int64_t detections() const { return m_detections; }

private:
    struct Similar {
        Vec2 centre{0.0}; ///< where the mean shape's centre lands
        double scale = 0.0;
        double angle = 0.0; ///< radians
    };
    Similar pose(const std::vector<Vec2>& landmarks) const;
    std::vector<Vec2> fitIn(const GreyFrame& frame, const FaceBox& box) const;
    FaceBox boxFor(const std::vector<Vec2>& landmarks) const;
    bool plausible(const std::vector<Vec2>& previous, const std::vector<Vec2>& next) const;
    std::optional<FaceBox> match(const std::vector<FaceBox>& boxes, const FaceBox& tracked, double radius) const;
    TrackedFrame emit(const std::vector<Vec2>* fitted, bool redetected);

    const LandmarkDetector* m_detector;
    double m_fps;
    TrackOptions m_options;
    std::int64_t m_frame = 0;
    std::int64_t m_detections = 0;

    bool m_tracking = false; ///< the last frame's fit was accepted
    bool m_everFound = false;
    std::vector<Vec2> m_raw;       ///< the last accepted fit, unfiltered
    FaceBox m_lastBox;             ///< the box of the last accepted fit
    std::int64_t m_lastFound = -1; ///< frame of the last accepted fit
    std::int64_t m_lastCheck = -1; ///< frame of the last detector check that found the face
    int m_misses = 0;

    std::vector<OneEuroFilter> m_filters;     ///< one a landmark
    std::vector<OneEuroFilter> m_partFilters; ///< one a part of the face, for its speed
    std::vector<Vec2> m_filtered;
};

/// Gives frames before the first found one that frame's landmarks (a clip whose face appears late starts with it).
/// False when no frame has landmarks.
bool backFill(std::vector<TrackedFrame>& frames);

/// A whole clip tracked by trackClip.
struct ClipTrack {
    /// 68 points a frame. Frames before the face is first found hold its first fit, frames where it is lost the
    /// last one (as FaceTracker holds them).
    std::vector<std::vector<Vec2>> frames;
    /// The runs of frames [first, last] without a fit of their own (those before the first fit included).
    std::vector<std::pair<std::int64_t, std::int64_t>> lost;
    std::int64_t detections = 0; ///< frames where the detector ran
    bool cancelled = false;      ///< `progress` asked to stop: `frames` and `lost` are empty
};

/// Frame k of the clip, upright, into `out` (frames are asked for in order: 0, 1, 2, ...). `out` is the same
/// Image on every call, so a reader may reuse its pixels.
using ReadFrame = std::function<Expected<void>(std::int64_t k, Image& out)>;
/// Called after each frame with the number of frames tracked so far (1 .. frameCount); false stops the tracking
/// there (ClipTrack::cancelled).
using TrackProgress = std::function<bool(std::int64_t done)>;

/// Tracks one face through the `frameCount` frames (>= 1) of a clip at `fps` with a FaceTracker: what
/// `simplicia landmarks VIDEO` and the editor's Detect face on footage run. Fails with the reader's error, or,
/// when no frame has a face, with one line that says so (without the file's name: the caller adds it).
Expected<ClipTrack> trackClip(std::int64_t frameCount, double fps, const ReadFrame& read,
                              const LandmarkDetector& detector, const TrackOptions& options = {},
                              const TrackProgress& progress = {});

} // namespace simplicia::faces
