#include "video/video_reader.h"

#include "core/image_signature.h"
#include "video/video_reader_state.h"

extern "C" {
#include <libavutil/display.h>
}

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdarg>
#include <cstring>
#include <limits>
#include <mutex>
#include <optional>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

namespace simplicia::video {

namespace {

/// The demuxers the reader lets FFmpeg pick: containers that hold their own media. Playlists and concatenations
/// (hls, concat) would open other files, which may be devices; image demuxers would read a still as a clip.
constexpr const char* kDemuxers = "mov,matroska,webm,avi,mpegts,mpeg,flv,ogg,asf,mxf";
constexpr const char* kDemuxerNames = "MP4/MOV, WebM/MKV, AVI, MPEG-TS/PS, FLV, Ogg, WMV, MXF";

/// A read of frame k whose keyframe is at most this many pictures past the current one decodes forward: a seek
/// flushes the decoder and its threads, which costs about as much as decoding that many pictures.
constexpr std::int64_t kForwardSlack = 8;

/// The most pictures a stream may have (over 4 days at 25 fps): the index stays under 160 MB even for a hostile file
/// of tiny packets.
constexpr std::size_t kMaxPictures = 10'000'000;

// What FFmpeg logs (at the level quietFfmpegLogs sets: errors) in a thread that is opening a video goes into that
// open's message instead of to stderr. The callback is process-wide; in any other thread, or outside an open, it
// is FFmpeg's own. (Not StderrCapture: that would swallow every thread's stderr for the whole index pass.)
thread_local std::string* t_openLog = nullptr;
constexpr std::size_t kOpenLogChars = 300;

void openLogCallback(void* context, int level, const char* format, va_list args)
{
    if (!t_openLog) {
        av_log_default_callback(context, level, format, args);
        return;
    }
    if (level > av_log_get_level() || t_openLog->size() >= kOpenLogChars) {
        return;
    }
    char line[512];
    int printPrefix = 0;
    // No context: the message without its "[mov,mp4,m4a,3gp,3g2,mj2 @ 0x55e1...]" prefix.
    if (av_log_format_line2(nullptr, level, format, args, line, sizeof line, &printPrefix) < 0) {
        return;
    }
    std::string text;
    for (const char* c = line; *c; ++c) {
        if (static_cast<unsigned char>(*c) >= 0x20) {
            text += *c;
        }
    }
    if (text.empty()) {
        return;
    }
    if (!t_openLog->empty()) {
        *t_openLog += "; ";
    }
    *t_openLog += text;
    if (t_openLog->size() > kOpenLogChars) {
        t_openLog->resize(kOpenLogChars);
        *t_openLog += "...";
    }
}

/// Collects this thread's FFmpeg log lines while alive.
class OpenLog {
public:
    OpenLog()
    {
        static std::once_flag once;
        std::call_once(once, [] { av_log_set_callback(openLogCallback); });
        t_openLog = &m_text;
    }
    ~OpenLog() { t_openLog = nullptr; }
    OpenLog(const OpenLog&) = delete;
    OpenLog& operator=(const OpenLog&) = delete;
    const std::string& text() const { return m_text; }

private:
    std::string m_text;
};

} // namespace

// The next picture in presentation order; false once the stream has ended.
Expected<bool> VideoReader::State::decodeNext(AVFrame* into)
{
    for (;;) {
        int r = avcodec_receive_frame(decoder.get(), into);
        if (r >= 0) {
            ++stats.picturesDecoded;
            decodedSinceSeek = true;
            return true;
        }
        if (r == AVERROR_EOF) {
            return false;
        }
        if (r != AVERROR(EAGAIN)) {
            return std::unexpected(error("cannot decode the video (" + avError(r) + "); the file may be corrupt"));
        }
        r = av_read_frame(format.get(), packet.get());
        if (r == AVERROR_EOF) {
            if (flushed) {
                return false;
            }
            flushed = true;
            if (int s = avcodec_send_packet(decoder.get(), nullptr); s < 0 && s != AVERROR_EOF) {
                return std::unexpected(error("cannot decode the video (" + avError(s) + ")"));
            }
            continue;
        }
        if (r < 0) {
            return std::unexpected(error("cannot read the video (" + avError(r) + "); the file may be truncated"));
        }
        if (packet->stream_index != streamIndex) {
            av_packet_unref(packet.get());
            continue;
        }
        // The decoder just asked for input, so it takes this packet (it may not refuse both ways at once).
        r = avcodec_send_packet(decoder.get(), packet.get());
        av_packet_unref(packet.get());
        if (r == AVERROR_INVALIDDATA && !decodedSinceSeek) {
            // Pictures before the first keyframe after a seek may reference what the decoder never saw (a stream
            // cut mid-GOP); they are skipped until a picture decodes. Past that, damaged data is an error.
            continue;
        }
        if (r < 0) {
            return std::unexpected(error("cannot decode the video (" + avError(r) + "); the file may be corrupt"));
        }
    }
}

// Decodes until `current` is the last picture at or before `want` ticks (or the stream ends).
Expected<void> VideoReader::State::decodeForward(std::int64_t want)
{
    for (;;) {
        if (haveCurrent && currentTicks == want) {
            return {};
        }
        if (!haveAhead) {
            auto got = decodeNext(ahead.get());
            if (!got) {
                return std::unexpected(got.error());
            }
            if (!*got) {
                return {};
            }
            aheadTicks = ahead->best_effort_timestamp;
            if (aheadTicks == AV_NOPTS_VALUE) {
                aheadTicks = ahead->pts;
            }
            haveAhead = true;
            if (aheadTicks == AV_NOPTS_VALUE) {
                return std::unexpected(error("a decoded picture has no timestamp; remux the file (ffmpeg -i IN -c copy "
                                             "OUT.mp4)"));
            }
        }
        if (aheadTicks > want) {
            return {};
        }
        std::swap(current, ahead);
        av_frame_unref(ahead.get());
        currentTicks = aheadTicks;
        haveCurrent = true;
        haveAhead = false;
    }
}

// Seeks to the keyframe at or before `want` and decodes forward. The container's seek may land after the picture
// (it searches by decode time, or its keyframe index is coarse): then the keyframe before is tried, then the start.
Expected<void> VideoReader::State::seekTo(std::int64_t want)
{
    auto key = std::upper_bound(keyframes.begin(), keyframes.end(), want);
    for (int attempt = 0;; ++attempt) {
        const bool fromStart = key == keyframes.begin() || attempt >= 3;
        const std::int64_t target = fromStart ? startTicks : *std::prev(key);
        ++stats.seeks;
        int r = -1;
        if (fromStart && byteSeekable) {
            // The very first byte: a timestamp search in a stream without an index (MPEG-TS) can land past it.
            r = av_seek_frame(format.get(), -1, 0, AVSEEK_FLAG_BYTE);
        }
        if (r < 0) {
            r = fromStart ? avformat_seek_file(format.get(), streamIndex, std::numeric_limits<std::int64_t>::min(),
                                               target, target, 0)
                          : av_seek_frame(format.get(), streamIndex, target, AVSEEK_FLAG_BACKWARD);
        }
        if (r < 0) {
            return std::unexpected(error("cannot seek (" + avError(r) + ")"));
        }
        avcodec_flush_buffers(decoder.get());
        flushed = false;
        decodedSinceSeek = false;
        haveCurrent = haveAhead = false;
        av_frame_unref(current.get());
        av_frame_unref(ahead.get());
        if (auto d = decodeForward(want); !d) {
            return d;
        }
        if (haveCurrent || fromStart) {
            return {};
        }
        --key;
    }
}

Expected<void> VideoReader::State::settleOn(std::int64_t want)
{
    if (haveCurrent && currentTicks == want) {
        return {};
    }
    bool forward = haveCurrent && currentTicks < want;
    if (forward) {
        // Decoding forward from here beats seeking unless a keyframe lies well past the current picture.
        const auto key = std::upper_bound(keyframes.begin(), keyframes.end(), want);
        if (key != keyframes.begin()) {
            const std::int64_t keyIndex = pictureIndex(*std::prev(key));
            forward = keyIndex <= pictureIndex(currentTicks) + kForwardSlack;
        }
    }
    if (forward) {
        if (auto d = decodeForward(want); !d) {
            return d;
        }
    } else if (auto s = seekTo(want); !s) {
        return s;
    }
    if (!haveCurrent) {
        const double seconds = av_q2d(timeBase) * static_cast<double>(want - startTicks);
        return std::unexpected(
            error("no picture decodes at " + std::to_string(seconds) + " s; the file may be corrupt"));
    }
    return {};
}

VideoReader::VideoReader(std::unique_ptr<State> state)
    : m_state(std::move(state))
{}
VideoReader::VideoReader(VideoReader&& other) noexcept = default;
VideoReader& VideoReader::operator=(VideoReader&& other) noexcept = default;
VideoReader::~VideoReader() = default;

Expected<VideoReader> VideoReader::open(const std::filesystem::path& path, int decoderThreads)
{
    quietFfmpegLogs();
    auto s = std::make_unique<State>();
    s->path = path;
    s->decoderThreads = decoderThreads;
    // What FFmpeg logs while opening ("moov atom not found") joins the one-line message.
    OpenLog log;
    if (auto opened = s->open(); !opened) {
        std::string message = opened.error().message;
        if (!log.text().empty()) {
            message += " [FFmpeg: " + log.text() + "]";
        }
        return fail(message);
    }
    return VideoReader(std::move(s));
}

Expected<void> VideoReader::State::open()
{
    const auto isoMedia = checkInput();
    if (!isoMedia) {
        return std::unexpected(isoMedia.error());
    }
    if (auto container = openContainer(*isoMedia); !container) {
        return container;
    }
    const auto codec = pickStream();
    if (!codec) {
        return std::unexpected(codec.error());
    }
    if (auto picture = readPictureFormat(); !picture) {
        return picture;
    }
    if (auto decoding = openDecoder(*codec); !decoding) {
        return decoding;
    }
    const auto lastEnd = indexPackets();
    if (!lastEnd) {
        return std::unexpected(lastEnd.error());
    }
    measureTiming(*lastEnd);
    return decodeFirst();
}

Expected<bool> VideoReader::State::checkInput()
{
    // FFmpeg would read a device or a FIFO for ever: only a regular file within the bound goes to it. The file is
    // closed again before FFmpeg opens it.
    auto file = InputFile::open(path, kVideoInput);
    if (!file) {
        return std::unexpected(file.error());
    }
    auto head = file->head(kImageSignatureBytes);
    if (!head) {
        return std::unexpected(head.error());
    }
    if (const auto image = detectImageFormat(*head, path.extension().string())) {
        return std::unexpected(
            error("this is a " + std::string(image->name) + " image, not a video; use it as a still image"));
    }
    // Starts like MP4 / MOV (an "ftyp" box).
    return head->size() >= 8 && head->compare(4, 4, "ftyp") == 0;
}

Expected<void> VideoReader::State::openContainer(bool isoMedia)
{
    AVDictionary* options = nullptr;
    av_dict_set(&options, "protocol_whitelist", "file", 0);
    av_dict_set(&options, "format_whitelist", kDemuxers, 0);
    AVFormatContext* raw = nullptr;
    // "file:" so that a colon in the name is not read as a protocol.
    const std::string url = "file:" + path.string();
    const int opened = avformat_open_input(&raw, url.c_str(), nullptr, &options);
    av_dict_free(&options);
    if (opened < 0) {
        if (isoMedia && opened == AVERROR_INVALIDDATA) {
            // ffmpeg and most cameras write the MP4 index (the moov box) last: a cut file has none.
            return std::unexpected(error("the MP4/MOV file has no index (moov box): it is truncated, or its "
                                         "recording never finished"));
        }
        if (opened == AVERROR_EOF) {
            return std::unexpected(error("the file ends inside its header: it is truncated or empty"));
        }
        if (opened == AVERROR(EINVAL) || opened == AVERROR_INVALIDDATA) {
            return std::unexpected(error(std::string("not a video in a format Simplicia reads (") + kDemuxerNames +
                                         "), or its header is truncated (" + avError(opened) + ")"));
        }
        return std::unexpected(error("cannot open video (" + avError(opened) + ")"));
    }
    format.reset(raw);
    byteSeekable = std::strcmp(raw->iformat->name, "mpegts") == 0 || std::strcmp(raw->iformat->name, "mpeg") == 0;
    if (int r = avformat_find_stream_info(raw, nullptr); r < 0) {
        return std::unexpected(error("cannot read the video's streams (" + avError(r) +
                                     "); the file may be "
                                     "truncated or corrupt"));
    }
    return {};
}

Expected<const AVCodec*> VideoReader::State::pickStream()
{
    AVFormatContext* raw = format.get();
    for (unsigned i = 0; i < raw->nb_streams; ++i) {
        if (raw->streams[i]->codecpar->codec_type == AVMEDIA_TYPE_AUDIO) {
            audio = true;
        }
    }
    const AVCodec* codec = nullptr;
    streamIndex = av_find_best_stream(raw, AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
    if (streamIndex == AVERROR_STREAM_NOT_FOUND) {
        return std::unexpected(error("the file has no video stream" + std::string(audio ? " (only audio)" : "")));
    }
    if (streamIndex < 0 || !codec) {
        const AVStream* st = streamIndex >= 0 ? raw->streams[streamIndex] : nullptr;
        const AVCodecDescriptor* d = st ? avcodec_descriptor_get(st->codecpar->codec_id) : nullptr;
        return std::unexpected(error("this FFmpeg has no decoder for its video codec" +
                                     std::string(d ? std::string(" (") + d->name + ")" : "") +
                                     "; convert it first, e.g. ffmpeg -i IN -c:v libx264 -crf 16 OUT.mp4"));
    }
    stream = raw->streams[streamIndex];
    timeBase = stream->time_base;
    for (unsigned i = 0; i < raw->nb_streams; ++i) {
        if (static_cast<int>(i) != streamIndex) {
            raw->streams[i]->discard = AVDISCARD_ALL;
        }
    }
    return codec;
}

Expected<void> VideoReader::State::readPictureFormat()
{
    AVFormatContext* raw = format.get();
    const AVCodecParameters* par = stream->codecpar;
    width = par->width;
    height = par->height;
    if (width <= 0 || height <= 0) {
        return std::unexpected(error("the video stream has no picture size"));
    }
    if (width > kMaxSide || height > kMaxSide || static_cast<std::int64_t>(width) * height > kMaxPixels) {
        return std::unexpected(error("video is " + std::to_string(width) + "x" + std::to_string(height) +
                                     ", larger than the limit of " + std::to_string(kMaxPixels) + " pixels (" +
                                     std::to_string(kMaxSide) + " per side); scale it down first"));
    }

    const AVRational guessed = av_guess_frame_rate(raw, stream, nullptr);
    if (guessed.num <= 0 || guessed.den <= 0 || av_q2d(guessed) > 1000.0) {
        return std::unexpected(error("the video stream has no usable frame rate"));
    }
    rate = FrameRate{guessed.num, guessed.den};

    std::size_t matrixSize = 0;
    if (const std::uint8_t* matrix = av_stream_get_side_data(stream, AV_PKT_DATA_DISPLAYMATRIX, &matrixSize);
        matrix && matrixSize >= 9 * sizeof(std::int32_t)) {
        const double counterClockwise = av_display_rotation_get(reinterpret_cast<const std::int32_t*>(matrix));
        if (std::isfinite(counterClockwise)) {
            const long quarter = std::lround(-counterClockwise / 90.0);
            rotation = static_cast<int>(((quarter % 4) + 4) % 4) * 90;
        }
    }
    return {};
}

Expected<void> VideoReader::State::openDecoder(const AVCodec* codec)
{
    const AVCodecParameters* par = stream->codecpar;
    decoder.reset(avcodec_alloc_context3(codec));
    if (!decoder || avcodec_parameters_to_context(decoder.get(), par) < 0) {
        return std::unexpected(error("cannot set up the video decoder"));
    }
    decoder->pkt_timebase = timeBase;
    // Frame threads hold a picture each: a few are as fast on 1080p and keep the memory the same on any machine.
    decoder->thread_count =
        decoderThreads > 0 ? decoderThreads : static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 4u));
    if (int r = avcodec_open2(decoder.get(), codec, nullptr); r < 0) {
        return std::unexpected(error(std::string("cannot open the ") + codec->name + " decoder (" + avError(r) + ")"));
    }
    packet.reset(av_packet_alloc());
    current.reset(av_frame_alloc());
    ahead.reset(av_frame_alloc());
    if (!packet || !current || !ahead) {
        return std::unexpected(error("out of memory"));
    }
    return {};
}

