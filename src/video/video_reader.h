#pragma once
// Footage in: the frames of a video file (anything libavformat/libavcodec read: MP4/MOV, WebM/MKV, AVI, ...), one
// at a time, frame-exact, at a constant rate (docs/video.md, "Reading footage").
//
// Frames. The reader's frames are those of a constant rate, frameRate(): frame k is the picture shown at
// t_k = k / fps seconds from the start of the stream (the first frame's presentation time), that is the decoded
// picture whose presentation time is the last one <= t_k. For constant-rate footage frame k is the stream's k-th
// picture; variable-rate footage is sampled at that rate (a picture may repeat or be skipped). Timestamps count as
// equal within kTimestampTolerance (containers round them: WebM to the millisecond).
//
// Memory. open() demuxes the file once, without decoding, to index every picture's presentation time and the
// keyframes (8 bytes a picture and 8 a keyframe: 0.7 MB for an hour at 25 fps); read() holds the picture it
// returned and at most one picture decoded past it, besides the decoder's own reference frames. Nothing grows with
// the clip's length beyond the index.
//
// A reader is used by one thread at a time; open one per thread to read in parallel.
#include "core/expected.h"
#include "core/file_io.h"
#include "core/image.h"

#include <cstdint>
#include <filesystem>
#include <memory>

namespace simplicia::video {

/// The largest video file the reader opens.
inline constexpr InputKind kVideoInput{"video", 256 * kGiB};

/// Presentation times closer than this count as the same (seconds): a millisecond, bounded by a quarter of a
/// frame at very high rates.
inline constexpr double kTimestampTolerance = 0.001;

/// A frame rate as a fraction, frames per second = num / den (25/1, 30000/1001).
struct FrameRate {
    int num = 0;
    int den = 1;
    double value() const { return static_cast<double>(num) / den; }
};

class VideoReader {
public:
    /// Opens `path` (a regular file within kVideoInput's bound), picks its best video stream, indexes it and decodes
    /// its first frame. Errors are one line naming the file: missing or not a regular file, an image rather than a
    /// video, no video stream, no decoder for the codec, a size past kMaxPixels / kMaxSide, no frames, a truncated or
    /// corrupt file (a read error while indexing), timestamps missing, more than 10 million pictures. Pictures
    /// before the stream's first keyframe (a stream cut mid-GOP) are not part of the clip. `decoderThreads`: the
    /// decoder's frame threads, each holding a picture; 0 for one a core (up to 4). A caller that renders on every
    /// core while it reads (an export) gives 1: decoding in parallel gains it nothing and costs a picture a thread.
    static Expected<VideoReader> open(const std::filesystem::path& path, int decoderThreads = 0);

    VideoReader(VideoReader&& other) noexcept;
    VideoReader& operator=(VideoReader&& other) noexcept;
    VideoReader(const VideoReader&) = delete;
    VideoReader& operator=(const VideoReader&) = delete;
    ~VideoReader();

    const std::filesystem::path& path() const;
    /// The decoded picture's size in pixels, as stored (before rotation()).
    int width() const;
    int height() const;
    /// The stream's rate as FFmpeg guesses it (av_guess_frame_rate: the container's real base rate, or its average
    /// when that is implausible): for constant-rate footage, its rate.
    FrameRate frameRate() const;
    /// Frames at frameRate() that start before the end of the stream: ceil(duration() * fps) (within
    /// kTimestampTolerance). For constant-rate footage, the number of pictures in the stream.
    std::int64_t frameCount() const;
    /// From the first picture's presentation time to the end of the last one (its pts plus its duration, or plus
    /// one frame at frameRate() when the container gives none), in seconds.
    double duration() const;
    /// Pictures in the stream (frameCount() for constant-rate footage).
    std::int64_t pictureCount() const;
    /// True when some picture is not at its place k / fps on the constant-rate grid (within kTimestampTolerance),
    /// or the counts differ: the footage is sampled, pictures repeat or are skipped.
    bool variableFrameRate() const;
    bool hasAudio() const;
    /// Degrees (0, 90, 180 or 270) to turn a decoded picture clockwise to show it upright, from the stream's display
    /// matrix (phone footage). read() returns pictures as stored: turnClockwise() applies this.
    int rotation() const;
    /// The codec's name ("h264", "vp9"), for messages.
    const char* codecName() const;

    /// k / fps: where frame k starts, in seconds.
    double frameTime(std::int64_t k) const;
    /// The frame shown at t seconds: floor(t * fps) within a microsecond of a frame's start, clamped to
    /// [0, frameCount() - 1]. frameAt(frameTime(k)) == k for every frame k.
    std::int64_t frameAt(double t) const;

    /// Frame k (0 <= k < frameCount()) into `out` (resized to width() x height()): RGBA floats, the decoded 8-bit
    /// sRGB values / 255 as core/image_io loads an 8-bit PNG, opaque (alpha 1) unless the codec carries alpha
    /// (then premultiplied, as image_io delivers). YUV is converted with the stream's matrix and range (untagged
    /// footage: BT.709 from 720 lines up, BT.601 below, limited range). Reading frame k after frame j < k with no
    /// keyframe within a few frames before k decodes forward without seeking; any other read seeks to the keyframe
    /// at or before frame k and decodes forward. Data the decoder rejects right after a seek, before a picture
    /// decodes, is skipped (pictures referring to what precedes the keyframe); any later decode error is an error,
    /// not a partial frame.
    Expected<void> read(std::int64_t k, Image& out);
    /// Starts decoding frame k on another thread, so that a read(k) next only turns it into floats: for reading
    /// frames in order (an export) while the caller renders. read() of another frame waits for it and then reads as
    /// usual; the picture or error read(k) gives is the same either way. Out-of-range k starts nothing.
    void readAhead(std::int64_t k);

    /// What the reader did, for tests and benchmarks.
    struct Stats {
        std::int64_t seeks = 0;           ///< seeks made by read() (open() makes none)
        std::int64_t picturesDecoded = 0; ///< pictures received from the decoder, including open()'s first
    };
    Stats stats() const;

private:
    struct State;
    explicit VideoReader(std::unique_ptr<State> state);
    std::unique_ptr<State> m_state;
};

/// `stored` turned `rotation` degrees clockwise (0, 90, 180 or 270, as VideoReader::rotation() gives; anything else
/// is taken modulo 360 and rounded to a quarter turn): the picture as a player shows it. 90 and 270 swap the sides.
Image turnClockwise(const Image& stored, int rotation);

} // namespace simplicia::video
