// simplicia exaggerate PROJECT --factor K [--region eyes=K1,...] -o OUT [--at T]: targets = mean + K (source - mean),
// the mean face aligned to the project's landmarks (docs/faces.md).
#include "app/commands.h"

#include "core/project_io.h"
#include "faces/face_features.h"
#include "faces/landmarks.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

namespace simplicia::app {

namespace {

struct ExaggerateArgs {
    std::string project;
    std::string output;
    std::optional<double> factor;
    std::string regions;
    std::optional<double> at;
    std::optional<double> expression;
    std::string interp = "ease";
    std::string image;
    bool quiet = false;
};

int runExaggerate(const ExaggerateArgs& args)
{
    if (!args.factor && args.regions.empty() && !args.expression) {
        return badInput("exaggerate: give --factor K, --region GROUP=K,... and/or --expression E");
    }
    if (args.expression && !std::isfinite(*args.expression)) {
        return badInput("--expression must be a finite number (1 keeps each frame's expression)");
    }
    auto factors = faces::exaggerateFactors(args.factor, args.regions);
    if (!factors) {
        return badInput(factors.error().message);
    }
    faces::ExaggerateOptions options = std::move(*factors);
    options.at = args.at;
    options.expression = args.expression.value_or(1.0);
    options.imageId = args.image;
    options.interp = args.interp == "linear"   ? Interp::Linear
                     : args.interp == "smooth" ? Interp::Smooth
                     : args.interp == "hold"   ? Interp::Hold
                                               : Interp::Ease;
    auto loaded = loadProject(args.project);
    if (!loaded) {
        return badInput(loaded.error().message);
    }
    Project& project = loaded->project;
    auto mean = faces::readMeanShape(faces::modelPath());
    if (!mean) {
        return badInput(mean.error().message);
    }
    if (auto e = faces::exaggerate(project, *mean, options); !e) {
        return badInput(args.project + ": " + e.error().message);
    }
    // Image paths stay as written; they are relative to the project's folder, so the output goes beside it
    // or the paths are rewritten against the new folder.
    std::error_code ec;
    const auto outDir = std::filesystem::absolute(args.output, ec).parent_path();
    if (std::filesystem::weakly_canonical(outDir, ec) != std::filesystem::weakly_canonical(project.baseDir, ec)) {
        for (ProjectImage& img : project.images) {
            const std::filesystem::path abs = project.resolvedImagePath(img);
            const std::filesystem::path rel = std::filesystem::relative(abs, outDir, ec);
            img.path = (ec || rel.empty()) ? abs.string() : rel.generic_string();
        }
    }
    if (auto saved = saveProject(project, args.output); !saved) {
        return badInput(saved.error().message);
    }
    if (!args.quiet) {
        std::printf("%s\n", args.output.c_str());
    }
    return kExitOk;
}

} // namespace

Runner addExaggerateCommand(CLI::App& app)
{
    auto* cmd = app.add_subcommand("exaggerate", "Exaggerate a face from the mean face: targets = mean + K (source - "
                                                 "mean); K 1 the face, 0 the average, > 1 a caricature");
    auto args = std::make_shared<ExaggerateArgs>();
    cmd->add_option("project", args->project, "Project with landmarks (from `simplicia landmarks`)")->required();
    cmd->add_option("-o,--output", args->output, "Project file to write")->required();
    cmd->add_option("--factor", args->factor, "K for every feature group (default 1 when --region is given)");
    cmd->add_option("--region", args->regions, "Per-group factors, e.g. eyes=2,nose=3,mouth=0.5");
    cmd->add_option("--expression", args->expression,
                    "Footage: scales each frame's expression, its deviation from the clip's average face (default 1)");
    cmd->add_option("--at", args->at,
                    "Write the exaggerated geometry as a key at time T (seconds), keeping earlier keys, so the "
                    "sequence grows into the caricature; the duration grows to T if shorter");
    cmd->add_option("--interp", args->interp, "How the track arrives at the --at key (default ease)")
        ->check(CLI::IsMember({"linear", "smooth", "ease", "hold"}));
    cmd->add_option("--image", args->image, "Image id of the face (default: the first image with landmarks)");
    cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
    return [args]() { return runExaggerate(*args); };
}

} // namespace simplicia::app
