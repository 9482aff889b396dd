// The editor's pictures: the project's images decoded, the result and source drawn when they change, the grid
// and fold overlays, the --capture-result picture and the frame copied to the clipboard.
#include "core/flow.h"
#include "core/forward_grid.h"
#include "core/frame.h"
#include "core/image_io.h"
#include "ui/clipboard_x11.h"
#include "ui/editor_internal.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <set>

#include <unistd.h>

namespace simplicia::ui {

namespace {

/// True when the two image lists decode to the same pixels: the same files, as the same footage. Landmarks and
/// placements do not matter (correcting a tracked landmark must not open the footage again).
bool sameDecodedImages(const std::vector<ProjectImage>& a, const std::vector<ProjectImage>& b)
{
    return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const ProjectImage& x, const ProjectImage& y) {
        return x.path == y.path && x.video == y.video;
    });
}

/// Decodes the project's images when the list (or the folder it is relative to) changed; footage is opened
/// through video::ClipFrames and shows its frame at t = 0 (refreshFrames brings it to the playhead).
void refreshImages(Editor& e)
{
    const Project& p = e.doc.project();
    const bool same = sameDecodedImages(p.images, e.pictures.loadedImageList) && p.baseDir == e.pictures.loadedBaseDir;
    if (e.pictures.images && same) {
        e.pictures.loadedImageList = p.images;
        return;
    }
    if (!e.pictures.images && same && !e.pictures.loadedImageList.empty()) {
        return; // failed before; do not retry every frame
    }
    e.pictures.loadedImageList = p.images;
    e.pictures.loadedBaseDir = p.baseDir;
    e.pictures.images.reset();
    e.pictures.clips.reset();
    e.pictures.framesTime = -1.0;
    e.pictures.frameError.clear();
    e.pictures.framesDecoded = 0;
    e.pictures.renderedProject.reset();
    e.pictures.renderedSourceProject.reset();
    if (p.images.empty()) {
        return;
    }
    const bool footage = std::any_of(p.images.begin(), p.images.end(), [](const ProjectImage& i) { return i.video; });
    if (footage) {
        auto clips = video::ClipFrames::open(p);
        if (!clips) {
            showError(e, "Cannot open the footage: " + clips.error().message);
            return;
        }
        e.pictures.clips = std::move(*clips);
    }
    auto loaded = loadProjectImages(p, e.pictures.clips.get());
    if (!loaded) {
        e.pictures.clips.reset();
        showError(e, "Cannot load the images: " + loaded.error().message);
        return;
    }
    e.pictures.images = std::move(*loaded);
    e.pictures.framesTime = -1.0; // refreshFrames brings the frames to the playhead (and logs them)
    for (std::int64_t k : e.pictures.images->frames) {
        e.pictures.framesDecoded += k >= 0 ? 1 : 0;
    }
    if (e.pictures.resultRenderer) {
        e.pictures.resultRenderer->releaseTextures();
    }
    if (e.pictures.sourceRenderer) {
        e.pictures.sourceRenderer->releaseTextures();
    }
}

/// Brings the video images to their frames at the playhead when the time changed: a frame that stays (a time
/// within the same frame, still footage's last frame) decodes nothing. The renderers upload a new frame's texture
/// at the next draw (their texture cache is keyed by the frame, ProjectImages::frames).
void refreshFrames(Editor& e)
{
    if (!e.pictures.clips || !e.pictures.images || e.pictures.framesTime == e.time) {
        return;
    }
    const std::vector<std::int64_t> before = e.pictures.images->frames;
    auto shown = showFramesAt(e.doc.project(), *e.pictures.images, e.time, *e.pictures.clips);
    e.pictures.framesTime = e.time;
    const std::vector<std::int64_t>& after = e.pictures.images->frames;
    for (std::size_t i = 0; i < after.size(); ++i) {
        if (i < before.size() && before[i] == after[i]) {
            continue;
        }
        ++e.pictures.framesDecoded;
    }
    if (!shown) {
        // Said once: the next time reads it again (a frame past a damaged one may well decode).
        if (e.pictures.frameError != shown.error().message) {
            e.pictures.frameError = shown.error().message;
            showError(e, "Cannot read the footage: " + shown.error().message);
        }
        return;
    }
    e.pictures.frameError.clear();
    if (testLogging(e)) {
        for (std::size_t i = 0; i < after.size(); ++i) {
            if (after[i] >= 0) {
                testLogChanged(e, "footage-frame-" + std::to_string(i),
                               "footage " + std::to_string(i) + " frame " + std::to_string(after[i]) + " decoded " +
                                   std::to_string(e.pictures.framesDecoded) + "\n");
            }
        }
    }
}

