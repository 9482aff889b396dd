// simplicia render PROJECT -o OUT: render a still (or, later, a sequence or a clip).
#include "app/commands.h"

#include "core/frame.h"
#include "core/image_io.h"
#include "core/project_io.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

namespace simplicia::app {

namespace {

struct RenderArgs {
    std::string project;
    std::string output;
    std::optional<double> time;
    std::optional<long long> frame;
    std::string backend = "auto";
    bool stats = false;
    bool quiet = false;
};

int runRender(const RenderArgs& args)
{
    namespace fs = std::filesystem;
    auto loaded = loadProject(args.project);
    if (!loaded) {
        return badInput(loaded.error().message);
    }
    if (!args.quiet) {
        for (const std::string& w : loaded->warnings) {
            std::fprintf(stderr, "simplicia: warning: %s\n", w.c_str());
        }
    }
    const Project& project = loaded->project;

    // Everything that can be checked is checked before the first pixel is rendered.
    const fs::path out(args.output);
    if (out.extension().empty() || !canWriteImageFormat(out)) {
        return badInput(args.output + ": unknown output format '" + out.extension().string() +
                        "' (use .png, .jpg, .tif or .exr)");
    }
    const fs::path dir = out.parent_path().empty() ? fs::path(".") : out.parent_path();
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
        return badInput(args.output + ": folder '" + dir.string() + "' does not exist");
    }
    double t = 0.0;
    if (args.time) {
        if (!std::isfinite(*args.time) || *args.time < 0.0 || *args.time > project.duration) {
            char buf[128];
            std::snprintf(buf, sizeof buf, "--time %g is outside the clip (0 to %g s)", *args.time, project.duration);
            return badInput(buf);
        }
        t = *args.time;
    } else if (args.frame) {
        const long long n = static_cast<long long>(project.frameCount());
        if (*args.frame < 0 || *args.frame >= n) {
            return badInput("--frame " + std::to_string(*args.frame) + " is outside the clip (0 to " +
                            std::to_string(n - 1) + ")");
        }
        t = project.frameTime(*args.frame);
    }
    if (args.backend == "gl") {
        return badInput("--backend gl: this build has no GL renderer (use --backend cpu)");
    }

    auto images = loadProjectImages(project);
    if (!images) {
        return badInput(args.project + ": " + images.error().message);
    }
    const auto start = std::chrono::steady_clock::now();
    FrameStats stats;
    Image frame = renderFrameCpu(project, *images, t, &stats);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (auto written = writeImage(out, frame); !written) {
        return badInput(written.error().message);
    }
    if (args.stats) {
        std::fprintf(stderr, "frame t=%g: %lld triangles, %lld folded, %.1f ms (cpu)\n", t,
                     static_cast<long long>(stats.triangles), static_cast<long long>(stats.folded), ms);
    }
    if (!args.quiet) {
        std::printf("%s\n", args.output.c_str());
    }
    return kExitOk;
}

} // namespace

Runner addRenderCommand(CLI::App& app)
{
    auto* cmd = app.add_subcommand("render", "Render a project to an image file");
    auto args = std::make_shared<RenderArgs>();
    cmd->add_option("project", args->project, "Project file (*.simplicia.json)")->required();
    cmd->add_option("-o,--output", args->output, "Output image: .png, .jpg, .tif, .exr (any format OpenImageIO writes)")
        ->required();
    auto* timeOpt = cmd->add_option("--time", args->time, "Time in seconds to render (default 0)");
    auto* frameOpt = cmd->add_option("--frame", args->frame, "0-based frame index to render");
    timeOpt->excludes(frameOpt);
    cmd->add_option("--backend", args->backend, "Renderer: auto, gl or cpu")
        ->check(CLI::IsMember({"auto", "gl", "cpu"}))
        ->default_str("auto");
    cmd->add_flag("--stats", args->stats, "Print triangles, folded triangles and render time per frame on stderr");
    cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
    return [args]() { return runRender(*args); };
}

} // namespace simplicia::app
