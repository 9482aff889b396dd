// The face tracker and its One-Euro filter (docs/faces.md, "Tracking footage"), on synthetic footage made in-process
// from a portrait (tracking_footage.h), where the true landmark positions are known. Errors are RMS over the 68
// points and the frames of the 2D distance to the truth, in pixels. Needs dlib's model, as test_faces.cpp.
#include "faces/face_tracker.h"
#include "faces/one_euro.h"
#include "tracking_footage.h"

#include "core/image_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace simplicia::faces {
namespace {

const std::filesystem::path kSource = SIMPLICIA_SOURCE_DIR;

const LandmarkDetector& detector()
{
    static auto d = LandmarkDetector::load(modelPath());
    if (!d) {
        ADD_FAILURE() << d.error().message;
        std::abort();
    }
    return *d;
}

using test::Footage;
using test::kFps;
using test::unfiltered;

test::FootageMaker& subject()
{
    static test::FootageMaker maker = test::trackingSubject(detector(), kSource);
    return maker;
}

const Footage& movingFootage()
{
    static const Footage f = test::movingFootage(subject());
    return f;
}

const Footage& stillFootage()
{
    static const Footage f = test::stillFootage(subject());
    return f;
}

test::TrackErrors track(const Footage& footage, TrackOptions options = {})
{
    return test::trackFootage(detector(), footage, options);
}

constexpr double kNoise = test::kNoise;

TEST(OneEuro, FirstSamplePassesAndAStillPointStays)
{
    OneEuroFilter f({1.0, 0.01, 1.0}, 30.0);
    EXPECT_EQ(f.filter(Vec2(3.25, -1.5)), Vec2(3.25, -1.5));
    for (int i = 0; i < 10; ++i) {
        EXPECT_NEAR(f.filter(Vec2(3.25, -1.5)).x, 3.25, 1e-12);
    }
}

TEST(OneEuro, WithoutBetaItIsTheExponentialLowPass)
{
    // alpha = 1 / (1 + tau rate), tau = 1 / (2 pi fc): at fc = 1 Hz and 30 Hz, alpha = 0.17312.
    OneEuroFilter f({1.0, 0.0, 1.0}, 30.0);
    f.filter(Vec2(0.0));
    const double alpha = 1.0 / (1.0 + 30.0 / (2.0 * std::numbers::pi));
    double expect = 0.0;
    for (int i = 0; i < 5; ++i) {
        expect += alpha * (10.0 - expect);
        EXPECT_NEAR(f.filter(Vec2(10.0, 0.0)).x, expect, 1e-12);
    }
}

TEST(OneEuro, BetaCutsTheLagOfAMovingPoint)
{
    // A point moving at 90 px/s (3 px a frame): after a second, the lag of the plain low-pass is about
    // speed / (2 pi fc) = 14 px; with beta = 0.05 the cutoff rises to about 5.5 Hz and the lag to under 3 px.
    OneEuroFilter plain({1.0, 0.0, 1.0}, 30.0);
    OneEuroFilter fast({1.0, 0.05, 1.0}, 30.0);
    double lagPlain = 0.0;
    double lagFast = 0.0;
    for (int i = 0; i <= 30; ++i) {
        const Vec2 x(3.0 * i, 0.0);
        lagPlain = x.x - plain.filter(x).x;
        lagFast = x.x - fast.filter(x).x;
    }
    EXPECT_GT(lagPlain, 10.0);
    EXPECT_LT(lagFast, 3.0);
}

double overlap(const FaceBox& a, const FaceBox& b)
{
    const double w = std::min(a.right, b.right) - std::max(a.left, b.left);
    const double h = std::min(a.bottom, b.bottom) - std::max(a.top, b.top);
    return w > 0.0 && h > 0.0 ? w * h / (a.area() + b.area() - w * h) : 0.0;
}

TEST(LandmarkDetector, FitAndRegionSearchAgreeWithDetect)
{
    const Image frame = test::withNoise(subject().render(test::HeadPose{}), kNoise, 2);
    const GreyFrame grey(frame);
    const std::vector<DetectedFace> faces = detector().detect(grey);
    ASSERT_EQ(faces.size(), 1u);
    const FaceBox box = faces[0].box;
    // The shape predictor in the detector's own box gives detect's landmarks exactly (the box survives the trip
    // through FaceBox's half-open edges).
    EXPECT_EQ(detector().fit(grey, box), faces[0].landmarks);
    // The whole frame at 1:1 finds the same box; a region around the face searched at 2/3 of the size finds it
    // back in frame pixels, overlapping by at least 0.7 (the HOG pyramid's steps are a sixth of a size apart, and
    // resampling moves the box by a pixel or two).
    const FaceBox all{0.0, 0.0, 640.0, 480.0};
    const std::vector<FaceBox> full = detector().findFaces(grey, all, 1.0);
    ASSERT_EQ(full.size(), 1u);
    EXPECT_EQ(full[0].left, box.left);
    EXPECT_EQ(full[0].bottom, box.bottom);
    const double w = box.right - box.left;
    const FaceBox region{box.left - 0.75 * w, box.top - 0.75 * w, box.right + 0.75 * w, box.bottom + 0.75 * w};
    const std::vector<FaceBox> around = detector().findFaces(grey, region, 100.0 / w);
    ASSERT_EQ(around.size(), 1u);
    EXPECT_GE(overlap(around[0], box), 0.7) << around[0].left << " " << around[0].top << " " << around[0].right;
    // A region away from the face finds nothing.
    EXPECT_TRUE(detector().findFaces(grey, FaceBox{0.0, 0.0, 120.0, 120.0}, 1.0).empty());
}

TEST(FaceTracker, FirstFrameIsFittedAsLaterFramesAre)
{
    // The first face found is fitted again in the box its landmarks give, as every later frame is, so that the clip
    // starts in the convention it continues in; it stays near the detector's own landmarks (within 3 px RMS: the
    // shape predictor's answer moves with its box) and keeps their pixel-centre convention.
    const Image frame = test::withNoise(subject().render(test::HeadPose{}), kNoise, 1);
    const std::vector<DetectedFace> faces = detector().detect(frame);
    ASSERT_EQ(faces.size(), 1u);
    FaceTracker tracker(detector(), kFps);
    const TrackedFrame t = tracker.push(frame);
    EXPECT_TRUE(t.found);
    EXPECT_TRUE(t.redetected);
    ASSERT_EQ(t.landmarks.size(), faces[0].landmarks.size());
    double se = 0.0;
    for (std::size_t i = 0; i < t.landmarks.size(); ++i) {
        const Vec2 d = t.landmarks[i] - faces[0].landmarks[i];
        se += d.x * d.x + d.y * d.y;
    }
    EXPECT_LE(std::sqrt(se / static_cast<double>(t.landmarks.size())), 3.0);
    EXPECT_NE(t.landmarks, faces[0].landmarks) << "refitted, not the detector's";
}

TEST(FaceTracker, StillFootageHoldsWithinAQuarterPixel)
{
    // On still footage the landmarks must hold within a quarter pixel RMS about their own mean (measured 0.11 px;
    // unfiltered 0.29). Against the truth the error is mostly the shape predictor's own bias on this face at this
    // size (the portrait's landmarks were found at 1:1, the footage shows it at 1.6x), which no filter removes:
    // measured 0.95 px; that bias reached 1.4 px over the scales 0.6x to 1.9x of the portrait, hence 1.5 px.
    const test::TrackErrors raw = track(stillFootage(), unfiltered());
    const test::TrackErrors filtered = track(stillFootage());
    std::printf("still: raw jitter %.3f px, rms %.3f px; filtered jitter %.3f px, rms %.3f px; %d detections\n",
                raw.jitter, raw.rms, filtered.jitter, filtered.rms, filtered.detections);
    EXPECT_EQ(filtered.found, 60);
    EXPECT_LE(filtered.jitter, 0.25);
    EXPECT_LT(filtered.jitter, raw.jitter); // the filter is what holds them
    EXPECT_LE(filtered.rms, 1.5);
}

TEST(FaceTracker, MovingTalkingHeadIsFollowed)
{
    // A head moving up to 3.1 px a frame and a mouth opening 8 px: measured 1.09 px RMS filtered, 1.06 unfiltered.
    // The filter must not add lag beyond a fraction of the predictor's own error (filtered within 115 % of
    // unfiltered: a filter tuned for stillness alone, minCutoff 0.5 Hz and beta 0.1, gives 165 %), and the error
    // stays under 2 px RMS (the predictor's bias on this face, as above, and its noise).
    const test::TrackErrors raw = track(movingFootage(), unfiltered());
    const test::TrackErrors filtered = track(movingFootage());
    std::printf("moving: raw rms %.3f px, filtered rms %.3f px; %d detections in 60 frames\n", raw.rms, filtered.rms,
                filtered.detections);
    EXPECT_EQ(filtered.found, 60);
    EXPECT_LE(filtered.rms, 2.0);
    EXPECT_LE(filtered.rms, 1.15 * raw.rms);
    // Tracking, not detecting: the first frame, then a check every 10 frames (and whenever a fit looks wrong).
    EXPECT_LE(filtered.detections, 12);
}

/// The frames through H.264 and back with the ffmpeg command-line tool (8-bit RGB in, libx264 CRF 23 4:2:0, 8-bit
/// RGB out), as a camera's footage is.
std::vector<Image> throughH264(const std::vector<Image>& frames)
{
    const std::filesystem::path dir = std::filesystem::path(SIMPLICIA_TEST_OUTPUT_DIR) / "face_tracker_h264";
    std::filesystem::create_directories(dir);
    const int w = frames.front().width;
    const int h = frames.front().height;
    {
        std::ofstream raw(dir / "in.rgb", std::ios::binary);
        std::vector<char> row(static_cast<std::size_t>(w) * 3);
        for (const Image& f : frames) {
            for (int y = 0; y < h; ++y) {
                for (int x = 0; x < w; ++x) {
                    for (int c = 0; c < 3; ++c) {
                        const float v = std::clamp(f.rgba[f.index(x, y) + static_cast<std::size_t>(c)], 0.0f, 1.0f);
                        row[static_cast<std::size_t>(x * 3 + c)] = static_cast<char>(std::lround(v * 255.0f));
                    }
                }
                raw.write(row.data(), static_cast<std::streamsize>(row.size()));
            }
        }
    }
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    const std::string encode = std::string(SIMPLICIA_FFMPEG) + " -loglevel error -y -f rawvideo -pix_fmt rgb24 -s " +
                               size + " -r 30 -i '" + (dir / "in.rgb").string() +
                               "' -c:v libx264 -crf 23 -pix_fmt yuv420p '" + (dir / "clip.mp4").string() + "'";
    const std::string decode = std::string(SIMPLICIA_FFMPEG) + " -loglevel error -y -i '" +
                               (dir / "clip.mp4").string() + "' -f rawvideo -pix_fmt rgb24 '" +
                               (dir / "out.rgb").string() + "'";
    if (std::system(encode.c_str()) != 0 || std::system(decode.c_str()) != 0) {
        ADD_FAILURE() << "ffmpeg failed: " << encode << " / " << decode;
        return {};
    }
    std::ifstream raw(dir / "out.rgb", std::ios::binary);
    std::vector<Image> out;
    std::vector<unsigned char> row(static_cast<std::size_t>(w) * 3);
    for (std::size_t k = 0; k < frames.size(); ++k) {
        Image f(w, h);
        for (int y = 0; y < h; ++y) {
            if (!raw.read(reinterpret_cast<char*>(row.data()), static_cast<std::streamsize>(row.size()))) {
                ADD_FAILURE() << "the decoded clip is short: frame " << k;
                return {};
            }
            for (int x = 0; x < w; ++x) {
                const std::size_t i = static_cast<std::size_t>(x) * 3;
                f.set(x, y, glm::vec4(row[i] / 255.0f, row[i + 1] / 255.0f, row[i + 2] / 255.0f, 1.0f));
            }
        }
        out.push_back(std::move(f));
    }
    return out;
}

TEST(FaceTracker, FollowsTheHeadThroughH264)
{
    // One short clip (1 s of the moving head) through a real encoder: blocking and chroma subsampling on top of the
    // noise. Measured 1.08 px RMS against the truth on 3 s of this footage (docs/faces.md); the bound is the moving
    // test's, 2 px.
    test::Footage footage = test::movingFootage(subject(), 30);
    footage.frames = throughH264(footage.frames);
    ASSERT_EQ(footage.frames.size(), 30u);
    const test::TrackErrors e = track(footage);
    std::printf("through H.264: rms %.3f px, %d detections in 30 frames\n", e.rms, e.detections);
    EXPECT_EQ(e.found, 30);
    EXPECT_LE(e.rms, 2.0);
}

Vec2 centroid(const std::vector<Vec2>& points)
{
    Vec2 sum(0.0);
    for (Vec2 p : points) {
        sum += p;
    }
    return points.empty() ? Vec2(NAN) : sum / static_cast<double>(points.size());
}

/// Eileen Collins, her face about 90 px wide, moving on the left; from frame `enters` on, Grace Hopper at half size
/// (face about 110 px, the larger) on the right.
Footage twoFaces(int frames, int enters)
{
    static test::FootageMaker small(detector(), kSource / "examples", "faces/eileen_collins.jpg", 640, 480, 0.95,
                                    Vec2(170.0, 240.0));
    auto intruder = readImage(kSource / "examples/faces/grace_hopper.jpg");
    EXPECT_TRUE(intruder);
    Footage out;
    for (int k = 0; k < frames; ++k) {
        std::vector<Vec2> truth;
        Image frame = small.render(test::movingPose(k / kFps), &truth);
        if (k >= enters && intruder) {
            test::paste(frame, *intruder, 0.5, Vec2(370.0, 90.0));
        }
        out.frames.push_back(test::withNoise(frame, kNoise, static_cast<unsigned>(k + 7)));
        out.truth.push_back(std::move(truth));
    }
    return out;
}

TEST(FaceTracker, StaysOnItsPersonWhenALargerFaceEnters)
{
    const Footage footage = twoFaces(24, 8);
    // The footage is what it should be: from frame 8 the detector's largest face is the newcomer's, on the right.
    const std::vector<DetectedFace> faces = detector().detect(footage.frames[12]);
    ASSERT_EQ(faces.size(), 2u);
    ASSERT_GT(centroid(faces[0].landmarks).x, 320.0);
    for (const int checkEvery : {1, 10}) {
        // Every frame checked by the detector (the choice among detections made 24 times), and the default.
        TrackOptions options;
        options.checkEvery = checkEvery;
        FaceTracker tracker(detector(), kFps, options);
        for (std::size_t k = 0; k < footage.frames.size(); ++k) {
            const TrackedFrame t = tracker.push(footage.frames[k]);
            ASSERT_TRUE(t.found) << "frame " << k << ", checked every " << checkEvery;
            // On her face (about 90 px wide): the centroid within 5 px of the truth's.
            const Vec2 d = centroid(t.landmarks) - centroid(footage.truth[k]);
            EXPECT_LT(std::hypot(d.x, d.y), 5.0) << "frame " << k << ", checked every " << checkEvery;
        }
    }
}

TEST(FaceTracker, FaceIndexPicksBySizeAtTheFirstFrame)
{
    const Footage footage = twoFaces(3, 0);
    for (const int index : {0, 1}) {
        TrackOptions options;
        options.faceIndex = index;
        FaceTracker tracker(detector(), kFps, options);
        TrackedFrame t;
        for (const Image& frame : footage.frames) {
            t = tracker.push(frame);
        }
        ASSERT_TRUE(t.found);
        // 0: the larger face (Grace Hopper's, right of x = 320); 1: Eileen Collins's, on the left.
        EXPECT_EQ(centroid(t.landmarks).x > 320.0, index == 0) << "face " << index;
    }
}

TEST(FaceTracker, ReportsALostFaceHoldsItAndFindsItAgain)
{
    // 3 empty frames, the still face for 15, 12 empty frames, the face again for 6.
    const Image empty = test::withNoise(Image(640, 480, glm::vec4(0.35f, 0.33f, 0.3f, 1.0f)), kNoise, 5);
    std::vector<const Image*> clip;
    for (int k = 0; k < 3; ++k) {
        clip.push_back(&empty);
    }
    for (int k = 0; k < 15; ++k) {
        clip.push_back(&stillFootage().frames[static_cast<std::size_t>(k)]);
    }
    for (int k = 0; k < 12; ++k) {
        clip.push_back(&empty);
    }
    for (int k = 15; k < 21; ++k) {
        clip.push_back(&stillFootage().frames[static_cast<std::size_t>(k)]);
    }
    FaceTracker tracker(detector(), kFps);
    std::vector<TrackedFrame> out;
    for (const Image* frame : clip) {
        out.push_back(tracker.push(*frame));
    }
    const std::vector<Vec2>& truth = stillFootage().truth[0];
    for (int k = 0; k < 3; ++k) {
        EXPECT_FALSE(out[k].found) << k;
        EXPECT_TRUE(out[k].landmarks.empty()) << k;
    }
    for (int k = 3; k < 18; ++k) {
        EXPECT_TRUE(out[k].found) << k;
    }
    // Gone at frame 18: noticed at the next check (frame 13 + 10 at the latest, the face was checked at 3) and
    // lost after 3 missed checks, that is by frame 25; from then on held, detector on every frame.
    int lostAt = -1;
    for (int k = 18; k < 30; ++k) {
        if (!out[k].found) {
            lostAt = k;
            break;
        }
    }
    ASSERT_GE(lostAt, 18);
    EXPECT_LE(lostAt, 25);
    for (int k = lostAt; k < 30; ++k) {
        EXPECT_FALSE(out[k].found) << k;
        EXPECT_TRUE(out[k].redetected) << k;
        EXPECT_EQ(out[k].landmarks, out[static_cast<std::size_t>(lostAt - 1)].landmarks) << k;
    }
    // Back at once, within 1.5 px RMS of the truth (as on still footage).
    for (int k = 30; k < 36; ++k) {
        EXPECT_TRUE(out[k].found) << k;
        double sum = 0.0;
        int count = 0;
        test::addSquares(out[k].landmarks, truth, sum, count);
        EXPECT_LT(std::sqrt(sum / count), 1.5) << k;
    }
    // The frames before the face first shows take its first landmarks.
    ASSERT_TRUE(backFill(out));
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(out[k].landmarks, out[3].landmarks) << k;
    }
    std::vector<TrackedFrame> none(2);
    EXPECT_FALSE(backFill(none));
}

