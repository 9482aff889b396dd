// Footage rendered (docs/video.md "Footage in a project"): a project whose image is a video renders the clip's own
// frames, one for one, at its rate, with its sound, and a one-frame clip renders as the still of that frame does.
#include "core/image_io.h"
#include "core/project_io.h"
#include "export/export.h"
#include "video/clip_frames.h"
#include "video/video_clips.h"
#include "video/video_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

namespace simplicia::video {
namespace {

/// 30 frames (1.2 s) of the numbered picture as H.264 with a 440 Hz sine as AAC sound.
fs::path soundClip()
{
    return makeClip("footage-sound.mp4", numberedSource(30) +
                                             " -f lavfi -i sine=frequency=440:duration=1.2 -map 0:v -map 1:a "
                                             "-c:v libx264 -preset veryfast -g 10 -c:a aac -shortest");
}

/// A project of one video image and no features: each frame is drawn as it is.
Project footageOnly(const fs::path& clip)
{
    auto reader = VideoReader::open(clip);
    EXPECT_TRUE(reader.has_value()) << (reader ? "" : reader.error().message);
    Project p;
    ProjectImage img;
    img.id = "clip";
    img.path = clip.string();
    img.video = describeClip(*reader);
    p.images.push_back(img);
    p.fps = img.video->fps;
    p.duration = static_cast<double>(img.video->frames - 1) / img.video->fps;
    return p;
}

fs::path outDir()
{
    const fs::path dir = workDir() / "footage_render";
    fs::create_directories(dir);
    return dir;
}

ExportOutcome exportTo(const Project& project, ExportOptions options)
{
    options.backend = "cpu";
    options.quiet = true;
    options.preset = "veryfast";
    auto plan = planExport(project, "test", options);
    EXPECT_TRUE(plan.has_value()) << (plan ? "" : plan.error().message);
    if (!plan) {
        return ExportOutcome::Cancelled;
    }
    auto run = runExport(*plan, {});
    EXPECT_TRUE(run.has_value()) << (run ? "" : run.error().message);
    return run ? *run : ExportOutcome::Cancelled;
}

/// ffprobe's duration of the file's first audio stream, in seconds (-1 when there is none).
double audioDuration(const fs::path& file)
{
    const std::string cmd =
        "ffprobe -v error -select_streams a:0 -show_entries stream=duration -of csv=p=0 '" + file.string() + "'";
    FILE* pipe = ::popen(cmd.c_str(), "r");
    if (pipe == nullptr) {
        return -1.0;
    }
    char buf[64] = {};
    const bool got = std::fgets(buf, sizeof buf, pipe) != nullptr;
    ::pclose(pipe);
    return got && buf[0] != '\n' ? std::atof(buf) : -1.0;
}

TEST(FootageRender, EveryOutputFrameIsItsInputFrameWithTheClipsSound)
{
    const Project p = footageOnly(soundClip());
    const fs::path out = outDir() / "all.mp4";
    ExportOptions o;
    o.output = out.string();
    ASSERT_EQ(exportTo(p, o), ExportOutcome::Done);
    auto back = VideoReader::open(out);
    ASSERT_TRUE(back.has_value()) << back.error().message;
    EXPECT_EQ(back->frameCount(), 30);
    EXPECT_NEAR(back->frameRate().value(), 25.0, 1e-9);
    Image frame;
    for (std::int64_t k = 0; k < back->frameCount(); ++k) {
        ASSERT_TRUE(back->read(k, frame).has_value());
        EXPECT_EQ(frameNumber(frame), k) << "output frame " << k;
    }
    // The footage's sound by default, trimmed to the clip: 1.2 s within an AAC frame (1024 samples at 48 kHz).
    ASSERT_TRUE(back->hasAudio());
    EXPECT_NEAR(audioDuration(out), 1.2, 0.03);
}

TEST(FootageRender, ShardsStayFrameExactAndNoAudioDropsTheSound)
{
    const Project p = footageOnly(soundClip());
    const fs::path out = outDir() / "shard.mp4";
    ExportOptions o;
    o.output = out.string();
    o.frames = "12-19";
    o.noAudio = true;
    ASSERT_EQ(exportTo(p, o), ExportOutcome::Done);
    auto back = VideoReader::open(out);
    ASSERT_TRUE(back.has_value()) << back.error().message;
    ASSERT_EQ(back->frameCount(), 8);
    Image frame;
    for (std::int64_t k = 0; k < 8; ++k) {
        ASSERT_TRUE(back->read(k, frame).has_value());
        EXPECT_EQ(frameNumber(frame), 12 + k) << "shard frame " << k;
    }
    EXPECT_FALSE(back->hasAudio());
}

TEST(FootageRender, OneFrameClipRendersAsTheStillOfThatFrame)
{
    // Lossless footage (FFV1, RGB): its frame decodes to the PNG's very values.
    const fs::path clip = makeClip("one-frame.mkv", numberedSource(1) + " -pix_fmt bgr0 -c:v ffv1");
    const fs::path png = makeClip("one-frame.png", "-i '" + clip.string() + "' -frames:v 1");
    // A line and a triangle, the same on both; on the clip the line is keyed (one key).
    const std::string features = R"("features": [
        {"id": "l", "kind": "line", "source": {"IMG": SRC_L}, "target": [{"t": 0, "points": [[40, 70], [120, 50]]}]},
        {"id": "t", "kind": "triangle", "source": {"IMG": [[20, 100], [60, 100], [40, 80]]},
         "target": [{"t": 0, "points": [[25, 105], [65, 95], [40, 70]]}]}
      ])";
    const auto project = [&](const std::string& image, const std::string& srcL) {
        std::string f = features;
        for (std::string::size_type at; (at = f.find("IMG")) != std::string::npos;) {
            f.replace(at, 3, "img");
        }
        f.replace(f.find("SRC_L"), 5, srcL);
        const std::string text = R"({"format": "simplicia", "version": 1, "images": [)" + image + "], " + f + "}";
        auto r = parseProject(text, "test.json");
        EXPECT_TRUE(r.has_value()) << (r ? "" : r.error().message);
        return r ? r->project : Project{};
    };
    const Project still = project(R"({"id": "img", "path": ")" + png.string() + R"("})", "[[40, 60], [120, 60]]");
    const Project footage = project(R"({"id": "img", "path": ")" + clip.string() +
                                        R"(", "video": {"fps": 25, "frames": 1, "width": 160, "height": 120}})",
                                    R"([{"t": 0, "points": [[40, 60], [120, 60]]}])");
    ExportOptions o;
    o.output = (outDir() / "still.png").string();
    ASSERT_EQ(exportTo(still, o), ExportOutcome::Done);
    o.output = (outDir() / "footage.png").string();
    ASSERT_EQ(exportTo(footage, o), ExportOutcome::Done);
    auto a = readImage(outDir() / "still.png");
    auto b = readImage(outDir() / "footage.png");
    ASSERT_TRUE(a && b);
    ASSERT_EQ(a->rgba.size(), b->rgba.size());
    EXPECT_EQ(a->rgba, b->rgba); // exact: the same pixels through the same pipeline
}

