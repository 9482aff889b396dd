// simplicia landmarks IMAGE -o PROJECT [--face N] [--factor K] [--region G=K,...]: a one-image project whose
// features come from the face's 68 landmarks, targets equal to sources or, with --factor / --region, exaggerated
// from the mean face as `simplicia exaggerate` does (docs/faces.md): a caricature project in one command. On
// footage the face is tracked through the clip (cmd_landmarks_video.cpp).
#include "app/cmd_landmarks.h"
#include "app/commands.h"

#include "core/footage.h"
#include "core/project_io.h"
#include "faces/face_features.h"
#include "faces/landmarks.h"

#include <chrono>
#include <cmath>
#include <optional>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

namespace simplicia::app {

namespace fs = std::filesystem;

std::string pathFrom(const fs::path& project, const fs::path& file)
{
    std::error_code ec;
    const fs::path dir = fs::absolute(project, ec).parent_path();
    const fs::path rel = fs::relative(fs::absolute(file, ec), dir, ec);
    if (ec || rel.empty()) {
        return fs::absolute(file, ec).string();
    }
    return rel.generic_string();
}

std::string idFromPath(const fs::path& file)
{
    std::string id;
    for (char c : file.stem().string()) {
        id += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
    }
    return id.empty() ? "face" : id;
}

namespace {

int runLandmarks(const LandmarksArgs& args)
{
    if (isFootageFile(args.image)) {
        return runFootageLandmarks(args);
    }
    if (!args.pointsCsv.empty()) {
        return badInput("--points-csv " + args.pointsCsv + ": writes tracked footage's points; " + args.image +
                        " is a still");
    }
    auto factors = faces::exaggerateFactors(args.factor, args.regions);
    if (!factors) {
        return badInput(factors.error().message);
    }
    const faces::ExaggerateOptions exaggeration = std::move(*factors);
    const auto start = std::chrono::steady_clock::now();
    auto detector = faces::LandmarkDetector::load(faces::modelPath());
    if (!detector) {
        return badInput(detector.error().message);
    }
    const double loadMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    auto found = faces::detectFaceInFile(*detector, args.image, args.face);
    if (!found) {
        return badInput(found.error().message);
    }
    const std::string id = args.id.empty() ? idFromPath(args.image) : args.id;
    Project project = faces::landmarkProject(pathFrom(args.output, args.image), id, found->width, found->height,
                                             found->face.landmarks);
    project.defaults.mapping = args.mapping == "forward" ? Mapping::Forward : Mapping::Flow;
    if (args.factor || !exaggeration.regions.empty()) {
        if (auto done = faces::exaggerate(project, detector->meanShape(), exaggeration); !done) {
            return badInput(done.error().message);
        }
    }
    if (auto reparsed = parseProject(serializeProject(project), args.output); !reparsed) {
        return badInput("internal: the project built from the landmarks does not load: " + reparsed.error().message);
    }
    if (auto saved = saveProject(project, args.output); !saved) {
        return badInput(saved.error().message);
    }
    if (args.stats) {
        const faces::FaceBox& b = found->face.box;
        std::fprintf(stderr,
                     "landmarks: model %.0f ms, detection and landmarks %.0f ms, %d face(s), using face %d "
                     "(box %.0f,%.0f-%.0f,%.0f)\n",
                     loadMs, found->detectMs, found->faceCount, args.face, b.left, b.top, b.right, b.bottom);
    }
    if (!args.quiet) {
        std::printf("%s\n", args.output.c_str());
    }
    return kExitOk;
}

} // namespace

Runner addLandmarksCommand(CLI::App& app)
{
    auto* cmd = app.add_subcommand("landmarks", "Detect a face and write a project of editable features built from its "
                                                "68 landmarks (needs libdlib-data)");
    auto args = std::make_shared<LandmarksArgs>();
    cmd->add_option("image", args->image, "Portrait (any format OpenImageIO reads), or footage (MP4, WebM, MOV, ...)")
        ->required();
    cmd->add_option("-o,--output", args->output, "Project file to write (*.simplicia.json)")->required();
    cmd->add_option("--face", args->face, "Which face when there are several: 0 the largest, 1 the next, ...")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--id", args->id, "Image id in the project (default: from the file name)");
    cmd->add_option(
        "--factor", args->factor,
        "Exaggerate from the mean face by K (1 the face, 0 the average, > 1 a caricature; as `exaggerate`)");
    cmd->add_option("--region", args->regions, "Per-group factors, e.g. eyes=2,nose=3,mouth=0.5 (as `exaggerate`)");
    cmd->add_option("--mapping", args->mapping,
                    "flow (default: fold-free at any exaggeration) or forward (the paper's blend of translations)")
        ->check(CLI::IsMember({"flow", "forward"}));
    cmd->add_option("--points-csv", args->pointsCsv,
                    "Footage: also write the tracked 68 points as frame,point,x,y (pixel centres at i + 0.5)");
    cmd->add_flag("--stats", args->stats, "Print model load and detection times on stderr");
    cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
    return [args]() { return runLandmarks(*args); };
}

} // namespace simplicia::app
