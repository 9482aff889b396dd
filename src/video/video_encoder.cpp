#include "video/video_encoder.h"

#include "core/parallel.h"

#include "video/audio_mux.h"
#include "video/encode_thread.h"
#include "video/ffmpeg_ptr.h"
#include "video/frame_ops.h"

extern "C" {
#include <libavfilter/buffersink.h>
#include <libavfilter/buffersrc.h>
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
}

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <mutex>

namespace simplicia::video {

void quietFfmpegLogs()
{
    static std::once_flag once;
    std::call_once(once, [] { av_log_set_level(AV_LOG_ERROR); });
}

std::optional<VideoFormat> videoFormatFor(const std::filesystem::path& path)
{
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".mp4") {
        return VideoFormat::Mp4;
    }
    if (ext == ".webm") {
        return VideoFormat::Webm;
    }
    if (ext == ".gif") {
        return VideoFormat::Gif;
    }
    return std::nullopt;
}

const char* videoFormatName(VideoFormat format)
{
    switch (format) {
    case VideoFormat::Mp4:
        return "mp4";
    case VideoFormat::Webm:
        return "webm";
    case VideoFormat::Gif:
        return "gif";
    }
    return "mp4";
}

int x264Crf(int quality)
{
    return static_cast<int>(std::lround(51.0 - 0.41 * std::clamp(quality, 0, 100)));
}

int x264Lookahead(const std::string& preset, int width, int height)
{
    // rc-lookahead of each preset (x264 --fullhelp).
    static const std::pair<const char*, int> kPresets[] = {
        {"ultrafast", 0}, {"superfast", 0}, {"veryfast", 10}, {"faster", 20},   {"fast", 30},
        {"medium", 40},   {"slow", 50},     {"slower", 60},   {"veryslow", 60}, {"placebo", 60},
    };
    int own = 40;
    for (const auto& [name, frames] : kPresets) {
        if (preset == name) {
            own = frames;
        }
    }
    const double pixels = std::max(1.0, static_cast<double>(width) * static_cast<double>(height));
    const int bound = std::max(10, static_cast<int>(std::lround(10.0 * 1920.0 * 1080.0 / pixels)));
    return std::min(own, bound);
}

int vp9Crf(int quality)
{
    return static_cast<int>(std::lround(63.0 - 0.5 * std::clamp(quality, 0, 100)));
}

int gifColours(int quality)
{
    return std::min(256, static_cast<int>(std::lround(64.0 + 2.88 * std::clamp(quality, 0, 100))));
}

Expected<void> VideoEncoder::addPaletteSample(const Image&)
{
    return {};
}

Expected<void> VideoEncoder::addFrameRgba8(const std::function<bool(std::span<std::uint8_t>)>&)
{
    return fail("this encoder takes float frames only");
}

