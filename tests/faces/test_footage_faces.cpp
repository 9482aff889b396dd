// Footage projects from tracked landmarks and their exaggeration (docs/faces.md "Footage"): identity by --factor,
// expression by --expression, and the still formula again on a one-frame clip. Needs dlib's model file (its mean
// face) from libdlib-data: without it the tests FAIL.
#include "core/footage.h"
#include "core/project_io.h"
#include "core/track.h"
#include "faces/face_features.h"
#include "faces/landmarks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace simplicia::faces {
namespace {

const std::vector<Vec2>& meanFace()
{
    static const std::vector<Vec2> mean = [] {
        auto m = readMeanShape(modelPath());
        EXPECT_TRUE(m) << (m ? "" : m.error().message);
        return m ? *m : std::vector<Vec2>{};
    }();
    return mean;
}

/// The mean face at 200 px, placed on a 400x400 frame, with frame k's head turned by 2k degrees and moved 3k px
/// right, and its mouth (lower lip and chin, ids 56-58, 7-9) opened by `open(k)` px.
std::vector<std::vector<Vec2>> clipFrames(int n, double (*open)(int))
{
    std::vector<std::vector<Vec2>> frames;
    for (int k = 0; k < n; ++k) {
        const double a = 2.0 * k * 3.14159265358979 / 180.0;
        std::vector<Vec2> f;
        for (std::size_t i = 0; i < meanFace().size(); ++i) {
            Vec2 p = meanFace()[i] * 200.0 + Vec2(100.0, 100.0);
            if ((i >= 56 && i <= 58) || (i >= 7 && i <= 9)) {
                p.y += open(k);
            }
            // A little shape of the person's own: a wider nose than the mean's.
            if (i >= 31 && i <= 35) {
                p.x += (static_cast<double>(i) - 33.0) * 3.0;
            }
            const Vec2 d = p - Vec2(200.0, 200.0);
            f.push_back(Vec2(200.0 + std::cos(a) * d.x - std::sin(a) * d.y + 3.0 * k,
                             200.0 + std::sin(a) * d.x + std::cos(a) * d.y));
        }
        frames.push_back(std::move(f));
    }
    return frames;
}

double talking(int k)
{
    return k % 2 == 0 ? 0.0 : 12.0;
}

double still(int)
{
    return 0.0;
}

VideoClip clipOf(int n)
{
    VideoClip c;
    c.fps = 25.0;
    c.frames = n;
    c.width = 400;
    c.height = 400;
    return c;
}

double maxDistance(const std::vector<Vec2>& a, const std::vector<Vec2>& b)
{
    double d = 0.0;
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
        d = std::max(d, std::hypot(a[i].x - b[i].x, a[i].y - b[i].y));
    }
    return a.size() == b.size() ? d : 1e9;
}

TEST(FootageFaces, ProjectKeysEveryFrameAndLeavesItUnchanged)
{
    const auto frames = clipFrames(6, talking);
    const Project p = footageProject("clip.mp4", "clip", clipOf(6), frames);
    EXPECT_EQ(p.fps, 25.0);
    EXPECT_DOUBLE_EQ(p.duration, 5.0 / 25.0);
    ASSERT_EQ(p.images[0].landmarkKeys.size(), 6u);
    for (const Feature& f : p.features) {
        if (f.landmarkIds.empty()) {
            EXPECT_EQ(f.sourceKeysOn("clip"), nullptr) << f.id; // border anchors hold still
            continue;
        }
        ASSERT_NE(f.sourceKeysOn("clip"), nullptr) << f.id;
        EXPECT_EQ(f.sourceKeysOn("clip")->size(), 6u);
        // At frame 3 the source is frame 3's landmarks, and the target (`from` the clip) is the same.
        const double t = 3.0 / 25.0;
        std::vector<Vec2> want;
        for (int id : f.landmarkIds) {
            want.push_back(landmarkPoint(frames[3], id));
        }
        EXPECT_LT(maxDistance(f.sourceAt("clip", t), want), 1e-9) << f.id;
        EXPECT_LT(maxDistance(evaluateTarget(p, f, t), want), 1e-9) << f.id;
    }
    // The file form loads back to the same project.
    auto back = parseProject(serializeProject(p), "clip.simplicia.json");
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(back->project, p);
}

