// The editor's main loop, its actions (open, save, undo, ...), the menu bar, shortcuts and the prompts.
#include "ui/editor.h"

#include "core/flow.h"
#include "core/forward_grid.h"
#include "core/image_io.h"
#include "core/project_io.h"
#include "render/window_context.h"
#include "ui/clipboard_x11.h"
#include "ui/editor_state.h"
#include "ui/imgui_util.h"
#include "ui/input_queue.h"
#include "ui/recovery.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <imgui_internal.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <iterator>
#include <memory>
#include <set>
#include <string_view>
#include <thread>

#include <unistd.h>

namespace simplicia::ui {

namespace {

using Clock = std::chrono::steady_clock;

constexpr int kResultMsaa = 4; // samples of the shown result when no handle is dragged


double msSince(Clock::time_point start)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

bool endsWith(std::string_view s, std::string_view suffix)
{
    return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

std::string lower(std::string s)
{
    for (char& c : s) {
        if (c >= 'A' && c <= 'Z') {
            c = static_cast<char>(c - 'A' + 'a');
        }
    }
    return s;
}

/// "PATH: message", unless the message names the path already.
std::string withPath(const std::filesystem::path& path, const std::string& message)
{
    return message.find(path.string()) != std::string::npos ? message : path.string() + ": " + message;
}

bool isProjectFile(const std::filesystem::path& p)
{
    return endsWith(lower(p.filename().string()), ".json");
}

void resetEditing(Editor& e)
{
    e.history.clear();
    e.selection.clear();
    e.pending.clear();
    e.placingSourceFor.clear();
    e.hover.reset();
    e.drag.reset();
    e.renderedProject.reset();
    e.renderedSourceProject.reset();
    e.sourceImage = 0;
    e.fitPending = true;
    e.fitWholeCanvas = false;
    e.time = 0.0;
    e.playing = false;
    e.selectedKey.reset();
    e.keyDragId = 0;
    e.renderedTime = -1.0;
    e.hiddenGroups.clear();
    e.lockedGroups.clear();
}

/// A new project of the given images (ids named after their files), relative to the first image's folder.
Project projectFromImages(const std::vector<std::filesystem::path>& paths)
{
    Project p;
    std::error_code ec;
    const std::filesystem::path first = std::filesystem::absolute(paths.front(), ec);
    p.baseDir = first.parent_path();
    for (const std::filesystem::path& path : paths) {
        ProjectImage img;
        AddImage add(ProjectImage{imageIdForFile(path), "-", std::nullopt, {}});
        img.id = add.resolvedId(p);
        const std::filesystem::path abs = std::filesystem::absolute(path, ec);
        const std::filesystem::path rel = abs.lexically_relative(p.baseDir);
        img.path = (rel.empty() || rel.string().starts_with("..")) ? abs.string() : rel.string();
        p.images.push_back(std::move(img));
    }
    return p;
}

/// Decodes the project's images when the list (or the folder it is relative to) changed.
void refreshImages(Editor& e)
{
    const Project& p = e.doc.project();
    if (e.images && p.images == e.loadedImageList && p.baseDir == e.loadedBaseDir) {
        return;
    }
    if (!e.images && p.images == e.loadedImageList && p.baseDir == e.loadedBaseDir && !e.loadedImageList.empty()) {
        return; // failed before; do not retry every frame
    }
    e.loadedImageList = p.images;
    e.loadedBaseDir = p.baseDir;
    e.images.reset();
    e.renderedProject.reset();
    e.renderedSourceProject.reset();
    if (p.images.empty()) {
        return;
    }
    auto loaded = loadProjectImages(p);
    if (!loaded) {
        showError(e, "Cannot load the images: " + loaded.error().message);
        return;
    }
    e.images = std::move(*loaded);
    if (e.resultRenderer) {
        e.resultRenderer->releaseTextures();
    }
    if (e.sourceRenderer) {
        e.sourceRenderer->releaseTextures();
    }
}

/// The grid and fold overlays for the current project (CPU: the same grid the renderer draws).
void computeOverlays(Editor& e)
{
    e.gridLines.clear();
    e.foldTriangles.clear();
    e.foldMarks.clear();
    // Folds are outlined only when the renderer counted some: the CPU grid costs a full field evaluation.
    if (!e.images || (!e.showGrid && !(e.showFolds && e.stats.folded > 0))) {
        return;
    }
    const Project& p = e.doc.project();
    if (p.defaults.mapping == Mapping::Inverse) {
        return;
    }
    for (const ImageLayer& layer : frameLayers(p, e.time)) {
        const Image& tex = e.images->images[static_cast<std::size_t>(layer.imageIndex)];
        const Placement placement = p.images[static_cast<std::size_t>(layer.imageIndex)].placement.value_or(Placement{});
        const TranslationField field(layer.pairs);
        if (e.showGrid) {
            // A coarser lattice for looking at: every line of a 4 px grid would be a grey fog.
            const double spacing = std::max(p.defaults.gridSpacing, 16.0);
            ForwardGrid grid;
            if (p.defaults.mapping == Mapping::Flow) {
                grid = makeGridLattice(tex.width, tex.height, e.images->canvas.width, e.images->canvas.height, placement,
                                       GridOptions{spacing, Border::Transparent}, 0);
                moveGridByFlow(grid, placement, layer.pairs);
            } else {
                grid = buildForwardGrid(tex.width, tex.height, e.images->canvas.width, e.images->canvas.height,
                                        placement, field, GridOptions{spacing, Border::Transparent});
            }
            const int stride = grid.cols + 1;
            for (int j = 0; j <= grid.rows; ++j) {
                for (int i = 0; i <= grid.cols; ++i) {
                    const Vec2 a = grid.moved[static_cast<std::size_t>(j * stride + i)];
                    if (i < grid.cols) {
                        e.gridLines.push_back(a);
                        e.gridLines.push_back(grid.moved[static_cast<std::size_t>(j * stride + i + 1)]);
                    }
                    if (j < grid.rows) {
                        e.gridLines.push_back(a);
                        e.gridLines.push_back(grid.moved[static_cast<std::size_t>((j + 1) * stride + i)]);
                    }
                }
            }
        }
        if (e.showFolds && e.stats.folded > 0) {
            // The renderer's own lattice (WarpCache, as GlRenderer builds it), so the outline matches the count.
            if (e.overlayCache.clipWide() != (p.duration > 0.0)) {
                e.overlayCache = WarpCache(GridKind::Adaptive, 0.25, p.duration > 0.0);
            }
            const ForwardGrid& grid = e.overlayCache.grid(p, *e.images, layer);
            for (std::size_t t = 0; t + 2 < grid.indices.size(); t += 3) {
                if (isFolded(grid, t) && e.foldTriangles.size() < 3 * 200000) {
                    e.foldTriangles.insert(e.foldTriangles.end(), {grid.moved[grid.indices[t]],
                                                                   grid.moved[grid.indices[t + 1]],
                                                                   grid.moved[grid.indices[t + 2]]});
                }
            }
        }
    }
    // Folded triangles are often slivers a pixel wide: a ring marks each 24 px cell that has some.
    constexpr double kCell = 24.0;
    std::set<std::pair<long, long>> cells;
    for (std::size_t i = 0; i + 2 < e.foldTriangles.size(); i += 3) {
        const Vec2 c = (e.foldTriangles[i] + e.foldTriangles[i + 1] + e.foldTriangles[i + 2]) / 3.0;
        if (!std::isfinite(c.x) || !std::isfinite(c.y)) {
            continue;
        }
        const std::pair<long, long> cell(std::lround(std::floor(c.x / kCell)), std::lround(std::floor(c.y / kCell)));
        if (cells.insert(cell).second) {
            e.foldMarks.push_back((Vec2(static_cast<double>(cell.first), static_cast<double>(cell.second)) + 0.5) *
                                  kCell);
        }
    }
}

/// Triangles of the drag preview's uniform lattice (for the largest image): with the preview drawn at the shown
/// zoom, a 1024^2 image with 50 features draws in about 5.4 ms on llvmpipe on two cores (bench/editor_drag.sh).
constexpr double kPreviewTriangles = 8192.0;

double previewSpacing(const ProjectImages& images)
{
    double area = 0.0;
    for (const Image& im : images.images) {
        area = std::max(area, static_cast<double>(im.width) * static_cast<double>(im.height));
    }
    return std::sqrt(2.0 * area / kPreviewTriangles);
}

/// Draws the result (and the source picture) again when the project changed since the last draw.
void refreshPictures(Editor& e)
{
    refreshImages(e);
    if (!e.images || !e.resultRenderer || !e.sourceRenderer) {
        return;
    }
    const Project& p = e.doc.project();
    // While a handle is dragged the result is drawn without multisampling (llvmpipe's triangle setup is the limit);
    // the release draws it again with MSAA. While dragging, the result is drawn on a uniform preview lattice of
    // about kPreviewTriangles triangles (GlOptions::previewSpacing) with its own field cache: a target drag is a
    // weighted sum over it, a source drag recomputes the dragged feature's columns only. The release draws the
    // project's own grid again (its adaptive lattice is rebuilt if the sources changed).
    const Project& shown = p;
    const bool preview = e.drag.has_value();
    if (!e.renderedProject || *e.renderedProject != shown || e.renderedPreview != preview || e.renderedTime != e.time) {
        GlOptions options = e.resultRenderer->options();
        options.msaaSamples = preview ? 0 : kResultMsaa;
        options.mipmaps = !preview;
        options.previewSpacing = preview ? previewSpacing(*e.images) : 0.0;
        // An animated project is drawn on the clip-wide lattice its export uses, so that a frame and its folds are
        // those of the exported clip (a lattice refined for the first frame drawn, often the unwarped start, is
        // too coarse for the caricature at the end).
        options.clipGrid = p.duration > 0.0;
        // Drawn at the size it is shown (the canvas texture is shown at e.view.zoom), in steps of 1/8 so that a
        // zoom during a drag does not reallocate the framebuffers every frame.
        options.previewScale = std::min(1.0, std::ceil(e.view.zoom * 8.0) / 8.0);
        e.resultRenderer->setOptions(options);
        e.renderedPreview = preview;
        const auto start = Clock::now();
        FrameStats stats;
        auto ok = e.resultRenderer->draw(shown, *e.images, e.time, &stats);
        e.renderedProject = shown;
        e.renderedTime = e.time;
        if (!ok) {
            showError(e, "Cannot draw the result: " + ok.error().message);
        } else {
            e.stats = stats;
            e.mirrored = flowDroppedFeatures(shown, e.time);
            e.timings = e.resultRenderer->lastTimings();
        }
        computeOverlays(e);
        e.warpMs = msSince(start);
        ++e.resultDraws;
    }
    e.sourceImage = std::clamp(e.sourceImage, 0, static_cast<int>(p.images.size()) - 1);
    // The source pane: the chosen image alone, unwarped, placed on the canvas.
    Project src;
    src.canvas = e.images->canvas;
    src.images = p.images;
    src.baseDir = p.baseDir;
    src.defaults.gridSpacing = 64.0; // the identity warp is exact at any spacing
    src.defaults.border = p.defaults.border;
    src.blend = {BlendKey{0.0, {{p.images[static_cast<std::size_t>(e.sourceImage)].id, 1.0}}, Interp::Linear}};
    if (!e.renderedSourceProject || *e.renderedSourceProject != src) {
        auto ok = e.sourceRenderer->draw(src, *e.images, 0.0, nullptr);
        e.renderedSourceProject = src;
        if (!ok) {
            showError(e, "Cannot draw the source image: " + ok.error().message);
        }
    }
}

/// The result at 1:1 without overlays, as `simplicia render` draws it (no MSAA, no mipmaps).
Expected<void> writeCapture(Editor& e, const std::filesystem::path& path)
{
    if (!e.images || !e.resultRenderer) {
        return fail("no picture to capture");
    }
    const GlOptions shown = e.resultRenderer->options();
    e.resultRenderer->setOptions(GlOptions{false, 0});
    auto picture = e.resultRenderer->render(e.doc.project(), *e.images, e.time, nullptr);
    e.resultRenderer->setOptions(shown);
    e.renderedProject.reset(); // the canvas texture now holds the capture; draw the shown picture again
    if (!picture) {
        return fail(picture.error().message);
    }
    return writeImage(path, *picture);
}

} // namespace

void copyFrameToClipboard(Editor& e)
{
    if (!e.images || !e.resultRenderer) {
        showError(e, "Copy frame: no picture yet (open a project or an image)");
        return;
    }
    // The frame as `simplicia render` draws a still (the renderer's defaults: mipmaps, 4x MSAA), at the canvas size.
    const GlOptions shown = e.resultRenderer->options();
    e.resultRenderer->setOptions(GlOptions{});
    auto picture = e.resultRenderer->render(e.doc.project(), *e.images, e.time, nullptr);
    e.resultRenderer->setOptions(shown);
    e.renderedProject.reset();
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
    if (e.options.testLog) {
        std::printf("clipboard frame %.6f %dx%d %zu bytes\n", e.time, picture->width, picture->height, bytes);
        std::fflush(stdout);
    }
}

namespace {

/// Writes the recovery file when there are unsaved changes it does not hold and the interval has passed.
void autosave(Editor& e)
{
    const double now = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
    if (e.lastAutosave < 0.0) {
        e.lastAutosave = now;
    }
    if (!e.doc.dirty() || e.drag || e.keyDragId != 0 || e.recoveryOffer ||
        (e.autosaved && *e.autosaved == e.doc.project()) || now - e.lastAutosave < autosaveInterval()) {
        return;
    }
    e.lastAutosave = now;
    const std::filesystem::path file = recoveryPath(e.doc.path());
    if (auto ok = writeRecovery(e.doc.project(), file); !ok) {
        e.status = "autosave failed: " + ok.error().message;
        return;
    }
    e.autosaved = e.doc.project();
    if (e.options.testLog) {
        std::printf("autosaved %s\n", file.string().c_str());
        std::fflush(stdout);
    }
}

/// --test-log: the undo steps, the folds of the shown frame, the selection and whether handles are shown, each
/// printed when it changes.
void logState(Editor& e)
{
    if (!e.options.testLog) {
        return;
    }
    std::string selection;
    for (const std::string& id : e.selection) {
        selection += (selection.empty() ? "" : ",") + id;
    }
    char line[1024];
    std::snprintf(line, sizeof line, "history undo %zu redo %zu\nfolds %lld\nselection %s\nhandles %s\n",
                  e.history.undoCount(), e.history.redoCount(), static_cast<long long>(e.stats.folded),
                  selection.empty() ? "-" : selection.c_str(), e.showHandles ? "on" : "off");
    // Line by line, so that a test sees only what changed.
    std::size_t start = 0;
    for (std::size_t i = 0; i < 4; ++i) {
        const std::string text(line);
        const std::size_t end = text.find('\n', start);
        const std::string one = text.substr(start, end - start + 1);
        std::string& last = e.widgetLog["state" + std::to_string(i)];
        if (last != one) {
            last = one;
            std::fputs(one.c_str(), stdout);
        }
        start = end + 1;
    }
    std::fflush(stdout);
}

void logViews(Editor& e, Vec2 sourceMin, Vec2 resultMin)
{
    if (!e.options.testLog) {
        return;
    }
    char line[512];
    std::snprintf(line, sizeof line, "view source %.3f %.3f %.6f %.6f %.9f\nview result %.3f %.3f %.6f %.6f %.9f\n",
                  sourceMin.x, sourceMin.y, e.view.offset.x, e.view.offset.y, e.view.zoom, resultMin.x, resultMin.y,
                  e.view.offset.x, e.view.offset.y, e.view.zoom);
    if (e.lastViewLog != line) {
        e.lastViewLog = line;
        std::fputs(line, stdout);
        std::fflush(stdout);
    }
}

void handleShortcut(Editor& e, const KeyPress& press)
{
    const bool ctrl = (press.mods & GLFW_MOD_CONTROL) != 0;
    const bool shift = (press.mods & GLFW_MOD_SHIFT) != 0;
    const int key = press.key;
    if (ctrl) {
        if (key == GLFW_KEY_Z) {
            shift ? redo(e) : undo(e);
        } else if (key == GLFW_KEY_Y) {
            redo(e);
        } else if (key == GLFW_KEY_S) {
            shift ? saveAs(e) : save(e);
        } else if (key == GLFW_KEY_O || key == GLFW_KEY_N) {
            openBrowser(e, BrowserMode::Open);
        } else if (key == GLFW_KEY_E) {
            openExport(e, shift);
        } else if (key == GLFW_KEY_D) {
            duplicateSelection(e);
        } else if (key == GLFW_KEY_M) {
            mirrorSelection(e);
        } else if (key == GLFW_KEY_Q) {
            requestQuit(e);
        } else if (key == GLFW_KEY_C && shift) {
            copyFrameToClipboard(e);
        } else if (key == GLFW_KEY_C) {
            if (!copySelectedKey(e)) {
                e.status = "Nothing to copy: click a key diamond on the timeline first";
            }
        } else if (key == GLFW_KEY_V) {
            pasteKey(e);
        } else if (key == GLFW_KEY_L) {
            startFaceDetection(e);
        } else if (key == GLFW_KEY_RIGHT_BRACKET) {
            stepExaggeration(e, 1.0);
        } else if (key == GLFW_KEY_LEFT_BRACKET) {
            stepExaggeration(e, -1.0);
        }
        return;
    }
    switch (key) {
    case GLFW_KEY_DELETE:
    case GLFW_KEY_BACKSPACE:
        if (!deleteSelectedKey(e)) {
            deleteSelection(e);
        }
        break;
    case GLFW_KEY_ENTER:
        if (!e.exportOpen) { // the export dialog takes Enter
            togglePlay(e);
        }
        break;
    case GLFW_KEY_LEFT: seekFrame(e, currentFrame(e) - 1); break;
    case GLFW_KEY_RIGHT: seekFrame(e, currentFrame(e) + 1); break;
    case GLFW_KEY_HOME: seekFrame(e, 0); break;
    case GLFW_KEY_END: seekFrame(e, e.doc.project().frameCount() - 1); break;
    case GLFW_KEY_K: keySelection(e); break;
    case GLFW_KEY_O: e.onionSkin = !e.onionSkin; break;
    case GLFW_KEY_C: e.showCurves = !e.showCurves; break;
    case GLFW_KEY_ESCAPE:
        e.pending.clear();
        e.placingSourceFor.clear();
        break;
    case GLFW_KEY_V: e.tool = Tool::Select; e.pending.clear(); break;
    case GLFW_KEY_P: e.tool = Tool::Point; e.pending.clear(); break;
    case GLFW_KEY_L: e.tool = Tool::Line; e.pending.clear(); break;
    case GLFW_KEY_T: e.tool = Tool::Triangle; e.pending.clear(); break;
    case GLFW_KEY_F: shift ? fitCanvas(e) : fitFace(e); break;
    case GLFW_KEY_H:
        e.showHandles = !e.showHandles;
        e.status = e.showHandles ? "handles shown (H hides them)" : "handles hidden (H shows them)";
        break;
    case GLFW_KEY_1: actualSize(e); break;
    case GLFW_KEY_TAB:
        e.viewMode = e.viewMode == ViewMode::SideBySide ? ViewMode::Source
                     : e.viewMode == ViewMode::Source    ? ViewMode::Result
                                                         : ViewMode::SideBySide;
        break;
    case GLFW_KEY_G:
        e.showGrid = !e.showGrid;
        e.renderedProject.reset();
        break;
    default: break;
    }
}

void handleShortcuts(Editor& e)
{
    const std::vector<KeyPress> presses = takeKeyPresses();
    const ImGuiIO& io = ImGui::GetIO();
    if (io.WantTextInput || ImGui::GetTopMostPopupModal() != nullptr) {
        return; // a text field or a modal dialog has the keyboard
    }
    for (const KeyPress& press : presses) {
        // An open menu (or combo, or context menu) closes on a key: Esc only closes it, a shortcut then acts.
        if (ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId)) {
            ImGui::ClosePopupToLevel(0, true);
            if (e.options.testLog) {
                std::printf("closed menus\n");
                std::fflush(stdout);
            }
            if (press.key == GLFW_KEY_ESCAPE) {
                continue;
            }
        }
        handleShortcut(e, press);
    }
}

void drawMenuBar(Editor& e, bool& showShortcuts)
{
    if (!ImGui::BeginMainMenuBar()) {
        return;
    }
    const bool fileMenu = ImGui::BeginMenu("File");
    logWidget(e, "menu-file");
    if (fileMenu) {
        if (ImGui::MenuItem("Open...", "Ctrl+O")) {
            openBrowser(e, BrowserMode::Open);
        }
        if (ImGui::BeginMenu("Open recent", !e.settings.recentFiles.empty())) {
            for (const std::string& r : e.settings.recentFiles) {
                if (ImGui::MenuItem(r.c_str())) {
                    const std::filesystem::path path = r; // opening edits the list
                    requestOpen(e, {path});
                    break;
                }
            }
            ImGui::EndMenu();
        }
        if (ImGui::MenuItem("Add image...", nullptr, false, !e.doc.project().images.empty())) {
            openBrowser(e, BrowserMode::AddImage);
        }
        logWidget(e, "menu-add-image");
        ImGui::Separator();
        if (ImGui::MenuItem("Save", "Ctrl+S")) {
            save(e);
        }
        if (ImGui::MenuItem("Export video...", "Ctrl+E", false, !e.doc.project().images.empty())) {
            openExport(e, false);
        }
        if (ImGui::MenuItem("Export frame...", "Ctrl+Shift+E", false, !e.doc.project().images.empty())) {
            openExport(e, true);
        }
        if (ImGui::MenuItem("Save as...", "Ctrl+Shift+S")) {
            saveAs(e);
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Quit", "Ctrl+Q")) {
            requestQuit(e);
        }
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Edit")) {
        const std::string undoLabel = "Undo " + e.history.undoName();
        const std::string redoLabel = "Redo " + e.history.redoName();
        if (ImGui::MenuItem(undoLabel.c_str(), "Ctrl+Z", false, e.history.canUndo())) {
            undo(e);
        }
        if (ImGui::MenuItem(redoLabel.c_str(), "Ctrl+Shift+Z / Ctrl+Y", false, e.history.canRedo())) {
            redo(e);
        }
        ImGui::Separator();
        const bool any = !e.selection.empty();
        if (ImGui::MenuItem("Delete", "Del", false, any)) {
            deleteSelection(e);
        }
        if (ImGui::MenuItem("Duplicate", "Ctrl+D", false, any)) {
            duplicateSelection(e);
        }
        if (ImGui::MenuItem("Mirror copy across the axis", "Ctrl+M", false, any)) {
            mirrorSelection(e);
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Copy key", "Ctrl+C", false, e.selectedKey.has_value())) {
            copySelectedKey(e);
        }
        if (ImGui::MenuItem("Paste key at the playhead", "Ctrl+V", false, e.keyClip.has_value())) {
            pasteKey(e);
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Copy frame to the clipboard", "Ctrl+Shift+C", false, e.images.has_value())) {
            copyFrameToClipboard(e);
        }
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
        if (ImGui::MenuItem("Side by side", "Tab", e.viewMode == ViewMode::SideBySide)) {
            e.viewMode = ViewMode::SideBySide;
        }
        if (ImGui::MenuItem("Source only", nullptr, e.viewMode == ViewMode::Source)) {
            e.viewMode = ViewMode::Source;
        }
        if (ImGui::MenuItem("Result only", nullptr, e.viewMode == ViewMode::Result)) {
            e.viewMode = ViewMode::Result;
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Fit (the face when there is one)", "F")) {
            fitFace(e);
        }
        if (ImGui::MenuItem("Fit the whole canvas", "Shift+F")) {
            fitCanvas(e);
        }
        if (ImGui::MenuItem("1:1", "1")) {
            actualSize(e);
        }
        ImGui::Separator();
        ImGui::MenuItem("Handles", "H", &e.showHandles);
        if (ImGui::MenuItem("Grid", "G", &e.showGrid) || ImGui::MenuItem("Folded triangles", nullptr, &e.showFolds)) {
            e.renderedProject.reset();
        }
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Face")) {
        const bool haveImages = !e.doc.project().images.empty();
        if (ImGui::MenuItem("Detect face", "Ctrl+L", false, haveImages && !faceDetectionRunning(e))) {
            startFaceDetection(e);
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Exaggerate more", "Ctrl+]", false, haveImages)) {
            stepExaggeration(e, 1.0);
        }
        if (ImGui::MenuItem("Exaggerate less", "Ctrl+[", false, haveImages)) {
            stepExaggeration(e, -1.0);
        }
        if (ImGui::MenuItem("Reset to the face", nullptr, false, haveImages)) {
            resetExaggeration(e);
        }
        if (ImGui::MenuItem("Exaggeration sliders", nullptr, e.faceSectionOpen)) {
            e.faceSectionOpen = !e.faceSectionOpen;
        }
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Help")) {
        if (ImGui::MenuItem("Shortcuts")) {
            showShortcuts = true;
        }
        ImGui::EndMenu();
    }
    ImGui::EndMainMenuBar();
}

void drawShortcutsWindow(bool& open)
{
    if (!open) {
        return;
    }
    ImGui::SetNextWindowSize(ImVec2(420.0f, 0.0f), ImGuiCond_FirstUseEver);
    if (ImGui::Begin("Shortcuts", &open)) {
        static constexpr const char* kRows[][2] = {
            {"Ctrl+O", "open a project or image(s)"}, {"Ctrl+S / Ctrl+Shift+S", "save / save as"},
            {"Ctrl+Z", "undo"},                       {"Ctrl+Shift+Z, Ctrl+Y", "redo"},
            {"V P L T", "select, point, line, triangle tool"},
            {"click (P/L/T)", "place a vertex on the source image"},
            {"drag a handle", "move a source (circle) or target (square) vertex"},
            {"Del", "delete the selection"},          {"Ctrl+D", "duplicate the selection"},
            {"Ctrl+M", "mirror copy across the axis"}, {"wheel", "zoom about the cursor"},
            {"middle drag, Space+drag", "pan"},       {"F / 1", "fit / 1:1"},
            {"Tab", "side by side, source, result"},  {"G", "grid overlay"},
            {"Esc", "cancel the feature being placed"}, {"Ctrl+Q", "quit"},
            {"Enter", "play / pause"},                {"Left / Right", "previous / next frame"},
            {"Home / End", "first / last frame"},     {"K", "key the selection at the playhead"},
            {"Del (key selected)", "delete the key"}, {"double-click a track", "add a key there"},
            {"drag a key", "move it in time"},        {"right-click a key", "interpolation, motion, spin"},
            {"Ctrl+E / Ctrl+Shift+E", "export the clip / the current frame"},
            {"O", "onion skin (previous / next keys)"},
            {"C", "timeline: curves (warp and dissolve) / key tracks"},
            {"Ctrl+C / Ctrl+V", "copy the selected key / paste it at the playhead"},
            {"Ctrl+Shift+C", "copy the current frame to the clipboard (PNG)"},
            {"Ctrl+L", "detect the face (adds face features)"},
            {"Ctrl+] / Ctrl+[", "exaggerate the face more / less (by 0.5)"},
        };
        if (ImGui::BeginTable("keys", 2)) {
            for (const auto& row : kRows) {
                ImGui::TableNextRow();
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(row[0]);
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(row[1]);
            }
            ImGui::EndTable();
        }
    }
    ImGui::End();
}

/// A key press answering the popup being drawn; not on the frame the popup appears, whose keys were meant for
/// what opened it (an Enter in a dialog's name field must not dismiss the error it raised).
bool promptKey(int key)
{
    return !ImGui::IsWindowAppearing() && ImGui::IsKeyPressed(key, false);
}

void drawPrompts(Editor& e)
{
    if (e.recoveryPromptPending) {
        ImGui::OpenPopup("Recover unsaved changes");
        e.recoveryPromptPending = false;
    }
    if (ImGui::BeginPopupModal("Recover unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        if (e.doc.path().empty()) {
            const std::size_t features = e.recoveryOffer ? e.recoveryOffer->features.size() : 0;
            const std::size_t images = e.recoveryOffer ? e.recoveryOffer->images.size() : 0;
            ImGui::Text("A project that was never saved (%zu image%s, %zu feature%s) was autosaved to\n%s\n"
                        "by a session that did not end.",
                        images, images == 1 ? "" : "s", features, features == 1 ? "" : "s",
                        recoveryPath({}).string().c_str());
            ImGui::Text("Recover it? It opens unsaved (Save as to keep it); undo starts there.");
        } else {
            ImGui::Text("%s has unsaved changes from a session that did not end (autosaved to\n%s).",
                        e.doc.path().filename().string().c_str(), recoveryPath(e.doc.path()).string().c_str());
            ImGui::Text("Recover them? The project opens with them, unsaved; undo starts there.");
        }
        const bool recover = ImGui::Button("Recover (Enter)", ImVec2(150.0f, 0.0f)) || promptKey(GLFW_KEY_ENTER) ||
                             promptKey(GLFW_KEY_R);
        ImGui::SameLine();
        const bool discard = ImGui::Button("Discard (Esc)", ImVec2(150.0f, 0.0f)) || promptKey(GLFW_KEY_ESCAPE);
        if (recover && e.recoveryOffer) {
            if (e.doc.path().empty()) {
                // Whatever this start opened (nothing, or images) gives way to the recovered project.
                e.doc = Document(Project{}, {});
                resetEditing(e);
                e.loadedImageList.clear();
                e.images.reset();
            }
            e.doc.setProject(std::move(*e.recoveryOffer)); // saved state stays the file's: the document is dirty
            e.history.clear();
            e.renderedProject.reset();
            e.status = "recovered unsaved changes";
            if (e.options.testLog) {
                std::printf("recovered features %zu images %zu%s\n", e.doc.project().features.size(),
                            e.doc.project().images.size(), e.doc.dirty() ? " dirty" : "");
                std::fflush(stdout);
            }
        } else if (discard) {
            removeRecovery(recoveryPath(e.doc.path()));
        }
        if (recover || discard) {
            e.recoveryOffer.reset();
            ImGui::CloseCurrentPopup();
        }
        ImGui::EndPopup();
    }
    if (e.errorPopupPending) {
        ImGui::OpenPopup("Error");
        e.errorPopupPending = false;
    }
    if (ImGui::BeginPopupModal("Error", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        if (e.options.testLog && e.loggedError != e.error) {
            e.loggedError = e.error;
            std::string oneLine = e.error;
            std::replace(oneLine.begin(), oneLine.end(), '\n', ' ');
            std::printf("error shown %s\n", oneLine.c_str());
            std::fflush(stdout);
        }
        ImGui::PushTextWrapPos(ImGui::GetFontSize() * 40.0f);
        ImGui::TextUnformatted(e.error.c_str());
        ImGui::PopTextWrapPos();
        if (ImGui::Button("OK (Enter)", ImVec2(120.0f, 0.0f)) || promptKey(GLFW_KEY_ENTER) ||
            promptKey(GLFW_KEY_ESCAPE)) {
            e.error.clear();
            ImGui::CloseCurrentPopup();
            if (e.options.testLog) {
                e.loggedError.clear();
                std::printf("error dismissed\n");
                std::fflush(stdout);
            }
        }
        ImGui::EndPopup();
    }
    if (e.closePrompt) {
        ImGui::OpenPopup("Unsaved changes");
        e.closePrompt = false;
    }
    if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        const std::string name = e.doc.path().empty() ? "the new project" : e.doc.path().filename().string();
        const bool opening = e.afterPrompt == AfterPrompt::Open && !e.pendingOpen.empty();
        if (opening) {
            ImGui::Text("Save the changes to %s before opening %s?", name.c_str(),
                        e.pendingOpen.front().filename().string().c_str());
        } else {
            ImGui::Text("Save the changes to %s before closing?", name.c_str());
        }
        if (e.options.testLog && ImGui::IsWindowAppearing()) {
            std::printf("prompt unsaved %s\n", opening ? "open" : "quit");
            std::fflush(stdout);
        }
        const auto goOn = [&] { // what the prompt was asked for
            const AfterPrompt after = std::exchange(e.afterPrompt, AfterPrompt::None);
            if (after == AfterPrompt::Open) {
                openFiles(e, std::exchange(e.pendingOpen, {}));
            } else {
                e.quit = true;
            }
        };
        if (ImGui::Button("Save (Enter)", ImVec2(130.0f, 0.0f)) || promptKey(GLFW_KEY_ENTER) ||
            promptKey(GLFW_KEY_S)) {
            ImGui::CloseCurrentPopup();
            if (e.doc.path().empty()) {
                saveAs(e); // the action goes on once the project is saved (trySave)
            } else {
                saveTo(e, e.doc.path());
            }
        }
        ImGui::SameLine();
        if (ImGui::Button("Discard (D)", ImVec2(130.0f, 0.0f)) || promptKey(GLFW_KEY_D)) {
            ImGui::CloseCurrentPopup();
            removeRecovery(recoveryPath(e.doc.path()));
            goOn();
        }
        ImGui::SameLine();
        if (ImGui::Button("Cancel (Esc)", ImVec2(130.0f, 0.0f)) || promptKey(GLFW_KEY_ESCAPE)) {
            ImGui::CloseCurrentPopup();
            e.afterPrompt = AfterPrompt::None;
            e.pendingOpen.clear();
        }
        ImGui::EndPopup();
    }
}

void drawFrame(Editor& e, bool& showShortcuts)
{
    // Undo can take an image away: keep the shown one valid before any panel indexes with it.
    e.sourceImage = std::clamp(e.sourceImage, 0, std::max(static_cast<int>(e.doc.project().images.size()) - 1, 0));
    settleNumericFields(e); // before a shortcut (Ctrl+Z) acts on the history
    handleShortcuts(e);
    drawMenuBar(e, showShortcuts);
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    const float menu = ImGui::GetFrameHeight();
    const float status = ImGui::GetFrameHeight() + 6.0f;
    const Vec2 origin(vp->Pos.x, vp->Pos.y + menu);
    const double timeline = std::clamp(vp->Size.y * 0.25, 120.0, 260.0);
    const Vec2 size(vp->Size.x, std::max(vp->Size.y - menu - status - timeline, 100.0));
    const double left = 250.0;
    const double right = 330.0;
    drawFeaturesPanel(e, origin, Vec2(left, size.y));
    drawCanvasPanel(e, origin + Vec2(left, 0.0), Vec2(std::max(size.x - left - right, 100.0), size.y));
    drawPropertiesPanel(e, origin + Vec2(size.x - right, 0.0), Vec2(right, size.y));
    drawTimelinePanel(e, Vec2(origin.x, origin.y + size.y), Vec2(size.x, timeline));
    drawStatusBar(e, Vec2(origin.x, origin.y + size.y + timeline), Vec2(size.x, status));
    drawFileBrowser(e);
    drawExportDialog(e);
    drawShortcutsWindow(showShortcuts);
    drawPrompts(e);
    // The panes' screen rectangles, for tests that click on canvas points.
    logViews(e, e.sourcePaneMin, e.resultPaneMin);
    logState(e);
    if (e.options.testLog && e.time != e.loggedTime) {
        e.loggedTime = e.time;
        std::printf("time %.6f frame %lld%s\n", e.time, static_cast<long long>(currentFrame(e)),
                    e.playing ? " playing" : "");
        std::fflush(stdout);
    }
}

/// Before ImGui draws: the default framebuffer, cleared. GlRenderer::draw leaves its own framebuffer bound, and
/// only src/render includes GL headers (STYLE.md), so the three calls are looked up through GLFW.
/// TODO(render): a `bindDefaultFramebuffer()` (or draw() restoring the binding) in simplicia_gl would replace this.
void prepareDefaultFramebuffer(int width, int height)
{
    using BindFramebuffer = void (*)(unsigned target, unsigned framebuffer);
    using Viewport = void (*)(int x, int y, int w, int h);
    using ClearColor = void (*)(float r, float g, float b, float a);
    using Clear = void (*)(unsigned mask);
    constexpr unsigned kFramebuffer = 0x8D40;     // GL_FRAMEBUFFER
    constexpr unsigned kColorBufferBit = 0x4000;  // GL_COLOR_BUFFER_BIT
    static const auto bind = reinterpret_cast<BindFramebuffer>(glfwGetProcAddress("glBindFramebuffer"));
    static const auto viewport = reinterpret_cast<Viewport>(glfwGetProcAddress("glViewport"));
    static const auto clearColor = reinterpret_cast<ClearColor>(glfwGetProcAddress("glClearColor"));
    static const auto clear = reinterpret_cast<Clear>(glfwGetProcAddress("glClear"));
    if (bind == nullptr || viewport == nullptr || clearColor == nullptr || clear == nullptr) {
        return;
    }
    bind(kFramebuffer, 0);
    viewport(0, 0, width, height);
    const ImVec4 bg = panelBackground(ImVec4(0.12f, 0.12f, 0.13f, 1.0f)); // the panels draw no background
    clearColor(bg.x, bg.y, bg.z, 1.0f);
    clear(kColorBufferBit);
}

/// "name.simplicia.json* - Simplicia": the file and whether it has unsaved changes.
void updateTitle(Editor& e)
{
    const std::string name = e.doc.path().empty() ? std::string("untitled") : e.doc.path().filename().string();
    const std::string title = name + (e.doc.dirty() ? "*" : "") + " - Simplicia";
    if (title != e.title) {
        e.title = title;
        glfwSetWindowTitle(e.window, title.c_str());
    }
}

/// Files dropped onto the window, collected by the GLFW callback and handled in the frame.
std::vector<std::string> g_dropped;

void onDrop(GLFWwindow*, int count, const char** paths)
{
    for (int i = 0; i < count; ++i) {
        g_dropped.emplace_back(paths[i]);
    }
}

void handleDrops(Editor& e)
{
    if (g_dropped.empty()) {
        return;
    }
    std::vector<std::string> dropped;
    dropped.swap(g_dropped);
    // Images dropped on a project join it (a morph); a project file, or images on an empty editor, open instead.
    if (!isProjectFile(dropped.front()) && !e.doc.project().images.empty()) {
        for (const std::string& path : dropped) {
            addImageFile(e, path);
        }
        return;
    }
    requestOpen(e, std::vector<std::filesystem::path>(dropped.begin(), dropped.end()));
}

/// SIMPLICIA_FRAME_LOG=PATH: one line per frame, for bench/editor_drag.sh (tab-separated: wall ms since start,
/// dragging 0/1, frame, pictures (field + upload + draw of the warp), ui, present, field, upload, draw, ImGui's draw
/// within present (waited for with glFinish, only when logging), in ms; ImGui's vertex and draw-list counts).
std::FILE* openFrameLog()
{
    const char* path = std::getenv("SIMPLICIA_FRAME_LOG");
    if (path == nullptr || *path == '\0') {
        return nullptr;
    }
    std::FILE* f = std::fopen(path, "w");
    if (f == nullptr) {
        std::fprintf(stderr, "simplicia: SIMPLICIA_FRAME_LOG: cannot write %s: %s\n", path, std::strerror(errno));
        return nullptr;
    }
    std::setvbuf(f, nullptr, _IOLBF, 0); // whole lines, even if the process is killed
    std::fprintf(f, "t\tdrag\tframe\tpictures\tui\tpresent\tfield\tupload\tdraw\timgui\tvertices\tlists\n");
    return f;
}

int runLoop(Editor& e, WindowContext& window)
{
    bool showShortcuts = false;
    bool captured = false;
    const std::unique_ptr<std::FILE, int (*)(std::FILE*)> frameLog(openFrameLog(), [](std::FILE* f) {
        return f != nullptr ? std::fclose(f) : 0;
    });
    const auto loopStart = Clock::now();
    // SIMPLICIA_TEST_FRAME_MS: every frame takes at least this long (a test of input at slow frame rates).
    const char* slowFrames = std::getenv("SIMPLICIA_TEST_FRAME_MS");
    const double minFrameMs = slowFrames != nullptr ? std::max(std::atof(slowFrames), 0.0) : 0.0;
    while (!e.quit) {
        const auto loopFrameStart = Clock::now();
        if (e.drag || e.panning || !e.options.captureResult.empty() || inputPending()) {
            glfwPollEvents();
        } else if (e.playing) {
            glfwWaitEventsTimeout(0.25 / std::max(e.doc.project().fps, 4.0)); // wake for the next frame
        } else {
            glfwWaitEventsTimeout(0.05); // idle: do not spin a shared CPU
        }
        if (window.shouldClose()) {
            glfwSetWindowShouldClose(window.window(), GLFW_FALSE);
            requestQuit(e);
        }
        handleDrops(e);
        pollFaceDetection(e);
        updatePlayback(e);
        autosave(e);
        const auto frameStart = Clock::now();
        const bool dragging = e.drag.has_value();
        const std::uint64_t drawsBefore = e.resultDraws;
        try {
            refreshPictures(e);
        } catch (const std::exception& ex) {
            showError(e, std::string("Internal error while drawing: ") + ex.what());
        }
        deliverInput(window.window(), ImGui::GetIO().WantTextInput);
        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        placeMouseForPress();
        ImGui::NewFrame();
        const auto uiStart = Clock::now();
        try {
            drawFrame(e, showShortcuts);
        } catch (const std::exception& ex) {
            ImGui::ErrorCheckEndFrameRecover(nullptr, nullptr);
            showError(e, std::string("Internal error: ") + ex.what());
        } catch (...) {
            ImGui::ErrorCheckEndFrameRecover(nullptr, nullptr);
            showError(e, "Internal error");
        }
        e.uiMs = msSince(uiStart);
        const auto presentStart = Clock::now();
        ImGui::Render();
        int fbWidth = 0;
        int fbHeight = 0;
        window.framebufferSize(fbWidth, fbHeight);
        prepareDefaultFramebuffer(fbWidth, fbHeight);
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        double imguiMs = 0.0;
        if (frameLog) { // the log splits present into ImGui's draw (waited for) and the swap
            static const auto finish = reinterpret_cast<void (*)()>(glfwGetProcAddress("glFinish"));
            if (finish != nullptr) {
                finish();
            }
            imguiMs = msSince(presentStart);
        }
        window.swapBuffers();
        if (minFrameMs > 0.0) {
            const double left = minFrameMs - msSince(loopFrameStart);
            if (left > 0.0) {
                std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(left));
            }
        }
        e.presentMs = msSince(presentStart);
        e.frameMs = msSince(frameStart); // the work of one frame, without the wait for events
        if (frameLog) {
            const bool drew = e.resultDraws != drawsBefore;
            const ImDrawData* dd = ImGui::GetDrawData();
            std::fprintf(frameLog.get(), "%.2f\t%d\t%.2f\t%.2f\t%.2f\t%.2f\t%.2f\t%.2f\t%.2f\t%.2f\t%d\t%d\n",
                         msSince(loopStart), dragging ? 1 : 0, e.frameMs, drew ? e.warpMs : 0.0, e.uiMs, e.presentMs,
                         drew ? e.timings.grid : 0.0, drew ? e.timings.upload : 0.0, drew ? e.timings.draw : 0.0, imguiMs,
                         dd->TotalVtxCount, dd->CmdListsCount);
        }
        updateTitle(e);
        if (!e.options.captureResult.empty() && !captured && e.images && e.renderedProject) {
            captured = true;
            auto ok = writeCapture(e, e.options.captureResult);
            if (!ok) {
                std::fprintf(stderr, "simplicia: --capture-result: %s\n", ok.error().message.c_str());
                return 2;
            }
            return 0;
        }
        if (!e.options.captureResult.empty() && !captured && !e.error.empty()) {
            std::fprintf(stderr, "simplicia: --capture-result: %s\n", e.error.c_str());
            return 2;
        }
    }
    int w = 0;
    int h = 0;
    glfwGetWindowSize(window.window(), &w, &h);
    if (w > 0 && h > 0) {
        e.settings.windowWidth = w;
        e.settings.windowHeight = h;
    }
    saveSettings(e.settings);
    return 0;
}

} // namespace

