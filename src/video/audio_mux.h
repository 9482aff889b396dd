#pragma once
// Internal to simplicia_video: an audio file decoded, trimmed to the clip, resampled and encoded into the output.
#include "core/expected.h"
#include "video/ffmpeg_ptr.h"

#include <filesystem>
#include <memory>

namespace simplicia::video {

class AudioMux {
public:
    /// Adds an audio stream to `out` (before its header is written) encoded by `encoderName` ("aac", "libopus"),
    /// carrying the file's audio from `start` seconds for `duration` seconds.
    static Expected<std::unique_ptr<AudioMux>> open(const std::filesystem::path& path, AVFormatContext* out,
                                                    const char* encoderName, double start, double duration);
    /// Encodes and writes audio until its time reaches `seconds` (or the trimmed audio ends).
    Expected<void> writeUntil(double seconds);
    /// Writes the rest and flushes the encoder.
    Expected<void> finish();

private:
    Expected<void> pull(bool& gotFrame);
    Expected<void> encode(AVFrame* frame);

    AVFormatContext* m_out = nullptr;
    AVStream* m_stream = nullptr;
    InputPtr m_in;
    int m_streamIndex = -1;
    CodecContextPtr m_dec;
    CodecContextPtr m_enc;
    FilterGraphPtr m_graph;
    AVFilterContext* m_src = nullptr;
    AVFilterContext* m_sink = nullptr;
    PacketPtr m_packet;
    FramePtr m_frame;
    std::int64_t m_samples = 0; // samples written, in the encoder's rate
    bool m_inputDone = false;
    bool m_done = false;
};

} // namespace simplicia::video
