// Running an export: frames rendered one by one and handed to the image writer or the video encoder.
#include "export/export.h"

#include "core/file_io.h"
#include "core/frame.h"
#include "core/image_io.h"
#include "export/frame_renderer.h"
#include "video/clip_frames.h"
#include "video/frame_ops.h"
#include "video/stmap.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace simplicia {

namespace {

namespace fs = std::filesystem;

using Result = std::expected<ExportOutcome, ExportError>;

std::unexpected<ExportError> refused(std::string message)
{
    return std::unexpected(ExportError{std::move(message), false});
}

std::unexpected<ExportError> failedMidway(std::string message)
{
    return std::unexpected(ExportError{std::move(message), true});
}

/// The frames of one export: rendered by the backend, fitted to the output size; and the UV maps beside them.
class FrameSource {
public:
    FrameSource(const ExportPlan& plan, ProjectImages& images, VideoFrameSource& footage, FrameRenderer& backend,
                const ExportCallbacks& callbacks)
        : m_plan(plan)
        , m_images(images)
        , m_footage(footage)
        , m_backend(backend)
        , m_callbacks(callbacks)
    {}

    bool cancelled() const { return m_callbacks.cancel != nullptr && m_callbacks.cancel->load(); }

    void log(const std::string& line) const
    {
        if (m_callbacks.log) {
            m_callbacks.log(line);
        }
    }

    void progress(std::int64_t done, std::int64_t total) const
    {
        if (m_callbacks.progress) {
            m_callbacks.progress(done, total);
        }
    }

    /// Whether frames can come as 8-bit RGBA (frameRgba8At): the output is the canvas' size.
    bool canvasSized() const
    {
        return m_images.canvas.width == m_plan.width && m_images.canvas.height == m_plan.height;
    }

    /// Whether the canvas' background is opaque, so that every frame is (frameRgba8At's bytes are opaque).
    bool opaqueBackground() const { return m_images.canvas.background.a >= 1.0; }

    /// The frame at t, fitted to the output size; fails only when the footage cannot be decoded there.
    Expected<Image> frameAt(double t)
    {
        if (auto shown = showFramesAt(m_plan.project, m_images, t, m_footage); !shown) {
            return std::unexpected(shown.error());
        }
        const auto start = std::chrono::steady_clock::now();
        FrameStats stats;
        Image frame = m_backend.render(m_plan.project, m_images, t, &stats);
        logStats(t, stats, start);
        if (frame.width != m_plan.width || frame.height != m_plan.height) {
            const glm::dvec4& bg = m_images.canvas.background;
            const glm::vec4 pad(static_cast<float>(bg.r * bg.a), static_cast<float>(bg.g * bg.a),
                                static_cast<float>(bg.b * bg.a), static_cast<float>(bg.a));
            frame = video::fitImage(frame, m_plan.width, m_plan.height, pad);
        }
        return frame;
    }

    /// The frame at t as opaque 8-bit RGBA into `out` (the canvas' size: only when canvasSized()), the bytes
    /// toRgba8 makes of frameAt(t); fails only when the footage cannot be decoded there.
    Expected<void> frameRgba8At(double t, std::span<std::uint8_t> out)
    {
        if (auto shown = showFramesAt(m_plan.project, m_images, t, m_footage); !shown) {
            return std::unexpected(shown.error());
        }
        const auto start = std::chrono::steady_clock::now();
        FrameStats stats;
        m_backend.renderRgba8(m_plan.project, m_images, t, &stats, out);
        logStats(t, stats, start);
        return {};
    }

    Expected<void> writeStmap(std::int64_t k, double t)
    {
        if (!m_plan.stmapPattern && m_plan.options.stmap.empty()) {
            return {};
        }
        const std::string path = m_plan.stmapPattern ? m_plan.stmapPattern->format(k) : m_plan.options.stmap;
        return video::writeExrFloat(path, video::stmapImage(m_plan.project, m_images, t));
    }

private:
    void logStats(double t, const FrameStats& stats, std::chrono::steady_clock::time_point start) const
    {
        if (!m_plan.options.stats) {
            return;
        }
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        std::string mirrored;
        for (const std::string& id : flowDroppedFeatures(m_plan.project, t)) {
            mirrored += (mirrored.empty() ? ", mirrored (not in the flow): " : ", ") + id;
        }
        char line[160];
        std::snprintf(line, sizeof line, "frame t=%g: %lld triangles, %lld folded, %.1f ms (%s)", t,
                      static_cast<long long>(stats.triangles), static_cast<long long>(stats.folded), ms,
                      m_backend.name());
        log(line + mirrored);
    }