namespace {

// Frames up to 720p are encoded on a second thread (EncodeThread); larger ones on the caller's (LibavEncoder::addFrame).
constexpr std::int64_t kThreadedPixels = 1280 * 720;

// A filter graph with named buffer sources and one buffer sink, from a filter description.
struct Graph {
    FilterGraphPtr graph;
    AVFilterContext* src = nullptr;
    AVFilterContext* pal = nullptr; // second source (paletteuse), or null
    AVFilterContext* sink = nullptr;
};

Expected<Graph> makeGraph(const std::string& desc, int w, int h, AVRational tb, bool withPalette)
{
    Graph g;
    g.graph.reset(avfilter_graph_alloc());
    g.graph->nb_threads = 1;
    char args[256];
    std::snprintf(args, sizeof args, "video_size=%dx%d:pix_fmt=%d:time_base=%d/%d:pixel_aspect=1/1", w, h,
                  static_cast<int>(AV_PIX_FMT_RGBA), tb.num, tb.den);
    const AVFilter* buffer = avfilter_get_by_name("buffer");
    if (avfilter_graph_create_filter(&g.src, buffer, "in", args, nullptr, g.graph.get()) < 0) {
        return fail("gif: cannot set up the filter graph");
    }
    if (withPalette) {
        std::snprintf(args, sizeof args, "video_size=16x16:pix_fmt=%d:time_base=%d/%d:pixel_aspect=1/1",
                      static_cast<int>(AV_PIX_FMT_RGB32), tb.num, tb.den);
        if (avfilter_graph_create_filter(&g.pal, buffer, "pal", args, nullptr, g.graph.get()) < 0) {
            return fail("gif: cannot set up the filter graph");
        }
    }
    if (avfilter_graph_create_filter(&g.sink, avfilter_get_by_name("buffersink"), "out", nullptr, nullptr,
                                     g.graph.get()) < 0) {
        return fail("gif: cannot set up the filter graph");
    }
    AVFilterInOut* outputs = avfilter_inout_alloc();
    outputs->name = av_strdup("in");
    outputs->filter_ctx = g.src;
    if (withPalette) {
        AVFilterInOut* second = avfilter_inout_alloc();
        second->name = av_strdup("pal");
        second->filter_ctx = g.pal;
        outputs->next = second;
    }
    AVFilterInOut* inputs = avfilter_inout_alloc();
    inputs->name = av_strdup("out");
    inputs->filter_ctx = g.sink;
    int r = avfilter_graph_parse_ptr(g.graph.get(), desc.c_str(), &inputs, &outputs, nullptr);
    avfilter_inout_free(&inputs);
    avfilter_inout_free(&outputs);
    if (r < 0 || (r = avfilter_graph_config(g.graph.get(), nullptr)) < 0) {
        return fail("gif: cannot set up the filter graph (" + avError(r) + ")");
    }
    return g;
}

class LibavEncoder final : public VideoEncoder {
public:
    ~LibavEncoder() override { m_thread.reset(); } // before the codec and the file it writes to
    Expected<void> open(const std::filesystem::path& path, VideoFormat format, const VideoOptions& options);

    bool wantsPaletteSamples() const override { return m_format == VideoFormat::Gif && !m_paletteUse.graph; }
    Expected<void> addPaletteSample(const Image& frame) override;
    Expected<void> addFrame(const Image& frame) override;
    bool takesRgba8() const override
    {
        return m_format != VideoFormat::Gif && !m_options.alpha && m_width == m_options.width &&
               m_height == m_options.height;
    }
    Expected<void> addFrameRgba8(const std::function<bool(std::span<std::uint8_t>)>& fill) override;
    Expected<void> finish() override;
    int paddedWidth() const override { return m_width; }
    int paddedHeight() const override { return m_height; }

private:
    Expected<void> encode(AVFrame* frame);
    Expected<void> encodeRgba8(const std::vector<std::uint8_t>& rgba8);
    EncodeThread& encodeThread(); ///< started on first use
    Expected<void> drainGraph();
    Expected<void> startPaletteUse();
    Expected<void> rgbaFrame(const Image& image, AVFrame* into);
    // The steps of open(), in order; `file` is the output path as a string.
    Expected<void> openEncoder(const std::string& file, AVRational fr);
    Expected<void> openOutput(const std::string& file);
    Expected<void> allocateFrames();