Expected<std::int64_t> VideoReader::State::indexPackets()
{
    AVFormatContext* raw = format.get();
    // The index: one pass over the stream's packets, demuxing only. A read error or a packet cut short is a
    // truncated or damaged file, reported now rather than at some frame of a render.
    std::int64_t lastEnd = std::numeric_limits<std::int64_t>::min();
    std::int64_t packets = 0; // including those an edit list drops, as the container's frame count does
    for (;;) {
        const int r = av_read_frame(raw, packet.get());
        if (r == AVERROR_EOF) {
            break;
        }
        if (r < 0) {
            return std::unexpected(error("cannot read the video (" + avError(r) +
                                         "); the file is truncated or "
                                         "corrupt"));
        }
        AVPacket* p = packet.get();
        if (p->stream_index == streamIndex) {
            ++packets;
            if (p->flags & AV_PKT_FLAG_CORRUPT) {
                av_packet_unref(p);
                return std::unexpected(error("the video data ends early or is damaged (at packet " +
                                             std::to_string(packets) + "); the file is truncated or corrupt"));
            }
            const std::int64_t ticks = p->pts != AV_NOPTS_VALUE ? p->pts : p->dts;
            // A packet an edit list hides is no picture of the clip, but a keyframe among them is where decoding
            // the clip's first pictures starts.
            const bool hidden = (p->flags & AV_PKT_FLAG_DISCARD) != 0;
            if (ticks == AV_NOPTS_VALUE && !hidden) {
                av_packet_unref(p);
                return std::unexpected(error("the video has no timestamps; remux it first, e.g. ffmpeg -i IN -c "
                                             "copy OUT.mp4"));
            }
            if (ticks != AV_NOPTS_VALUE && (p->flags & AV_PKT_FLAG_KEY)) {
                keyframes.push_back(ticks);
            }
            if (!hidden) {
                if (pictures.size() >= kMaxPictures) {
                    av_packet_unref(p);
                    return std::unexpected(error("the video has more than " + std::to_string(kMaxPictures) +
                                                 " frames, the most Simplicia reads; cut it into parts first"));
                }
                pictures.push_back(ticks);
                lastEnd = std::max(lastEnd, ticks + std::max<std::int64_t>(p->duration, 0));
            }
        }
        av_packet_unref(p);
    }
    if (pictures.empty()) {
        return std::unexpected(error("the video stream has no frames"));
    }
    if (stream->nb_frames > 0 && packets < stream->nb_frames) {
        return std::unexpected(error("the video data ends after " + std::to_string(packets) + " of " +
                                     std::to_string(stream->nb_frames) + " frames; the file is truncated"));
    }
    std::sort(pictures.begin(), pictures.end());
    pictures.erase(std::unique(pictures.begin(), pictures.end()), pictures.end());
    std::sort(keyframes.begin(), keyframes.end());
    // Pictures before the first keyframe cannot be decoded (a stream cut mid-GOP, as a recording joined late):
    // the clip starts at its first keyframe.
    if (!keyframes.empty() && keyframes.front() > pictures.front()) {
        pictures.erase(pictures.begin(), std::lower_bound(pictures.begin(), pictures.end(), keyframes.front()));
    }
    return lastEnd;
}

