// simplicia render PROJECT -o OUT: a still, an image sequence (DIR/frame_%04d.png) or a clip (.mp4, .webm, .gif),
// and optionally the warp as UV maps (--stmap). docs/video.md describes the options.
#include "app/commands.h"

#include "app/frame_renderer.h"
#include "app/progress.h"
#include "core/file_io.h"
#include "core/frame.h"
#include "core/image_io.h"
#include "core/project_io.h"
#include "video/frame_ops.h"
#include "video/stmap.h"
#include "video/video_encoder.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

namespace simplicia::app {

namespace {

namespace fs = std::filesystem;

// SIMPLICIA_BACKEND (cpu or gl) sets the default renderer; an explicit --backend wins.
std::string defaultBackend()
{
    const char* env = std::getenv("SIMPLICIA_BACKEND");
    if (env && (std::string(env) == "cpu" || std::string(env) == "gl")) {
        return env;
    }
    return "auto";
}

struct RenderArgs {
    std::string project;
    std::string output;
    std::optional<double> time;
    std::optional<long long> frame;
    std::string frames;
    std::string size;
    std::optional<double> fps;
    int quality = video::kDefaultQuality;
    std::string preset = "medium";
    std::string audio;
    std::string stmap;
    std::string backend = defaultBackend();
    bool stats = false;
    bool quiet = false;
};

// Set by SIGINT / SIGTERM; checked between frames.
volatile std::sig_atomic_t g_cancelled = 0;

extern "C" void onCancelSignal(int)
{
    g_cancelled = 1;
}

/// Installs the cancel handlers for the lifetime of a render and restores the previous ones after.
class CancelGuard {
public:
    CancelGuard()
    {
        g_cancelled = 0;
        struct sigaction sa{};
        sa.sa_handler = onCancelSignal;
        sigemptyset(&sa.sa_mask);
        sigaction(SIGINT, &sa, &m_oldInt);
        sigaction(SIGTERM, &sa, &m_oldTerm);
    }
    ~CancelGuard()
    {
        sigaction(SIGINT, &m_oldInt, nullptr);
        sigaction(SIGTERM, &m_oldTerm, nullptr);
    }
    CancelGuard(const CancelGuard&) = delete;
    CancelGuard& operator=(const CancelGuard&) = delete;

private:
    struct sigaction m_oldInt{};
    struct sigaction m_oldTerm{};
};

/// A printf-style frame number in a path: exactly one %d, %Nd or %0Nd, and no other '%'.
struct FramePattern {
    std::string prefix;
    std::string suffix;
    int width = 0;
    bool zero = false;

    std::string format(std::int64_t k) const
    {
        std::string digits = std::to_string(k);
        if (static_cast<int>(digits.size()) < width) {
            digits.insert(0, static_cast<std::size_t>(width) - digits.size(), zero ? '0' : ' ');
        }
        return prefix + digits + suffix;
    }
};

/// The pattern of `path`, nullopt if it has no '%', or an error for a '%' that is not one frame number.
Expected<std::optional<FramePattern>> parsePattern(const std::string& path)
{
    const std::size_t at = path.find('%');
    if (at == std::string::npos) {
        return std::optional<FramePattern>{};
    }
    FramePattern p;
    p.prefix = path.substr(0, at);
    std::size_t i = at + 1;
    if (i < path.size() && path[i] == '0') {
        p.zero = true;
        ++i;
    }
    std::size_t digitsStart = i;
    while (i < path.size() && std::isdigit(static_cast<unsigned char>(path[i])) && i - digitsStart < 2) {
        ++i;
    }
    if (i > digitsStart) {
        p.width = std::stoi(path.substr(digitsStart, i - digitsStart));
    }
    if (i >= path.size() || path[i] != 'd') {
        return fail(path + ": a '%' in an output path must be a frame number such as %04d");
    }
    p.suffix = path.substr(i + 1);
    if (p.suffix.find('%') != std::string::npos) {
        return fail(path + ": only one frame number (%d) is allowed in an output path");
    }
    return std::optional<FramePattern>{p};
}

/// The folder a file goes into exists and can be written.
Expected<void> checkFolder(const std::string& what, const fs::path& file)
{
    const fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
        return fail(what + ": folder '" + dir.string() + "' does not exist");
    }
    if (access(dir.c_str(), W_OK) != 0) {
        return fail(what + ": folder '" + dir.string() + "' is not writable");
    }
    return {};
}

enum class OutputKind { Still, Sequence, Video };

struct Plan {
    OutputKind kind = OutputKind::Still;
    std::optional<FramePattern> pattern;
    video::VideoFormat videoFormat = video::VideoFormat::Mp4;
    std::int64_t first = 0;
    std::int64_t last = 0;
    double stillTime = 0.0;
    int width = 0; ///< output size (the canvas, or --size)
    int height = 0;
    std::optional<FramePattern> stmapPattern;
};

class Renderer {
public:
    Renderer(const RenderArgs& args, Project& project, ProjectImages& images, FrameRenderer& backend, const Plan& plan)
        : m_args(args), m_project(project), m_images(images), m_backend(backend), m_plan(plan)
    {
    }