    VideoFormat m_format = VideoFormat::Mp4;
    VideoOptions m_options;
    int m_width = 0;
    int m_height = 0;
    AVRational m_tb{1, 30};
    OutputPtr m_out;
    CodecContextPtr m_enc;
    AVStream* m_stream = nullptr;
    std::unique_ptr<AudioMux> m_audio;
    SwsPtr m_sws;
    FramePtr m_frame; // what the encoder takes
    FramePtr m_rgba;  // GIF: what the filters take
    PacketPtr m_packet;
    std::vector<std::uint8_t> m_rgba8;
    Graph m_paletteGen;
    Graph m_paletteUse;
    std::int64_t m_index = 0;
    bool m_finished = false;
    // MP4 and WebM: the colour conversion, the codec and the muxer run here while the caller renders on.
    std::unique_ptr<EncodeThread> m_thread;
};

Expected<void> LibavEncoder::open(const std::filesystem::path& path, VideoFormat format, const VideoOptions& options)
{
    quietFfmpegLogs();
    m_format = format;
    m_options = options;
    const bool yuv = format != VideoFormat::Gif;
    m_width = yuv ? (options.width + 1) / 2 * 2 : options.width;
    m_height = yuv ? (options.height + 1) / 2 * 2 : options.height;
    const AVRational fr = av_d2q(options.fps, 1000000);
    m_tb = av_inv_q(fr);
    const std::string file = path.string();

    AVFormatContext* oc = nullptr;
    if (int r = avformat_alloc_output_context2(&oc, nullptr, videoFormatName(format), file.c_str()); r < 0 || !oc) {
        return fail(file + ": cannot set up the " + videoFormatName(format) + " muxer (" + avError(r) + ")");
    }
    m_out.reset(oc);
    if (auto e = openEncoder(file, fr); !e) {
        return e;
    }
    if (auto o = openOutput(file); !o) {
        return o;
    }
    return allocateFrames();
}

// The codec for m_format, set up for the padded size and rate `fr`, and the video stream that carries it.
Expected<void> LibavEncoder::openEncoder(const std::string& file, AVRational fr)
{
    const VideoFormat format = m_format;
    const VideoOptions& options = m_options;
    const bool yuv = format != VideoFormat::Gif;
    AVFormatContext* oc = m_out.get();
    const char* codecName = format == VideoFormat::Mp4 ? "libx264" : format == VideoFormat::Webm ? "libvpx-vp9" : "gif";
    const AVCodec* codec = avcodec_find_encoder_by_name(codecName);
    if (!codec) {
        return fail(std::string("this FFmpeg has no ") + codecName + " encoder");
    }
    m_enc.reset(avcodec_alloc_context3(codec));
    AVCodecContext* enc = m_enc.get();
    enc->width = m_width;
    enc->height = m_height;
    enc->time_base = m_tb;
    enc->framerate = fr;
    enc->sample_aspect_ratio = AVRational{1, 1};
    AVDictionary* opts = nullptr;
    if (yuv) {
        enc->pix_fmt = (format == VideoFormat::Webm && options.alpha) ? AV_PIX_FMT_YUVA420P : AV_PIX_FMT_YUV420P;
        enc->color_primaries = AVCOL_PRI_BT709;
        enc->color_trc = AVCOL_TRC_BT709;
        enc->colorspace = AVCOL_SPC_BT709;
        enc->color_range = AVCOL_RANGE_MPEG;
        enc->gop_size = static_cast<int>(std::clamp(std::lround(options.fps * 5.0), 1L, 600L));
    } else {
        enc->pix_fmt = AV_PIX_FMT_PAL8;
    }
    if (format == VideoFormat::Mp4) {
        av_dict_set(&opts, "preset", options.preset.c_str(), 0);
        av_dict_set_int(&opts, "crf", x264Crf(options.quality), 0);
        // Memory: x264 keeps its lookahead's frames, the frames queued between lookahead and encoding threads
        // (sync-lookahead; 0 gives the same stream) and one frame per thread (its own default: 1.5 per core).
        // Bounded here, a 1080p export stays under 400 MB (docs/video.md, bench/README.md).
        const std::string params =
            "rc-lookahead=" + std::to_string(x264Lookahead(options.preset, m_width, m_height)) + ":sync-lookahead=0";
        av_dict_set(&opts, "x264-params", params.c_str(), 0);
        enc->thread_count = workerCount();
    } else if (format == VideoFormat::Webm) {
        enc->bit_rate = 0; // constant quality
        av_dict_set_int(&opts, "crf", vp9Crf(options.quality), 0);
        av_dict_set(&opts, "deadline", "good", 0);
        av_dict_set(&opts, "cpu-used", "4", 0);
        av_dict_set(&opts, "row-mt", "1", 0);
    }
    if (oc->oformat->flags & AVFMT_GLOBALHEADER) {
        enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    }
    const int r = avcodec_open2(enc, codec, &opts);
    av_dict_free(&opts);
    if (r < 0) {
        return fail(std::string("cannot open the ") + codecName + " encoder (" + avError(r) + ")");
    }
    m_stream = avformat_new_stream(oc, nullptr);
    if (!m_stream) {
        return fail(file + ": cannot add a video stream");
    }
    m_stream->time_base = format == VideoFormat::Gif ? AVRational{1, 100} : m_tb;
    m_stream->avg_frame_rate = fr;
    m_stream->r_frame_rate = fr;
    avcodec_parameters_from_context(m_stream->codecpar, enc);
    return {};
}

// The audio stream (when asked for), then the file opened and the container's header written: after this no
// stream can be added.
Expected<void> LibavEncoder::openOutput(const std::string& file)
{
    AVFormatContext* oc = m_out.get();
    if (!m_options.audio.empty() && m_format != VideoFormat::Gif) {
        auto audio = AudioMux::open(m_options.audio, oc, m_format == VideoFormat::Mp4 ? "aac" : "libopus",
                                    m_options.audioStart, m_options.audioDuration);
        if (!audio) {
            return std::unexpected(audio.error());
        }
        m_audio = std::move(*audio);
    }

    if (!(oc->oformat->flags & AVFMT_NOFILE)) {
        if (int o = avio_open(&oc->pb, file.c_str(), AVIO_FLAG_WRITE); o < 0) {
            return fail(file + ": cannot write (" + avError(o) + ")");
        }
    }
    AVDictionary* muxOpts = nullptr;
    if (m_format == VideoFormat::Mp4) {
        av_dict_set(&muxOpts, "movflags", "+faststart", 0);
    }
    const int r = avformat_write_header(oc, &muxOpts);
    av_dict_free(&muxOpts);
    if (r < 0) {
        return fail(file + ": cannot write the header (" + avError(r) + ")");
    }
    return {};
}

// The packet and the frames addFrame fills: a Y'CbCr frame and its converter, or (GIF) the frame the filters take.
Expected<void> LibavEncoder::allocateFrames()
{
    AVCodecContext* enc = m_enc.get();
    m_packet.reset(av_packet_alloc());
    m_frame.reset(av_frame_alloc());
    if (m_format != VideoFormat::Gif) {
        m_frame->format = enc->pix_fmt;
        m_frame->width = m_width;
        m_frame->height = m_height;
        if (av_frame_get_buffer(m_frame.get(), 0) < 0) {
            return fail("out of memory for a video frame");
        }
        m_sws.reset(sws_getContext(m_width, m_height, AV_PIX_FMT_RGBA, m_width, m_height, enc->pix_fmt,
                                   SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT, nullptr, nullptr, nullptr));
        if (!m_sws) {
            return fail("cannot set up the colour conversion");
        }
        // RGB (full range) -> Y'CbCr with BT.709 coefficients, limited (tv) range.
        const int* coeffs = sws_getCoefficients(SWS_CS_ITU709);
        sws_setColorspaceDetails(m_sws.get(), coeffs, 1, coeffs, 0, 0, 1 << 16, 1 << 16);
    } else {
        m_rgba.reset(av_frame_alloc());
    }
    return {};
}

Expected<void> LibavEncoder::rgbaFrame(const Image& image, AVFrame* into)
{
    av_frame_unref(into);
    into->format = AV_PIX_FMT_RGBA;
    into->width = image.width;
    into->height = image.height;
    if (av_frame_get_buffer(into, 0) < 0) {
        return fail("out of memory for a video frame");
    }
    toRgba8(image, false, image.width, image.height, m_rgba8);
    for (int y = 0; y < image.height; ++y) {
        std::memcpy(into->data[0] + static_cast<std::ptrdiff_t>(y) * into->linesize[0],
                    m_rgba8.data() + static_cast<std::size_t>(y) * image.width * 4,
                    static_cast<std::size_t>(image.width) * 4);
    }
    return {};
}

Expected<void> LibavEncoder::addPaletteSample(const Image& frame)
{
    if (!wantsPaletteSamples()) {
        return {};
    }
    if (!m_paletteGen.graph) {
        char desc[128];
        std::snprintf(desc, sizeof desc, "[in]palettegen=max_colors=%d:reserve_transparent=0:stats_mode=full[out]",
                      gifColours(m_options.quality));
        auto g = makeGraph(desc, m_options.width, m_options.height, m_tb, false);
        if (!g) {
            return std::unexpected(g.error());
        }
        m_paletteGen = std::move(*g);
    }
    if (auto e = rgbaFrame(frame, m_rgba.get()); !e) {
        return e;
    }
    m_rgba->pts = m_index++;
    if (av_buffersrc_add_frame(m_paletteGen.src, m_rgba.get()) < 0) {
        return fail("gif: the palette filter refused a frame");
    }
    return {};
}

// The palette is made from the samples: palettegen only emits it at end of stream, so the sample stream is ended
// here; paletteuse then keeps that one palette for every frame (its palette input holds after its last frame).
Expected<void> LibavEncoder::startPaletteUse()
{
    if (!m_paletteGen.graph) {
        return fail("gif: no frames were sampled for the palette");
    }
    endOfStream(m_paletteGen.src);
    FramePtr palette(av_frame_alloc());
    if (int r = av_buffersink_get_frame(m_paletteGen.sink, palette.get()); r < 0) {
        return fail("gif: no palette (" + avError(r) + ")");
    }
    m_paletteGen = Graph{};
    auto g = makeGraph("[in]format=bgra[x];[x][pal]paletteuse=dither=sierra2_4a:diff_mode=rectangle[out]",
                       m_options.width, m_options.height, m_tb, true);
    if (!g) {
        return std::unexpected(g.error());
    }
    m_paletteUse = std::move(*g);
    palette->pts = 0;
    if (av_buffersrc_add_frame(m_paletteUse.pal, palette.get()) < 0) {
        return fail("gif: the palette was refused");
    }
    endOfStream(m_paletteUse.pal);
    m_index = 0;
    return {};
}

Expected<void> LibavEncoder::encode(AVFrame* frame)
{
    if (int r = avcodec_send_frame(m_enc.get(), frame); r < 0) {
        return fail(std::string("video encoder: ") + avError(r));
    }
    for (;;) {
        const int r = avcodec_receive_packet(m_enc.get(), m_packet.get());
        if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) {
            return {};
        }
        if (r < 0) {
            return fail(std::string("video encoder: ") + avError(r));
        }
        av_packet_rescale_ts(m_packet.get(), m_enc->time_base, m_stream->time_base);
        m_packet->stream_index = m_stream->index;
        if (int w = av_interleaved_write_frame(m_out.get(), m_packet.get()); w < 0) {
            return fail(std::string("writing video: ") + avError(w));
        }
    }
}