TEST(FootageFaces, TrackedFaceOnAnOpenedClipIsTheFootageProject)
{
    // The editor's path: a bare clip opened as a project (makeFootage), then the tracked face added to it, gives
    // the project `simplicia landmarks VIDEO` writes (footageProject), lost frames included.
    const auto frames = clipFrames(6, talking);
    VideoClip clip = clipOf(6);
    clip.lost = {{2, 3}};
    Project opened;
    ProjectImage img;
    img.id = "clip";
    img.path = "clip.mp4";
    opened.images.push_back(img);
    VideoClip bare = clip;
    bare.lost.clear();
    makeFootage(opened, 0, bare);
    EXPECT_EQ(opened.fps, 25.0);
    EXPECT_DOUBLE_EQ(opened.duration, 5.0 / 25.0);
    ASSERT_TRUE(addTrackedFace(opened, "clip", frames, clip.lost, 400, 400));
    EXPECT_EQ(opened, footageProject("clip.mp4", "clip", clip, frames));
    EXPECT_EQ(opened.images[0].video->lost, clip.lost);
    EXPECT_EQ(opened.images[0].landmarks, frames[0]);
    ASSERT_EQ(opened.images[0].landmarkKeys.size(), 6u);
    EXPECT_EQ(opened.images[0].landmarkKeys.pointsCopy(4), frames[4]);
    EXPECT_DOUBLE_EQ(opened.images[0].landmarkKeys[4].t, 4.0 / 25.0);

    // Tracking again replaces the face features (and keeps a feature of the user's, and the anchors once).
    Feature own;
    own.id = "mine";
    own.kind = SimplexKind::Point;
    own.source.emplace_back("clip", std::vector<Vec2>{Vec2(10.0, 10.0)});
    opened.features.push_back(own);
    const std::size_t before = opened.features.size();
    ASSERT_TRUE(addTrackedFace(opened, "clip", clipFrames(6, still), {}, 400, 400));
    EXPECT_EQ(opened.features.size(), before);
    EXPECT_TRUE(opened.images[0].video->lost.empty());
    EXPECT_TRUE(
        std::any_of(opened.features.begin(), opened.features.end(), [](const Feature& f) { return f.id == "mine"; }));

    // Not footage, or footage of another length: one line, the project unchanged.
    const Project kept = opened;
    auto shorter = addTrackedFace(opened, "clip", clipFrames(5, still), {}, 400, 400);
    ASSERT_FALSE(shorter);
    EXPECT_NE(shorter.error().message.find("not footage of 5 frames"), std::string::npos) << shorter.error().message;
    EXPECT_FALSE(addTrackedFace(opened, "nobody", frames, {}, 400, 400));
    EXPECT_EQ(opened, kept);
}

TEST(FootageFaces, OneFrameClipExaggeratesAsTheStill)
{
    const auto frames = clipFrames(1, still);
    Project clip = footageProject("clip.mp4", "clip", clipOf(1), frames);
    Project photo = landmarkProject("photo.png", "clip", 400, 400, frames[0]);
    ExaggerateOptions o;
    o.factor = 3.0;
    o.regions["mouth"] = 0.5;
    ASSERT_TRUE(exaggerate(clip, meanFace(), o));
    ASSERT_TRUE(exaggerate(photo, meanFace(), o));
    ASSERT_EQ(clip.features.size(), photo.features.size());
    for (std::size_t i = 0; i < clip.features.size(); ++i) {
        // Within 1e-6 px: the clip's path fits a similarity of the frame onto itself first.
        EXPECT_LT(maxDistance(evaluateTarget(clip, clip.features[i], 0.0),
                              evaluateTarget(photo, photo.features[i], 0.0)),
                  1e-6)
            << clip.features[i].id;
    }
}

/// A feature's target and source at frame k of a clip project.
std::vector<Vec2> targetAt(const Project& p, const std::string& id, int k)
{
    for (const Feature& f : p.features) {
        if (f.id == id) {
            return evaluateTarget(p, f, k / 25.0);
        }
    }
    ADD_FAILURE() << "no feature " << id;
    return {};
}

