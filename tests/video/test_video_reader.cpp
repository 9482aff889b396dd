// VideoReader: frame-exact reading of footage made here by the ffmpeg command-line tool. Each clip's frame n shows
// n in binary along its top (eight 20x24 blocks, block b white when bit b of n is set) over a texture that moves
// with n, so a frame's number can be read back from its pixels.
#include "core/image_io.h"
#include "video/video_reader.h"
#include "video/video_clips.h"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace simplicia::video {
namespace {

namespace fs = std::filesystem;

/// 60 frames (2.4 s) of H.264 in MP4, a keyframe every 12 frames exactly, B-frames, with a sine as AAC sound.
fs::path h264Clip()
{
    const std::string sound = " -f lavfi -i sine=frequency=440:duration=2.4 -map 0:v -map 1:a -c:v libx264 ";
    const std::string gop = "-preset veryfast -g 12 -keyint_min 12 -sc_threshold 0 -bf 3 -c:a aac -shortest";
    return makeClip("numbered.mp4", numberedSource(60) + sound + gop);
}

/// The same picture as VP9 in WebM (millisecond timestamps), no sound.
fs::path vp9Clip()
{
    return makeClip("numbered.webm",
                    numberedSource(60) + " -c:v libvpx-vp9 -g 12 -deadline realtime -cpu-used 8 -b:v 400k");
}

float maxAbsDifference(const Image& a, const Image& b)
{
    if (a.width != b.width || a.height != b.height) {
        return 1e9f;
    }
    float m = 0.0f;
    for (std::size_t i = 0; i < a.rgba.size(); ++i) {
        m = std::max(m, std::abs(a.rgba[i] - b.rgba[i]));
    }
    return m;
}

std::vector<Image> readAllSequentially(VideoReader& reader)
{
    std::vector<Image> frames(static_cast<std::size_t>(reader.frameCount()));
    for (std::int64_t k = 0; k < reader.frameCount(); ++k) {
        auto r = reader.read(k, frames[static_cast<std::size_t>(k)]);
        EXPECT_TRUE(r) << (r ? "" : r.error().message);
    }
    return frames;
}

VideoReader openOrDie(const fs::path& path)
{
    auto reader = VideoReader::open(path);
    if (!reader) {
        ADD_FAILURE() << reader.error().message;
        std::abort();
    }
    return std::move(*reader);
}

TEST(VideoReader, H264MetadataIsTheClips)
{
    VideoReader reader = openOrDie(h264Clip());
    EXPECT_EQ(reader.width(), 160);
    EXPECT_EQ(reader.height(), 120);
    EXPECT_EQ(reader.frameRate().num, 25);
    EXPECT_EQ(reader.frameRate().den, 1);
    EXPECT_EQ(reader.frameCount(), 60);
    EXPECT_EQ(reader.pictureCount(), 60);
    EXPECT_NEAR(reader.duration(), 2.4, 1e-9);
    EXPECT_FALSE(reader.variableFrameRate());
    EXPECT_TRUE(reader.hasAudio());
    EXPECT_EQ(reader.rotation(), 0);
    EXPECT_STREQ(reader.codecName(), "h264");
}

TEST(VideoReader, Vp9MetadataIsTheClips)
{
    VideoReader reader = openOrDie(vp9Clip());
    EXPECT_EQ(reader.width(), 160);
    EXPECT_EQ(reader.height(), 120);
    EXPECT_EQ(reader.frameRate().num, 25);
    EXPECT_EQ(reader.frameRate().den, 1);
    EXPECT_EQ(reader.frameCount(), 60);
    EXPECT_NEAR(reader.duration(), 2.4, 1e-9);
    EXPECT_FALSE(reader.variableFrameRate());
    EXPECT_FALSE(reader.hasAudio());
    EXPECT_STREQ(reader.codecName(), "vp9");
}

// Frame k shows k; reading backwards, jumping, and across GOPs gives the very same pixels as reading in order
// (max abs difference 0); in-order reads never seek.
void checkExactFrames(const fs::path& clip)
{
    VideoReader sequential = openOrDie(clip);
    const std::vector<Image> frames = readAllSequentially(sequential);
    EXPECT_EQ(sequential.stats().seeks, 0) << "reading in order must not seek";
    for (std::size_t k = 0; k < frames.size(); ++k) {
        EXPECT_EQ(frameNumber(frames[k]), static_cast<int>(k)) << "frame " << k;
    }

    VideoReader reader = openOrDie(clip);
    Image img;
    // Far forward, backward, forward past a keyframe, back to the start: each seeks once.
    const std::int64_t jumps[] = {40, 3, 39, 0};
    for (const std::int64_t k : jumps) {
        const auto seeksBefore = reader.stats().seeks;
        ASSERT_TRUE(reader.read(k, img));
        EXPECT_EQ(reader.stats().seeks, seeksBefore + 1) << "frame " << k;
        EXPECT_EQ(maxAbsDifference(img, frames[static_cast<std::size_t>(k)]), 0.0f) << "frame " << k;
    }
    // In order across the keyframes at 12 and 24, and a short skip forward within a GOP: no seek.
    const auto seeksBefore = reader.stats().seeks;
    for (std::int64_t k = 1; k <= 26; k += (k < 20 ? 1 : 3)) {
        ASSERT_TRUE(reader.read(k, img));
        EXPECT_EQ(maxAbsDifference(img, frames[static_cast<std::size_t>(k)]), 0.0f) << "frame " << k;
    }
    EXPECT_EQ(reader.stats().seeks, seeksBefore);
    // Random reads (seeded): the same pixels again.
    std::mt19937 rng(7);
    std::uniform_int_distribution<std::int64_t> pick(0, static_cast<std::int64_t>(frames.size()) - 1);
    for (int i = 0; i < 30; ++i) {
        const std::int64_t k = pick(rng);
        ASSERT_TRUE(reader.read(k, img));
        EXPECT_EQ(maxAbsDifference(img, frames[static_cast<std::size_t>(k)]), 0.0f) << "frame " << k;
    }
    // The same frame twice, then the last frame and the first.
    for (const std::int64_t k : {26, 26, 59, 0}) {
        ASSERT_TRUE(reader.read(k, img));
        EXPECT_EQ(maxAbsDifference(img, frames[static_cast<std::size_t>(k)]), 0.0f) << "frame " << k;
    }
}

TEST(VideoReader, H264FramesAreExactInAnyOrder)
{
    checkExactFrames(h264Clip());
}
TEST(VideoReader, Vp9FramesAreExactInAnyOrder)
{
    checkExactFrames(vp9Clip());
}
// Reading ahead gives the pixels of plain reads (max abs difference 0): in order with each next frame read ahead,
// and when the frame read ahead is not the one read next (a jump back, forward, the same frame again); reading ahead
// past the last frame starts nothing; a bad frame number read ahead does not spoil the next read.
TEST(VideoReader, ReadAheadGivesThePlainReadsPixels)
{
    VideoReader plain = openOrDie(h264Clip());
    const std::vector<Image> frames = readAllSequentially(plain);
    VideoReader reader = openOrDie(h264Clip());
    Image img;
    for (std::int64_t k = 0; k < reader.frameCount(); ++k) {
        ASSERT_TRUE(reader.read(k, img));
        EXPECT_EQ(maxAbsDifference(img, frames[static_cast<std::size_t>(k)]), 0.0f) << "frame " << k;
        reader.readAhead(k + 1);
    }
    EXPECT_EQ(reader.stats().seeks, 0) << "reading in order with read-ahead must not seek";
    const std::pair<std::int64_t, std::int64_t> misses[] = {{10, 3}, {4, 40}, {41, 41}, {-5, 7}, {60, 59}, {30, 30}};
    for (const auto& [ahead, k] : misses) {
        reader.readAhead(ahead);
        ASSERT_TRUE(reader.read(k, img)) << "ahead " << ahead << ", read " << k;
        EXPECT_EQ(maxAbsDifference(img, frames[static_cast<std::size_t>(k)]), 0.0f)
            << "ahead " << ahead << ", read " << k;
    }
    reader.readAhead(5);
    VideoReader moved = std::move(reader); // the job keeps working for the reader it moved to
    ASSERT_TRUE(moved.read(5, img));
    EXPECT_EQ(maxAbsDifference(img, frames[5]), 0.0f);
    EXPECT_FALSE(moved.read(60, img)) << "frame 60 is past the end";
}

// Written to a pipe, a WebM has no cues (no keyframe index), as a browser's recording: seeking still lands right.
TEST(VideoReader, Vp9WithoutCuesFramesAreExactInAnyOrder)
{
    checkExactFrames(makeClip("nocues.webm", "-i '" + vp9Clip().string() + "' -c copy -f webm - >"));
}

// Other containers and codecs: H.264 copied into Matroska and QuickTime, MPEG-4 Part 2 in AVI (no presentation
// times: the demuxer derives them), Theora in Ogg, ProRes in MOV (intra-only: every picture a keyframe).
TEST(VideoReader, OtherContainersReadExactly)
{
    const std::string h264 = "-i '" + h264Clip().string() + "' -an -c copy";
    const std::pair<const char*, std::string> clips[] = {
        {"numbered.mkv", h264},
        {"numbered.mov", h264},
        {"numbered.avi", numberedSource(60) + " -c:v mpeg4 -q:v 3 -g 12"},
        {"numbered.ogv", numberedSource(60) + " -c:v libtheora -q:v 7 -g 12"},
        {"prores.mov", numberedSource(60) + " -c:v prores_ks -profile:v 0"},
    };
    for (const auto& [name, args] : clips) {
        SCOPED_TRACE(name);
        const fs::path clip = makeClip(name, args);
        auto opened = VideoReader::open(clip);
        ASSERT_TRUE(opened) << opened.error().message;
        VideoReader& reader = *opened;
        EXPECT_EQ(reader.frameCount(), 60);
        EXPECT_EQ(reader.frameRate().value(), 25.0);
        const std::vector<Image> frames = readAllSequentially(reader);
        for (std::size_t k = 0; k < frames.size(); ++k) {
            EXPECT_EQ(frameNumber(frames[k]), static_cast<int>(k)) << "frame " << k;
        }
        Image img;
        for (const std::int64_t k : {40, 3, 39, 0, 59, 25}) {
            ASSERT_TRUE(reader.read(k, img));
            EXPECT_EQ(maxAbsDifference(img, frames[static_cast<std::size_t>(k)]), 0.0f) << "frame " << k;
        }
    }
}

// 29.97 fps (30000/1001): WebM rounds each picture's time to the millisecond, to either side of k / fps (frame 2 is
// at 67 ms, after 2 / 29.97 = 66.73 ms); the tolerance keeps frame k on picture k.
TEST(VideoReader, NtscRateInMillisecondTimestampsIsExact)
{
    const std::string source =
        "-f lavfi -i \"nullsrc=s=160x120:r=30000/1001,trim=end_frame=45,format=yuv420p,"
        "geq=lum='if(lt(Y,24),if(mod(floor(N/pow(2,floor(X/20))),2),235,16),128)':cb=128:cr=128\"";
    for (const char* name : {"ntsc.webm", "ntsc.mp4"}) {
        SCOPED_TRACE(name);
        const std::string codec = std::string(name) == "ntsc.webm"
                                      ? " -c:v libvpx-vp9 -g 12 -deadline realtime -cpu-used 8 -b:v 200k"
                                      : " -c:v libx264 -preset ultrafast -g 12";
        VideoReader reader = openOrDie(makeClip(name, source + codec));
        EXPECT_EQ(reader.frameRate().num, 30000);
        EXPECT_EQ(reader.frameRate().den, 1001);
        EXPECT_EQ(reader.frameCount(), 45);
        EXPECT_FALSE(reader.variableFrameRate());
        Image img;
        for (std::int64_t k = 0; k < reader.frameCount(); ++k) {
            ASSERT_TRUE(reader.read(k, img));
            EXPECT_EQ(frameNumber(img), static_cast<int>(k)) << "frame " << k;
            EXPECT_EQ(reader.frameAt(reader.frameTime(k)), k);
        }
        for (const std::int64_t k : {30, 2, 44, 0}) {
            ASSERT_TRUE(reader.read(k, img));
            EXPECT_EQ(frameNumber(img), static_cast<int>(k)) << "frame " << k;
        }
    }
}

TEST(VideoReader, FrameTimeAndFrameAtAreInverse)
{
    VideoReader reader = openOrDie(h264Clip());
    for (std::int64_t k = 0; k < reader.frameCount(); ++k) {
        EXPECT_EQ(reader.frameAt(reader.frameTime(k)), k);
        EXPECT_EQ(reader.frameAt(reader.frameTime(k) + 0.039), k) << "still frame k until the next starts";
    }
    EXPECT_DOUBLE_EQ(reader.frameTime(25), 1.0);
    EXPECT_EQ(reader.frameAt(-1.0), 0);
    EXPECT_EQ(reader.frameAt(100.0), 59);
    Image img;
    const auto outside = reader.read(60, img);
    ASSERT_FALSE(outside);
    EXPECT_NE(outside.error().message.find("no frame 60 (the video has frames 0 to 59)"), std::string::npos)
        << outside.error().message;
}

// The frame as a float image is the 8-bit RGB / 255 that image_io gives for the same pixels saved as a PNG
// (max abs difference 0); and it is the frame ffmpeg itself decodes as frame 17 (within 1/255: the same swscale
// conversion, BT.601 for untagged footage of this size).
TEST(VideoReader, FrameEqualsTheSameFrameAsPng)
{
    VideoReader reader = openOrDie(h264Clip());
    Image frame;
    ASSERT_TRUE(reader.read(17, frame));
    const fs::path png = workDir() / ("frame17-" + std::to_string(::getpid()) + ".png");
    ASSERT_TRUE(writeImage(png, frame));
    auto back = readImage(png);
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(maxAbsDifference(frame, *back), 0.0f);
    fs::remove(png);

    const fs::path ffmpegPng =
        makeClip("frame17.png", "-i '" + h264Clip().string() +
                                    "' -vf \"select=eq(n\\,17)\" -fps_mode passthrough -frames:v 1 "
                                    "-sws_flags bilinear+accurate_rnd+full_chroma_int -pix_fmt rgba");
    auto theirs = readImage(ffmpegPng);
    ASSERT_TRUE(theirs) << theirs.error().message;
    EXPECT_EQ(frameNumber(*theirs), 17);
    EXPECT_LE(maxAbsDifference(frame, *theirs), 1.0f / 255.0f + 1e-6f);
}

// Variable-rate footage: 10 pictures at 25 fps, 10 at 50, 20 at 12.5. FFmpeg's rate guess is 50 (the finest),
// so every picture is some frame's; frame k shows the last picture at or before k / 50 s.
TEST(VideoReader, VariableFrameRateIsSampledAtTheGuessedRate)
{
    const fs::path clip =
        makeClip("vfr.mp4", numberedSource(40, ",settb=1/1000,setpts='(if(lt(N,10),N/25,if(lt(N,20),0.4+(N-10)/50,"
                                               "0.6+(N-20)/12.5)))/TB'") +
                                " -fps_mode vfr -c:v libx264 -preset ultrafast -g 12");
    VideoReader reader = openOrDie(clip);
    EXPECT_EQ(reader.frameRate().num, 50);
    EXPECT_EQ(reader.frameRate().den, 1);
    EXPECT_TRUE(reader.variableFrameRate());
    EXPECT_EQ(reader.pictureCount(), 40);
    // The last picture starts at 2.12 s and lasts 0.02 s (the muxer's guess): 107 frames at 50 fps.
    EXPECT_NEAR(reader.duration(), 2.14, 1e-9);
    EXPECT_EQ(reader.frameCount(), 107);
    // Picture i's start in hundredths of a second.
    auto start = [](int i) { return i < 10 ? 4 * i : (i < 20 ? 40 + 2 * (i - 10) : 60 + 8 * (i - 20)); };
    Image img;
    std::vector<int> shown;
    for (std::int64_t k = 0; k < reader.frameCount(); ++k) {
        ASSERT_TRUE(reader.read(k, img));
        int expected = 0;
        while (expected + 1 < 40 && start(expected + 1) <= 2 * k) {
            ++expected;
        }
        EXPECT_EQ(frameNumber(img), expected) << "frame " << k;
        shown.push_back(frameNumber(img));
    }
    EXPECT_EQ(reader.stats().seeks, 0);
    // Backwards into the dense part: frame 25 is picture 15.
    ASSERT_TRUE(reader.read(25, img));
    EXPECT_EQ(frameNumber(img), 15);
}

// A clip cut without re-encoding starts at the keyframe before the cut (frame 12) with an edit list that hides
// frames 12-14: the reader's frame 0 is the clip's frame 15, and it has 45 frames.
TEST(VideoReader, EditListHidesTheFramesBeforeTheCut)
{
    const fs::path clip = makeClip("trimmed.mp4", "-ss 0.6 -i '" + h264Clip().string() + "' -c copy -an");
    VideoReader reader = openOrDie(clip);
    EXPECT_EQ(reader.frameCount(), 45);
    EXPECT_NEAR(reader.duration(), 1.8, 1e-9);
    EXPECT_FALSE(reader.variableFrameRate());
    const std::vector<Image> frames = readAllSequentially(reader);
    for (std::size_t k = 0; k < frames.size(); ++k) {
        EXPECT_EQ(frameNumber(frames[k]), static_cast<int>(k) + 15) << "frame " << k;
    }
    Image img;
    for (const std::int64_t k : {0, 44, 20, 1}) {
        ASSERT_TRUE(reader.read(k, img));
        EXPECT_EQ(maxAbsDifference(img, frames[static_cast<std::size_t>(k)]), 0.0f) << "frame " << k;
    }
}

// An MPEG-TS cut mid-GOP (as a recording joined late): the pictures before its first keyframe cannot be decoded,
// so the clip starts there (a keyframe every 12 frames: frame 0 shows a multiple of 12), and reads stay exact.
TEST(VideoReader, TransportStreamCutMidGopStartsAtItsFirstKeyframe)
{
    const fs::path ts = makeClip("numbered.ts", "-i '" + h264Clip().string() + "' -c copy -an -f mpegts");
    std::string bytes;
    {
        std::ifstream in(ts, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    ASSERT_GT(bytes.size(), 188u * 30);
    const fs::path cut = workDir() / ("cut-" + std::to_string(::getpid()) + ".ts");
    std::ofstream(cut, std::ios::binary) << bytes.substr(188 * (bytes.size() / 188 / 3));
    VideoReader reader = openOrDie(cut);
    const std::int64_t first = 60 - reader.frameCount();
    EXPECT_GT(first, 0);
    EXPECT_EQ(first % 12, 0) << "starts at a keyframe";
    const std::vector<Image> frames = readAllSequentially(reader);
    for (std::size_t k = 0; k < frames.size(); ++k) {
        EXPECT_EQ(frameNumber(frames[k]), static_cast<int>(first + static_cast<std::int64_t>(k))) << "frame " << k;
    }
    Image img;
    for (const std::int64_t k : {reader.frameCount() - 1, std::int64_t{0}, reader.frameCount() / 2, std::int64_t{3}}) {
        ASSERT_TRUE(reader.read(k, img));
        EXPECT_EQ(maxAbsDifference(img, frames[static_cast<std::size_t>(k)]), 0.0f) << "frame " << k;
    }
    fs::remove(cut);
}

TEST(VideoReader, RotationFromTheDisplayMatrix)
{
    // ffmpeg's "rotate=90" tag writes a matrix that players (and ffmpeg's autorotate) apply as a quarter turn
    // counterclockwise: 270 degrees clockwise.
    const fs::path clip = makeClip("rotated.mp4", "-i '" + h264Clip().string() + "' -c copy -metadata:s:v:0 rotate=90");
    VideoReader reader = openOrDie(clip);
    EXPECT_EQ(reader.rotation(), 270);
    EXPECT_EQ(reader.width(), 160) << "pictures are as stored";
    Image frame;
    ASSERT_TRUE(reader.read(5, frame));
    EXPECT_EQ(frameNumber(frame), 5);

    // ffmpeg's upright picture is the stored one turned 270 degrees clockwise: stored (x, y) lands at (y, W-1-x).
    // ffmpeg turns the YUV picture before converting it, so its chroma is interpolated along the other axis: the
    // colours agree within 8/255 (4/255 measured).
    const fs::path upright =
        makeClip("rotated5.png", "-i '" + clip.string() +
                                     "' -vf \"select=eq(n\\,5)\" -fps_mode passthrough -frames:v 1 "
                                     "-sws_flags bilinear+accurate_rnd+full_chroma_int -pix_fmt rgba");
    auto theirs = readImage(upright);
    ASSERT_TRUE(theirs) << theirs.error().message;
    ASSERT_EQ(theirs->width, 120);
    ASSERT_EQ(theirs->height, 160);
    const Image turned = turnClockwise(frame, reader.rotation());
    ASSERT_EQ(turned.width, 120);
    ASSERT_EQ(turned.height, 160);
    float worst = 0.0f;
    for (int y = 0; y < frame.height; ++y) {
        for (int x = 0; x < frame.width; ++x) {
            // By hand: stored (x, y) is at (y, W - 1 - x) upright, in ffmpeg's picture and in turnClockwise's.
            const glm::vec4 d = frame.at(x, y) - theirs->at(y, frame.width - 1 - x);
            worst = std::max({worst, std::abs(d.r), std::abs(d.g), std::abs(d.b)});
            EXPECT_EQ(turned.at(y, frame.width - 1 - x), frame.at(x, y));
        }
    }
    EXPECT_LE(worst, 8.0f / 255.0f);
    // The other turns: four quarter turns are the picture again, two are a half turn.
    const Image quarter = turnClockwise(frame, 90);
    EXPECT_EQ(quarter.at(frame.height - 1, 0), frame.at(0, 0)) << "the top-left corner goes to the top right";
    EXPECT_EQ(maxAbsDifference(turnClockwise(turnClockwise(quarter, 90), 180), frame), 0.0f);
    EXPECT_EQ(maxAbsDifference(turnClockwise(turnClockwise(frame, 90), 90), turnClockwise(frame, 180)), 0.0f);
    EXPECT_EQ(turnClockwise(frame, 180).at(0, 0), frame.at(frame.width - 1, frame.height - 1));
}

// 10-bit footage keeps its precision: it goes through 16-bit RGBA, and the floats are what image_io gives for the
// same pixels saved as a 16-bit TIFF (max abs difference 0). Most values are then not multiples of 1/255.
TEST(VideoReader, TenBitFootageKeepsItsPrecision)
{
    const fs::path clip =
        makeClip("numbered10.mp4", numberedSource(12) + " -c:v libx264 -preset ultrafast -pix_fmt yuv420p10le");
    VideoReader reader = openOrDie(clip);
    Image frame;
    ASSERT_TRUE(reader.read(9, frame));
    EXPECT_EQ(frameNumber(frame), 9);
    std::size_t off = 0;
    for (std::size_t i = 0; i < frame.rgba.size(); i += 4) {
        const float v = frame.rgba[i + 1] * 255.0f;
        off += std::abs(v - std::round(v)) > 0.01f ? 1 : 0;
    }
    EXPECT_GT(off, frame.rgba.size() / 4 / 2) << "values off the 8-bit steps";
    const fs::path tif = workDir() / ("frame9-" + std::to_string(::getpid()) + ".tif");
    ASSERT_TRUE(writeImage(tif, frame));
    auto back = readImage(tif);
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(maxAbsDifference(frame, *back), 0.0f);
    fs::remove(tif);
}

std::string openError(const fs::path& path)
{
    auto reader = VideoReader::open(path);
    EXPECT_FALSE(reader) << path;
    const std::string message = reader ? std::string() : reader.error().message;
    std::printf("%s\n", message.c_str());
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
    EXPECT_EQ(message.rfind(path.string(), 0), 0u) << "starts with the file's name";
    return message;
}

TEST(VideoReader, BadFilesGiveOneClearLine)
{
    const fs::path dir = workDir();
    const std::string missing = openError(dir / "no-such-clip.mp4");
    EXPECT_NE(missing.find("no-such-clip.mp4: cannot read video (No such file or directory)"), std::string::npos)
        << missing;

    EXPECT_NE(openError(dir).find("cannot read video (it is a folder)"), std::string::npos);

    // A FIFO is refused before anything reads it (FFmpeg would wait for a writer for ever).
    const fs::path fifo = workDir() / ("pipe-" + std::to_string(::getpid()) + ".mp4");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const std::string pipe = openError(fifo);
    EXPECT_NE(pipe.find("cannot read video (it is a named pipe, not a regular file)"), std::string::npos) << pipe;
    fs::remove(fifo);

    // A WebM with its track but no frame: ffmpeg writes the header only.
    const fs::path empty = makeClip("empty.webm", "-f lavfi -i nullsrc=s=160x120:r=25 -frames:v 0 -c:v libvpx-vp9");
    const std::string noFrames = openError(empty);
    EXPECT_NE(noFrames.find("truncated or empty"), std::string::npos) << noFrames;

    const fs::path png = workDir() / ("still-" + std::to_string(::getpid()) + ".png");
    ASSERT_TRUE(writeImage(png, Image(8, 8, glm::vec4(0.5f, 0.5f, 0.5f, 1.0f))));
    const std::string image = openError(png);
    EXPECT_NE(image.find("this is a PNG image, not a video"), std::string::npos) << image;
    fs::remove(png);

    const fs::path text = workDir() / ("notes-" + std::to_string(::getpid()) + ".mp4");
    std::ofstream(text) << "not a video at all\n";
    const std::string notVideo = openError(text);
    EXPECT_NE(notVideo.find("not a video in a format Simplicia reads"), std::string::npos) << notVideo;
    fs::remove(text);

    // Cut in half: without the index at its end (as ffmpeg writes it) ...
    const std::string bytes = [] {
        std::ifstream in(h264Clip(), std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    }();
    ASSERT_GT(bytes.size(), 1000u);
    const fs::path cut = workDir() / ("cut-" + std::to_string(::getpid()) + ".mp4");
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    const std::string truncated = openError(cut);
    EXPECT_NE(truncated.find("truncated"), std::string::npos) << truncated;
    // ... and with the index first (+faststart), which then lists frames that are not there.
    const fs::path fast = makeClip("faststart.mp4", "-i '" + h264Clip().string() + "' -c copy -movflags +faststart");
    std::string fastBytes;
    {
        std::ifstream in(fast, std::ios::binary);
        fastBytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    std::ofstream(cut, std::ios::binary | std::ios::trunc) << fastBytes.substr(0, fastBytes.size() / 2);
    const std::string truncatedFast = openError(cut);
    EXPECT_NE(truncatedFast.find("truncated"), std::string::npos) << truncatedFast;
    fs::remove(cut);

    const fs::path audio = makeClip("sine.m4a", "-f lavfi -i sine=frequency=440:duration=0.5 -c:a aac");
    const std::string noVideo = openError(audio);
    EXPECT_NE(noVideo.find("the file has no video stream (only audio)"), std::string::npos) << noVideo;
}

long residentKiB()
{
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line)) {
        if (line.rfind("VmRSS:", 0) == 0) {
            return std::stol(line.substr(6));
        }
    }
    return -1;
}

// Reading every frame of a 150-frame 1080p clip keeps the reader's memory bounded: the resident size grows by less
// than 100 MB (45-73 MB measured, of which the output image is 33 MB and the RGBA staging 8 MB; holding the
// clip's pictures would take 150 x 3 MB as YUV). Under
// AddressSanitizer freed blocks wait in its 256 MB quarantine, so the bound is 400 MB there.
TEST(VideoReader, MemoryStaysBoundedOver1080pClip)
{
    const fs::path clip = makeClip("testsrc-1080p.mp4", "-f lavfi -i testsrc2=s=1920x1080:r=25:d=6 -c:v libx264 "
                                                        "-preset ultrafast -g 50 -b:v 500k");
#if defined(__SANITIZE_ADDRESS__)
    const long boundKiB = 400 * 1024;
#else
    const long boundKiB = 100 * 1024;
#endif
    const long before = residentKiB();
    ASSERT_GT(before, 0);
    VideoReader reader = openOrDie(clip);
    ASSERT_EQ(reader.frameCount(), 150);
    Image img;
    long peak = residentKiB();
    for (std::int64_t k = 0; k < reader.frameCount(); ++k) {
        ASSERT_TRUE(reader.read(k, img));
        if (k % 10 == 0) {
            peak = std::max(peak, residentKiB());
        }
    }
    peak = std::max(peak, residentKiB());
    std::printf("resident memory: %ld MiB before opening, %ld MiB at most while reading (growth %ld MiB)\n",
                before / 1024, peak / 1024, (peak - before) / 1024);
    EXPECT_LT(peak - before, boundKiB);
    EXPECT_EQ(reader.stats().seeks, 0);
}

} // namespace
} // namespace simplicia::video
