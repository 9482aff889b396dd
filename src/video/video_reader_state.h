#pragma once
// Internal to simplicia_video: the state behind a VideoReader, shared by video_reader.cpp (opening, the index,
// seeking and decoding) and video_reader_convert.cpp (a decoded picture to an Image).
#include "video/ffmpeg_ptr.h"
#include "video/video_reader.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace simplicia::video {

struct AvFree {
    void operator()(std::uint8_t* p) const { av_free(p); }
};

struct VideoReader::State {
    std::filesystem::path path;
    int decoderThreads = 0; ///< as VideoReader::open takes it
    InputPtr format;
    int streamIndex = -1;
    AVStream* stream = nullptr;
    CodecContextPtr decoder;
    PacketPtr packet;
    AVRational timeBase{1, 1};

    // The index: every picture's presentation time (sorted), and the keyframes' (sorted), in timeBase ticks.
    std::vector<std::int64_t> pictures;
    std::vector<std::int64_t> keyframes;
    std::int64_t startTicks = 0;
    std::int64_t toleranceTicks = 0;

    int width = 0;
    int height = 0;
    FrameRate rate;
    std::int64_t frameCount = 0;
    double duration = 0.0;
    bool variable = false;
    bool audio = false;
    int rotation = 0;

    // Decoding: `current` is the picture read() last settled on; `ahead` a picture decoded past it (when a read
    // overshot, at a gap of variable-rate footage). Their times are in ticks.
    FramePtr current;
    FramePtr ahead;
    bool haveCurrent = false;
    bool haveAhead = false;
    std::int64_t currentTicks = 0;
    std::int64_t aheadTicks = 0;
    bool flushed = false;          // the demuxer ended and the decoder was told
    bool decodedSinceSeek = false; // a picture came out of the decoder since the last seek
    bool byteSeekable = false;     // MPEG-TS / PS: packets resynchronise at any byte, the start is byte 0

    // Colour conversion.
    SwsPtr sws;
    int swsWidth = 0, swsHeight = 0, swsFormat = -1, swsSpace = -1, swsRange = -1;
    std::unique_ptr<std::uint8_t, AvFree> rgba;
    int rgbaStride = 0;
    bool rgbaDeep = false;  // 16 bits a sample
    bool rgbaAlpha = false; // the codec carries alpha
    std::array<float, 256> toFloat{};

    Stats stats;

    // Reading ahead (VideoReader::readAhead): decodeFrame(readAheadFrame) on another thread. Declared last, so that
    // destroying the state waits for the job before anything it uses goes.
    std::int64_t readAheadFrame = -1;
    std::optional<Expected<void>> readAheadResult;
    std::future<Expected<void>> readAheadJob;

    Error error(const std::string& what) const { return Error{path.string() + ": " + what}; }

    std::int64_t pictureIndex(std::int64_t ticks) const
    {
        const auto it = std::upper_bound(pictures.begin(), pictures.end(), ticks);
        return static_cast<std::int64_t>(it - pictures.begin()) - 1;
    }
    /// The grid time k / fps in ticks from the start, rounded down.
    std::int64_t gridTicks(std::int64_t k) const
    {
        return av_rescale_rnd(k, static_cast<std::int64_t>(rate.den) * timeBase.den,
                              static_cast<std::int64_t>(rate.num) * timeBase.num, AV_ROUND_DOWN);
    }

    Expected<bool> decodeNext(AVFrame* into);
    Expected<void> decodeForward(std::int64_t want);
    Expected<void> seekTo(std::int64_t want);
    Expected<void> settleOn(std::int64_t want);
    /// `frame` as a width x height premultiplied RGBA Image, reusing out's pixels when the size matches:
    /// scaleToRgba, then expandRgba.
    Expected<void> convert(const AVFrame* frame, Image& out);
    /// `frame` converted to RGBA at 8 or 16 bits a sample into `rgba` (rgbaDeep, rgbaAlpha say which).
    Expected<void> scaleToRgba(const AVFrame* frame);
    /// `rgba` as floats into `out`.
    void expandRgba(Image& out) const;
    /// Frame k settled on and scaled into `rgba` (read() but the floats).
    Expected<void> decodeFrame(std::int64_t k);
    /// Waits for the read-ahead job, if one runs, keeping its result in readAheadResult.
    void finishReadAhead();
    Expected<void> open();

    // The steps of open(), in order; each sets the fields it names and fails with a one-line message.
    /// A regular file within kVideoInput that is no still image; true if it starts like MP4 / MOV.
    Expected<bool> checkInput();
    /// format (whitelisted demuxers only), byteSeekable, the streams' parameters.
    Expected<void> openContainer(bool isoMedia);
    /// audio, streamIndex, stream, timeBase; every other stream discarded. Returns the video stream's decoder.
    Expected<const AVCodec*> pickStream();
    /// width and height (within kMaxPixels / kMaxSide), rate, rotation.
    Expected<void> readPictureFormat();
    /// decoder, packet, current, ahead.
    Expected<void> openDecoder(const AVCodec* codec);
    /// pictures and keyframes from one pass over the packets. Returns where the last picture ends, in ticks.
    Expected<std::int64_t> indexPackets();
    /// startTicks, toleranceTicks, duration, frameCount, variable, from the index.
    void measureTiming(std::int64_t lastEnd);
    /// toFloat, and `current` the first picture: a codec that cannot decode the stream fails here.
    Expected<void> decodeFirst();
};

} // namespace simplicia::video
