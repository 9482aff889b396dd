// The editor's face commands (ui/face_commands.h) through the undo history: Detect face is one step, a slider drag
// (one drag id) is one step, and undo restores the exact previous project.
#include "core/footage.h"
#include "faces/face_features.h"
#include "faces/landmarks.h"
#include "ui/face_commands.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace simplicia::ui {
namespace {

const std::filesystem::path kSource = SIMPLICIA_SOURCE_DIR;

TEST(FaceCommands, DetectAndDragAreOneUndoStepEach)
{
    auto detector = faces::LandmarkDetector::load(faces::modelPath());
    ASSERT_TRUE(detector) << detector.error().message;
    auto found = faces::detectFaceInFile(*detector, kSource / "examples/faces/grace_hopper.jpg");
    ASSERT_TRUE(found) << found.error().message;
    Project start;
    ProjectImage img;
    img.id = "hopper";
    img.path = "faces/grace_hopper.jpg";
    start.images.push_back(img);
    Document doc(start, {});
    History history;
    ASSERT_TRUE(history.execute(doc, AddFace({"hopper"}, {found->face.landmarks}, found->width, found->height)));
    EXPECT_EQ(history.undoCount(), 1u);
    EXPECT_EQ(history.undoName(), "Detect face");
    const Project detected = doc.project();
    EXPECT_GT(detected.features.size(), 20u);

    // A drag of the slider: three commands with one drag id, then the drag ends.
    const std::uint64_t drag = history.newDragId();
    for (double k : {1.5, 2.0, 2.5}) {
        faces::ExaggerateOptions o;
        o.factor = k;
        ASSERT_TRUE(history.execute(doc, ExaggerateFace(detector->meanShape(), o, drag)));
    }
    history.endDrag();
    EXPECT_EQ(history.undoCount(), 2u);
    const auto factors = faces::estimateFactors(doc.project(), detector->meanShape(), "hopper", 0.0);
    EXPECT_NEAR(factors.at(""), 2.5, 1e-9);

    // Undo: the face itself again, exactly; undo again: the empty project.
    ASSERT_TRUE(history.undo(doc));
    EXPECT_EQ(doc.project(), detected);
    ASSERT_TRUE(history.undo(doc));
    EXPECT_EQ(doc.project(), start);

    // A bad command leaves the document alone: no image "nobody".
    faces::ExaggerateOptions bad;
    bad.imageId = "nobody";
    EXPECT_FALSE(history.execute(doc, ExaggerateFace(detector->meanShape(), bad)));
    EXPECT_EQ(doc.project(), start);
}

TEST(FaceCommands, TrackedFaceIsOneUndoStep)
{
    // Footage opened bare (no landmarks), then a tracked face: features, landmark keys and lost frames are one
    // step, undone exactly.
    auto mean = faces::readMeanShape(faces::modelPath());
    ASSERT_TRUE(mean) << mean.error().message;
    std::vector<std::vector<Vec2>> frames;
    for (int k = 0; k < 4; ++k) {
        std::vector<Vec2> f;
        for (const Vec2& p : *mean) {
            f.push_back(p * 200.0 + Vec2(100.0 + 2.0 * k, 100.0));
        }
        frames.push_back(std::move(f));
    }
    Project start;
    ProjectImage img;
    img.id = "clip";
    img.path = "clip.mp4";
    start.images.push_back(img);
    VideoClip clip;
    clip.fps = 25.0;
    clip.frames = 4;
    clip.width = 400;
    clip.height = 400;
    makeFootage(start, 0, clip);
    Document doc(start, {});
    History history;
    ASSERT_TRUE(history.execute(doc, AddTrackedFace("clip", frames, {{3, 3}}, 400, 400)));
    EXPECT_EQ(history.undoCount(), 1u);
    EXPECT_EQ(history.undoName(), "Detect face");
    EXPECT_EQ(doc.project().images[0].landmarkKeys.size(), 4u);
    EXPECT_EQ(doc.project().images[0].video->lost, (std::vector<std::pair<std::int64_t, std::int64_t>>{{3, 3}}));
    ASSERT_TRUE(history.undo(doc));
    EXPECT_EQ(doc.project(), start);
}

} // namespace
} // namespace simplicia::ui
