// The editor's face commands (ui/face_commands.h) through the undo history: Detect face is one step, a slider drag
// (one drag id) is one step, and undo restores the exact previous project.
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

} // namespace
} // namespace simplicia::ui