TEST(FootageRender, RotatedPhoneFootageRendersUpright)
{
    // ffmpeg's rotate=90 tag: players show the stored 160x120 picture turned a quarter counterclockwise, 120x160.
    const fs::path stored = makeClip("footage-unrotated.mp4", numberedSource(4) + " -c:v libx264 -preset veryfast");
    const fs::path clip =
        makeClip("footage-rotated.mp4", "-i '" + stored.string() + "' -c copy -metadata:s:v:0 rotate=90");
    const Project p = footageOnly(clip);
    EXPECT_EQ(p.images[0].video->width, 120);
    EXPECT_EQ(p.images[0].video->height, 160);
    auto clips = ClipFrames::open(p);
    ASSERT_TRUE(clips.has_value()) << clips.error().message;
    auto upright = (*clips)->frame(0, 2);
    ASSERT_TRUE(upright.has_value()) << upright.error().message;
    ExportOptions o;
    o.output = (outDir() / "rotated.png").string();
    o.frame = 2;
    ASSERT_EQ(exportTo(p, o), ExportOutcome::Done);
    auto out = readImage(o.output);
    ASSERT_TRUE(out.has_value());
    ASSERT_EQ(out->width, 120);
    ASSERT_EQ(out->height, 160);
    // The render is the upright frame (8-bit PNG: within 1/255 + rounding), and the upright frame is the stored
    // one turned: its number reads back when turned a quarter clockwise again.
    float worst = 0.0f;
    for (std::size_t i = 0; i < out->rgba.size(); ++i) {
        worst = std::max(worst, std::abs(out->rgba[i] - upright->rgba[i]));
    }
    EXPECT_LE(worst, 1.0f / 255.0f + 1e-6f);
    EXPECT_EQ(frameNumber(turnClockwise(*upright, 90)), 2);
}

TEST(FootageRender, FootageThatNoLongerMatchesItsRecordIsRefused)
{
    Project p = footageOnly(soundClip());
    p.images[0].video->frames = 31;
    ExportOptions o;
    o.output = (outDir() / "refused.mp4").string();
    o.backend = "cpu";
    o.quiet = true;
    auto plan = planExport(p, "test", o);
    ASSERT_TRUE(plan.has_value());
    auto run = runExport(*plan, {});
    ASSERT_FALSE(run.has_value());
    EXPECT_NE(run.error().message.find("but the project records 160x120, 31 frames"), std::string::npos)
        << run.error().message;
    EXPECT_FALSE(run.error().midway);
    EXPECT_FALSE(fs::exists(o.output));
}

} // namespace
} // namespace simplicia::video