Expected<void> LibavEncoder::drainGraph()
{
    FramePtr out(av_frame_alloc());
    for (;;) {
        const int r = av_buffersink_get_frame(m_paletteUse.sink, out.get());
        if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) {
            return {};
        }
        if (r < 0) {
            return fail("gif: filters: " + avError(r));
        }
        out->pict_type = AV_PICTURE_TYPE_NONE;
        auto e = encode(out.get());
        av_frame_unref(out.get());
        if (!e) {
            return e;
        }
    }
}

Expected<void> LibavEncoder::addFrame(const Image& frame)
{
    if (frame.width != m_options.width || frame.height != m_options.height) {
        return fail("video frame of the wrong size");
    }
    if (m_format == VideoFormat::Gif) {
        if (!m_paletteUse.graph) {
            if (auto e = startPaletteUse(); !e) {
                return e;
            }
        }
        if (auto e = rgbaFrame(frame, m_rgba.get()); !e) {
            return e;
        }
        m_rgba->pts = m_index++;
        if (av_buffersrc_add_frame(m_paletteUse.src, m_rgba.get()) < 0) {
            return fail("gif: the filters refused a frame");
        }
        return drainGraph();
    }
    // Above 720p the frames are encoded on the caller's thread: there x264's own frame threads keep both cores
    // busy (a 1080p export gains 6 %), and the hand-off's 8-bit frames (8 MB each) would take a 1080p export past
    // its memory bound.
    if (static_cast<std::int64_t>(m_width) * m_height > kThreadedPixels) {
        toRgba8(frame, m_options.alpha, m_width, m_height, m_rgba8);
        return encodeRgba8(m_rgba8);
    }
    EncodeThread::Buffer rgba8 = encodeThread().buffer();
    toRgba8(frame, m_options.alpha, m_width, m_height, rgba8);
    return m_thread->push(std::move(rgba8));
}