// --- actions ---

void showError(Editor& e, std::string message)
{
    std::fprintf(stderr, "simplicia: %s\n", message.c_str());
    // A second error before the first was read is shown with it: none goes unseen.
    if (!e.error.empty() && e.error != message) {
        e.error += "\n\n" + message;
    } else {
        e.error = std::move(message);
    }
    e.errorPopupPending = true;
}

bool runCommand(Editor& e, const Command& command)
{
    auto ok = e.history.execute(e.doc, command);
    if (!ok) {
        e.status = command.name() + ": " + ok.error().message;
        if (command.dragId() == 0) {
            showError(e, command.name() + ": " + ok.error().message);
        }
        return false;
    }
    // Drop selected ids that no longer exist.
    std::erase_if(e.selection, [&](const std::string& id) { return featureIndex(e.doc.project(), id) < 0; });
    return true;
}

Expected<void> tryOpen(Editor& e, const std::filesystem::path& path)
{
    if (isProjectFile(path)) {
        auto loaded = loadProject(path);
        if (!loaded) {
            return fail(loaded.error().message);
        }
        for (const std::string& w : loaded->warnings) {
            e.status = "warning: " + w;
        }
        e.doc = Document(std::move(loaded->project), path);
        e.settings.addRecent(path);
        e.recoveryOffer = readRecovery(recoveryPath(path), path, e.doc.project());
        if (e.recoveryOffer && *e.recoveryOffer == e.doc.project()) {
            e.recoveryOffer.reset();
        }
        e.recoveryPromptPending = e.recoveryOffer.has_value();
    } else {
        auto info = readImageInfo(path);
        if (!info) {
            return fail(withPath(path, info.error().message));
        }
        e.doc = Document(projectFromImages({path}), {});
    }
    resetEditing(e);
    e.loadedImageList.clear();
    e.images.reset();
    e.status = "opened " + path.string();
    if (e.options.testLog) {
        std::printf("opened %s\n", path.string().c_str());
        std::fflush(stdout);
    }
    return {};
}

