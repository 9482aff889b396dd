#include "video/audio_mux.h"

#include "core/file_io.h"
#include "video/video_encoder.h"

extern "C" {
#include <libavfilter/buffersink.h>
#include <libavfilter/buffersrc.h>
#include <libavutil/channel_layout.h>
#include <libavutil/opt.h>
}

#include <cmath>
#include <cstdio>
#include <limits>

namespace simplicia::video {

namespace {

struct Opened {
    InputPtr in;
    int stream = -1;
    CodecContextPtr dec;
};

Expected<Opened> openAudioInput(const std::filesystem::path& path)
{
    quietFfmpegLogs();
    const std::string name = path.string();
    // FFmpeg would read a device or a pipe for ever: only a regular file within the bound goes to it.
    if (auto checked = InputFile::open(path, kAudioInput); !checked) {
        return fail("--audio " + checked.error().message);
    }
    AVFormatContext* raw = nullptr;
    if (int r = avformat_open_input(&raw, name.c_str(), nullptr, nullptr); r < 0) {
        return fail("--audio " + name + ": cannot open (" + avError(r) + ")");
    }
    Opened o;
    o.in.reset(raw);
    if (int r = avformat_find_stream_info(raw, nullptr); r < 0) {
        return fail("--audio " + name + ": cannot read (" + avError(r) + ")");
    }
    const AVCodec* codec = nullptr;
    o.stream = av_find_best_stream(raw, AVMEDIA_TYPE_AUDIO, -1, -1, &codec, 0);
    if (o.stream < 0 || !codec) {
        return fail("--audio " + name + ": no audio stream that can be decoded");
    }
    o.dec.reset(avcodec_alloc_context3(codec));
    if (!o.dec || avcodec_parameters_to_context(o.dec.get(), raw->streams[o.stream]->codecpar) < 0) {
        return fail("--audio " + name + ": cannot set up its decoder");
    }
    o.dec->pkt_timebase = raw->streams[o.stream]->time_base;
    if (int r = avcodec_open2(o.dec.get(), codec, nullptr); r < 0) {
        return fail("--audio " + name + ": cannot open its decoder (" + avError(r) + ")");
    }
    return o;
}

} // namespace

Expected<void> checkAudioFile(const std::filesystem::path& path)
{
    auto o = openAudioInput(path);
    if (!o) {
        return std::unexpected(o.error());
    }
    return {};
}

Expected<std::unique_ptr<AudioMux>> AudioMux::open(const std::filesystem::path& path, AVFormatContext* out,
                                                   const char* encoderName, double start, double duration)
{
    auto in = openAudioInput(path);
    if (!in) {
        return std::unexpected(in.error());
    }
    auto mux = std::unique_ptr<AudioMux>(new AudioMux());
    mux->m_out = out;
    mux->m_in = std::move(in->in);
    mux->m_streamIndex = in->stream;
    mux->m_dec = std::move(in->dec);

    const AVCodec* codec = avcodec_find_encoder_by_name(encoderName);
    if (!codec) {
        return fail(std::string("this FFmpeg has no ") + encoderName + " encoder");
    }
    mux->m_enc.reset(avcodec_alloc_context3(codec));
    AVCodecContext* enc = mux->m_enc.get();
    AVCodecContext* dec = mux->m_dec.get();
    // The sound's own rate when the encoder takes it (AAC takes 44.1 kHz, Opus does not), else 48 kHz; mono stays
    // mono and more channels are mixed to stereo: no resampling and no copied channel to encode where none is due.
    enc->sample_rate = 48000;
    for (const int* rate = codec->supported_samplerates; rate && *rate != 0; ++rate) {
        if (*rate == dec->sample_rate) {
            enc->sample_rate = dec->sample_rate;
        }
    }
    if (!codec->supported_samplerates && dec->sample_rate > 0) {
        enc->sample_rate = dec->sample_rate;
    }
    const int channels = dec->ch_layout.nb_channels == 1 ? 1 : 2;
    enc->sample_fmt = codec->sample_fmts ? codec->sample_fmts[0] : AV_SAMPLE_FMT_FLTP;
    av_channel_layout_default(&enc->ch_layout, channels);
    enc->bit_rate = 80000 * channels; // 160 kb/s stereo
    enc->time_base = AVRational{1, enc->sample_rate};
    if (out->oformat->flags & AVFMT_GLOBALHEADER) {
        enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    }
    if (int r = avcodec_open2(enc, codec, nullptr); r < 0) {
        return fail(std::string("cannot open the ") + encoderName + " encoder (" + avError(r) + ")");
    }
    mux->m_stream = avformat_new_stream(out, nullptr);
    if (!mux->m_stream) {
        return fail("cannot add an audio stream");
    }
    mux->m_stream->time_base = enc->time_base;
    avcodec_parameters_from_context(mux->m_stream->codecpar, enc);

    // abuffer -> atrim (the clip's part) -> asetpts -> aresample/aformat (the encoder's) -> abuffersink
    mux->m_graph.reset(avfilter_graph_alloc());
    AVChannelLayout layout{};
    if (dec->ch_layout.order == AV_CHANNEL_ORDER_UNSPEC || dec->ch_layout.nb_channels <= 0) {
        av_channel_layout_default(&layout, std::max(1, dec->ch_layout.nb_channels));
    } else {
        av_channel_layout_copy(&layout, &dec->ch_layout);
    }
    char layoutName[128] = {};
    av_channel_layout_describe(&layout, layoutName, sizeof layoutName);
    av_channel_layout_uninit(&layout);
    const AVRational tb = mux->m_in->streams[mux->m_streamIndex]->time_base;
    char args[512];
    std::snprintf(args, sizeof args, "time_base=%d/%d:sample_rate=%d:sample_fmt=%s:channel_layout=%s", tb.num, tb.den,
                  dec->sample_rate, av_get_sample_fmt_name(dec->sample_fmt), layoutName);
    if (avfilter_graph_create_filter(&mux->m_src, avfilter_get_by_name("abuffer"), "in", args, nullptr,
                                     mux->m_graph.get()) < 0 ||
        avfilter_graph_create_filter(&mux->m_sink, avfilter_get_by_name("abuffersink"), "out", nullptr, nullptr,
                                     mux->m_graph.get()) < 0) {
        return fail("--audio " + path.string() + ": cannot set up the audio filters");
    }
    char desc[512];
    std::snprintf(desc, sizeof desc,
                  "atrim=start=%.6f:duration=%.6f,asetpts=PTS-STARTPTS,aresample=%d,"
                  "aformat=sample_fmts=%s:channel_layouts=%s",
                  start, duration, enc->sample_rate, av_get_sample_fmt_name(enc->sample_fmt),
                  channels == 1 ? "mono" : "stereo");
    AVFilterInOut* outputs = avfilter_inout_alloc();
    AVFilterInOut* inputs = avfilter_inout_alloc();
    outputs->name = av_strdup("in");
    outputs->filter_ctx = mux->m_src;
    inputs->name = av_strdup("out");
    inputs->filter_ctx = mux->m_sink;
    int r = avfilter_graph_parse_ptr(mux->m_graph.get(), desc, &inputs, &outputs, nullptr);
    avfilter_inout_free(&inputs);
    avfilter_inout_free(&outputs);
    if (r < 0 || (r = avfilter_graph_config(mux->m_graph.get(), nullptr)) < 0) {
        return fail("--audio " + path.string() + ": cannot set up the audio filters (" + avError(r) + ")");
    }
    if (enc->frame_size > 0 && !(codec->capabilities & AV_CODEC_CAP_VARIABLE_FRAME_SIZE)) {
        av_buffersink_set_frame_size(mux->m_sink, static_cast<unsigned>(enc->frame_size));
    }
    mux->m_packet.reset(av_packet_alloc());
    mux->m_frame.reset(av_frame_alloc());
    return mux;
}

Expected<void> AudioMux::encode(AVFrame* frame)
{
    if (int r = avcodec_send_frame(m_enc.get(), frame); r < 0 && r != AVERROR_EOF) {
        return fail("audio encoder: " + avError(r));
    }
    for (;;) {
        const int r = avcodec_receive_packet(m_enc.get(), m_packet.get());
        if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) {
            return {};
        }
        if (r < 0) {
            return fail("audio encoder: " + avError(r));
        }
        av_packet_rescale_ts(m_packet.get(), m_enc->time_base, m_stream->time_base);
        m_packet->stream_index = m_stream->index;
        if (int w = av_interleaved_write_frame(m_out, m_packet.get()); w < 0) {
            return fail("writing audio: " + avError(w));
        }
    }
}

