// simplicia render PROJECT -o OUT: a still, an image sequence (DIR/frame_%04d.png) or a clip (.mp4, .webm, .gif),
// and optionally the warp as UV maps (--stmap). docs/video.md describes the options. The export itself is the
// library call of src/export/export.h; this file is its command line: options, progress bar, signals, exit status.
#include "app/commands.h"

#include "app/progress.h"
#include "core/image.h"
#include "core/project_io.h"
#include "export/export.h"

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <memory>
#include <string>
#include <optional>

namespace simplicia::app {

namespace {

// SIMPLICIA_BACKEND (cpu or gl) sets the default renderer; an explicit --backend wins.
std::string defaultBackend()
{
    const char* env = std::getenv("SIMPLICIA_BACKEND");
    if (env && (std::string(env) == "cpu" || std::string(env) == "gl")) {
        return env;
    }
    return "auto";
}

/// The command's arguments: the export's options (bound to the options below by name) and the project file.
struct RenderArgs : ExportOptions {
    std::string project;

    RenderArgs() { backend = defaultBackend(); }
};

// Set by SIGINT / SIGTERM; the export checks it between frames.
std::atomic<bool> g_cancelled{false};
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");

extern "C" void onCancelSignal(int)
{
    g_cancelled.store(true);
}

/// Installs the cancel handlers for the lifetime of a render and restores the previous ones after.
class CancelGuard {
public:
    CancelGuard()
    {
        g_cancelled.store(false);
        struct sigaction sa {};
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
    struct sigaction m_oldInt {};
    struct sigaction m_oldTerm {};
};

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
    auto plan = planExport(std::move(loaded->project), args.project, static_cast<const ExportOptions&>(args));
    if (!plan) {
        return badInput(plan.error().message);
    }
    releaseFreeHeap();
    if (plan->kind == OutputKind::Still) {
        reserveHugePageHeap(); // a one-off still's memory is all new: it faults in 2 MiB at a time
    }
    // The bar starts when the export's first frame does (a still has none).
    std::unique_ptr<Progress> progress;
    std::string renderer; // named on the progress line
    ExportCallbacks callbacks;
    callbacks.renderer = [&](const std::string& name) { renderer = name; };
    callbacks.cancel = &g_cancelled;
    callbacks.renderer = [&](const std::string& name) { renderer = name; };
    callbacks.progress = [&](std::int64_t done, std::int64_t total) {
        if (!progress) {
            progress = std::make_unique<Progress>(renderer.empty() ? args.output : args.output + " (" + renderer + ")",
                                                  total, args.quiet);
        }
        progress->update(done);
    };
    callbacks.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    CancelGuard cancelGuard;
    const auto outcome = runExport(*plan, callbacks);
    if (progress) {
        progress->finish();
    }
    if (!outcome) {
        badInput(outcome.error().message);
        return outcome.error().midway ? kExitInternal : kExitBadInput;
    }
    if (*outcome == ExportOutcome::Cancelled) {
        std::fprintf(stderr, "simplicia: cancelled\n");
        return kExitCancelled;
    }
    if (!args.quiet) {
        std::printf("%s\n", args.output.c_str());
    }
    return kExitOk;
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
        ->check(CLI::IsMember(
            {"ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow", "slower", "veryslow"}));
    cmd->add_option("--audio", args->audio,
                    "Audio file to mux into .mp4 (AAC) or .webm (Opus), trimmed to the clip (default: the footage's)");
    cmd->add_flag("--no-audio", args->noAudio, "No sound, not even the footage's");
    cmd->add_option("--stmap", args->stmap, "Also write the warp as UV maps, e.g. DIR/uv_%04d.exr (docs/video.md)");
    cmd->add_option("--backend", args->backend, "Renderer: auto, gl or cpu (default auto, or $SIMPLICIA_BACKEND)")
        ->check(CLI::IsMember({"auto", "gl", "cpu"}));
    cmd->add_flag("--stats", args->stats, "Print triangles, folded triangles and render time per frame on stderr");
    cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
    return [args]() { return runRender(*args); };
}

} // namespace simplicia::app