bool openPath(Editor& e, const std::filesystem::path& path)
{
    auto ok = tryOpen(e, path);
    if (!ok) {
        showError(e, ok.error().message);
        return false;
    }
    return true;
}

bool openFiles(Editor& e, const std::vector<std::filesystem::path>& paths)
{
    if (paths.empty()) {
        return false;
    }
    if (paths.size() == 1 || isProjectFile(paths.front())) {
        return openPath(e, paths.front());
    }
    for (const std::filesystem::path& path : paths) {
        if (auto info = readImageInfo(path); !info) {
            showError(e, withPath(path, info.error().message));
            return false;
        }
    }
    e.doc = Document(projectFromImages(paths), {});
    resetEditing(e);
    e.loadedImageList.clear();
    e.images.reset();
    e.status = "opened " + std::to_string(paths.size()) + " images as a new project";
    return true;
}

void requestOpen(Editor& e, std::vector<std::filesystem::path> paths)
{
    if (paths.empty()) {
        return;
    }
    if (!e.doc.dirty()) {
        openFiles(e, paths);
        return;
    }
    e.afterPrompt = AfterPrompt::Open;
    e.pendingOpen = std::move(paths);
    e.closePrompt = true;
}

Expected<void> trySave(Editor& e, const std::filesystem::path& path)
{
    // A project saved into another folder keeps its images: relative paths are rewritten for the new folder.
    std::error_code ec;
    const std::filesystem::path folder = std::filesystem::absolute(path, ec).parent_path();
    int rewritten = 0;
    Project p = withImagePathsFor(e.doc.project(), folder, &rewritten);
    auto ok = saveProject(p, path);
    if (!ok) {
        return fail("Cannot save: " + ok.error().message);
    }
    removeRecovery(recoveryPath(e.doc.path()));
    removeRecovery(recoveryPath(path));
    e.autosaved.reset();
    if (p.images != e.doc.project().images || p.baseDir != e.doc.project().baseDir) {
        e.doc.setProject(std::move(p)); // the same pictures, named from the new folder
    }
    e.doc.setPath(path);
    e.doc.markSaved();
    e.settings.addRecent(path);
    saveSettings(e.settings);
    e.status = "saved " + path.string();
    if (rewritten > 0) {
        e.status += " (" + std::to_string(rewritten) + " image path" + (rewritten == 1 ? "" : "s") +
                    " rewritten relative to " + folder.string() + ")";
    }
    if (e.options.testLog) {
        std::printf("saved %s rewritten %d\n", path.string().c_str(), rewritten);
        std::fflush(stdout);
    }
    if (!e.options.captureOnSave.empty()) {
        if (auto cap = writeCapture(e, e.options.captureOnSave); !cap) {
            showError(e, "Cannot write the capture: " + cap.error().message);
        }
    }
    // Saving from the unsaved-changes prompt goes on with what the prompt was asked for.
    const AfterPrompt after = e.afterPrompt;
    e.afterPrompt = AfterPrompt::None;
    if (after == AfterPrompt::Quit) {
        e.quit = true;
    } else if (after == AfterPrompt::Open) {
        openFiles(e, std::exchange(e.pendingOpen, {}));
    }
    return {};
}

