#pragma once
// Synthetic footage for the face tracker's tests: a portrait rendered by Simplicia itself with its face features'
// targets moved over time (a head that translates, turns and scales, a mouth that opens and closes), so that the
// true landmark positions of every frame are known: the portrait's landmarks carried by the frame's warp.
#include "core/frame.h"
#include "core/image_io.h"
#include "core/warp_point.h"
#include "faces/face_features.h"
#include "faces/face_tracker.h"
#include "faces/landmarks.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace simplicia::faces::test {

/// The head's pose and the mouth's opening at one frame, relative to the portrait as placed.
struct HeadPose {
    Vec2 shift{0.0};    ///< px
    double turn = 0.0;  ///< degrees, about the face's centre
    double scale = 1.0; ///< about the face's centre
    double mouth = 0.0; ///< px the lower lip drops (the chin follows by 60 %)
};

/// A moving, talking head: 24 px side to side (period 1.6 s: up to 3.1 px a frame at 30 fps), 10 px up and down,
/// 4 degrees of turn, 3 % of scale, the mouth opening 8 px 2.5 times a second.
inline HeadPose movingPose(double t)
{
    const double tau = 2.0 * std::numbers::pi;
    HeadPose p;
    p.shift = Vec2(24.0 * std::sin(tau * t / 1.6), 10.0 * std::sin(tau * t / 2.3));
    p.turn = 4.0 * std::sin(tau * t / 1.9);
    p.scale = 1.0 + 0.03 * std::sin(tau * t / 2.7);
    p.mouth = 4.0 * (1.0 - std::cos(tau * t * 2.5));
    return p;
}

/// How far a landmark id follows the mouth's opening: the lower lip fully, the mouth's corners by half, the chin
/// and the jaw beside it by 60 % and 30 %.
inline double mouthWeight(int id)
{
    if ((id >= 55 && id <= 59) || (id >= 65 && id <= 67)) {
        return 1.0;
    }
    if (id == 48 || id == 54 || id == 60 || id == 64) {
        return 0.5;
    }
    if (id >= 7 && id <= 9) {
        return 0.6;
    }
    if (id == 6 || id == 10) {
        return 0.3;
    }
    return 0.0;
}

/// A portrait placed on a canvas, its face features ready to be moved.
class FootageMaker {
public:
    /// `image` relative to `baseDir`; the portrait is scaled by `scale` and placed with its face's centre (its
    /// landmarks' centroid) at `faceCentre` on a canvas of width x height.
    FootageMaker(const LandmarkDetector& detector, const std::filesystem::path& baseDir, const std::string& image,
                 int width, int height, double scale, Vec2 faceCentre)
    {
        auto pixels = readImage(baseDir / image);
        if (!pixels) {
            throw std::runtime_error(pixels.error().message);
        }
        const std::vector<DetectedFace> faces = detector.detect(*pixels);
        if (faces.empty()) {
            throw std::runtime_error(image + ": no face");
        }
        m_project = landmarkProject(image, "face", width, height, faces[0].landmarks);
        m_project.baseDir = baseDir;
        m_project.canvas = Canvas{width, height, glm::dvec4(0.35, 0.33, 0.3, 1.0)};
        Vec2 sum(0.0);
        for (Vec2 p : faces[0].landmarks) {
            sum += p;
        }
        m_project.images[0].placement =
            Placement{scale, 0.0, faceCentre - scale * sum / static_cast<double>(faces[0].landmarks.size())};
        // The forward mapping: the quickest on the CPU, and exact at the features' vertices.
        m_project.defaults.mapping = Mapping::Forward;
        std::erase_if(m_project.features, [](const Feature& f) { return f.group == "anchors"; });
        for (Feature& a : buildBorderAnchors(m_project, width, height)) {
            m_project.features.push_back(std::move(a));
        }
        const Similarity place = m_project.images[0].placement->forward();
        for (Vec2 p : faces[0].landmarks) {
            m_landmarks.push_back(place.apply(p));
        }
        m_centre = faceCentre;
        auto images = loadProjectImages(m_project);
        if (!images) {
            throw std::runtime_error(images.error().message);
        }
        m_images = std::move(*images);
    }

