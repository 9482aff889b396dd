// Footage in the model (docs/project-format.md "Footage"): a video image's record, sources and landmarks keyed over
// time, the frame shown at t, and the timing a project takes from its footage.
#include "core/frame.h"
#include "core/project_io.h"
#include "core/track.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <tuple>

namespace simplicia {
namespace {

// A 10-frame 25 fps clip with one line keyed on frames 0, 5 and 9, a static point, and keyed landmarks.
const char* kFootage = R"({
  "format": "simplicia", "version": 1,
  "images": [{"id": "clip", "path": "clip.mp4",
              "video": {"fps": 25, "frames": 10, "width": 64, "height": 48, "lost": [[3, 4]]},
              "landmarks": [{"t": 0, "points": [[1, 1], [2, 2]]}, {"t": 0.2, "points": [[3, 3], [4, 4]]}]}],
  "features": [
    {"id": "l", "kind": "line",
     "source": {"clip": [{"t": 0, "points": [[10, 10], [20, 10]]}, {"t": 0.2, "points": [[20, 10], [30, 10]]},
                         {"t": 0.36, "points": [[20, 20], [30, 20]]}]},
     "target": [{"t": 0, "from": "clip"}]},
    {"id": "p", "kind": "point", "source": {"clip": [[5, 5]]}}
  ]
})";

Project load(const std::string& text)
{
    auto r = parseProject(text, "test.json");
    EXPECT_TRUE(r.has_value()) << (r ? "" : r.error().message);
    return r ? r->project : Project{};
}

std::string errorOf(const std::string& text)
{
    auto r = parseProject(text, "test.json");
    EXPECT_FALSE(r.has_value()) << "parsed, but an error was expected";
    return r ? std::string() : r.error().message;
}