bool saveTo(Editor& e, const std::filesystem::path& path)
{
    auto ok = trySave(e, path);
    if (!ok) {
        e.afterPrompt = AfterPrompt::None; // the prompt's action waits for a save that did not happen
        showError(e, ok.error().message);
        return false;
    }
    return true;
}

Expected<void> tryAddImageFile(Editor& e, const std::filesystem::path& path)
{
    auto info = readImageInfo(path);
    if (!info) {
        return fail(withPath(path, info.error().message));
    }
    const Project& p = e.doc.project();
    if (p.images.empty()) {
        e.doc = Document(projectFromImages({path}), {});
        resetEditing(e);
        return {};
    }
    std::error_code ec;
    const std::filesystem::path abs = std::filesystem::absolute(path, ec);
    const std::filesystem::path rel = abs.lexically_relative(std::filesystem::absolute(p.baseDir, ec));
    ProjectImage img;
    img.id = imageIdForFile(path);
    img.path = (rel.empty() || rel.string().starts_with("..")) ? abs.string() : rel.string();
    AddImage add(img);
    const std::string id = add.resolvedId(p);
    if (auto ok = e.history.execute(e.doc, add); !ok) {
        return fail(add.name() + ": " + ok.error().message);
    }
    e.sourceImage = static_cast<int>(e.doc.project().images.size()) - 1;
    e.status = "added image " + id + " (" + img.path + ")";
    return {};
}