EncodeThread& LibavEncoder::encodeThread()
{
    if (!m_thread) {
        // Two frames wait while one is encoded: enough to even out frames that render slower or faster than they
        // encode, in little memory (8-bit frames).
        m_thread = std::make_unique<EncodeThread>([this](const EncodeThread::Buffer& b) { return encodeRgba8(b); }, 2);
    }
    return *m_thread;
}

Expected<void> LibavEncoder::addFrameRgba8(const std::function<bool(std::span<std::uint8_t>)>& fill)
{
    if (!takesRgba8()) {
        return fail("8-bit frames need an opaque MP4 or WebM of even size");
    }
    const std::size_t bytes = static_cast<std::size_t>(m_width) * m_height * 4;
    if (static_cast<std::int64_t>(m_width) * m_height > kThreadedPixels) { // as addFrame: on the caller's thread
        m_rgba8.resize(bytes);
        return fill(m_rgba8) ? encodeRgba8(m_rgba8) : Expected<void>{};
    }
    EncodeThread::Buffer rgba8 = encodeThread().buffer();
    rgba8.resize(bytes);
    if (!fill(rgba8)) {
        return {};
    }
    return m_thread->push(std::move(rgba8));
}

// On the encoder's thread: one frame of m_width x m_height RGBA8 to Y'CbCr, the codec, and the sound up to it.
Expected<void> LibavEncoder::encodeRgba8(const std::vector<std::uint8_t>& rgba8)
{
    if (av_frame_make_writable(m_frame.get()) < 0) {
        return fail("out of memory for a video frame");
    }
    const std::uint8_t* srcData[4] = {rgba8.data(), nullptr, nullptr, nullptr};
    const int srcStride[4] = {m_width * 4, 0, 0, 0};
    sws_scale(m_sws.get(), srcData, srcStride, 0, m_height, m_frame->data, m_frame->linesize);
    m_frame->pts = m_index++;
    if (auto e = encode(m_frame.get()); !e) {
        return e;
    }
    if (m_audio) {
        return m_audio->writeUntil(static_cast<double>(m_index) / m_options.fps);
    }
    return {};
}