/// A clip of `frames` for trackClip, counting the frames it reads; frame `failAt` fails to read.
struct ClipReader {
    std::vector<const Image*> frames;
    std::int64_t failAt = -1;
    std::int64_t reads = 0;

    ReadFrame reader()
    {
        return [this](std::int64_t k, Image& out) -> Expected<void> {
            ++reads;
            if (k == failAt) {
                return fail("frame " + std::to_string(k) + ": cannot decode");
            }
            out = *frames.at(static_cast<std::size_t>(k));
            return {};
        };
    }
};

TEST(TrackClip, ReportsEveryFrameAndIsThePushedTracker)
{
    // 2 empty frames, then 6 of the still face: progress 1..8 in order, the frames before the face hold its first
    // fit and are reported lost, the rest are exactly what a FaceTracker pushed the same frames gives.
    const Image empty = test::withNoise(Image(640, 480, glm::vec4(0.35f, 0.33f, 0.3f, 1.0f)), kNoise, 5);
    ClipReader clip;
    clip.frames = {&empty, &empty};
    for (int k = 0; k < 6; ++k) {
        clip.frames.push_back(&stillFootage().frames[static_cast<std::size_t>(k)]);
    }
    std::vector<std::int64_t> reported;
    auto track = trackClip(8, kFps, clip.reader(), detector(), {}, [&](std::int64_t done) {
        reported.push_back(done);
        return true;
    });
    ASSERT_TRUE(track) << track.error().message;
    EXPECT_FALSE(track->cancelled);
    EXPECT_EQ(reported, (std::vector<std::int64_t>{1, 2, 3, 4, 5, 6, 7, 8}));
    EXPECT_EQ(clip.reads, 8);
    ASSERT_EQ(track->frames.size(), 8u);
    EXPECT_EQ(track->lost, (std::vector<std::pair<std::int64_t, std::int64_t>>{{0, 1}}));
    FaceTracker tracker(detector(), kFps);
    for (std::size_t k = 0; k < 8; ++k) {
        const TrackedFrame t = tracker.push(*clip.frames[k]);
        if (k >= 2) {
            EXPECT_EQ(track->frames[k], t.landmarks) << k;
        }
    }
    EXPECT_EQ(track->frames[0], track->frames[2]);
    EXPECT_EQ(track->frames[1], track->frames[2]);
    EXPECT_EQ(track->detections, tracker.detections());
}