/// The grid and fold overlays for the current project (CPU: the same grid the renderer draws).
void computeOverlays(Editor& e)
{
    e.pictures.gridLines.clear();
    e.pictures.foldTriangles.clear();
    e.pictures.foldMarks.clear();
    // Folds are outlined only when the renderer counted some: the CPU grid costs a full field evaluation.
    if (!e.pictures.images || (!e.canvas.showGrid && !(e.canvas.showFolds && e.pictures.stats.folded > 0))) {
        return;
    }
    const Project& p = e.doc.project();
    if (p.defaults.mapping == Mapping::Inverse) {
        return;
    }
    for (const ImageLayer& layer : frameLayers(p, e.time)) {
        const Image& tex = e.pictures.images->images[static_cast<std::size_t>(layer.imageIndex)];
        const Placement placement =
            p.images[static_cast<std::size_t>(layer.imageIndex)].placement.value_or(Placement{});
        const TranslationField field(layer.pairs);
        if (e.canvas.showGrid) {
            // A coarser lattice for looking at: every line of a 4 px grid would be a grey fog.
            const double spacing = std::max(p.defaults.gridSpacing, 16.0);
            ForwardGrid grid;
            if (p.defaults.mapping == Mapping::Flow) {
                grid = makeGridLattice(tex.width, tex.height, e.pictures.images->canvas.width,
                                       e.pictures.images->canvas.height, placement,
                                       GridOptions{spacing, Border::Transparent}, 0);
                moveGridByFlow(grid, placement, layer.pairs);
            } else {
                grid = buildForwardGrid(tex.width, tex.height, e.pictures.images->canvas.width,
                                        e.pictures.images->canvas.height, placement, field,
                                        GridOptions{spacing, Border::Transparent});
            }
            const int stride = grid.cols + 1;
            for (int j = 0; j <= grid.rows; ++j) {
                for (int i = 0; i <= grid.cols; ++i) {
                    const Vec2 a = grid.moved[static_cast<std::size_t>(j * stride + i)];
                    if (i < grid.cols) {
                        e.pictures.gridLines.push_back(a);
                        e.pictures.gridLines.push_back(grid.moved[static_cast<std::size_t>(j * stride + i + 1)]);
                    }
                    if (j < grid.rows) {
                        e.pictures.gridLines.push_back(a);
                        e.pictures.gridLines.push_back(grid.moved[static_cast<std::size_t>((j + 1) * stride + i)]);
                    }
                }
            }
        }
        if (e.canvas.showFolds && e.pictures.stats.folded > 0) {
            // The renderer's own lattice (WarpCache, as GlRenderer builds it), so the outline matches the count.
            if (e.pictures.overlayCache.clipWide() != (p.duration > 0.0)) {
                e.pictures.overlayCache = WarpCache(GridKind::Adaptive, 0.25, p.duration > 0.0);
            }
            const ForwardGrid& grid = e.pictures.overlayCache.grid(p, *e.pictures.images, layer);
            for (std::size_t t = 0; t + 2 < grid.indices.size(); t += 3) {
                if (isFolded(grid, t) && e.pictures.foldTriangles.size() < 3 * 200000) {
                    e.pictures.foldTriangles.insert(e.pictures.foldTriangles.end(),
                                                    {grid.moved[grid.indices[t]], grid.moved[grid.indices[t + 1]],
                                                     grid.moved[grid.indices[t + 2]]});
                }
            }
        }
    }
    // Folded triangles are often slivers a pixel wide: a ring marks each 24 px cell that has some.
    constexpr double kCell = 24.0;
    std::set<std::pair<long, long>> cells;
    for (std::size_t i = 0; i + 2 < e.pictures.foldTriangles.size(); i += 3) {
        const Vec2 c =
            (e.pictures.foldTriangles[i] + e.pictures.foldTriangles[i + 1] + e.pictures.foldTriangles[i + 2]) / 3.0;
        if (!std::isfinite(c.x) || !std::isfinite(c.y)) {
            continue;
        }
        const std::pair<long, long> cell(std::lround(std::floor(c.x / kCell)), std::lround(std::floor(c.y / kCell)));
        if (cells.insert(cell).second) {
            e.pictures.foldMarks.push_back(
                (Vec2(static_cast<double>(cell.first), static_cast<double>(cell.second)) + 0.5) * kCell);
        }
    }
}