// One filtered frame into the encoder, feeding the decoder and the filters as they need.
Expected<void> AudioMux::pull(bool& gotFrame)
{
    gotFrame = false;
    for (;;) {
        const int r = av_buffersink_get_frame(m_sink, m_frame.get());
        if (r >= 0) {
            m_frame->pts = m_samples;
            m_samples += m_frame->nb_samples;
            auto e = encode(m_frame.get());
            av_frame_unref(m_frame.get());
            gotFrame = true;
            return e;
        }
        if (r == AVERROR_EOF) {
            m_done = true;
            return {};
        }
        if (r != AVERROR(EAGAIN)) {
            return fail("audio filters: " + avError(r));
        }
        if (m_inputDone) {
            m_done = true; // the graph wants more but there is none (should not happen after EOF)
            return {};
        }
        // Feed: read packets until the decoder gives frames, then push them into the graph.
        const int rd = av_read_frame(m_in.get(), m_packet.get());
        if (rd < 0) {
            avcodec_send_packet(m_dec.get(), nullptr);
        } else if (m_packet->stream_index != m_streamIndex) {
            av_packet_unref(m_packet.get());
            continue;
        } else {
            avcodec_send_packet(m_dec.get(), m_packet.get());
            av_packet_unref(m_packet.get());
        }
        for (;;) {
            const int d = avcodec_receive_frame(m_dec.get(), m_frame.get());
            if (d == AVERROR(EAGAIN)) {
                break;
            }
            if (d == AVERROR_EOF || d < 0) {
                endOfStream(m_src);
                m_inputDone = true;
                break;
            }
            m_frame->pts = m_frame->best_effort_timestamp;
            if (av_buffersrc_add_frame(m_src, m_frame.get()) < 0) {
                av_frame_unref(m_frame.get());
                return fail("audio filters: cannot take a frame");
            }
        }
        if (rd < 0 && !m_inputDone) {
            endOfStream(m_src);
            m_inputDone = true;
        }
    }
}

Expected<void> AudioMux::writeUntil(double seconds)
{
    while (!m_done && static_cast<double>(m_samples) / m_enc->sample_rate < seconds) {
        bool got = false;
        if (auto e = pull(got); !e) {
            return e;
        }
    }
    return {};
}

Expected<void> AudioMux::finish()
{
    if (auto e = writeUntil(std::numeric_limits<double>::infinity()); !e) {
        return e;
    }
    return encode(nullptr);
}

} // namespace simplicia::video