Expected<void> LibavEncoder::finish()
{
    if (m_finished) {
        return {};
    }
    m_finished = true;
    if (m_thread) {
        auto done = m_thread->finish();
        m_thread.reset();
        if (!done) {
            return done;
        }
    }
    if (m_format == VideoFormat::Gif) {
        if (!m_paletteUse.graph) {
            return fail("gif: no frames");
        }
        endOfStream(m_paletteUse.src);
        if (auto e = drainGraph(); !e) {
            return e;
        }
    }
    if (auto e = encode(nullptr); !e) {
        return e;
    }
    if (m_audio) {
        if (auto e = m_audio->finish(); !e) {
            return e;
        }
    }
    if (int r = av_write_trailer(m_out.get()); r < 0) {
        return fail(std::string("cannot finish the file (") + avError(r) + ")");
    }
    if (m_out->pb) {
        avio_closep(&m_out->pb);
    }
    return {};
}

} // namespace

Expected<std::unique_ptr<VideoEncoder>> openVideoEncoder(const std::filesystem::path& path, VideoFormat format,
                                                         const VideoOptions& options)
{
    if (options.width <= 0 || options.height <= 0 || !(options.fps > 0.0)) {
        return fail("video: bad frame size or rate");
    }
    auto enc = std::make_unique<LibavEncoder>();
    if (auto e = enc->open(path, format, options); !e) {
        return std::unexpected(e.error());
    }
    return std::unique_ptr<VideoEncoder>(std::move(enc));
}

} // namespace simplicia::video