    /// The portrait's landmarks on the canvas, unmoved.
    const std::vector<Vec2>& landmarks() const { return m_landmarks; }

    /// Where a landmark (id, canvas position as placed) is at `pose`.
    Vec2 moved(int id, Vec2 p, const HeadPose& pose) const
    {
        if (id < kLandmarkCount) {
            p.y += pose.mouth * mouthWeight(id);
        } else if (id == kDerivedForehead) {
            p.y -= 0.5 * pose.mouth * mouthWeight(8); // 27 + 0.5 (27 - 8)
        }
        const double a = pose.turn * std::numbers::pi / 180.0;
        const Vec2 d = (p - m_centre) * pose.scale;
        return m_centre + Vec2(std::cos(a) * d.x - std::sin(a) * d.y, std::sin(a) * d.x + std::cos(a) * d.y) +
               pose.shift;
    }

    /// The frame at `pose` (the face features' targets moved there, the border held), and into `truth` the 68
    /// landmarks' true positions: the portrait's landmarks carried by the frame's warp.
    Image render(const HeadPose& pose, std::vector<Vec2>* truth = nullptr)
    {
        Project p = m_project;
        const Similarity place = p.images[0].placement->forward();
        for (Feature& f : p.features) {
            if (f.landmarkIds.empty()) {
                continue;
            }
            const std::vector<Vec2>& src = *f.sourceOn("face");
            GeometryKey k;
            for (std::size_t i = 0; i < src.size(); ++i) {
                k.points.push_back(moved(f.landmarkIds[i], place.apply(src[i]), pose));
            }
            f.target = {k};
        }
        if (truth != nullptr) {
            *truth = warpPoints(p, 0, 0.0, m_landmarks);
        }
        return renderFrameCpu(p, m_images, 0.0);
    }

private:
    Project m_project;
    ProjectImages m_images;
    std::vector<Vec2> m_landmarks;
    Vec2 m_centre{0.0};
};

/// Camera noise: Gaussian, sigma `sigma` (of 1) on each colour channel, from `seed`, then quantised to 8 bits as
/// footage is.
inline Image withNoise(const Image& clean, double sigma, unsigned seed)
{
    Image out = clean;
    std::mt19937 rng(seed);
    std::normal_distribution<float> noise(0.0f, static_cast<float>(sigma));
    for (std::size_t i = 0; i < out.rgba.size(); i += 4) {
        for (std::size_t c = 0; c < 3; ++c) {
            const float v = std::clamp(out.rgba[i + c] + noise(rng), 0.0f, 1.0f);
            out.rgba[i + c] = std::round(v * 255.0f) / 255.0f;
        }
        out.rgba[i + 3] = 1.0f;
    }
    return out;
}

/// `patch` scaled by `scale` and pasted (opaque) with its top-left at `at`.
inline void paste(Image& frame, const Image& patch, double scale, Vec2 at)
{
    const int w = static_cast<int>(std::lround(patch.width * scale));
    const int h = static_cast<int>(std::lround(patch.height * scale));
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const int fx = static_cast<int>(at.x) + x;
            const int fy = static_cast<int>(at.y) + y;
            if (fx < 0 || fy < 0 || fx >= frame.width || fy >= frame.height) {
                continue;
            }
            glm::vec4 c = patch.sampleBilinear((x + 0.5) / scale, (y + 0.5) / scale);
            c.a = 1.0f;
            frame.set(fx, fy, c);
        }
    }
}

/// RMS distance between two point sets of a frame, summed into `sum` / `count` for a clip-wide RMS.
inline void addSquares(const std::vector<Vec2>& a, const std::vector<Vec2>& b, double& sum, int& count)
{
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
        const Vec2 d = a[i] - b[i];
        sum += d.x * d.x + d.y * d.y;
        ++count;
    }
}