    const ExportPlan& m_plan;
    ProjectImages& m_images;
    VideoFrameSource& m_footage;
    FrameRenderer& m_backend;
    const ExportCallbacks& m_callbacks;
};

Result exportStill(const ExportPlan& plan, FrameSource& frames)
{
    if (writesEightBit(plan.options.output) && frames.canvasSized() && frames.opaqueBackground()) {
        // A PNG or JPEG of an opaque canvas: the renderer's 8-bit frame, the bytes the float frame would give the
        // file, without the float frame (64 MB at 2048^2, all of it new memory in a one-off still).
        std::vector<std::uint8_t> rgba(static_cast<std::size_t>(plan.width) * static_cast<std::size_t>(plan.height) *
                                       4);
        if (auto rendered = frames.frameRgba8At(plan.stillTime, rgba); !rendered) {
            return refused(plan.source + ": " + rendered.error().message);
        }
        if (frames.cancelled()) {
            return ExportOutcome::Cancelled;
        }
        if (auto written = writeImageRgba8(plan.options.output, plan.width, plan.height, rgba); !written) {
            return refused(written.error().message);
        }
    } else {
        const Expected<Image> frame = frames.frameAt(plan.stillTime);
        if (!frame) {
            return refused(plan.source + ": " + frame.error().message);
        }
        if (frames.cancelled()) {
            return ExportOutcome::Cancelled;
        }
        if (auto written = writeImage(plan.options.output, *frame); !written) {
            return refused(written.error().message);
        }
    }
    if (auto s = frames.writeStmap(0, plan.stillTime); !s) {
        return refused(s.error().message);
    }
    return ExportOutcome::Done;
}

Result exportSequence(const ExportPlan& plan, FrameSource& frames)
{
    const std::int64_t total = plan.last - plan.first + 1;
    frames.progress(0, total);
    for (std::int64_t k = plan.first; k <= plan.last; ++k) {
        if (frames.cancelled()) {
            return ExportOutcome::Cancelled;
        }
        const double t = plan.project.frameTime(k);
        const Expected<Image> frame = frames.frameAt(t);
        if (!frame) {
            return failedMidway(plan.source + ": " + frame.error().message);
        }
        if (frames.cancelled()) {
            return ExportOutcome::Cancelled; // the frame in progress is not written
        }
        // writeImage is atomic: a frame file is either complete or absent.
        if (auto w = writeImage(plan.pattern->format(k), *frame); !w) {
            return failedMidway(w.error().message);
        }
        if (auto s = frames.writeStmap(k, t); !s) {
            return failedMidway(s.error().message);
        }
        frames.progress(k - plan.first + 1, total);
    }
    return ExportOutcome::Done;
}

/// The sound to mux: --audio, or else (unless --no-audio) the first video image's, when its footage has sound.
std::string soundFor(const ExportPlan& plan, const video::ClipFrames& footage)
{
    if (!plan.options.audio.empty() || plan.options.noAudio || plan.videoFormat == video::VideoFormat::Gif) {
        return plan.options.audio;
    }
    for (std::size_t i = 0; i < plan.project.images.size(); ++i) {
        if (const video::VideoReader* reader = footage.reader(i)) {
            return reader->hasAudio() ? reader->path().string() : std::string();
        }
    }
    return {};
}

Result exportVideo(const ExportPlan& plan, FrameSource& frames, bool alpha, const std::string& audio)
{
    const std::string& output = plan.options.output;
    auto file = AtomicFile::create(output);
    if (!file) {
        return refused(output + ": cannot write (" + file.error().message + ")");
    }
    video::VideoOptions options;
    options.width = plan.width;
    options.height = plan.height;
    options.fps = plan.project.fps;
    options.quality = plan.options.quality;
    options.preset = plan.options.preset;
    options.alpha = alpha;
    if (!audio.empty()) {
        options.audio = audio;
        options.audioStart = plan.project.frameTime(plan.first);
        options.audioDuration = static_cast<double>(plan.last - plan.first + 1) / plan.project.fps;
    }
    auto encoder = video::openVideoEncoder(file->temporary(), plan.videoFormat, options);
    if (!encoder) {
        return refused(output + ": " + encoder.error().message);
    }
    video::VideoEncoder& enc = **encoder;
    if (!plan.options.quiet && (enc.paddedWidth() != plan.width || enc.paddedHeight() != plan.height)) {
        char line[160];
        std::snprintf(line, sizeof line, "simplicia: note: %dx%d padded to %dx%d (yuv420p needs even sizes)",
                      plan.width, plan.height, enc.paddedWidth(), enc.paddedHeight());
        frames.log(line);
    }
    const std::int64_t count = plan.last - plan.first + 1;
    // A GIF's one palette comes from frames sampled evenly across the clip, rendered before the clip itself.
    const std::int64_t samples = enc.wantsPaletteSamples() ? std::min<std::int64_t>(count, 12) : 0;
    const std::int64_t total = count + samples;
    // Leaving early closes the partial file (the encoder) and removes it (the AtomicFile), in that order.
    const auto stop = [&](Result result) {
        encoder->reset();
        file->abandon();
        return result;
    };
    frames.progress(0, total);
    for (std::int64_t s = 0; s < samples; ++s) {
        if (frames.cancelled()) {
            return stop(ExportOutcome::Cancelled);
        }
        const std::int64_t k = plan.first + (samples > 1 ? s * (count - 1) / (samples - 1) : 0);
        const Expected<Image> frame = frames.frameAt(plan.project.frameTime(k));
        if (!frame) {
            return stop(failedMidway(plan.source + ": " + frame.error().message));
        }
        if (auto e = enc.addPaletteSample(*frame); !e) {
            return stop(failedMidway(output + ": " + e.error().message));
        }
        frames.progress(s + 1, total);
    }
    // Opaque frames of the canvas' size go to the encoder as 8-bit RGBA without a float frame between.
    const bool eightBit = enc.takesRgba8() && frames.canvasSized();
    for (std::int64_t k = plan.first; k <= plan.last; ++k) {
        if (frames.cancelled()) {
            return stop(ExportOutcome::Cancelled);
        }
        const double t = plan.project.frameTime(k);
        if (eightBit) {
            // Rendered straight into the encoder's buffer: the same bytes as the float frame would give.
            std::optional<Error> failed;
            auto e = enc.addFrameRgba8([&](std::span<std::uint8_t> out) {
                auto rendered = frames.frameRgba8At(t, out);
                if (!rendered) {
                    failed = rendered.error();
                }
                return rendered.has_value();
            });
            if (failed) {
                return stop(failedMidway(plan.source + ": " + failed->message));
            }
            if (!e) {
                return stop(failedMidway(output + ": " + e.error().message));
            }
        } else {
            const Expected<Image> frame = frames.frameAt(t);
            if (!frame) {
                return stop(failedMidway(plan.source + ": " + frame.error().message));
            }
            if (auto e = enc.addFrame(*frame); !e) {
                return stop(failedMidway(output + ": " + e.error().message));
            }
        }
        if (auto s = frames.writeStmap(k, t); !s) {
            return stop(failedMidway(s.error().message));
        }
        frames.progress(samples + k - plan.first + 1, total);
    }
    if (frames.cancelled()) {
        return stop(ExportOutcome::Cancelled);
    }
    if (auto e = enc.finish(); !e) {
        return stop(failedMidway(output + ": " + e.error().message));
    }
    encoder->reset();
    if (auto committed = file->commit(); !committed) {
        return failedMidway(output + ": cannot write (" + committed.error().message + ")");
    }
    return ExportOutcome::Done;
}

} // namespace

