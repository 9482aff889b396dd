// The command layer of the editor, without a window: every command undoes to the exact previous project and redoes
// to the exact next (Project::operator==, so exact to the bit); drags coalesce into one undo step.
#include "ui/commands.h"

#include "core/project_io.h"
#include "core/track.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

namespace simplicia::ui {
namespace {

Project exampleProject()
{
    auto loaded =
        loadProject(std::filesystem::path(SIMPLICIA_SOURCE_DIR) / "examples/hopper_caricature.simplicia.json");
    EXPECT_TRUE(loaded.has_value()) << (loaded ? "" : loaded.error().message);
    return loaded ? loaded->project : Project{};
}

Feature lineFeature(Vec2 p, Vec2 q)
{
    Feature f;
    f.kind = SimplexKind::Line;
    f.source = {{"hopper", {p, q}}};
    GeometryKey key;
    key.points = {p, q};
    f.target = {key};
    return f;
}

/// Executes the command, then checks undo -> before, redo -> after, undo again -> before (and leaves it applied).
void expectExactUndoRedo(Document& doc, History& history, const Command& command)
{
    const Project before = doc.project();
    auto ok = history.execute(doc, command);
    ASSERT_TRUE(ok.has_value()) << command.name() << ": " << ok.error().message;
    const Project after = doc.project();
    ASSERT_NE(before, after) << command.name() << " changed nothing";
    ASSERT_TRUE(validateProject(after).has_value());
    ASSERT_TRUE(history.undo(doc));
    EXPECT_EQ(doc.project(), before) << "undo of " << command.name();
    ASSERT_TRUE(history.redo(doc));
    EXPECT_EQ(doc.project(), after) << "redo of " << command.name();
    ASSERT_TRUE(history.undo(doc));
    EXPECT_EQ(doc.project(), before);
    ASSERT_TRUE(history.redo(doc));
    EXPECT_EQ(doc.project(), after);
}

TEST(Commands, EveryCommandUndoesAndRedoesExactly)
{
    Document doc(exampleProject(), "hopper.simplicia.json");
    History history;
    std::vector<std::unique_ptr<Command>> commands;
    commands.push_back(std::make_unique<AddFeature>(lineFeature({100.0, 100.0}, {150.25, 120.5})));
    commands.push_back(std::make_unique<DeleteFeatures>(std::vector<std::string>{"nose", "hat"}));
    commands.push_back(std::make_unique<MoveVertices>(
        std::vector<VertexMove>{{{"mouth", Role::Target, "", 1}, {320.125, 299.0}},
                                {{"mouth", Role::Source, "hopper", 0}, {229.5, 288.0}}}));
    commands.push_back(std::make_unique<MoveVertices>(
        std::vector<VertexMove>{{{"anchor-top", Role::Target, "", 0}, {256.0, 10.0}}})); // an anchor gains a key
    WeightKernel hermite = defaultKernel(KernelKind::Hermite);
    hermite.mu = 33.0;
    commands.push_back(std::make_unique<SetFeatureWeight>("mouth", hermite));
    commands.push_back(std::make_unique<SetFeatureWeight>("chin", std::nullopt));
    Defaults d = doc.project().defaults;
    d.gridSpacing = 8.0;
    d.mapping = Mapping::Inverse;
    d.border = Border::Transparent;
    d.weight = defaultKernel(KernelKind::BeierNeely);
    commands.push_back(std::make_unique<SetDefaults>(d));
    commands.push_back(std::make_unique<Rename>("chin", "jaw-tip"));
    commands.push_back(std::make_unique<SetGroup>(std::vector<std::string>{"left-pupil", "right-pupil"}, "pupils"));
    commands.push_back(std::make_unique<Duplicate>(std::vector<std::string>{"left-brow"}, Vec2(0.0, 20.0)));
    commands.push_back(std::make_unique<Mirror>(std::vector<std::string>{"left-brow", "left-pupil"}, 262.0, true));
    commands.push_back(std::make_unique<Mirror>(std::vector<std::string>{"mouth"}, 262.0, false));
    ProjectImage second;
    second.path = "faces/grace_hopper.jpg";
    commands.push_back(std::make_unique<AddImage>(second));
    for (const auto& command : commands) {
        SCOPED_TRACE(command->name());
        expectExactUndoRedo(doc, history, *command);
    }
    EXPECT_EQ(history.undoCount(), commands.size());
    // Unwinding the whole history gives back the loaded project.
    while (history.undo(doc)) {
    }
    EXPECT_EQ(doc.project(), exampleProject());
    EXPECT_FALSE(doc.dirty());
}

TEST(Commands, SetSourcePlacesAFeatureOnASecondImageAndUndoes)
{
    Project p = exampleProject();
    ProjectImage b;
    b.id = "b";
    b.path = "faces/grace_hopper.jpg";
    p.images.push_back(b);
    Document doc(p, "");
    History history;
    expectExactUndoRedo(doc, history, SetSource("nose", "b", std::vector<Vec2>{{250.0, 200.0}, {251.0, 260.0}}));
    EXPECT_EQ(doc.project().features[0].source.size(), 2u);
    expectExactUndoRedo(doc, history, SetSource("nose", "b", std::nullopt));
    EXPECT_EQ(doc.project().features[0].source.size(), 1u);
    EXPECT_FALSE(history.execute(doc, SetSource("nose", "hopper", std::nullopt))) << "the last source stays";
    EXPECT_FALSE(history.execute(doc, SetSource("nose", "b", std::vector<Vec2>{{1.0, 2.0}})));
    EXPECT_FALSE(history.execute(doc, SetSource("nose", "zz", std::vector<Vec2>{{1.0, 2.0}, {3.0, 4.0}})));
}

TEST(Commands, AddImageMakesIdsUnique)
{
    Document doc(exampleProject(), "");
    History history;
    ProjectImage img;
    img.path = "faces/grace_hopper.jpg";
    ASSERT_TRUE(history.execute(doc, AddImage(img)));
    img.id = "hopper";
    ASSERT_TRUE(history.execute(doc, AddImage(img)));
    ASSERT_EQ(doc.project().images.size(), 3u);
    EXPECT_EQ(doc.project().images[1].id, "a");
    EXPECT_EQ(doc.project().images[2].id, "hopper-2"); // a second photo of the same name
    img.path.clear();
    EXPECT_FALSE(history.execute(doc, AddImage(img)));
}

TEST(Commands, ImageIdsAreNamedAfterTheirFiles)
{
    EXPECT_EQ(imageIdForFile("/photos/grace hopper.jpg"), "grace_hopper");
    EXPECT_EQ(imageIdForFile("faces/eileen_collins.JPG"), "eileen_collins");
    EXPECT_EQ(imageIdForFile("a-b.c.png"), "a-b_c");
    EXPECT_EQ(imageIdForFile(".png"), "_png"); // a dot file has no extension
    EXPECT_EQ(imageIdForFile(""), "image");
}

TEST(Commands, ImagePathsAreRewrittenForAnotherFolder)
{
    Project p = exampleProject();
    p.baseDir = "/work/projects/hopper";
    p.images[0].path = "faces/grace_hopper.jpg";
    ProjectImage elsewhere;
    elsewhere.id = "b";
    elsewhere.path = "/data/collins.jpg";
    p.images.push_back(elsewhere);
    int rewritten = -1;
    const Project up = withImagePathsFor(p, "/work/projects", &rewritten);
    EXPECT_EQ(rewritten, 1);
    EXPECT_EQ(up.images[0].path, "hopper/faces/grace_hopper.jpg");
    EXPECT_EQ(up.images[1].path, "/data/collins.jpg") << "absolute paths are kept";
    EXPECT_EQ(up.baseDir, std::filesystem::path("/work/projects"));
    EXPECT_EQ(up.resolvedImagePath(up.images[0]), p.resolvedImagePath(p.images[0]).lexically_normal());
    const Project side = withImagePathsFor(p, "/work/other/", &rewritten);
    EXPECT_EQ(side.images[0].path, "../projects/hopper/faces/grace_hopper.jpg");
    EXPECT_EQ(rewritten, 1);
    const Project same = withImagePathsFor(p, "/work/projects/hopper", &rewritten);
    EXPECT_EQ(same.images, p.images);
    EXPECT_EQ(rewritten, 0);
}

TEST(Commands, DragCoalescesIntoOneStep)
{
    Document doc(exampleProject(), "");
    History history;
    const Project start = doc.project();
    const std::uint64_t drag = history.newDragId();
    for (int i = 1; i <= 20; ++i) {
        MoveVertices move({{{"nose", Role::Target, "", 1}, {270.0 + i, 292.0 + 0.5 * i}}}, 0.0, drag);
        ASSERT_TRUE(history.execute(doc, move).has_value());
    }
    history.endDrag();
    EXPECT_EQ(history.undoCount(), 1u);
    const Project end = doc.project();
    EXPECT_EQ(doc.project().features[0].target[0].points[1], Vec2(290.0, 302.0));
    ASSERT_TRUE(history.undo(doc));
    EXPECT_EQ(doc.project(), start);
    ASSERT_TRUE(history.redo(doc));
    EXPECT_EQ(doc.project(), end);

    // The same drag id after endDrag() is a new step; so is another drag id.
    ASSERT_TRUE(history.execute(doc, MoveVertices({{{"nose", Role::Target, "", 1}, {1.0, 2.0}}}, 0.0, drag)));
    ASSERT_TRUE(
        history.execute(doc, MoveVertices({{{"nose", Role::Target, "", 1}, {3.0, 2.0}}}, 0.0, history.newDragId())));
    EXPECT_EQ(history.undoCount(), 3u);
}

TEST(Commands, DragBackToStartLeavesNoStep)
{
    Document doc(exampleProject(), "");
    History history;
    const Vec2 original = doc.project().features[0].target[0].points[0];
    const std::uint64_t drag = history.newDragId();
    ASSERT_TRUE(history.execute(doc, MoveVertices({{{"nose", Role::Target, "", 0}, {1.0, 1.0}}}, 0.0, drag)));
    ASSERT_TRUE(history.execute(doc, MoveVertices({{{"nose", Role::Target, "", 0}, original}}, 0.0, drag)));
    EXPECT_EQ(history.undoCount(), 0u);
    EXPECT_FALSE(doc.dirty());
}

TEST(Commands, FailedCommandChangesNothing)
{
    Document doc(exampleProject(), "");
    History history;
    ASSERT_TRUE(history.execute(doc, Rename("nose", "snout")));
    ASSERT_TRUE(history.undo(doc));
    const Project before = doc.project();
    // A degenerate source line, a duplicate id, an unknown feature, a bad kernel, a too fine grid.
    EXPECT_FALSE(history.execute(doc, AddFeature(lineFeature({10.0, 10.0}, {10.0, 10.0}))));
    EXPECT_FALSE(history.execute(doc, Rename("nose", "mouth")));
    EXPECT_FALSE(history.execute(doc, DeleteFeatures({"no-such"})));
    WeightKernel bad = defaultKernel(KernelKind::Exp);
    bad.mu = -1.0;
    EXPECT_FALSE(history.execute(doc, SetFeatureWeight("nose", bad)));
    Defaults d = doc.project().defaults;
    d.gridSpacing = 0.1;
    EXPECT_FALSE(history.execute(doc, SetDefaults(d)));
    EXPECT_FALSE(history.execute(doc, MoveVertices({{{"mouth", Role::Source, "hopper", 1}, {228.0, 287.0}}})));
    EXPECT_FALSE(history.execute(doc, MoveVertices({{{"chin", Role::Source, "hopper", 2}, {263.0, 313.0}}})))
        << "a collinear source triangle";
    EXPECT_FALSE(history.execute(doc, MoveVertices({{{"nose", Role::Target, "", 0}, {std::nan(""), 1.0}}})));
    EXPECT_EQ(doc.project(), before);
    EXPECT_TRUE(history.canRedo()) << "a failed command keeps the redo list";
}

TEST(Commands, NewCommandClearsRedo)
{
    Document doc(exampleProject(), "");
    History history;
    ASSERT_TRUE(history.execute(doc, Rename("nose", "snout")));
    ASSERT_TRUE(history.undo(doc));
    EXPECT_TRUE(history.canRedo());
    ASSERT_TRUE(history.execute(doc, Rename("mouth", "lips")));
    EXPECT_FALSE(history.canRedo());
    EXPECT_EQ(history.undoName(), "Rename");
}

TEST(Commands, AddFeatureMakesIdsUnique)
{
    Document doc(exampleProject(), "");
    History history;
    const std::size_t n = doc.project().features.size();
    ASSERT_TRUE(history.execute(doc, AddFeature(lineFeature({1.0, 1.0}, {50.0, 1.0}))));
    ASSERT_TRUE(history.execute(doc, AddFeature(lineFeature({1.0, 5.0}, {50.0, 5.0}))));
    Feature named = lineFeature({1.0, 9.0}, {50.0, 9.0});
    named.id = "nose";
    ASSERT_TRUE(history.execute(doc, AddFeature(named)));
    ASSERT_EQ(doc.project().features.size(), n + 3);
    EXPECT_EQ(doc.project().features[n].id, "line");
    EXPECT_EQ(doc.project().features[n + 1].id, "line-2");
    EXPECT_EQ(doc.project().features[n + 2].id, "nose-2");
}

TEST(Commands, MirrorCopiesAcrossTheAxis)
{
    Document doc(exampleProject(), "");
    History history;
    ASSERT_TRUE(history.execute(doc, Mirror({"left-brow"}, 262.0, true)));
    const int i = featureIndex(doc.project(), "right-brow-2"); // "right-brow" exists, so the copy gets a suffix
    ASSERT_GE(i, 0);
    const Feature& m = doc.project().features[static_cast<std::size_t>(i)];
    const Feature& src = doc.project().features[static_cast<std::size_t>(featureIndex(doc.project(), "left-brow"))];
    for (std::size_t v = 0; v < 2; ++v) {
        EXPECT_DOUBLE_EQ(m.source[0].second[v].x, 2.0 * 262.0 - src.source[0].second[v].x);
        EXPECT_DOUBLE_EQ(m.source[0].second[v].y, src.source[0].second[v].y);
        EXPECT_DOUBLE_EQ(m.target[0].points[v].x, 2.0 * 262.0 - src.target[0].points[v].x);
    }
    EXPECT_EQ(m.group, src.group);
}

TEST(Commands, MoveTargetAtANewTimeAddsAKeyAndKeepsTheOthers)
{
    Project p = exampleProject();
    p.duration = 2.0;
    Document doc(p, "");
    History history;
    const Feature before = doc.project().features[0];
    const std::vector<Vec2> atOne = evaluateTarget(doc.project(), before, 1.0);
    ASSERT_TRUE(history.execute(doc, MoveVertices({{{"nose", Role::Target, "", 0}, {250.0, 200.0}}}, 1.0)));
    const Feature& after = doc.project().features[0];
    ASSERT_EQ(after.target.size(), 2u);
    EXPECT_EQ(after.target[0], before.target[0]);
    EXPECT_DOUBLE_EQ(after.target[1].t, 1.0);
    EXPECT_EQ(after.target[1].points[0], Vec2(250.0, 200.0));
    EXPECT_EQ(after.target[1].points[1], atOne[1]);
}

// --- Correcting tracked footage ----------------------------------------------------------------------------------

constexpr int kClipFrames = 20;
constexpr double kClipFps = 25.0;

/// Landmark i of frame k of a made-up tracked clip: a row of points drifting down a pixel a frame.
Vec2 trackedPoint(int i, int k)
{
    return Vec2(20.0 + 2.0 * i + 0.25 * (i % 5), 50.0 + 3.0 * (i % 7) + k);
}

/// A footage project as `simplicia landmarks` writes one (no file is read: commands decode nothing): landmark keys
/// on every frame and three features keyed likewise, two of them ending at landmark 19, targets `from` the clip.
Project footageProject()
{
    Project p;
    p.fps = kClipFps;
    p.duration = (kClipFrames - 1) / kClipFps;
    ProjectImage img;
    img.id = "clip";
    img.path = "clip.mp4";
    img.video = VideoClip{kClipFps, kClipFrames, 200, 200, {}};
    for (int k = 0; k < kClipFrames; ++k) {
        std::vector<Vec2> points;
        for (int i = 0; i < 68; ++i) {
            points.push_back(trackedPoint(i, k));
        }
        img.landmarkKeys.push(k / kClipFps, points);
    }
    img.landmarks = img.landmarkKeys.pointsCopy(0);
    p.images = {img};
    const std::pair<const char*, std::vector<int>> specs[] = {{"left-brow-outer", {17, 19}},
                                                              {"left-brow-inner", {19, 21}},
                                                              {"nose-tip", {30}}};
    for (const auto& [id, ids] : specs) {
        Feature f;
        f.id = id;
        f.kind = ids.size() == 2 ? SimplexKind::Line : SimplexKind::Point;
        f.landmarkIds = ids;
        PointKeys keys;
        for (int k = 0; k < kClipFrames; ++k) {
            std::vector<Vec2> points;
            for (int i : ids) {
                points.push_back(trackedPoint(i, k));
            }
            keys.push(k / kClipFps, points);
        }
        f.setSourceKeys("clip", keys);
        GeometryKey target;
        target.from = "clip";
        f.target = {target};
        p.features.push_back(f);
    }
    return p;
}

const PointKeys& keysOf(const Project& p, const std::string& featureId)
{
    return *p.features[static_cast<std::size_t>(featureIndex(p, featureId))].sourceKeysOn("clip");
}

TEST(Commands, CorrectionWeightIsARaisedCosineOverSixFrames)
{
    EXPECT_EQ(correctionWeight(0.0), 1.0);
    EXPECT_NEAR(correctionWeight(1.0), (1.0 + std::sqrt(3.0) / 2.0) / 2.0, 1e-15);
    EXPECT_NEAR(correctionWeight(-2.0), 0.75, 1e-15);
    EXPECT_NEAR(correctionWeight(3.0), 0.5, 1e-15);
    EXPECT_NEAR(correctionWeight(4.0), 0.25, 1e-15);
    EXPECT_NEAR(correctionWeight(5.0), (1.0 - std::sqrt(3.0) / 2.0) / 2.0, 1e-15);
    EXPECT_EQ(correctionWeight(6.0), 0.0);
    EXPECT_EQ(correctionWeight(-40.0), 0.0);
}

TEST(Commands, DraggingATrackedLandmarkCorrectsItsFrameAndEasesOut)
{
    const Project start = footageProject();
    ASSERT_TRUE(validateProject(start).has_value()) << validateProject(start).error().message;
    Document doc(start, "");
    History history;
    constexpr int kFrame = 10;
    const double t = kFrame / kClipFps;
    const Vec2 delta(3.0, -2.0);
    const Vec2 to = trackedPoint(19, kFrame) + delta;
    // Vertex 1 of left-brow-outer is landmark 19, at the playhead on frame 10.
    expectExactUndoRedo(doc, history, MoveVertices({{{"left-brow-outer", Role::Source, "clip", 1}, to}}, t));
    const Project& p = doc.project();
    // The landmark moves wherever it is: both brow lines end at it, and the image's landmark keys hold it.
    const PointKeys& outer = keysOf(p, "left-brow-outer");
    const PointKeys& inner = keysOf(p, "left-brow-inner");
    const PointKeys& marks = p.images[0].landmarkKeys;
    ASSERT_EQ(outer.size(), static_cast<std::size_t>(kClipFrames)) << "no key is added on a frame that has one";
    EXPECT_EQ(outer[kFrame].points[1], to) << "the corrected frame is where it was dragged, exactly";
    for (int k = 0; k < kClipFrames; ++k) {
        SCOPED_TRACE("frame " + std::to_string(k));
        const double w = correctionWeight(k - kFrame);
        const Vec2 expected = trackedPoint(19, k) + w * delta;
        const auto u = static_cast<std::size_t>(k);
        if (std::abs(k - kFrame) >= kCorrectionFrames) {
            EXPECT_EQ(outer[u].points[1], trackedPoint(19, k)) << "beyond the falloff nothing moves, to the bit";
            EXPECT_EQ(inner[u].points[0], trackedPoint(19, k));
            EXPECT_EQ(marks[u].points[19], trackedPoint(19, k));
        } else {
            EXPECT_NEAR(outer[u].points[1].x, expected.x, 1e-12);
            EXPECT_NEAR(outer[u].points[1].y, expected.y, 1e-12);
            EXPECT_NEAR(inner[u].points[0].x, expected.x, 1e-12);
            EXPECT_NEAR(inner[u].points[0].y, expected.y, 1e-12);
            EXPECT_NEAR(marks[u].points[19].x, expected.x, 1e-12);
            EXPECT_NEAR(marks[u].points[19].y, expected.y, 1e-12);
        }
        // The other landmarks stay.
        EXPECT_EQ(outer[u].points[0], trackedPoint(17, k));
        EXPECT_EQ(inner[u].points[1], trackedPoint(21, k));
        EXPECT_EQ(marks[u].points[17], trackedPoint(17, k));
        EXPECT_EQ(keysOf(p, "nose-tip")[u].points[0], trackedPoint(30, k));
    }
    EXPECT_NEAR(outer[kFrame + 3].points[1].x, trackedPoint(19, kFrame + 3).x + 1.5, 1e-12) << "half at 3 frames";
    // The source at the playhead is the corrected one (what the canvas shows and the render warps from).
    EXPECT_EQ(p.features[0].sourceAt("clip", t)[1], to);
    // One undo gives back the project to the byte.
    ASSERT_TRUE(history.undo(doc));
    EXPECT_EQ(serializeProject(doc.project()), serializeProject(start));
}

TEST(Commands, ADragOfATrackedLandmarkIsOneUndoStep)
{
    const Project start = footageProject();
    Document doc(start, "");
    History history;
    const double t = 4.0 / kClipFps;
    const std::uint64_t drag = history.newDragId();
    const VertexRef ref{"nose-tip", Role::Source, "clip", 0};
    // Mouse moves of one drag: each moves the rest of the way, and the neighbours by the weight of each step.
    for (const Vec2 step : {Vec2(1.0, 0.0), Vec2(2.0, 1.0), Vec2(4.0, -3.0)}) {
        ASSERT_TRUE(history.execute(doc, MoveVertices({{ref, trackedPoint(30, 4) + step}}, t, drag)));
    }
    history.endDrag();
    EXPECT_EQ(history.undoCount(), 1u);
    const PointKeys& keys = keysOf(doc.project(), "nose-tip");
    EXPECT_EQ(keys[4].points[0], trackedPoint(30, 4) + Vec2(4.0, -3.0));
    // Frame 0 is 4 frames back: a quarter of the whole displacement (the steps add up), and `landmarks`, the first
    // key's, follows it.
    EXPECT_NEAR(keys[0].points[0].x, trackedPoint(30, 0).x + 1.0, 1e-12);
    EXPECT_NEAR(keys[0].points[0].y, trackedPoint(30, 0).y - 0.75, 1e-12);
    EXPECT_EQ(doc.project().features[2].source[0].second, keys.pointsCopy(0)) << "`source` is the first key's";
    EXPECT_EQ(doc.project().images[0].landmarks[30], doc.project().images[0].landmarkKeys[0].points[30]);
    EXPECT_NEAR(doc.project().images[0].landmarks[30].x, trackedPoint(30, 0).x + 1.0, 1e-12);
    EXPECT_EQ(keys[10].points[0], trackedPoint(30, 10));
    ASSERT_TRUE(history.undo(doc));
    EXPECT_EQ(serializeProject(doc.project()), serializeProject(start));
}

TEST(Commands, ACorrectionBetweenFramesKeysThePlayhead)
{
    Document doc(footageProject(), "");
    History history;
    const double t = 7.5 / kClipFps; // half way between frames 7 and 8
    const VertexRef ref{"nose-tip", Role::Source, "clip", 0};
    const Vec2 at = doc.project().features[2].sourceAt("clip", t)[0];
    expectExactUndoRedo(doc, history, MoveVertices({{ref, at + Vec2(0.0, 2.0)}}, t));
    const PointKeys& keys = keysOf(doc.project(), "nose-tip");
    ASSERT_EQ(keys.size(), static_cast<std::size_t>(kClipFrames + 1));
    EXPECT_DOUBLE_EQ(keys[8].t, t);
    EXPECT_EQ(keys[8].points[0], at + Vec2(0.0, 2.0));
    // Frames 7 and 8 are half a frame away.
    EXPECT_NEAR(keys[7].points[0].y, trackedPoint(30, 7).y + 2.0 * correctionWeight(0.5), 1e-12);
    EXPECT_NEAR(keys[9].points[0].y, trackedPoint(30, 8).y + 2.0 * correctionWeight(0.5), 1e-12);
}

TEST(Commands, ACorrectionThatWouldCollapseALineIsRefused)
{
    Document doc(footageProject(), "");
    History history;
    const Project before = doc.project();
    // Vertex 1 of left-brow-outer onto its vertex 0 at frame 5.
    auto moved =
        history.execute(doc, MoveVertices({{{"left-brow-outer", Role::Source, "clip", 1}, trackedPoint(17, 5)}},
                                          5.0 / kClipFps));
    EXPECT_FALSE(moved.has_value());
    EXPECT_EQ(doc.project(), before);
}

TEST(Commands, DirtyFollowsTheSavedState)
{
    Document doc(exampleProject(), "x.simplicia.json");
    History history;
    EXPECT_FALSE(doc.dirty());
    ASSERT_TRUE(history.execute(doc, Rename("nose", "snout")));
    EXPECT_TRUE(doc.dirty());
    doc.markSaved();
    EXPECT_FALSE(doc.dirty());
    ASSERT_TRUE(history.undo(doc));
    EXPECT_TRUE(doc.dirty());
    ASSERT_TRUE(history.redo(doc));
    EXPECT_FALSE(doc.dirty());
}

} // namespace
} // namespace simplicia::ui