    /// The frame at t, fitted to the output size.
    Image frameAt(double t)
    {
        const auto start = std::chrono::steady_clock::now();
        FrameStats stats;
        Image frame = m_backend.render(m_project, m_images, t, &stats);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        if (m_args.stats) {
            std::string mirrored;
            for (const std::string& id : flowDroppedFeatures(m_project, t)) {
                mirrored += (mirrored.empty() ? ", mirrored (not in the flow): " : ", ") + id;
            }
            std::fprintf(stderr, "frame t=%g: %lld triangles, %lld folded, %.1f ms (%s)%s\n", t,
                         static_cast<long long>(stats.triangles), static_cast<long long>(stats.folded), ms,
                         m_backend.name(), mirrored.c_str());
        }
        if (frame.width != m_plan.width || frame.height != m_plan.height) {
            const glm::dvec4& bg = m_images.canvas.background;
            const glm::vec4 pad(static_cast<float>(bg.r * bg.a), static_cast<float>(bg.g * bg.a),
                                static_cast<float>(bg.b * bg.a), static_cast<float>(bg.a));
            frame = video::fitImage(frame, m_plan.width, m_plan.height, pad);
        }
        return frame;
    }

    Expected<void> writeStmap(std::int64_t k, double t)
    {
        if (!m_plan.stmapPattern && m_args.stmap.empty()) {
            return {};
        }
        const std::string path = m_plan.stmapPattern ? m_plan.stmapPattern->format(k) : m_args.stmap;
        return video::writeExrFloat(path, video::stmapImage(m_project, m_images, t));
    }

private:
    const RenderArgs& m_args;
    Project& m_project;
    ProjectImages& m_images;
    FrameRenderer& m_backend;
    const Plan& m_plan;
};

int cancelled(Progress& progress)
{
    progress.finish();
    std::fprintf(stderr, "simplicia: cancelled\n");
    return kExitCancelled;
}

int failed(Progress& progress, const std::string& message)
{
    progress.finish();
    badInput(message);
    return kExitInternal;
}

int renderSequence(const RenderArgs& args, Renderer& renderer, const Project& project, const Plan& plan)
{
    Progress progress(args.output, plan.last - plan.first + 1, args.quiet);
    for (std::int64_t k = plan.first; k <= plan.last; ++k) {
        if (g_cancelled) {
            return cancelled(progress);
        }
        const double t = project.frameTime(k);
        const Image frame = renderer.frameAt(t);
        if (g_cancelled) {
            return cancelled(progress); // the frame in progress is not written
        }
        // writeImage is atomic: a frame file is either complete or absent.
        if (auto w = writeImage(plan.pattern->format(k), frame); !w) {
            return failed(progress, w.error().message);
        }
        if (auto s = renderer.writeStmap(k, t); !s) {
            return failed(progress, s.error().message);
        }
        progress.update(k - plan.first + 1);
    }
    progress.finish();
    return kExitOk;
}

int renderVideo(const RenderArgs& args, Renderer& renderer, const Project& project, const Plan& plan, bool alpha)
{
    auto file = AtomicFile::create(args.output);
    if (!file) {
        return badInput(args.output + ": cannot write (" + file.error().message + ")");
    }
    video::VideoOptions options;
    options.width = plan.width;
    options.height = plan.height;
    options.fps = project.fps;
    options.quality = args.quality;
    options.preset = args.preset;
    options.alpha = alpha;
    if (!args.audio.empty()) {
        options.audio = args.audio;
        options.audioStart = project.frameTime(plan.first);
        options.audioDuration = static_cast<double>(plan.last - plan.first + 1) / project.fps;
    }
    auto encoder = video::openVideoEncoder(file->temporary(), plan.videoFormat, options);
    if (!encoder) {
        return badInput(args.output + ": " + encoder.error().message);
    }
    video::VideoEncoder& enc = **encoder;
    if (!args.quiet && (enc.paddedWidth() != plan.width || enc.paddedHeight() != plan.height)) {
        std::fprintf(stderr, "simplicia: note: %dx%d padded to %dx%d (yuv420p needs even sizes)\n", plan.width,
                     plan.height, enc.paddedWidth(), enc.paddedHeight());
    }
    const std::int64_t count = plan.last - plan.first + 1;
    // A GIF's one palette comes from frames sampled evenly across the clip, rendered before the clip itself.
    const std::int64_t samples = enc.wantsPaletteSamples() ? std::min<std::int64_t>(count, 12) : 0;
    Progress progress(args.output, count + samples, args.quiet);
    auto abandon = [&](int status, const std::string& message) {
        encoder->reset(); // closes the partial file before it is deleted
        file->abandon();
        if (status == kExitCancelled) {
            return cancelled(progress);
        }
        return failed(progress, message);
    };
    for (std::int64_t s = 0; s < samples; ++s) {
        if (g_cancelled) {
            return abandon(kExitCancelled, "");
        }
        const std::int64_t k = plan.first + (samples > 1 ? s * (count - 1) / (samples - 1) : 0);
        if (auto e = enc.addPaletteSample(renderer.frameAt(project.frameTime(k))); !e) {
            return abandon(kExitInternal, args.output + ": " + e.error().message);
        }
        progress.update(s + 1);
    }
    for (std::int64_t k = plan.first; k <= plan.last; ++k) {
        if (g_cancelled) {
            return abandon(kExitCancelled, "");
        }
        const double t = project.frameTime(k);
        if (auto e = enc.addFrame(renderer.frameAt(t)); !e) {
            return abandon(kExitInternal, args.output + ": " + e.error().message);
        }
        if (auto s = renderer.writeStmap(k, t); !s) {
            return abandon(kExitInternal, s.error().message);
        }
        progress.update(samples + k - plan.first + 1);
    }
    if (g_cancelled) {
        return abandon(kExitCancelled, "");
    }
    if (auto e = enc.finish(); !e) {
        return abandon(kExitInternal, args.output + ": " + e.error().message);
    }
    encoder->reset();
    if (auto committed = file->commit(); !committed) {
        return abandon(kExitInternal, args.output + ": cannot write (" + committed.error().message + ")");
    }
    progress.finish();
    return kExitOk;
}

Expected<std::pair<std::int64_t, std::int64_t>> parseFrames(const std::string& s, std::int64_t n)
{
    long long a = 0;
    long long b = 0;
    char tail = 0;
    if (std::sscanf(s.c_str(), "%lld-%lld%c", &a, &b, &tail) != 2) {
        return fail("--frames " + s + ": expected A-B (0-based, inclusive), e.g. 0-44");
    }
    if (a < 0 || b < a || b >= n) {
        return fail("--frames " + s + " is outside the clip (frames 0 to " + std::to_string(n - 1) + ")");
    }
    return std::pair<std::int64_t, std::int64_t>{a, b};
}

Expected<std::pair<int, int>> parseSize(const std::string& s)
{
    int w = 0;
    int h = 0;
    char tail = 0;
    if (std::sscanf(s.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w <= 0 || h <= 0) {
        return fail("--size " + s + ": expected WxH, e.g. 1280x720");
    }
    if (w > kMaxSide || h > kMaxSide || static_cast<std::int64_t>(w) * h > kMaxPixels) {
        return fail("--size " + s + " is larger than the limit of " + std::to_string(kMaxSide) + " px a side");
    }
    return std::pair<int, int>{w, h};
}

int runRender(const RenderArgs& args)
{
    auto loaded = loadProject(args.project);
    if (!loaded) {
        return badInput(loaded.error().message);
    }
    if (!args.quiet) {
        for (const std::string& w : loaded->warnings) {
            std::fprintf(stderr, "simplicia: warning: %s\n", w.c_str());
        }
    }
    Project& project = loaded->project;

    // Everything that can be checked is checked before the first pixel is rendered.
    Plan plan;
    const fs::path out(args.output);
    auto pattern = parsePattern(args.output);
    if (!pattern) {
        return badInput(pattern.error().message);
    }
    if (*pattern) {
        plan.kind = OutputKind::Sequence;
        plan.pattern = *pattern;
        if (!canWriteImageFormat(fs::path(plan.pattern->format(0)))) {
            return badInput(args.output + ": unknown image format '" + out.extension().string() +
                            "' for a sequence (use .png, .tif or .exr)");
        }
    } else if (auto vf = video::videoFormatFor(out)) {
        plan.kind = OutputKind::Video;
        plan.videoFormat = *vf;
    } else if (out.extension().empty() || !canWriteImageFormat(out)) {
        return badInput(args.output + ": unknown output format '" + out.extension().string() +
                        "' (use .png, .jpg, .tif or .exr, DIR/frame_%04d.png for a sequence, or .mp4, .webm, .gif)");
    }
    if (auto f = checkFolder(args.output, out); !f) {
        return badInput(f.error().message);
    }
    // Temporaries that an earlier, killed render left beside the output (their process is gone).
    removeStaleTemporaries(out.parent_path().empty() ? fs::path(".") : out.parent_path());
    if (args.fps) {
        if (!std::isfinite(*args.fps) || *args.fps <= 0.0 || *args.fps > 1000.0) {
            return badInput("--fps must be above 0 and at most 1000");
        }
        project.fps = *args.fps;
        if (project.frameCount() > kMaxFrames) {
            return badInput("--fps " + std::to_string(*args.fps) + " makes the clip longer than the limit of " +
                            std::to_string(kMaxFrames) + " frames");
        }
    }
    const std::int64_t n = project.frameCount();
    if (plan.kind == OutputKind::Still) {
        if (!args.frames.empty()) {
            return badInput("--frames needs a sequence (DIR/frame_%04d.png) or a video output; use --frame for a still");
        }
        if (args.time) {
            if (!std::isfinite(*args.time) || *args.time < 0.0 || *args.time > project.duration) {
                char buf[128];
                std::snprintf(buf, sizeof buf, "--time %g is outside the clip (0 to %g s)", *args.time, project.duration);
                return badInput(buf);
            }
            plan.stillTime = *args.time;
        } else if (args.frame) {
            if (*args.frame < 0 || *args.frame >= n) {
                return badInput("--frame " + std::to_string(*args.frame) + " is outside the clip (0 to " +
                                std::to_string(n - 1) + ")");
            }
            plan.stillTime = project.frameTime(*args.frame);
        }
    } else {
        if (args.time || args.frame) {
            return badInput(std::string(args.time ? "--time" : "--frame") +
                            " picks one frame for a still; use --frames A-B for a sequence or a video");
        }
        plan.first = 0;
        plan.last = n - 1;
        if (!args.frames.empty()) {
            auto range = parseFrames(args.frames, n);
            if (!range) {
                return badInput(range.error().message);
            }
            plan.first = range->first;
            plan.last = range->second;
        }
    }
    if (!args.stmap.empty()) {
        auto sp = parsePattern(args.stmap);
        if (!sp) {
            return badInput(sp.error().message);
        }
        plan.stmapPattern = *sp;
        if (!plan.stmapPattern && plan.kind != OutputKind::Still) {
            return badInput("--stmap " + args.stmap + ": needs a frame number for a sequence, e.g. DIR/uv_%04d.exr");
        }
        const fs::path first = plan.stmapPattern ? fs::path(plan.stmapPattern->format(plan.first)) : fs::path(args.stmap);
        if (first.extension() != ".exr") {
            return badInput("--stmap " + args.stmap + ": UV maps are written as .exr");
        }
        if (auto f = checkFolder("--stmap " + args.stmap, first); !f) {
            return badInput(f.error().message);
        }
        removeStaleTemporaries(first.parent_path().empty() ? fs::path(".") : first.parent_path());
    }
    if (!args.audio.empty()) {
        if (plan.kind != OutputKind::Video || plan.videoFormat == video::VideoFormat::Gif) {
            return badInput("--audio needs an .mp4 or .webm output");
        }
        if (auto a = video::checkAudioFile(args.audio); !a) {
            return badInput(a.error().message);
        }
    }
    auto canvas = resolveCanvas(project);
    if (!canvas) {
        return badInput(args.project + ": " + canvas.error().message);
    }
    plan.width = canvas->width;
    plan.height = canvas->height;
    if (!args.size.empty()) {
        auto size = parseSize(args.size);
        if (!size) {
            return badInput(size.error().message);
        }
        plan.width = size->first;
        plan.height = size->second;
    }
    // Float framebuffers for outputs that keep more than 8 bits (EXR, TIFF written at 16 bits).
    std::string ext = fs::path(args.output).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    const bool floatOutput = plan.kind != OutputKind::Video && (ext == ".exr" || ext == ".tif" || ext == ".tiff");
    auto renderer = makeFrameRenderer(args.backend, args.quiet, floatOutput, plan.kind != OutputKind::Still);
    if (!renderer) {
        return badInput(renderer.error().message);
    }

    auto images = loadProjectImages(project);
    if (!images) {
        return badInput(args.project + ": " + images.error().message);
    }
    CancelGuard cancelGuard;
    Renderer frames(args, project, *images, **renderer, plan);
    int status = kExitOk;
    if (plan.kind == OutputKind::Still) {
        Image frame = frames.frameAt(plan.stillTime);
        if (g_cancelled) {
            std::fprintf(stderr, "simplicia: cancelled\n");
            return kExitCancelled;
        }
        if (auto written = writeImage(out, frame); !written) {
            return badInput(written.error().message);
        }
        if (auto s = frames.writeStmap(0, plan.stillTime); !s) {
            return badInput(s.error().message);
        }
    } else if (plan.kind == OutputKind::Sequence) {
        status = renderSequence(args, frames, project, plan);
    } else {
        const bool alpha = plan.videoFormat == video::VideoFormat::Webm &&
                           (images->canvas.background.a < 1.0 || project.defaults.border == Border::Transparent);
        status = renderVideo(args, frames, project, plan, alpha);
    }
    if (status == kExitOk && !args.quiet) {
        std::printf("%s\n", args.output.c_str());
    }
    return status;
}

} // namespace

int renderProjectFile(const std::string& project, const std::string& output, bool quiet)
{
    RenderArgs args;
    args.project = project;
    args.output = output;
    args.quiet = quiet;
    return runRender(args);
}

Runner addRenderCommand(CLI::App& app)
{
    auto* cmd = app.add_subcommand("render", "Render a project to an image, an image sequence or a video");
    auto args = std::make_shared<RenderArgs>();
    cmd->add_option("project", args->project, "Project file (*.simplicia.json)")->required();
    cmd->add_option("-o,--output", args->output,
                    "Output: an image (.png, .jpg, .tif, .exr: one frame), a sequence (DIR/frame_%04d.png: numbered "
                    "by global frame index), or a video (.mp4 H.264, .webm VP9, .gif)")
        ->required();
    auto* timeOpt = cmd->add_option("--time", args->time, "Time in seconds to render, for a still (default 0)");
    auto* frameOpt = cmd->add_option("--frame", args->frame, "0-based frame index to render, for a still");
    timeOpt->excludes(frameOpt);
    cmd->add_option("--frames", args->frames, "Frames A-B (0-based, inclusive) of a sequence or video (default all)");
    cmd->add_option("--size", args->size, "Output size WxH: the canvas is scaled to fit and letterboxed");
    cmd->add_option("--fps", args->fps, "Frame rate, overriding the project's");
    cmd->add_option("--quality", args->quality,
                    "Quality 0-100, 100 best (x264: CRF = round(51 - 0.41 q); default 75, CRF 20)")
        ->check(CLI::Range(0, 100));
    cmd->add_option("--preset", args->preset, "x264 preset for .mp4 (default medium)")
        ->check(CLI::IsMember({"ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow", "slower",
                               "veryslow"}));
    cmd->add_option("--audio", args->audio, "Audio file to mux into .mp4 (AAC) or .webm (Opus), trimmed to the clip");
    cmd->add_option("--stmap", args->stmap, "Also write the warp as UV maps, e.g. DIR/uv_%04d.exr (docs/video.md)");
    cmd->add_option("--backend", args->backend, "Renderer: auto, gl or cpu (default auto, or $SIMPLICIA_BACKEND)")
        ->check(CLI::IsMember({"auto", "gl", "cpu"}));
    cmd->add_flag("--stats", args->stats, "Print triangles, folded triangles and render time per frame on stderr");
    cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
    return [args]() { return runRender(*args); };
}

} // namespace simplicia::app