/// Triangles of the drag preview's uniform lattice (for the largest image): few enough for a software rasteriser,
/// bound by triangle setup, to redraw the result on every mouse move (bench/README.md, "Editor").
constexpr double kPreviewTriangles = 8192.0;

double previewSpacing(const ProjectImages& images)
{
    double area = 0.0;
    for (const Image& im : images.images) {
        area = std::max(area, static_cast<double>(im.width) * static_cast<double>(im.height));
    }
    return std::sqrt(2.0 * area / kPreviewTriangles);
}

} // namespace

void refreshPictures(Editor& e)
{
    refreshImages(e);
    refreshFrames(e);
    if (!e.pictures.images || !e.pictures.resultRenderer || !e.pictures.sourceRenderer) {
        return;
    }
    const Project& p = e.doc.project();
    // While a handle is dragged the result is drawn without multisampling (llvmpipe's triangle setup is the limit);
    // the release draws it again with MSAA. While dragging, the result is drawn on a uniform preview lattice of
    // about kPreviewTriangles triangles (GlOptions::previewSpacing) with its own field cache: a target drag is a
    // weighted sum over it, a source drag recomputes the dragged feature's columns only. The release draws the
    // project's own grid again (its adaptive lattice is rebuilt if the sources changed).
    const Project& shown = p;
    const bool preview = e.canvas.drag.has_value();
    if (!e.pictures.renderedProject || *e.pictures.renderedProject != shown || e.pictures.renderedPreview != preview ||
        e.pictures.renderedTime != e.time) {
        GlOptions options = e.pictures.resultRenderer->options();
        options.msaaSamples = preview ? 0 : kResultMsaa;
        options.mipmaps = !preview;
        options.previewSpacing = preview ? previewSpacing(*e.pictures.images) : 0.0;
        // An animated project is drawn on the clip-wide lattice its export uses, so that a frame and its folds are
        // those of the exported clip (a lattice refined for the first frame drawn, often the unwarped start, is
        // too coarse for the caricature at the end).
        options.clipGrid = p.duration > 0.0;
        // Drawn at the size it is shown (the canvas texture is shown at e.canvas.view.zoom), in steps of 1/8 so that a
        // zoom during a drag does not reallocate the framebuffers every frame.
        options.previewScale = std::min(1.0, std::ceil(e.canvas.view.zoom * 8.0) / 8.0);
        e.pictures.resultRenderer->setOptions(options);
        e.pictures.renderedPreview = preview;
        const auto start = Clock::now();
        FrameStats stats;
        auto ok = e.pictures.resultRenderer->draw(shown, *e.pictures.images, e.time, &stats);
        e.pictures.renderedProject = shown;
        e.pictures.renderedTime = e.time;
        if (!ok) {
            showError(e, "Cannot draw the result: " + ok.error().message);
        } else {
            e.pictures.stats = stats;
            e.pictures.mirrored = flowDroppedFeatures(shown, e.time);
            e.pictures.timings = e.pictures.resultRenderer->lastTimings();
        }
        computeOverlays(e);
        e.pictures.warpMs = msSince(start);
        ++e.pictures.resultDraws;
    }
    e.canvas.sourceImage = std::clamp(e.canvas.sourceImage, 0, static_cast<int>(p.images.size()) - 1);
    // The source pane: the chosen image alone, unwarped, placed on the canvas.
    Project src;
    src.canvas = e.pictures.images->canvas;
    src.images = p.images;
    src.baseDir = p.baseDir;
    src.defaults.gridSpacing = 64.0; // the identity warp is exact at any spacing
    src.defaults.border = p.defaults.border;
    src.blend = {BlendKey{0.0, {{p.images[static_cast<std::size_t>(e.canvas.sourceImage)].id, 1.0}}, Interp::Linear}};
    // src has no sources that move and no keys: the one thing that changes it over time is a video image's frame.
    if (!e.pictures.renderedSourceProject || *e.pictures.renderedSourceProject != src ||
        e.pictures.renderedSourceFrames != e.pictures.images->frames) {
        auto ok = e.pictures.sourceRenderer->draw(src, *e.pictures.images, 0.0, nullptr);
        e.pictures.renderedSourceProject = src;
        e.pictures.renderedSourceFrames = e.pictures.images->frames;
        if (!ok) {
            showError(e, "Cannot draw the source image: " + ok.error().message);
        }
    }
}