bool addImageFile(Editor& e, const std::filesystem::path& path)
{
    auto ok = tryAddImageFile(e, path);
    if (!ok) {
        showError(e, ok.error().message);
        return false;
    }
    return true;
}

void save(Editor& e)
{
    if (e.doc.path().empty()) {
        saveAs(e);
    } else {
        saveTo(e, e.doc.path());
    }
}

void saveAs(Editor& e)
{
    openBrowser(e, BrowserMode::SaveAs);
}

void openBrowser(Editor& e, BrowserMode mode)
{
    e.browser.open = true;
    e.browser.mode = mode;
    e.browser.error.clear();
    e.browser.confirmReplace.clear();
    std::error_code ec;
    if (!e.doc.path().empty()) {
        e.browser.folder = std::filesystem::absolute(e.doc.path(), ec).parent_path();
    } else if (!e.doc.project().baseDir.empty()) {
        e.browser.folder = e.doc.project().baseDir;
    } else if (e.browser.folder.empty()) {
        e.browser.folder = std::filesystem::current_path(ec);
    }
    std::string name = mode == BrowserMode::SaveAs
                           ? (e.doc.path().empty() ? std::string("untitled.simplicia.json")
                                                   : e.doc.path().filename().string())
                           : std::string();
    std::snprintf(e.browser.fileName, sizeof e.browser.fileName, "%s", name.c_str());
}

