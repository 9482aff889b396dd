#pragma once
// Video export through FFmpeg's libraries (docs/video.md): MP4 (H.264, libx264), WebM (VP9, libvpx-vp9, with alpha
// when asked) and GIF (one palette from sampled frames, libavfilter palettegen + paletteuse). Frames stream
// through: nothing holds the whole clip. MP4 and WebM up to 1280x720 encode on a thread of their own
// (video/encode_thread.h): addFrame converts the frame to 8 bits and returns while the previous one is encoded, so
// the caller renders the next.
#include "core/expected.h"
#include "core/image.h"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>

namespace simplicia::video {

enum class VideoFormat { Mp4, Webm, Gif };

/// The format an output path asks for by its extension (.mp4, .webm, .gif; case-insensitive), if it is a video.
std::optional<VideoFormat> videoFormatFor(const std::filesystem::path& path);
const char* videoFormatName(VideoFormat format);

/// --quality (0-100, 100 best) per encoder; docs/video.md has the table.
inline constexpr int kDefaultQuality = 75;
/// round(51 - 0.41 q): q 75 (default) -> CRF 20, q 68 -> 23 (x264's own default), q 100 -> 10, q 0 -> 51
int x264Crf(int quality);
int vp9Crf(int quality);     ///< round(63 - 0.5 q): q 75 (default) -> 26, q 100 -> 13, q 0 -> 63
int gifColours(int quality); ///< min(256, round(64 + 2.88 q)): q >= 67 -> 256 colours, q 0 -> 64

/// x264's rate-control lookahead for a preset and frame size: the preset's own (medium: 40 frames), bounded to
/// about 10 frames of 1920x1080 (at least 10 frames), because the lookahead's frames are most of x264's memory
/// (~6.7 MB each at 1080p): 1280x720 -> 22, 1920x1080 -> 10. An unknown preset counts as medium.
int x264Lookahead(const std::string& preset, int width, int height);

struct VideoOptions {
    int width = 0; ///< frame size handed to addFrame; odd sizes are padded to even for yuv420p (paddedWidth)
    int height = 0;
    double fps = 30.0;
    int quality = kDefaultQuality;
    std::string preset = "medium"; ///< x264 preset
    bool alpha = false;            ///< WebM only: encode yuva420p (VP9 with alpha)
    /// Audio to mux (AAC in MP4, Opus in WebM; ignored for GIF), taken from audioStart seconds for audioDuration.
    std::filesystem::path audio;
    double audioStart = 0.0;
    double audioDuration = 0.0;
};

/// One output file being encoded. Write to a temporary path and rename it yourself when finish() succeeds;
/// destroying an unfinished encoder closes (and leaves) the partial file, which the caller deletes.
class VideoEncoder {
public:
    virtual ~VideoEncoder() = default;
    /// GIF needs its palette before the first frame: feed it a few frames sampled across the clip first.
    virtual bool wantsPaletteSamples() const { return false; }
    virtual Expected<void> addPaletteSample(const Image& frame);
    /// A frame of the options' size: premultiplied RGBA floats, rows top-down (as FrameRenderer delivers).
    virtual Expected<void> addFrame(const Image& frame) = 0;
    /// Whether addFrameRgba8 takes this encoder's frames: opaque frames whose size needs no padding, not a GIF.
    virtual bool takesRgba8() const { return false; }
    /// A frame as opaque 8-bit RGBA, rows top-down, which `fill` writes into a buffer of the options' width *
    /// height * 4 bytes that the encoder owns (recycled from frame to frame): the same frame as addFrame of a float
    /// frame that toRgba8 turns into those bytes. When `fill` returns false nothing is added. Only when takesRgba8().
    virtual Expected<void> addFrameRgba8(const std::function<bool(std::span<std::uint8_t>)>& fill);
    /// Flushes the encoders, writes the rest of the audio and the trailer (and, for MP4, moves the index to the front).
    virtual Expected<void> finish() = 0;
    /// The encoded frame size: the options' size, rounded up to even for yuv420p / yuva420p.
    virtual int paddedWidth() const = 0;
    virtual int paddedHeight() const = 0;
};

/// Opens the file and its encoders. `path` may be a temporary name: the container comes from `format`.
Expected<std::unique_ptr<VideoEncoder>> openVideoEncoder(const std::filesystem::path& path, VideoFormat format,
                                                         const VideoOptions& options);

/// Checks that `path` can be opened and decoded as audio (it has an audio stream FFmpeg can decode).
Expected<void> checkAudioFile(const std::filesystem::path& path);

} // namespace simplicia::video