inline constexpr double kFps = 30.0;
inline constexpr double kNoise = 2.0 / 255.0; ///< a clean camera's noise, before 8-bit quantisation

/// The tracking tests' subject: Eileen Collins at 640x480, her face about 150 px wide (the portrait at 1.6x), a
/// little above the middle. dlib's landmarks on her face agree with themselves within 1.4 px RMS across scales
/// and shifts; on Grace Hopper's (glasses, wrinkles) they move by 3 to 20 px with the detector's box, which would
/// measure dlib, not tracking. `source` is the repository.
inline FootageMaker trackingSubject(const LandmarkDetector& detector, const std::filesystem::path& source)
{
    return FootageMaker(detector, source / "examples", "faces/eileen_collins.jpg", 640, 480, 1.6, Vec2(320.0, 220.0));
}

struct Footage {
    std::vector<Image> frames;
    std::vector<std::vector<Vec2>> truth;
};

/// `frames` frames (2 s by default) of the moving, talking head (movingPose at 30 fps), with noise.
inline Footage movingFootage(FootageMaker& maker, int frames = 60)
{
    Footage out;
    for (int k = 0; k < frames; ++k) {
        std::vector<Vec2> truth;
        const Image clean = maker.render(movingPose(k / kFps), &truth);
        out.frames.push_back(withNoise(clean, kNoise, static_cast<unsigned>(k + 1)));
        out.truth.push_back(std::move(truth));
    }
    return out;
}

/// 2 s of the still head: the same picture with fresh noise in each frame.
inline Footage stillFootage(FootageMaker& maker)
{
    Footage out;
    std::vector<Vec2> truth;
    const Image clean = maker.render(HeadPose{}, &truth);
    for (int k = 0; k < 60; ++k) {
        out.frames.push_back(withNoise(clean, kNoise, static_cast<unsigned>(1000 + k)));
        out.truth.push_back(truth);
    }
    return out;
}

struct TrackErrors {
    double rms = 0.0;    ///< against the truth, over the 68 points and the frames
    double jitter = 0.0; ///< each point's distance from its own mean over the clip, RMS
    int found = 0;
    int detections = 0;
};

inline TrackErrors trackFootage(const LandmarkDetector& detector, const Footage& footage, const TrackOptions& options)
{
    FaceTracker tracker(detector, kFps, options);
    std::vector<std::vector<Vec2>> out;
    TrackErrors e;
    for (const Image& frame : footage.frames) {
        TrackedFrame t = tracker.push(frame);
        e.found += t.found ? 1 : 0;
        out.push_back(std::move(t.landmarks));
    }
    e.detections = static_cast<int>(tracker.detections());
    double sum = 0.0;
    int count = 0;
    for (std::size_t k = 0; k < out.size(); ++k) {
        addSquares(out[k], footage.truth[k], sum, count);
    }
    e.rms = count > 0 ? std::sqrt(sum / count) : INFINITY;
    std::vector<Vec2> mean(static_cast<std::size_t>(kLandmarkCount), Vec2(0.0));
    for (const auto& lm : out) {
        for (std::size_t i = 0; i < lm.size() && i < mean.size(); ++i) {
            mean[i] += lm[i] / static_cast<double>(out.size());
        }
    }
    sum = 0.0;
    count = 0;
    for (const auto& lm : out) {
        addSquares(lm, mean, sum, count);
    }
    e.jitter = count > 0 ? std::sqrt(sum / count) : INFINITY;
    return e;
}

/// Unfiltered tracking: a cutoff so high that the filter passes its input.
inline TrackOptions unfiltered()
{
    TrackOptions o;
    o.filter = OneEuroParams{1e9, 0.0, 1.0};
    return o;
}

} // namespace simplicia::faces::test