std::string replaced(std::string text, const std::string& from, const std::string& to)
{
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(FootageModel, ClipTimingAndRecordLoad)
{
    const Project p = load(kFootage);
    ASSERT_TRUE(p.images[0].video.has_value());
    const VideoClip& v = *p.images[0].video;
    EXPECT_EQ(v.fps, 25.0);
    EXPECT_EQ(v.frames, 10);
    EXPECT_EQ(v.width, 64);
    ASSERT_EQ(v.lost.size(), 1u);
    EXPECT_EQ(v.lost[0], std::make_pair(std::int64_t{3}, std::int64_t{4}));
    // No fps or duration in the file: the clip's (10 frames at 25 fps: 0.36 s, 10 project frames).
    EXPECT_EQ(p.fps, 25.0);
    EXPECT_DOUBLE_EQ(p.duration, 0.36);
    EXPECT_EQ(p.frameCount(), 10);
    // The canvas is the footage's size without decoding it.
    auto canvas = resolveCanvas(p);
    ASSERT_TRUE(canvas.has_value());
    EXPECT_EQ(canvas->width, 64);
    EXPECT_EQ(canvas->height, 48);
    // Given values win.
    const Project q = load(replaced(kFootage, R"("version": 1,)", R"("version": 1, "fps": 50, "duration": 1,)"));
    EXPECT_EQ(q.fps, 50.0);
    EXPECT_EQ(q.duration, 1.0);
}

TEST(FootageModel, FrameShownAtEachProjectFrameIsThatFrame)
{
    const Project p = load(kFootage);
    const VideoClip& v = *p.images[0].video;
    for (std::int64_t k = 0; k < p.frameCount(); ++k) {
        EXPECT_EQ(v.frameAt(p.frameTime(k)), k) << k; // k / 25 in doubles, floor within 1e-6 frames
    }
    EXPECT_EQ(v.frameAt(0.039), 0);
    EXPECT_EQ(v.frameAt(0.041), 1);
    EXPECT_EQ(v.frameAt(-1.0), 0);
    EXPECT_EQ(v.frameAt(100.0), 9); // held at the last frame
}

TEST(FootageModel, KeyedSourcesAreLinearBetweenKeysAndHoldOutside)
{
    const Project p = load(kFootage);
    const Feature& l = p.features[0];
    ASSERT_NE(l.sourceKeysOn("clip"), nullptr);
    EXPECT_EQ(l.sourceKeysOn("clip")->size(), 3u);
    // sourceOn is the first key's.
    EXPECT_EQ((*l.sourceOn("clip"))[0], Vec2(10, 10));
    // Within 1e-9 px: the interpolation weight (t - t0) / (t1 - t0) is rounded.
    const auto near = [](Vec2 a, Vec2 b) { return std::abs(a.x - b.x) < 1e-9 && std::abs(a.y - b.y) < 1e-9; };
    EXPECT_TRUE(near(l.sourceAt("clip", 0.1)[0], Vec2(15, 10)));  // half way from key 0 to key 1
    EXPECT_TRUE(near(l.sourceAt("clip", 0.28)[1], Vec2(30, 15))); // half way from key 1 to key 2
    EXPECT_EQ(l.sourceAt("clip", 5.0)[0], Vec2(20, 20));          // held after the last key
    // A static source on a video image is the same at every t.
    EXPECT_EQ(p.features[1].sourceKeysOn("clip"), nullptr);
    EXPECT_EQ(p.features[1].sourceAt("clip", 0.3)[0], Vec2(5, 5));
    // The frame's pairs take the source at t, and a target `from` the clip follows it (the picture is unchanged).
    const std::vector<SimplexPair> pairs = imagePairs(p, 0, 0.1);
    ASSERT_EQ(pairs.size(), 2u);
    EXPECT_TRUE(near(pairs[0].source.v[0], Vec2(15, 10)));
    EXPECT_EQ(pairs[0].target.v[0], pairs[0].source.v[0]);
    EXPECT_TRUE(near(pairs[0].target.v[1], Vec2(25, 10)));
    // Landmarks keyed likewise; `landmarks` holds the first key's.
    EXPECT_EQ(p.images[0].landmarkKeys.size(), 2u);
    EXPECT_EQ(p.images[0].landmarks[1], Vec2(2, 2));
}

TEST(FootageModel, SavesAndLoadsToTheSameProjectAndBytes)
{
    const Project p = load(kFootage);
    const std::string once = serializeProject(p);
    const Project again = load(once);
    EXPECT_EQ(again, p);
    EXPECT_EQ(again.features[0].sourceKeys, p.features[0].sourceKeys);
    EXPECT_EQ(again.images[0].landmarkKeys, p.images[0].landmarkKeys);
    EXPECT_EQ(serializeProject(again), once);
}

TEST(FootageModel, BadFootageRecordsAndKeysAreOneLineErrorsAtTheirPath)
{
    struct Case {
        std::string from, to, expect;
    };
    const Case cases[] = {
        {R"("fps": 25,)", R"("fps": 0,)", "images[0].video.fps: must be > 0"},
        {R"("frames": 10,)", R"("frames": 0,)", "images[0].video.frames: must be 1.."},
        {R"("width": 64,)", "", "images[0].video.width: required field is missing"},
        {R"([[3, 4]])", R"([[4, 3]])", "images[0].video.lost[0]: frames 4..3"},
        {R"([[3, 4]])", R"([[3, 10]])", "within the clip's 10 frames"},
        {R"({"t": 0.2, "points": [[20, 10])", R"({"t": 0, "points": [[20, 10])",
         "features[0].source.clip[1].t: key time 0 is not after"},
        {R"({"t": 0.36, "points": [[20, 20], [30, 20]]})", R"({"t": 0.36, "points": [[20, 20], [20, 20]]})",
         "features[0].source.clip[2].points"},
        {R"({"t": 0.2, "points": [[3, 3], [4, 4]]})", R"({"t": 0.2, "points": [[3, 3]]})",
         "images[0].landmarks[1].points: has 1 points, but the first key has 2"},
    };
    for (const Case& c : cases) {
        const std::string msg = errorOf(replaced(kFootage, c.from, c.to));
        EXPECT_NE(msg.find(c.expect), std::string::npos) << msg << "\n  expected: " << c.expect;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
    // Keys on a still image are refused, naming the still.
    const std::string still =
        replaced(kFootage, R"("video": {"fps": 25, "frames": 10, "width": 64, "height": 48, "lost": [[3, 4]]},)", "");
    EXPECT_NE(errorOf(still).find("a video image, and image \"clip\" is a still"), std::string::npos) << errorOf(still);
    // Sources keyed on a still too (with the landmarks left plain).
    const std::string stillSource =
        replaced(still, R"([{"t": 0, "points": [[1, 1], [2, 2]]}, {"t": 0.2, "points": [[3, 3], [4, 4]]}])",
                 "[[1, 1], [2, 2]]");
    EXPECT_NE(errorOf(stillSource).find("features[0].source.clip: a source keyed over time needs a video image"),
              std::string::npos)
        << errorOf(stillSource);
}

TEST(FootageModel, PointKeysHoldKeysFlatAndInterpolateLinearly)
{
    PointKeys keys;
    EXPECT_TRUE(keys.at(0.5).empty());
    const std::vector<Vec2> a{{0, 0}, {10, 0}}, b{{2, 4}, {12, 4}}, c{{4, 0}, {14, 0}};
    keys.push(0.0, a);
    keys.push(1.0, c);
    keys.insert(keys.after(0.5), 0.5, b); // between the two
    ASSERT_EQ(keys.size(), 3u);
    EXPECT_EQ(keys.pointsPerKey(), 2u);
    EXPECT_EQ(keys.time(1), 0.5);
    EXPECT_EQ(keys.pointsCopy(1), b);
    EXPECT_EQ(keys.at(-1.0), a) << "held before the first key";
    EXPECT_EQ(keys.at(2.0), c) << "held after the last";
    EXPECT_EQ(keys.at(0.5), b) << "a key's own time gives its points";
    const std::vector<Vec2> quarter = keys.at(0.25);
    EXPECT_EQ(quarter[0], Vec2(1, 2));
    EXPECT_EQ(quarter[1], Vec2(11, 2));
    keys.points(2)[1] = Vec2(-1, -1);
    EXPECT_EQ(keys[2].points[1], Vec2(-1, -1));
    std::size_t n = 0;
    for (const PointKeys::Key k : keys) {
        EXPECT_EQ(k.points.size(), 2u);
        ++n;
    }
    EXPECT_EQ(n, 3u);
}

// A footage target track in the form `exaggerate` writes (keys of points alone, which the parser packs) and the same
// with "interp": "linear" on every key (which it does not): one model, and the same messages for the same faults.
std::string plainTargetProject(const std::string& keyExtra, const std::string& t1 = "0.04",
                               const std::string& x1 = "11")
{
    std::string keys;
    for (int k = 0; k < 10; ++k) {
        const std::string t = k == 1 ? t1 : std::to_string(k * 0.04);
        const std::string x = k == 1 ? x1 : std::to_string(10 + k);
        keys += std::string(k > 0 ? ", " : "") + R"({"t": )" + t + R"(, "points": [[)" + x + R"(, 10], [30, )" +
                std::to_string(10 + 2 * k) + "]]" + keyExtra + "}";
    }
    return R"({"format": "simplicia", "version": 1,
  "images": [{"id": "clip", "path": "clip.mp4", "video": {"fps": 25, "frames": 10, "width": 64, "height": 48}}],
  "features": [{"id": "l", "kind": "line", "source": {"clip": [[10, 10], [20, 10]]}, "target": [)" +
           keys + "]}]}";
}

TEST(FootageModel, PackedAndPlainKeysLoadAlikeAndFailAlike)
{
    const Project packed = load(plainTargetProject(""));
    const Project plain = load(plainTargetProject(R"(, "interp": "linear")"));
    ASSERT_EQ(packed.features[0].target.size(), 10u);
    EXPECT_EQ(packed, plain);
    EXPECT_EQ(packed.features[0].target[3].points[1], Vec2(30, 16));
    EXPECT_EQ(serializeProject(packed), serializeProject(plain));
    for (const auto& [t1, x1, expect] :
         {std::tuple<std::string, std::string, std::string>{"0", "11",
                                                            "features[0].target[1].t: key time 0 is not after"},
          {"-1", "11", "features[0].target[1].t: key time -1 is negative"},
          {"0.04", "2e9", "features[0].target[1].points[0][0]: 2000000000 is beyond the coordinate limit"}}) {
        const std::string a = errorOf(plainTargetProject("", t1, x1));
        const std::string b = errorOf(plainTargetProject(R"(, "interp": "linear")", t1, x1));
        EXPECT_NE(a.find(expect), std::string::npos) << a;
        EXPECT_EQ(a, b);
    }
}

TEST(FootageModel, CompactTargetsGiveTheSameTrack)
{
    // A line turning as it moves, keyed on every frame as `exaggerate` writes footage: flat, its picture unchanged.
    Project p = load(plainTargetProject(""));
    Feature& f = p.features[0];
    for (std::size_t k = 0; k < f.target.size(); ++k) {
        const double a = 0.3 * static_cast<double>(k);
        f.target[k].points = {Vec2(20, 20), Vec2(20 + 10 * std::cos(a), 20 + 10 * std::sin(a))};
    }
    Project compact = p;
    compactTargets(compact);
    const Feature& c = compact.features[0];
    ASSERT_TRUE(c.target.empty());
    ASSERT_EQ(c.plainTarget.size(), 10u);
    EXPECT_FALSE(isAnchor(c));
    const std::vector<Vec2> source = sourceOnCanvas(p, f, "clip");
    for (double t = -0.1; t < 0.5; t += 0.0131) {
        SCOPED_TRACE("t = " + std::to_string(t));
        EXPECT_EQ(evaluateTarget(compact, c, t), evaluateTarget(p, f, t)) << "exactly";
        // Summed once instead of frame by frame: the same to the rounding of the sum (nine turns of 0.3 rad).
        EXPECT_NEAR(targetTurn(compact, c, source, t), targetTurn(p, f, source, t), 1e-12);
    }
    EXPECT_NEAR(targetTurn(compact, c, source, 1.0), 2.7, 1e-9) << "nine segments of 0.3 rad";
    // A track with any key that is not plain stays as it is.
    Project eased = p;
    eased.features[0].target[4].interp = Interp::Ease;
    compactTargets(eased);
    EXPECT_EQ(eased.features[0].target.size(), 10u);
    EXPECT_TRUE(eased.features[0].plainTarget.empty());
}

TEST(FootageModel, FootageWithoutAFrameSourceIsAnErrorNamingTheImage)
{
    const Project p = load(kFootage);
    auto images = loadProjectImages(p);
    ASSERT_FALSE(images.has_value());
    EXPECT_NE(images.error().message.find("image \"clip\" is footage"), std::string::npos) << images.error().message;
}

} // namespace
} // namespace simplicia