TEST(TrackClip, StopsAtTheFrameProgressSaysNo)
{
    ClipReader clip;
    for (int k = 0; k < 10; ++k) {
        clip.frames.push_back(&stillFootage().frames[static_cast<std::size_t>(k)]);
    }
    auto track = trackClip(10, kFps, clip.reader(), detector(), {}, [](std::int64_t done) { return done < 3; });
    ASSERT_TRUE(track) << track.error().message;
    EXPECT_TRUE(track->cancelled);
    EXPECT_EQ(clip.reads, 3) << "no frame is read after the one that was cancelled";
    EXPECT_TRUE(track->frames.empty());
    EXPECT_TRUE(track->lost.empty());
}

TEST(TrackClip, NoFaceOrAnUnreadableFrameFails)
{
    const Image empty = test::withNoise(Image(320, 240, glm::vec4(0.35f, 0.33f, 0.3f, 1.0f)), kNoise, 6);
    ClipReader blank;
    blank.frames = {&empty, &empty, &empty, &empty};
    std::int64_t last = 0;
    auto none = trackClip(4, kFps, blank.reader(), detector(), {}, [&](std::int64_t done) {
        last = done;
        return true;
    });
    ASSERT_FALSE(none);
    EXPECT_EQ(last, 4) << "every frame was tracked before saying so";
    EXPECT_NE(none.error().message.find("no face found in any of its 4 frames"), std::string::npos)
        << none.error().message;

    ClipReader broken;
    broken.frames = {&stillFootage().frames[0], &stillFootage().frames[1], &stillFootage().frames[2]};
    broken.failAt = 1;
    auto bad = trackClip(3, kFps, broken.reader(), detector());
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error().message, "frame 1: cannot decode");
    EXPECT_EQ(broken.reads, 2);
}

} // namespace
} // namespace simplicia::faces
