// The face tracker (face_tracker.h; docs/faces.md, "Tracking footage").
#include "faces/face_tracker.h"

#include "faces/face_features.h"

#include <algorithm>
#include <array>
#include <utility>
#include <cmath>
#include <numbers>

namespace simplicia::faces {

namespace {

// A fit is implausible when, from one frame to the next, the face moves more than this many face widths, changes
// size by more than this ratio (log), or turns by more than this angle: faces in footage do not, so the fit has
// slipped (onto the background, another face) and the detector is asked.
constexpr double kMaxStepWidths = 0.25;
constexpr double kMaxLogScaleStep = 0.12;
constexpr double kMaxTurnStep = 0.2; // radians, 11.5 degrees

// Around the tracked box the detector searches a region this many box widths wide on each side beyond it, at the
// scale that makes the face this many pixels wide (the HOG window is 80 px: faces from about 0.8 to 1.5 times
// the tracked size are found, and the search costs the same whatever the face's size).
constexpr double kSearchMargin = 0.75;
constexpr double kSearchFaceWidth = 100.0;

// A detection is the tracked face when its size is within this ratio of the tracked box's and it overlaps it
// (intersection over union) by at least kMinOverlap, else when its centre is the nearest within the radius.
constexpr double kMaxSizeRatio = 1.6;
constexpr double kMinOverlap = 0.3;
// When a check finds the face, the tracked fit is kept unless its box overlaps the detector's by less than this
// (then the fit is redone in the detector's box, the condition the shape predictor was trained in).
constexpr double kKeepFitOverlap = 0.6;
// A lost face is taken back within this many face widths of where it was lost, plus kReacquireGrowth widths per
// second lost (a person who left the frame comes back elsewhere; another person across the frame is not them).
constexpr double kReacquireWidths = 2.0;
constexpr double kReacquireGrowth = 1.0;

// Several fits of a frame are made, in the box and in boxes shifted by this fraction of its side around it: the shape
// predictor's answer moves by a pixel or so with its box (its points are whole pixels, and its cascade's features
// are pixels at offsets from them), and the mean of 5 fits shimmers half as much as one (0.29 against 0.58 px RMS
// on still footage, docs/faces.md).
constexpr double kFitSpread = 0.03;

// Before the first face, frames are also searched at twice their size (small faces) every this many frames.
constexpr std::int64_t kUpsampleEvery = 5;

// The parts of the face whose points share a speed for the filter: [first, last) in iBUG order.
constexpr std::array<std::pair<int, int>, 5> kParts = {{{0, 17}, {17, 27}, {27, 36}, {36, 48}, {48, 68}}};

double width(const FaceBox& b)
{
    return b.right - b.left;
}

Vec2 centre(const FaceBox& b)
{
    return Vec2(0.5 * (b.left + b.right), 0.5 * (b.top + b.bottom));
}

double overlap(const FaceBox& a, const FaceBox& b)
{
    const double w = std::min(a.right, b.right) - std::max(a.left, b.left);
    const double h = std::min(a.bottom, b.bottom) - std::max(a.top, b.top);
    if (w <= 0.0 || h <= 0.0) {
        return 0.0;
    }
    const double inter = w * h;
    return inter / (a.area() + b.area() - inter);
}

Vec2 centroid(const std::vector<Vec2>& points)
{
    Vec2 sum(0.0);
    for (Vec2 p : points) {
        sum += p;
    }
    return sum / static_cast<double>(points.size());
}

double angleStep(double a, double b)
{
    double d = b - a;
    while (d > std::numbers::pi) {
        d -= 2.0 * std::numbers::pi;
    }
    while (d < -std::numbers::pi) {
        d += 2.0 * std::numbers::pi;
    }
    return std::abs(d);
}

} // namespace

FaceTracker::FaceTracker(const LandmarkDetector& detector, double fps, TrackOptions options)
    : m_detector(&detector)
    , m_fps(fps > 0.0 ? fps : 30.0)
    , m_options(options)
{
    m_options.faceIndex = std::max(0, m_options.faceIndex);
    m_options.checkEvery = std::max(1, m_options.checkEvery);
    m_options.missesToLose = std::max(1, m_options.missesToLose);
    m_filters.assign(static_cast<std::size_t>(kLandmarkCount), OneEuroFilter(m_options.filter, m_fps));
    m_partFilters.assign(kParts.size(), OneEuroFilter(m_options.filter, m_fps));
}

FaceTracker::Similar FaceTracker::pose(const std::vector<Vec2>& landmarks) const
{
    const std::vector<Vec2>& mean = m_detector->meanShape();
    const Similarity s = fitSimilarity(mean, landmarks);
    return Similar{s.apply(centroid(mean)), std::hypot(s.c, s.s), std::atan2(s.s, s.c)};
}

FaceBox FaceTracker::boxFor(const std::vector<Vec2>& landmarks) const
{
    // The shape predictor starts from its mean shape drawn in the unit square of the box, and the mean is the
    // average of its training faces in their detector boxes: the box in which the mean best fits the landmarks
    // (least-squares similarity; its scale is the box's side) is the detector box the face would have on average.
    // Detector boxes come in the HOG pyramid's steps (a sixth of a size apart): one box learnt from the first
    // detection would keep that detection's error in scale through the clip, and the shape predictor's fit moves
    // with it (by 20 px on a 160 px face with glasses, in the tests' portraits).
    const Similarity s = fitSimilarity(m_detector->meanShape(), landmarks);
    const double side = std::hypot(s.c, s.s);
    const Vec2 c = s.apply(Vec2(0.5, 0.5));
    return FaceBox{c.x - 0.5 * side, c.y - 0.5 * side, c.x + 0.5 * side, c.y + 0.5 * side};
}

bool FaceTracker::plausible(const std::vector<Vec2>& previous, const std::vector<Vec2>& next) const
{
    const Similar a = pose(previous);
    const Similar b = pose(next);
    if (!(a.scale > 0.0) || !(b.scale > 0.0)) {
        return false;
    }
    const Vec2 step = b.centre - a.centre;
    return std::hypot(step.x, step.y) <= kMaxStepWidths * a.scale &&
           std::abs(std::log(b.scale / a.scale)) <= kMaxLogScaleStep && angleStep(a.angle, b.angle) <= kMaxTurnStep;
}

std::optional<FaceBox> FaceTracker::match(const std::vector<FaceBox>& boxes, const FaceBox& tracked,
                                          double radius) const
{
    const double w = width(tracked);
    std::optional<FaceBox> best;
    double bestOverlap = kMinOverlap;
    for (const FaceBox& b : boxes) {
        const double ratio = width(b) / w;
        if (ratio > kMaxSizeRatio || ratio < 1.0 / kMaxSizeRatio) {
            continue;
        }
        if (const double o = overlap(b, tracked); o >= bestOverlap) {
            bestOverlap = o;
            best = b;
        }
    }
    if (best) {
        return best;
    }
    double bestDistance = radius;
    for (const FaceBox& b : boxes) {
        const double ratio = width(b) / w;
        if (ratio > kMaxSizeRatio || ratio < 1.0 / kMaxSizeRatio) {
            continue;
        }
        const Vec2 d = centre(b) - centre(tracked);
        if (const double dist = std::hypot(d.x, d.y); dist <= bestDistance) {
            bestDistance = dist;
            best = b;
        }
    }
    return best;
}

std::vector<Vec2> FaceTracker::fitIn(const GreyFrame& frame, const FaceBox& box) const
{
    const int n = std::max(1, m_options.fits);
    if (n == 1) {
        return m_detector->fit(frame, box);
    }
    std::vector<Vec2> sum(static_cast<std::size_t>(kLandmarkCount), Vec2(0.0));
    const double side = width(box);
    for (int k = 0; k < n; ++k) {
        FaceBox b = box;
        if (k > 0) {
            const double a = 2.0 * std::numbers::pi * (k - 1) / (n - 1);
            const Vec2 d = kFitSpread * side * Vec2(std::cos(a), std::sin(a));
            b = FaceBox{box.left + d.x, box.top + d.y, box.right + d.x, box.bottom + d.y};
        }
        const std::vector<Vec2> one = m_detector->fit(frame, b);
        for (std::size_t i = 0; i < sum.size(); ++i) {
            sum[i] += one[i];
        }
    }
    for (Vec2& p : sum) {
        p /= static_cast<double>(n);
    }
    return sum;
}

TrackedFrame FaceTracker::emit(const std::vector<Vec2>* fitted, bool redetected)
{
    TrackedFrame out;
    out.redetected = redetected;
    if (fitted != nullptr) {
        m_raw = *fitted;
        m_lastBox = boxFor(m_raw);
        m_lastFound = m_frame;
        m_tracking = true;
        m_everFound = true;
        // Each part of the face (jaw, brows, nose, eyes, mouth) is filtered at the speed of its centroid: a part
        // moves as one, and the mean of its points is 3 to 4.5 times less noisy than any of them.
        m_filtered.resize(m_raw.size());
        for (std::size_t g = 0; g < kParts.size(); ++g) {
            Vec2 mean(0.0);
            for (int i = kParts[g].first; i < kParts[g].second; ++i) {
                mean += m_raw[static_cast<std::size_t>(i)];
            }
            m_partFilters[g].filter(mean / static_cast<double>(kParts[g].second - kParts[g].first));
            const double speed = std::max(0.0, m_partFilters[g].speed() - m_options.stillSpeed * width(m_lastBox));
            for (int i = kParts[g].first; i < kParts[g].second; ++i) {
                const auto k = static_cast<std::size_t>(i);
                m_filtered[k] = m_filters[k].filter(m_raw[k], speed);
            }
        }
        out.found = true;
    }
    out.landmarks = m_filtered;
    ++m_frame;
    return out;
}

TrackedFrame FaceTracker::push(const Image& frame)
{
    return push(GreyFrame(frame));
}

TrackedFrame FaceTracker::push(const GreyFrame& frame)
{
    if (!m_everFound) {
        // Until the face is found: the detector on the whole frame, as for a still, but its second look at twice
        // the size (for faces under 80 px; 4 times the cost) only every kUpsampleEvery frames, so that footage
        // without a face is searched at tracking speed.
        ++m_detections;
        std::vector<DetectedFace> faces = m_detector->detect(frame, m_frame % kUpsampleEvery == 0);
        const auto index = static_cast<std::size_t>(m_options.faceIndex);
        if (faces.size() <= index) {
            return emit(nullptr, true);
        }
        m_lastCheck = m_frame;
        // Fitted again as every later frame is (in the box the mean shape gives, several times): the detector's own
        // box gives the shape predictor another answer (by up to 6 px on the jaw of the bundled footage), which
        // would settle through the filter over the first frames as a jump.
        const std::vector<Vec2> fitted = fitIn(frame, boxFor(faces[index].landmarks));
        return emit(&fitted, true);
    }

    if (!m_tracking) {
        // Lost: the detector on the whole frame (at 1:1) for a face of about the size it had near where it was.
        ++m_detections;
        const FaceBox all{0.0, 0.0, static_cast<double>(frame.width()), static_cast<double>(frame.height())};
        const std::vector<FaceBox> boxes = m_detector->findFaces(frame, all, 1.0);
        const double lostSeconds = static_cast<double>(m_frame - m_lastFound) / m_fps;
        const double radius = width(m_lastBox) * (kReacquireWidths + kReacquireGrowth * lostSeconds);
        const std::optional<FaceBox> found = match(boxes, m_lastBox, radius);
        if (!found) {
            return emit(nullptr, true);
        }
        const std::vector<Vec2> fitted = fitIn(frame, *found);
        for (OneEuroFilter& f : m_filters) {
            f.reset();
        }
        for (OneEuroFilter& f : m_partFilters) {
            f.reset();
        }
        m_lastCheck = m_frame;
        m_misses = 0;
        return emit(&fitted, true);
    }

    // Tracking: fit in the box the last fit gives.
    std::vector<Vec2> fitted = fitIn(frame, boxFor(m_raw));
    const bool ok = plausible(m_raw, fitted);
    if (ok && m_misses == 0 && m_frame - m_lastCheck < m_options.checkEvery) {
        return emit(&fitted, false);
    }
    // Check with the detector around the face (where the new fit is, or the last one when it slipped).
    ++m_detections;
    const FaceBox around = ok ? boxFor(fitted) : m_lastBox;
    const double w = width(around);
    const FaceBox region{around.left - kSearchMargin * w, around.top - kSearchMargin * w,
                         around.right + kSearchMargin * w, around.bottom + kSearchMargin * w};
    const std::vector<FaceBox> boxes = m_detector->findFaces(frame, region, std::min(1.0, kSearchFaceWidth / w));
    const std::optional<FaceBox> found = match(boxes, around, 0.5 * w);
    if (found) {
        m_misses = 0;
        m_lastCheck = m_frame;
        if (!ok || overlap(boxFor(fitted), *found) < kKeepFitOverlap) {
            fitted = fitIn(frame, *found);
        }
        return emit(&fitted, true);
    }
    ++m_misses;
    if (ok && m_misses < m_options.missesToLose) {
        return emit(&fitted, true);
    }
    m_tracking = false;
    m_misses = 0;
    return emit(nullptr, true);
}

bool backFill(std::vector<TrackedFrame>& frames)
{
    const auto first = std::find_if(frames.begin(), frames.end(), [](const TrackedFrame& f) { return f.found; });
    if (first == frames.end()) {
        return false;
    }
    for (auto it = frames.begin(); it != first; ++it) {
        it->landmarks = first->landmarks;
    }
    return true;
}

Expected<ClipTrack> trackClip(std::int64_t frameCount, double fps, const ReadFrame& read,
                              const LandmarkDetector& detector, const TrackOptions& options,
                              const TrackProgress& progress)
{
    FaceTracker tracker(detector, fps, options);
    const auto n = static_cast<std::size_t>(std::max<std::int64_t>(frameCount, 0));
    ClipTrack out;
    out.frames.resize(n);
    std::vector<bool> found(n, false);
    std::size_t first = n;
    Image frame;
    for (std::size_t k = 0; k < n; ++k) {
        if (auto ok = read(static_cast<std::int64_t>(k), frame); !ok) {
            return std::unexpected(ok.error());
        }
        TrackedFrame tf = tracker.push(frame);
        found[k] = tf.found;
        if (tf.found && first == n) {
            first = k;
        }
        if (!tf.landmarks.empty()) {
            out.frames[k] = std::move(tf.landmarks);
        } else if (k > 0) {
            out.frames[k] = out.frames[k - 1];
        }
        if (progress && !progress(static_cast<std::int64_t>(k + 1))) {
            ClipTrack cancelled;
            cancelled.cancelled = true;
            return cancelled;
        }
    }
    out.detections = tracker.detections();
    if (first == n) {
        return fail("no face found in any of its " + std::to_string(n) +
                    " frames (a frontal face is needed; try footage where the face is larger or better lit)");
    }
    for (std::size_t k = 0; k < first; ++k) {
        out.frames[k] = out.frames[first];
    }
    for (std::size_t k = 0; k < n;) {
        if (found[k]) {
            ++k;
            continue;
        }
        std::size_t end = k;
        while (end + 1 < n && !found[end + 1]) {
            ++end;
        }
        out.lost.emplace_back(static_cast<std::int64_t>(k), static_cast<std::int64_t>(end));
        k = end + 1;
    }
    return out;
}

} // namespace simplicia::faces
