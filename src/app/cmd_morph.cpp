// simplicia morph A B [C ...] -o OUT [--duration S] [--save PROJECT]: detect the faces, build matching features,
// place each later face on the first (least-squares similarity of the landmarks) and render the morph or chain
// exactly as `simplicia render` would (docs/faces.md).
#include "app/commands.h"

#include "core/project_io.h"
#include "faces/face_features.h"
#include "faces/landmarks.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>

namespace simplicia::app {

namespace {

namespace fs = std::filesystem;

struct MorphArgs {
    std::vector<std::string> images;
    std::string output;
    std::optional<double> duration;
    double fps = 30.0;
    std::string save;
    std::string mapping = "flow";
    bool quiet = false;
};

std::string relativeTo(const fs::path& dir, const fs::path& file)
{
    std::error_code ec;
    const fs::path abs = fs::absolute(file, ec);
    const fs::path rel = fs::relative(abs, dir, ec);
    return (ec || rel.empty()) ? abs.string() : rel.generic_string();
}

int runMorph(const MorphArgs& args)
{
    if (args.images.size() < 2) {
        return badInput("morph needs at least two images");
    }
    const double duration = args.duration.value_or(2.0 * static_cast<double>(args.images.size() - 1));
    if (!std::isfinite(duration) || duration <= 0.0) {
        return badInput("--duration must be above 0 seconds");
    }
    if (!std::isfinite(args.fps) || args.fps <= 0.0 || args.fps > 1000.0) {
        return badInput("--fps must be above 0 and at most 1000");
    }
    auto detector = faces::LandmarkDetector::load(faces::modelPath());
    if (!detector) {
        return badInput(detector.error().message);
    }
    std::vector<std::vector<Vec2>> landmarks;
    std::vector<std::string> ids;
    std::set<std::string> used;
    int width = 0;
    int height = 0;
    for (std::size_t i = 0; i < args.images.size(); ++i) {
        auto found = faces::detectFaceInFile(*detector, args.images[i]);
        if (!found) {
            return badInput(found.error().message);
        }
        if (i == 0) {
            width = found->width;
            height = found->height;
        }
        landmarks.push_back(found->face.landmarks);
        std::string id;
        for (char c : fs::path(args.images[i]).stem().string()) {
            id += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
        }
        if (id.empty()) {
            id = "face";
        }
        const std::string unique = uniqueId(id, [&](const std::string& s) { return used.count(s) != 0; });
        used.insert(unique);
        ids.push_back(unique);
    }
    const bool keep = !args.save.empty();
    std::error_code ec;
    const fs::path projectPath =
        keep ? fs::path(args.save)
             : fs::temp_directory_path(ec) / ("simplicia-morph-" + std::to_string(getpid()) + ".simplicia.json");
    const fs::path dir = fs::absolute(projectPath, ec).parent_path();
    std::vector<std::string> paths;
    for (const std::string& img : args.images) {
        paths.push_back(keep ? relativeTo(dir, img) : fs::absolute(img, ec).string());
    }
    Project project = faces::morphProject(paths, ids, width, height, landmarks, duration, args.fps);
    project.defaults.mapping = args.mapping == "forward" ? Mapping::Forward : Mapping::Flow;
    if (auto saved = saveProject(project, projectPath); !saved) {
        return badInput(saved.error().message);
    }
    const int status = renderProjectFile(projectPath.string(), args.output, args.quiet);
    if (!keep) {
        fs::remove(projectPath, ec);
    }
    return status;
}

} // namespace

Runner addMorphCommand(CLI::App& app)
{
    auto* cmd = app.add_subcommand("morph", "Morph two faces, or chain several, in one command (needs libdlib-data)");
    auto args = std::make_shared<MorphArgs>();
    cmd->add_option("images", args->images, "Portraits, in order: A B [C ...]")->required();
    cmd->add_option("-o,--output", args->output,
                    "Output, as for `simplicia render` (.mp4, .webm, .gif, DIR/frame_%04d.png)")
        ->required();
    cmd->add_option("--duration", args->duration, "Length of the clip in seconds (default 2 s per transition)");
    cmd->add_option("--fps", args->fps, "Frame rate (default 30)");
    cmd->add_option("--save", args->save,
                    "Also keep the project it builds (editable, renders with `simplicia render`)");
    cmd->add_option("--mapping", args->mapping, "flow (default) or forward, as for `landmarks`")
        ->check(CLI::IsMember({"flow", "forward"}));
    cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
    return [args]() { return runMorph(*args); };
}

} // namespace simplicia::app