TEST(FootageFaces, FactorExaggeratesIdentityAndExpressionScalesEachFramesDeviation)
{
    const auto frames = clipFrames(8, talking);
    const Project base = footageProject("clip.mp4", "clip", clipOf(8), frames);
    // K = 1, E = 1 is the footage itself.
    Project same = base;
    ExaggerateOptions unit;
    ASSERT_TRUE(exaggerate(same, meanFace(), unit));
    for (int k = 0; k < 8; ++k) {
        EXPECT_LT(maxDistance(targetAt(same, "lower-lip", k), targetAt(base, "lower-lip", k)), 1e-6) << k;
    }
    // E = 2 doubles the mouth's opening about the clip's average (6 px, half the frames open 12 px): the lip moves
    // 24 px between a closed and an open frame instead of 12 (frames 2 and 3 are turned by 2 degrees more than the
    // one before, so the distance is measured in each frame's own pose by comparing with E = 1).
    Project doubled = base;
    ExaggerateOptions e2;
    e2.expression = 2.0;
    ASSERT_TRUE(exaggerate(doubled, meanFace(), e2));
    const double lipE1 = targetAt(same, "lower-lip", 3)[0].y - targetAt(same, "lower-lip", 2)[0].y;
    const double lipE2 = targetAt(doubled, "lower-lip", 3)[0].y - targetAt(doubled, "lower-lip", 2)[0].y;
    // Within 0.1: the 2-degree turn between the frames moves the lip by under a pixel besides the opening.
    EXPECT_NEAR(lipE2 / lipE1, 2.0, 0.1);
    // E = 0 freezes the expression: open and closed frames give the same lip-to-nose distance.
    Project frozen = base;
    ExaggerateOptions e0;
    e0.expression = 0.0;
    ASSERT_TRUE(exaggerate(frozen, meanFace(), e0));
    const auto gap = [&](const Project& p, int k) {
        const Vec2 lip = targetAt(p, "lower-lip", k)[0];
        const Vec2 nose = targetAt(p, "nose-tip", k)[0];
        return std::hypot(lip.x - nose.x, lip.y - nose.y);
    };
    // Within 1e-6 px: each frame's pose is fitted to the brows, nose and eyes, which the mouth does not move.
    EXPECT_NEAR(gap(frozen, 2), gap(frozen, 3), 1e-6);
    EXPECT_GT(gap(same, 3) - gap(same, 2), 10.0);
    // K = 3 makes the same caricature in every frame: the nostrils' width (the person's wide nose) is the same
    // in a closed and an open frame, and wider than at K = 1.
    Project k3 = base;
    ExaggerateOptions o3;
    o3.factor = 3.0;
    o3.expression = 0.0;
    ASSERT_TRUE(exaggerate(k3, meanFace(), o3));
    const auto nostrils = [&](const Project& p, int k) {
        const auto n = targetAt(p, "nostrils", k);
        return std::hypot(n[1].x - n[0].x, n[1].y - n[0].y);
    };
    EXPECT_NEAR(nostrils(k3, 2), nostrils(k3, 5), 1e-6);
    EXPECT_GT(nostrils(k3, 2), nostrils(same, 2) + 5.0);
}

TEST(FootageFaces, ExpressionOnAStillAndAtOnFootageAreErrors)
{
    Project photo = landmarkProject("photo.png", "p", 400, 400, clipFrames(1, still)[0]);
    ExaggerateOptions e;
    e.expression = 2.0;
    auto r = exaggerate(photo, meanFace(), e);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("--expression is for footage"), std::string::npos) << r.error().message;
    Project clip = footageProject("clip.mp4", "clip", clipOf(3), clipFrames(3, talking));
    ExaggerateOptions at;
    at.at = 1.0;
    auto r2 = exaggerate(clip, meanFace(), at);
    ASSERT_FALSE(r2);
    EXPECT_NE(r2.error().message.find("--at is for stills"), std::string::npos) << r2.error().message;
}

} // namespace
} // namespace simplicia::faces