void VideoReader::State::measureTiming(std::int64_t lastEnd)
{
    startTicks = pictures.front();
    const double tick = av_q2d(timeBase);
    const double toleranceSeconds = std::min(kTimestampTolerance, 0.25 / rate.value());
    toleranceTicks = static_cast<std::int64_t>(std::floor(toleranceSeconds / tick));
    // The last picture lasts its packet's duration, or one frame when the container gives none.
    std::int64_t end = lastEnd;
    if (end <= pictures.back()) {
        end = pictures.back() + std::max<std::int64_t>(1, gridTicks(1));
    }
    const std::int64_t span = end - startTicks;
    duration = static_cast<double>(span) * tick;
    frameCount =
        std::max<std::int64_t>(1, av_rescale_rnd(std::max<std::int64_t>(0, span - toleranceTicks),
                                                 static_cast<std::int64_t>(rate.num) * timeBase.num,
                                                 static_cast<std::int64_t>(rate.den) * timeBase.den, AV_ROUND_UP));
    variable = static_cast<std::int64_t>(pictures.size()) != frameCount;
    for (std::size_t i = 0; i < pictures.size() && !variable; ++i) {
        const std::int64_t grid = startTicks + gridTicks(static_cast<std::int64_t>(i));
        variable = std::llabs(pictures[i] - grid) > toleranceTicks;
    }
}