void logWidget(Editor& e, const std::string& name, float xFraction)
{
    if (!e.options.testLog) {
        return;
    }
    const ImVec2 a = ImGui::GetItemRectMin();
    const ImVec2 b = ImGui::GetItemRectMax();
    char line[256];
    std::snprintf(line, sizeof line, "widget %s %.0f %.0f\n", name.c_str(), a.x + xFraction * (b.x - a.x),
                  0.5 * (a.y + b.y));
    std::string& last = e.widgetLog[name];
    if (last != line) {
        last = line;
        std::fputs(line, stdout);
        std::fflush(stdout);
    }
}

void requestQuit(Editor& e)
{
    if (e.doc.dirty()) {
        e.afterPrompt = AfterPrompt::Quit;
        e.pendingOpen.clear();
        e.closePrompt = true;
    } else {
        e.quit = true;
    }
}

/// The status after an undo or redo: what was undone, and, for an exaggeration, the factor the face has now (a
/// notice of the factor before would be stale).
void undoStatus(Editor& e, const char* verb, const std::string& step)
{
    e.status = std::string(verb) + " " + step;
    if (const std::optional<double> k = currentExaggeration(e); k && step == "Exaggerate") {
        char buf[64];
        std::snprintf(buf, sizeof buf, ": exaggeration %.2f", *k);
        e.status += buf;
    }
    if (e.options.testLog) {
        std::printf("status %s\n", e.status.c_str());
        std::fflush(stdout);
    }
}