Expected<void> writeCapture(Editor& e, const std::filesystem::path& path)
{
    if (!e.pictures.images || !e.pictures.resultRenderer) {
        return fail("no picture to capture");
    }
    const GlOptions shown = e.pictures.resultRenderer->options();
    e.pictures.resultRenderer->setOptions(GlOptions{false, 0});
    auto picture = e.pictures.resultRenderer->render(e.doc.project(), *e.pictures.images, e.time, nullptr);
    e.pictures.resultRenderer->setOptions(shown);
    e.pictures.renderedProject.reset(); // the canvas texture now holds the capture; draw the shown picture again
    if (!picture) {
        return fail(picture.error().message);
    }
    return writeImage(path, *picture);
}

void copyFrameToClipboard(Editor& e)
{
    if (!e.pictures.images || !e.pictures.resultRenderer) {
        showError(e, "Copy frame: no picture yet (open a project or an image)");
        return;
    }
    // The frame as `simplicia render` draws a still, at the canvas size: with the renderer its `--backend auto` takes,
    // the CPU twin where the editor's GL is a software one, else GL with the renderer's defaults (mipmaps, 4x MSAA).
    Expected<Image> picture = Image();
    if (isSoftwareOpenGl(e.pictures.resultRenderer->description())) {
        picture = renderFrameCpu(e.doc.project(), *e.pictures.images, e.time);
    } else {
        const GlOptions shown = e.pictures.resultRenderer->options();
        e.pictures.resultRenderer->setOptions(GlOptions{});
        picture = e.pictures.resultRenderer->render(e.doc.project(), *e.pictures.images, e.time, nullptr);
        e.pictures.resultRenderer->setOptions(shown);
        e.pictures.renderedProject.reset();
    }
    if (!picture) {
        showError(e, "Copy frame: " + picture.error().message);
        return;
    }
    std::error_code ec;
    const std::filesystem::path file =
        std::filesystem::temp_directory_path(ec) / ("simplicia-clipboard-" + std::to_string(getpid()) + ".png");
    auto written = writeImage(file, *picture);
    std::vector<unsigned char> png;
    if (written) {
        std::ifstream in(file, std::ios::binary);
        png.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    std::filesystem::remove(file, ec);
    if (!written || png.empty()) {
        showError(e, "Copy frame: cannot encode the PNG" + (written ? std::string() : ": " + written.error().message));
        return;
    }
    if (!e.clipboard) {
        e.clipboard = std::make_shared<ImageClipboard>();
    }
    const std::size_t bytes = png.size();
    if (auto ok = e.clipboard->offerPng(std::move(png)); !ok) {
        showError(e, "Copy frame: " + ok.error().message);
        return;
    }
    char buf[160];
    std::snprintf(buf, sizeof buf, "Copied the frame at %.3f s to the clipboard (%dx%d PNG, %.0f kB)", e.time,
                  picture->width, picture->height, static_cast<double>(bytes) / 1e3);
    e.status = buf;
    testLog(e, "clipboard frame %.6f %dx%d %zu bytes\n", e.time, picture->width, picture->height, bytes);
}

} // namespace simplicia::ui
