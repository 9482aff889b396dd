// simplicia info PROJECT: validate (decoding every image in full) and summarise.
#include "app/commands.h"
#include "video/clip_frames.h"

#include "core/forward_grid.h"
#include "core/frame.h"
#include "core/project_io.h"

#include <algorithm>
#include <cstdio>
#include <memory>

namespace simplicia::app {

namespace {

// Flow mapping: the pairs that drop out (mirrored maps have no real logarithm), over the clip's frames (at most
// 2000 of them, evenly spaced), each with the first time it happens.
void printFlowDropped(const Project& p)
{
    if (p.defaults.mapping != Mapping::Flow) {
        return;
    }
    const std::int64_t frames = p.frameCount();
    const std::int64_t checked = std::min<std::int64_t>(frames, 2000);
    std::vector<std::pair<std::string, double>> first;
    for (std::int64_t i = 0; i < checked; ++i) {
        const double t = p.frameTime(checked > 1 ? i * (frames - 1) / (checked - 1) : 0);
        for (const std::string& id : flowDroppedFeatures(p, t)) {
            if (std::none_of(first.begin(), first.end(), [&](const auto& e) { return e.first == id; })) {
                first.emplace_back(id, t);
            }
        }
    }
    if (first.empty()) {
        std::printf("mirrored  none: every pair takes part in the flow\n");
        return;
    }
    std::printf("mirrored  %zu pair(s) drop out of the flow where their map mirrors:", first.size());
    for (const auto& [id, t] : first) {
        std::printf(" %s (from t=%g)", id.c_str(), t);
    }
    std::printf("\n");
}

} // namespace

Runner addInfoCommand(CLI::App& app)
{
    auto* cmd = app.add_subcommand("info", "Validate a project (decoding every image) and summarise it");
    auto path = std::make_shared<std::string>();
    cmd->add_option("project", *path, "Project file (*.simplicia.json)")->required();
    return [path]() -> int {
        auto loaded = loadProject(*path);
        if (!loaded) {
            return badInput(loaded.error().message);
        }
        for (const std::string& w : loaded->warnings) {
            std::fprintf(stderr, "simplicia: warning: %s\n", w.c_str());
        }
        const Project& p = loaded->project;
        auto footage = video::ClipFrames::open(p);
        if (!footage) {
            return badInput(*path + ": " + footage.error().message);
        }
        auto images = loadProjectImages(p, footage->get());
        if (!images) {
            return badInput(*path + ": " + images.error().message);
        }
        int counts[4] = {0, 0, 0, 0};
        int anchors = 0;
        for (const Feature& f : p.features) {
            ++counts[static_cast<int>(f.kind)];
            anchors += f.target.empty() ? 1 : 0;
        }
        std::printf("project   %s\n", path->c_str());
        std::printf("canvas    %dx%d%s\n", images->canvas.width, images->canvas.height,
                    p.canvas ? "" : " (from the first image)");
        std::printf("images    %zu\n", p.images.size());
        for (std::size_t i = 0; i < p.images.size(); ++i) {
            const ProjectImage& img = p.images[i];
            const Image& px = images->images[i];
            std::printf("  %-8s %dx%d  %s%s\n", img.id.c_str(), px.width, px.height, img.path.c_str(),
                        img.placement ? "  (placed)" : "");
            if (img.video) {
                std::printf("           footage: %lld frames at %g fps%s\n", static_cast<long long>(img.video->frames),
                            img.video->fps, img.landmarkKeys.empty() ? "" : ", landmarks tracked");
                for (const auto& [a, b] : img.video->lost) {
                    std::printf("           face lost in frames %lld-%lld\n", static_cast<long long>(a),
                                static_cast<long long>(b));
                }
            }
        }
        std::printf("features  %zu: %d point, %d line, %d triangle (%d anchors)\n", p.features.size(), counts[1],
                    counts[2], counts[3], anchors);
        std::printf("warp      %s, %s border, grid %g px, kernel %s\n",
                    std::string(mappingName(p.defaults.mapping)).c_str(),
                    std::string(borderName(p.defaults.border)).c_str(), p.defaults.gridSpacing,
                    std::string(kernelName(p.defaults.weight.kind)).c_str());
        std::printf("time      %g s at %g fps: %lld frames\n", p.duration, p.fps,
                    static_cast<long long>(p.frameCount()));
        if (p.defaults.mapping != Mapping::Inverse) {
            // The grid `render` draws for the still at t = 0 (adaptive, as rendered).
            std::int64_t folded = 0;
            std::int64_t triangles = 0;
            WarpCache cache;
            for (const ImageLayer& layer : frameLayers(p, 0.0)) {
                const ForwardGrid& grid = cache.grid(p, *images, layer);
                folded += countFoldedTriangles(grid);
                triangles += static_cast<std::int64_t>(grid.triangleCount());
            }
            std::printf("folds     %lld of %lld grid triangles at t=0\n", static_cast<long long>(folded),
                        static_cast<long long>(triangles));
            printFlowDropped(p);
        }
        return kExitOk;
    };
}

} // namespace simplicia::app