void undo(Editor& e)
{
    e.drag.reset();
    e.pending.clear();
    const std::string step = e.history.undoName();
    if (!e.history.undo(e.doc)) {
        e.status = "nothing to undo";
    } else {
        undoStatus(e, "undid", step);
    }
    std::erase_if(e.selection, [&](const std::string& id) { return featureIndex(e.doc.project(), id) < 0; });
}

void redo(Editor& e)
{
    e.drag.reset();
    const std::string step = e.history.redoName();
    if (!e.history.redo(e.doc)) {
        e.status = "nothing to redo";
    } else {
        undoStatus(e, "redid", step);
    }
    std::erase_if(e.selection, [&](const std::string& id) { return featureIndex(e.doc.project(), id) < 0; });
}

void deleteSelection(Editor& e)
{
    if (!e.selection.empty() && runCommand(e, DeleteFeatures(e.selection))) {
        e.selection.clear();
    }
}

void duplicateSelection(Editor& e)
{
    if (e.selection.empty()) {
        return;
    }
    const std::size_t before = e.doc.project().features.size();
    if (runCommand(e, Duplicate(e.selection, Vec2(12.0, 12.0)))) {
        e.status = "duplicated " + std::to_string(e.doc.project().features.size() - before) + " feature(s)";
    }
}