Result runExport(const ExportPlan& plan, const ExportCallbacks& callbacks)
{
    // Float framebuffers for outputs that keep more than 8 bits (EXR, TIFF written at 16 bits).
    std::string ext = fs::path(plan.options.output).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    const bool floatOutput = plan.kind != OutputKind::Video && (ext == ".exr" || ext == ".tif" || ext == ".tiff");
    auto renderer =
        makeFrameRenderer(plan.options.backend, plan.options.quiet, floatOutput, plan.kind != OutputKind::Still);
    if (!renderer) {
        return refused(renderer.error().message);
    }
    if (plan.options.stats && callbacks.log) {
        callbacks.log("backend: " + (*renderer)->describe());
    }
    if (callbacks.renderer) {
        callbacks.renderer((*renderer)->name());
    }
    auto footage = video::ClipFrames::open(plan.project);
    if (!footage) {
        return refused(plan.source + ": " + footage.error().message);
    }
    // The frames are read in order: each next one decodes while this one renders.
    (*footage)->setReadAhead(plan.kind != OutputKind::Still);
    auto images = loadProjectImages(plan.project, footage->get());
    if (!images) {
        return refused(plan.source + ": " + images.error().message);
    }
    FrameSource frames(plan, *images, **footage, **renderer, callbacks);
    switch (plan.kind) {
    case OutputKind::Still:
        return exportStill(plan, frames);
    case OutputKind::Sequence:
        return exportSequence(plan, frames);
    case OutputKind::Video:
        break;
    }
    const bool alpha = plan.videoFormat == video::VideoFormat::Webm &&
                       (images->canvas.background.a < 1.0 || plan.project.defaults.border == Border::Transparent);
    return exportVideo(plan, frames, alpha, soundFor(plan, **footage));
}

} // namespace simplicia