Expected<void> VideoReader::State::decodeFirst()
{
    for (int i = 0; i < 256; ++i) {
        // As OpenImageIO turns an 8-bit file into floats (a product, which differs from i / 255 in the last bit).
        toFloat[static_cast<std::size_t>(i)] = static_cast<float>(i) * (1.0f / 255.0f);
    }

    // Back to the start, and the first picture decoded: a codec that cannot decode this stream fails here.
    if (auto first = seekTo(startTicks); !first) {
        return std::unexpected(first.error());
    }
    if (!haveCurrent) {
        return std::unexpected(error("its first frame does not decode; the file may be corrupt"));
    }
    stats.seeks = 0;
    return {};
}

const std::filesystem::path& VideoReader::path() const
{
    return m_state->path;
}
int VideoReader::width() const
{
    return m_state->width;
}
int VideoReader::height() const
{
    return m_state->height;
}
FrameRate VideoReader::frameRate() const
{
    return m_state->rate;
}
std::int64_t VideoReader::frameCount() const
{
    return m_state->frameCount;
}
double VideoReader::duration() const
{
    return m_state->duration;
}
std::int64_t VideoReader::pictureCount() const
{
    return static_cast<std::int64_t>(m_state->pictures.size());
}
bool VideoReader::variableFrameRate() const
{
    return m_state->variable;
}
bool VideoReader::hasAudio() const
{
    return m_state->audio;
}
int VideoReader::rotation() const
{
    return m_state->rotation;
}
const char* VideoReader::codecName() const
{
    return m_state->decoder->codec->name;
}
VideoReader::Stats VideoReader::stats() const
{
    m_state->finishReadAhead(); // the job counts what it decodes
    return m_state->stats;
}

