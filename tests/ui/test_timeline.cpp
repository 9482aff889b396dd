// Timeline commands without a window: keys added, deleted, moved (one undo step per drag), interpolation, motion,
// blend weights, fps and duration; every one undoes to the exact previous project and redoes to the exact next.
#include "ui/commands.h"
#include "ui/curves.h"

#include "core/frame.h"
#include "core/project_io.h"
#include "core/track.h"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

namespace simplicia::ui {
namespace {

Project loadExample(const char* name)
{
    auto loaded = loadProject(std::filesystem::path(SIMPLICIA_SOURCE_DIR) / "examples" / name);
    EXPECT_TRUE(loaded.has_value()) << (loaded ? "" : loaded.error().message);
    return loaded ? loaded->project : Project{};
}

Project animated()
{
    return loadExample("hopper_animated.simplicia.json"); // nose, ... keyed at 0, 1.5, 3 s; 30 fps, 3 s
}

Project morph()
{
    return loadExample("hopper_collins_morph.simplicia.json"); // blend keys at 0 and 3 s
}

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
}

const Feature& feature(const Project& p, const std::string& id)
{
    return p.features[static_cast<std::size_t>(featureIndex(p, id))];
}

TEST(Timeline, EveryTimelineCommandUndoesAndRedoesExactly)
{
    Document doc(morph(), "morph.simplicia.json");
    History history;
    std::vector<std::unique_ptr<Command>> commands;
    commands.push_back(std::make_unique<AddKey>("nose", 1.0));
    commands.push_back(std::make_unique<MoveKey>("nose", 1.0, 2.0));
    commands.push_back(std::make_unique<SetKeyInterp>("nose", 2.0, Interp::Smooth));
    commands.push_back(std::make_unique<SetKeyMotion>("nose", 2.0, Motion::Rigid, 2));
    commands.push_back(std::make_unique<DeleteKey>("nose", 2.0));
    commands.push_back(std::make_unique<AddKey>(kBlendTrack, 1.5));
    commands.push_back(
        std::make_unique<SetBlendWeights>(1.5, std::vector<std::pair<std::string, double>>{{"hopper", 0.25},
                                                                                           {"collins", 0.75}}));
    commands.push_back(std::make_unique<MoveKey>(kBlendTrack, 1.5, 1.0));
    commands.push_back(std::make_unique<SetKeyInterp>(kBlendTrack, 1.0, Interp::Hold));
    commands.push_back(std::make_unique<DeleteKey>(kBlendTrack, 1.0));
    commands.push_back(std::make_unique<SetFps>(24.0));
    commands.push_back(std::make_unique<SetDuration>(5.0));
    commands.push_back(
        std::make_unique<MoveVertices>(std::vector<VertexMove>{{{"nose", Role::Target, "", 0}, {300.0, 310.0}}}, 2.5, 0,
                                       true));
    for (const auto& command : commands) {
        expectExactUndoRedo(doc, history, *command);
    }
    EXPECT_EQ(history.undoCount(), commands.size());
    while (history.undo(doc)) {
    }
    EXPECT_EQ(doc.project(), morph());
}

TEST(Timeline, AddKeyHoldsTheEvaluatedTargetSoThePictureDoesNotChange)
{
    Document doc(animated(), "");
    History history;
    const std::vector<Vec2> at = evaluateTarget(doc.project(), feature(doc.project(), "nose"), 0.7);
    ASSERT_TRUE(history.execute(doc, AddKey("nose", 0.7)).has_value());
    const Feature& nose = feature(doc.project(), "nose");
    ASSERT_EQ(nose.target.size(), 4u);
    EXPECT_EQ(nose.target[1].t, 0.7);
    EXPECT_EQ(nose.target[1].points, at);
    EXPECT_EQ(keyTimes(doc.project(), "nose"), (std::vector<double>{0.0, 0.7, 1.5, 3.0}));
    // A second key at the same time is refused, and changes nothing.
    const Project before = doc.project();
    EXPECT_FALSE(history.execute(doc, AddKey("nose", 0.7)).has_value());
    EXPECT_FALSE(history.execute(doc, AddKey("no-such-feature", 1.0)).has_value());
    EXPECT_FALSE(history.execute(doc, AddKey("nose", -1.0)).has_value());
    EXPECT_EQ(doc.project(), before);
}

TEST(Timeline, AddKeyToAnAnchorStartsItsTrack)
{
    Document doc(loadExample("hopper_caricature.simplicia.json"), "");
    History history;
    ASSERT_TRUE(feature(doc.project(), "anchor-left").target.empty());
    const std::vector<Vec2> held = evaluateTarget(doc.project(), feature(doc.project(), "anchor-left"), 0.0);
    expectExactUndoRedo(doc, history, AddKey("anchor-left", 0.0));
    ASSERT_EQ(feature(doc.project(), "anchor-left").target.size(), 1u);
    EXPECT_EQ(feature(doc.project(), "anchor-left").target[0].points, held);
    // Deleting the only key makes it an anchor again.
    expectExactUndoRedo(doc, history, DeleteKey("anchor-left", 0.0));
    EXPECT_TRUE(feature(doc.project(), "anchor-left").target.empty());
}

TEST(Timeline, BlendKeyTakesTheBlendAtItsTime)
{
    Document doc(morph(), "");
    History history;
    const std::vector<double> w = blendWeights(doc.project(), 1.5);
    ASSERT_TRUE(history.execute(doc, AddKey(kBlendTrack, 1.5)).has_value());
    ASSERT_EQ(doc.project().blend.size(), 3u);
    const BlendKey& key = doc.project().blend[1];
    EXPECT_EQ(key.t, 1.5);
    ASSERT_EQ(key.weights.size(), 2u);
    EXPECT_EQ(key.weights[0].second, w[0]);
    EXPECT_EQ(key.weights[1].second, w[1]);
    // All-zero weights, a negative one and an unknown image are refused.
    EXPECT_FALSE(history.execute(doc, SetBlendWeights(1.5, {{"hopper", 0.0}, {"collins", 0.0}})).has_value());
    EXPECT_FALSE(history.execute(doc, SetBlendWeights(1.5, {{"hopper", -1.0}, {"collins", 1.0}})).has_value());
    EXPECT_FALSE(history.execute(doc, SetBlendWeights(1.5, {{"nobody", 1.0}})).has_value());
    EXPECT_FALSE(history.execute(doc, SetBlendWeights(0.5, {{"hopper", 1.0}})).has_value()); // no key at 0.5
}

TEST(Timeline, CopiedKeysPasteAtAnotherTimeAndOntoAnotherFeature)
{
    Document doc(animated(), "");
    History history;
    const Feature nose = feature(doc.project(), "nose");
    ASSERT_GE(nose.target.size(), 2u);
    // The nose's key at 1.5 s, pasted at 2.2 s: a new key with the same geometry, interpolation and motion.
    auto clip = copyKey(doc.project(), "nose", 1.5);
    ASSERT_TRUE(clip);
    EXPECT_EQ(clip->geometry, nose.target[1]);
    EXPECT_FALSE(copyKey(doc.project(), "nose", 0.7)); // no key there
    expectExactUndoRedo(doc, history, PasteKey("nose", 2.2, *clip));
    const Feature& pasted = feature(doc.project(), "nose");
    ASSERT_EQ(pasted.target.size(), nose.target.size() + 1);
    EXPECT_EQ(keyTimes(doc.project(), "nose"), (std::vector<double>{0.0, 1.5, 2.2, 3.0}));
    GeometryKey want = nose.target[1];
    want.t = 2.2;
    EXPECT_EQ(pasted.target[2], want);
    // Pasting onto an existing key replaces it (at its own time).
    auto first = copyKey(doc.project(), "nose", 0.0);
    ASSERT_TRUE(first);
    expectExactUndoRedo(doc, history, PasteKey("nose", 3.0, *first));
    EXPECT_EQ(feature(doc.project(), "nose").target.back().points, nose.target.front().points);
    EXPECT_EQ(feature(doc.project(), "nose").target.size(), nose.target.size() + 1);
    // Onto another feature of the same kind; refused onto the blend track, a point, or an unknown feature.
    std::string otherLine;
    std::string point;
    for (const Feature& f : doc.project().features) {
        if (f.id != "nose" && f.kind == nose.kind && otherLine.empty()) {
            otherLine = f.id;
        }
        if (f.kind == SimplexKind::Point && point.empty()) {
            point = f.id;
        }
    }
    ASSERT_FALSE(otherLine.empty());
    expectExactUndoRedo(doc, history, PasteKey(otherLine, 0.5, *clip));
    EXPECT_EQ(evaluateTarget(doc.project(), feature(doc.project(), otherLine), 0.5), nose.target[1].points);
    const Project before = doc.project();
    EXPECT_FALSE(history.execute(doc, PasteKey(kBlendTrack, 1.0, *clip)).has_value());
    EXPECT_FALSE(history.execute(doc, PasteKey("no-such-feature", 1.0, *clip)).has_value());
    EXPECT_FALSE(history.execute(doc, PasteKey("nose", -1.0, *clip)).has_value());
    if (!point.empty() && nose.kind != SimplexKind::Point) {
        EXPECT_FALSE(history.execute(doc, PasteKey(point, 1.0, *clip)).has_value());
    }
    EXPECT_EQ(doc.project(), before);
}

TEST(Timeline, CopiedBlendKeysPasteOnTheBlendTrack)
{
    Document doc(morph(), "");
    History history;
    auto clip = copyKey(doc.project(), kBlendTrack, 0.0);
    ASSERT_TRUE(clip);
    EXPECT_TRUE(clip->blend);
    expectExactUndoRedo(doc, history, PasteKey(kBlendTrack, 2.0, *clip));
    ASSERT_EQ(doc.project().blend.size(), 3u);
    EXPECT_EQ(doc.project().blend[1].t, 2.0);
    EXPECT_EQ(doc.project().blend[1].weights, doc.project().blend[0].weights);
    EXPECT_FALSE(history.execute(doc, PasteKey("nose", 1.0, *clip)).has_value());
}

TEST(Timeline, CurvesOfAMorphAreItsEaseForTheWarpAndTheDissolve)
{
    // Every target eases from Hopper's geometry at 0 s to Collins's at 3 s, and the blend eases likewise. For the
    // features with vertex motion the warp curve is the ease profile 3s^2 - 2s^3 itself (all their vertices move in
    // proportion; 1e-9), and so is Collins's weight. With the nose and mouth too (rigid motion: not in
    // proportion) it still runs from 0 to 1, never backwards, within 0.02 of the ease.
    const Project p = morph();
    const TimelineCurves c = timelineCurves(p, {"left-pupil", "right-pupil", "left-brow", "right-brow", "chin"}, 31);
    const TimelineCurves all = timelineCurves(p, {}, 31);
    ASSERT_EQ(c.times.size(), 31u);
    ASSERT_EQ(c.blend.size(), 2u);
    EXPECT_GT(c.warpMaxPixels, 5.0);
    for (std::size_t i = 0; i < c.times.size(); ++i) {
        const double s = c.times[i] / p.duration;
        const double ease = easeProfile(Interp::Ease, s);
        EXPECT_NEAR(c.warp[i], ease, 1e-9) << "t = " << c.times[i];
        EXPECT_NEAR(c.blend[1][i], ease, 1e-9) << "t = " << c.times[i];
        EXPECT_NEAR(c.blend[0][i] + c.blend[1][i], 1.0, 1e-12);
        EXPECT_NEAR(all.warp[i], ease, 0.02) << "t = " << c.times[i];
        if (i > 0) {
            EXPECT_GE(all.warp[i], all.warp[i - 1]) << "t = " << c.times[i];
        }
    }
    EXPECT_EQ(all.warp.front(), 0.0);
    EXPECT_EQ(all.warp.back(), 1.0);
    EXPECT_EQ(c.warpKeys, (std::vector<double>{0.0, 3.0}));
    EXPECT_EQ(c.blendKeys, (std::vector<double>{0.0, 3.0}));
    // One feature only; an unknown one covers nothing, so its curve is flat.
    EXPECT_NEAR(timelineCurves(p, {p.features.front().id}, 5).warp[2], easeProfile(Interp::Ease, 0.5), 1e-9);
    const TimelineCurves none = timelineCurves(p, {"no-such-feature"}, 5);
    EXPECT_EQ(none.warpMaxPixels, 0.0);
    EXPECT_TRUE(none.warpKeys.empty());
}

TEST(Timeline, MoveKeyKeepsKeysStrictlyOrdered)
{
    Document doc(animated(), "");
    History history;
    const Project before = doc.project();
    EXPECT_FALSE(history.execute(doc, MoveKey("nose", 1.5, 3.0)).has_value()); // onto the next key
    EXPECT_FALSE(history.execute(doc, MoveKey("nose", 1.5, 3.5)).has_value()); // past it
    EXPECT_FALSE(history.execute(doc, MoveKey("nose", 1.5, 0.0)).has_value());
    EXPECT_FALSE(history.execute(doc, MoveKey("nose", 0.0, -0.5)).has_value());
    EXPECT_FALSE(history.execute(doc, MoveKey("nose", 1.0, 1.2)).has_value()); // no key at 1.0
    EXPECT_EQ(doc.project(), before);
    EXPECT_EQ(history.undoCount(), 0u);
    // clampKeyTime gives the nearest time that keeps one frame from each neighbour.
    EXPECT_DOUBLE_EQ(clampKeyTime(doc.project(), "nose", 1.5, 5.0), 3.0 - 1.0 / 30.0);
    EXPECT_DOUBLE_EQ(clampKeyTime(doc.project(), "nose", 1.5, -2.0), 1.0 / 30.0);
    EXPECT_DOUBLE_EQ(clampKeyTime(doc.project(), "nose", 1.5, 2.0), 2.0);
    EXPECT_DOUBLE_EQ(clampKeyTime(doc.project(), "nose", 0.0, -2.0), 0.0);
    EXPECT_DOUBLE_EQ(clampKeyTime(doc.project(), "nose", 3.0, 9.0), 9.0);
    ASSERT_TRUE(history.execute(doc, MoveKey("nose", 1.5, clampKeyTime(doc.project(), "nose", 1.5, 5.0))).has_value());
    EXPECT_EQ(keyTimes(doc.project(), "nose").size(), 3u);
    EXPECT_TRUE(validateProject(doc.project()).has_value());
}

TEST(Timeline, KeyDragIsOneUndoStep)
{
    Document doc(animated(), "");
    History history;
    const Project before = doc.project();
    const std::uint64_t drag = history.newDragId();
    double at = 1.5;
    for (double to : {1.6, 1.8, 2.0, 2.2}) {
        ASSERT_TRUE(history.execute(doc, MoveKey("nose", at, to, drag)).has_value());
        at = to;
    }
    history.endDrag();
    EXPECT_EQ(history.undoCount(), 1u);
    EXPECT_EQ(feature(doc.project(), "nose").target[1].t, 2.2);
    const Project after = doc.project();
    ASSERT_TRUE(history.undo(doc));
    EXPECT_EQ(doc.project(), before);
    ASSERT_TRUE(history.redo(doc));
    EXPECT_EQ(doc.project(), after);
    // A second drag with a fresh id is a second step.
    const std::uint64_t drag2 = history.newDragId();
    ASSERT_TRUE(history.execute(doc, MoveKey("nose", 2.2, 2.4, drag2)).has_value());
    history.endDrag();
    EXPECT_EQ(history.undoCount(), 2u);
}

TEST(Timeline, MotionAndInterp)
{
    Document doc(animated(), "");
    History history;
    expectExactUndoRedo(doc, history, SetKeyMotion("nose", 1.5, Motion::Rigid, -3));
    EXPECT_EQ(feature(doc.project(), "nose").target[1].motion, Motion::Rigid);
    EXPECT_EQ(feature(doc.project(), "nose").target[1].spin, -3);
    expectExactUndoRedo(doc, history, SetKeyInterp("nose", 3.0, Interp::Ease));
    EXPECT_EQ(feature(doc.project(), "nose").target[2].interp, Interp::Ease);
    // Rigid motion of a point is refused, as the format says.
    Document pupils(morph(), "");
    EXPECT_FALSE(history.execute(pupils, SetKeyMotion("left-pupil", 3.0, Motion::Rigid)).has_value());
    EXPECT_FALSE(history.execute(pupils, SetKeyMotion("", 3.0, Motion::Vertex)).has_value()); // no feature
    EXPECT_FALSE(history.execute(pupils, SetKeyMotion("nose", 3.0, Motion::Rigid, 2000000)).has_value());
}

TEST(Timeline, FpsAndDuration)
{
    Document doc(animated(), "");
    History history;
    expectExactUndoRedo(doc, history, SetFps(12.5));
    EXPECT_EQ(doc.project().fps, 12.5);
    expectExactUndoRedo(doc, history, SetDuration(0.0));
    EXPECT_EQ(doc.project().frameCount(), 1);
    const Project before = doc.project();
    EXPECT_FALSE(history.execute(doc, SetFps(0.0)).has_value());
    EXPECT_FALSE(history.execute(doc, SetFps(-30.0)).has_value());
    EXPECT_FALSE(history.execute(doc, SetDuration(-1.0)).has_value());
    EXPECT_FALSE(history.execute(doc, SetDuration(1e9)).has_value()); // more than kMaxFrames
    EXPECT_EQ(doc.project(), before);
    // A drag of the duration field is one step.
    const std::uint64_t drag = history.newDragId();
    const std::size_t steps = history.undoCount();
    for (double d : {1.0, 2.0, 3.0}) {
        ASSERT_TRUE(history.execute(doc, SetDuration(d, drag)).has_value());
    }
    EXPECT_EQ(history.undoCount(), steps + 1);
}

TEST(Timeline, AutoKeyCreatesAKeyAtTheTimeOfTheMove)
{
    Document doc(animated(), "");
    History history;
    const VertexRef ref{"nose", Role::Target, "", 1};
    ASSERT_TRUE(history.execute(doc, MoveVertices({{ref, {400.0, 420.0}}}, 2.0, 0, true)).has_value());
    const Feature& nose = feature(doc.project(), "nose");
    EXPECT_EQ(keyTimes(doc.project(), "nose"), (std::vector<double>{0.0, 1.5, 2.0, 3.0}));
    EXPECT_EQ(nose.target[2].points[1], Vec2(400.0, 420.0));
    EXPECT_EQ(evaluateTarget(doc.project(), nose, 2.0)[1], Vec2(400.0, 420.0));
    // Moving again at the same time edits that key.
    ASSERT_TRUE(history.execute(doc, MoveVertices({{ref, {401.0, 421.0}}}, 2.0, 0, true)).has_value());
    EXPECT_EQ(keyTimes(doc.project(), "nose").size(), 4u);
    EXPECT_EQ(feature(doc.project(), "nose").target[2].points[1], Vec2(401.0, 421.0));
}

TEST(Timeline, WithoutAutoKeyAMoveEditsTheKeyInEffect)
{
    Document doc(animated(), "");
    History history;
    const VertexRef ref{"nose", Role::Target, "", 0};
    const Project before = doc.project();
    expectExactUndoRedo(doc, history, MoveVertices({{ref, {123.0, 234.0}}}, 2.0, 0, false));
    const Feature& nose = feature(doc.project(), "nose");
    EXPECT_EQ(keyTimes(doc.project(), "nose"), (std::vector<double>{0.0, 1.5, 3.0})); // no new key
    EXPECT_EQ(nose.target[1].points[0], Vec2(123.0, 234.0));                          // the key at 1.5 s
    EXPECT_EQ(nose.target[0], feature(before, "nose").target[0]);
    EXPECT_EQ(nose.target[2], feature(before, "nose").target[2]);
    // Before the first key, the first key is edited.
    Document early(animated(), "");
    ASSERT_TRUE(history.execute(early, MoveVertices({{ref, {5.0, 6.0}}}, 0.0, 0, false)).has_value());
    EXPECT_EQ(feature(early.project(), "nose").target[0].points[0], Vec2(5.0, 6.0));
}

// A track is a feature's or the blend's, never a string that means the blend when empty: an empty feature id is a
// feature that does not exist.
TEST(Timeline, TrackRefNamesAFeatureTrackOrTheBlendTrack)
{
    EXPECT_TRUE(kBlendTrack.isBlend());
    EXPECT_FALSE(TrackRef("nose").isBlend());
    EXPECT_FALSE(TrackRef("").isBlend());
    EXPECT_NE(TrackRef(""), kBlendTrack);
    EXPECT_EQ(TrackRef("nose"), TrackRef(std::string("nose")));
    EXPECT_EQ(kBlendTrack.describe(), "the blend track");
    EXPECT_EQ(TrackRef("nose").describe(), "feature \"nose\"");

    Document doc(morph(), "");
    History history;
    EXPECT_FALSE(keyTimes(doc.project(), kBlendTrack).empty());
    EXPECT_TRUE(keyTimes(doc.project(), TrackRef("")).empty());
    auto added = history.execute(doc, AddKey(TrackRef(""), 1.0));
    ASSERT_FALSE(added.has_value());
    EXPECT_NE(added.error().message.find("no feature"), std::string::npos) << added.error().message;
    EXPECT_TRUE(history.execute(doc, AddKey(kBlendTrack, 1.0)).has_value());
}

} // namespace
} // namespace simplicia::ui