void mirrorSelection(Editor& e)
{
    if (e.selection.empty()) {
        return;
    }
    const double axis = e.mirrorAxis >= 0.0 ? e.mirrorAxis : 0.5 * canvasWidth(e);
    runCommand(e, Mirror(e.selection, axis, true));
}

bool isSelected(const Editor& e, const std::string& featureId)
{
    return std::find(e.selection.begin(), e.selection.end(), featureId) != e.selection.end();
}

void selectOnly(Editor& e, const std::string& featureId)
{
    e.selectedKey.reset();
    e.selection = {featureId};
}

int canvasWidth(const Editor& e)
{
    return e.images ? e.images->canvas.width : 0;
}

int canvasHeight(const Editor& e)
{
    return e.images ? e.images->canvas.height : 0;
}

int runEditor(const EditorOptions& options)
{
    try {
        Editor e;
        e.options = options;
        e.settings = loadSettings();
        WindowOptions wo;
        wo.width = options.width > 0 ? options.width : e.settings.windowWidth;
        wo.height = options.height > 0 ? options.height : e.settings.windowHeight;
        wo.title = "Simplicia";
        wo.vsync = true;
        auto window = WindowContext::create(wo);
        if (!window) {
            std::fprintf(stderr, "simplicia: edit: %s\n", window.error().message.c_str());
            return 2;
        }
        e.window = window->window();
        auto result = GlRenderer::createInCurrentContext(GlOptions{true, kResultMsaa});
        auto source = GlRenderer::createInCurrentContext(GlOptions{true, 0});
        if (!result || !source) {
            std::fprintf(stderr, "simplicia: edit: %s\n",
                         (!result ? result.error() : source.error()).message.c_str());
            return 2;
        }
        e.resultRenderer = std::move(*result);
        e.sourceRenderer = std::move(*source);

        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        static std::string iniPath; // ImGui keeps the pointer
        iniPath = (settingsFolder() / "imgui.ini").string();
        std::error_code ec;
        std::filesystem::create_directories(settingsFolder(), ec);
        ImGui::GetIO().IniFilename = iniPath.c_str();
        ImGui::StyleColorsDark();
        ImGui_ImplGlfw_InitForOpenGL(e.window, true);
        ImGui_ImplOpenGL3_Init("#version 330 core");
        glfwSetDropCallback(e.window, &onDrop);
        installInputQueue(e.window); // in front of ImGui's key, character and mouse-button callbacks

        if (options.inputs.size() == 1) {
            if (!openPath(e, options.inputs.front()) && !options.captureResult.empty()) {
                return 2;
            }
        } else if (options.inputs.size() > 1) {
            std::vector<std::filesystem::path> paths(options.inputs.begin(), options.inputs.end());
            e.doc = Document(projectFromImages(paths), {});
            resetEditing(e);
        }
        // A never-saved project from a session that did not end (its autosave is untitled.simplicia.json) is
        // offered when this start has no project file either.
        if (e.doc.path().empty() && options.captureResult.empty()) {
            e.recoveryOffer = readRecovery(recoveryPath({}), {}, Project{});
            e.recoveryPromptPending = e.recoveryOffer.has_value();
        }

        const int status = runLoop(e, *window);
        // The renderers hold GL objects: release them while the context is current, before the window goes.
        e.resultRenderer.reset();
        e.sourceRenderer.reset();
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
        return status;
    } catch (const std::exception& ex) {
        std::fprintf(stderr, "simplicia: edit: internal error: %s\n", ex.what());
        return 1;
    }
}

} // namespace simplicia::ui