double VideoReader::frameTime(std::int64_t k) const
{
    return static_cast<double>(k) * m_state->rate.den / m_state->rate.num;
}

std::int64_t VideoReader::frameAt(double t) const
{
    if (!(t > 0.0)) {
        return 0;
    }
    const double k = std::floor((t + 1e-6) * m_state->rate.num / m_state->rate.den);
    if (k >= static_cast<double>(m_state->frameCount - 1)) {
        return m_state->frameCount - 1;
    }
    return static_cast<std::int64_t>(k);
}

Expected<void> VideoReader::State::decodeFrame(std::int64_t k)
{
    if (k < 0 || k >= frameCount) {
        return std::unexpected(error("no frame " + std::to_string(k) + " (the video has frames 0 to " +
                                     std::to_string(frameCount - 1) + ")"));
    }
    const std::int64_t picture = std::max<std::int64_t>(0, pictureIndex(startTicks + gridTicks(k) + toleranceTicks));
    if (auto settled = settleOn(pictures[static_cast<std::size_t>(picture)]); !settled) {
        // The decoder's state is unknown after an error: the next read seeks.
        haveCurrent = haveAhead = false;
        return settled;
    }
    return scaleToRgba(current.get());
}

void VideoReader::State::finishReadAhead()
{
    if (readAheadJob.valid()) {
        readAheadResult = readAheadJob.get();
    }
}

Expected<void> VideoReader::read(std::int64_t k, Image& out)
{
    State& s = *m_state;
    s.finishReadAhead();
    const std::int64_t wasAhead = std::exchange(s.readAheadFrame, -1);
    std::optional<Expected<void>> result = std::exchange(s.readAheadResult, std::nullopt);
    // The frame read ahead is the one asked for: what decoding it now would give (its picture, or its error).
    if (wasAhead != k || !result) {
        result = s.decodeFrame(k);
    }
    if (!*result) {
        return *result;
    }
    s.expandRgba(out);
    return {};
}

void VideoReader::readAhead(std::int64_t k)
{
    State& s = *m_state;
    s.finishReadAhead();
    s.readAheadResult.reset();
    s.readAheadFrame = -1;
    if (k < 0 || k >= s.frameCount) {
        return;
    }
    State* state = &s; // the state stays where it is when the reader moves
    try {
        s.readAheadJob = std::async(std::launch::async, [state, k] { return state->decodeFrame(k); });
        s.readAheadFrame = k;
    } catch (const std::system_error&) { // no thread to be had: read(k) decodes it then
    }
}

Image turnClockwise(const Image& stored, int rotation)
{
    const int quarter = static_cast<int>(((std::lround(rotation / 90.0) % 4) + 4) % 4);
    if (quarter == 0) {
        return stored;
    }
    const int w = stored.width, h = stored.height;
    Image out(quarter == 2 ? w : h, quarter == 2 ? h : w);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            // Where stored pixel (x, y) lands: a quarter turn clockwise takes it to (h - 1 - y, x).
            int u = x, v = y;
            if (quarter == 1) {
                u = h - 1 - y;
                v = x;
            } else if (quarter == 2) {
                u = w - 1 - x;
                v = h - 1 - y;
            } else {
                u = y;
                v = w - 1 - x;
            }
            const float* p = &stored.rgba[stored.index(x, y)];
            float* q = &out.rgba[out.index(u, v)];
            q[0] = p[0];
            q[1] = p[1];
            q[2] = p[2];
            q[3] = p[3];
        }
    }
    return out;
}

} // namespace simplicia::video
