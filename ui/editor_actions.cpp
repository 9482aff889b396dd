// The editor's actions: open, save, add an image, undo and redo, the selection's edits, errors and quitting.
#include "core/footage.h"
#include "core/image_io.h"
#include "core/project_io.h"
#include "ui/editor_internal.h"
#include "ui/recovery.h"
#include "video/clip_frames.h"
#include "video/video_reader.h"

#include <algorithm>
#include <cstdio>
#include <string_view>
#include <utility>

namespace simplicia::ui {

namespace {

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

/// What a file added as an image is: footage (its clip, as the video reader describes it), or a still (nullopt);
/// an error names the file and what is wrong with it (the video reader's or the image reader's message).
Expected<std::optional<VideoClip>> probeImageFile(const std::filesystem::path& path)
{
    if (isFootageFile(path)) {
        auto reader = video::VideoReader::open(path);
        if (!reader) {
            return fail(withPath(path, reader.error().message));
        }
        return std::optional<VideoClip>(video::describeClip(*reader));
    }
    if (auto info = readImageInfo(path); !info) {
        return fail(withPath(path, info.error().message));
    }
    return std::optional<VideoClip>();
}

} // namespace

bool isProjectFile(const std::filesystem::path& p)
{
    return endsWith(lower(p.filename().string()), ".json");
}

void resetEditing(Editor& e)
{
    stopFaceDetection(e); // a detection of the document before has nothing left to add to
    e.history.clear();
    e.selection.clear();
    e.time = 0.0;
    e.timeline.reset();
    e.canvas.reset();
    e.pictures.reset();
}

Expected<Project> projectFromFiles(const std::vector<std::filesystem::path>& paths)
{
    Project p = projectFromImages(paths);
    for (std::size_t i = 0; i < paths.size(); ++i) {
        auto clip = probeImageFile(paths[i]);
        if (!clip) {
            return std::unexpected(clip.error());
        }
        if (*clip && i == 0) {
            makeFootage(p, i, **clip); // fps and duration from the first image's clip
        } else if (*clip) {
            p.images[i].video = **clip;
        }
    }
    return p;
}

Project projectFromImages(const std::vector<std::filesystem::path>& paths)
{
    Project p;
    std::error_code ec;
    const std::filesystem::path first = std::filesystem::absolute(paths.front(), ec);
    p.baseDir = first.parent_path();
    for (const std::filesystem::path& path : paths) {
        ProjectImage img;
        ProjectImage probe;
        probe.id = imageIdForFile(path);
        probe.path = "-";
        AddImage add(probe);
        img.id = add.resolvedId(p);
        const std::filesystem::path abs = std::filesystem::absolute(path, ec);
        const std::filesystem::path rel = abs.lexically_relative(p.baseDir);
        img.path = (rel.empty() || rel.string().starts_with("..")) ? abs.string() : rel.string();
        p.images.push_back(std::move(img));
    }
    return p;
}

void autosave(Editor& e)
{
    const double now = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
    if (e.recovery.lastAutosave < 0.0) {
        e.recovery.lastAutosave = now;
    }
    if (!e.doc.dirty() || e.canvas.drag || e.timeline.keyDrag || e.recovery.offer ||
        (e.recovery.autosaved && *e.recovery.autosaved == e.doc.project()) ||
        now - e.recovery.lastAutosave < autosaveInterval()) {
        return;
    }
    e.recovery.lastAutosave = now;
    const std::filesystem::path file = recoveryPath(e.doc.path());
    if (auto ok = writeRecovery(e.doc.project(), file); !ok) {
        e.status = "autosave failed: " + ok.error().message;
        return;
    }
    e.recovery.autosaved = e.doc.project();
    testLog(e, "autosaved %s\n", file.string().c_str());
}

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
        e.recovery.offer = readRecovery(recoveryPath(path), path, e.doc.project());
        if (e.recovery.offer && *e.recovery.offer == e.doc.project()) {
            e.recovery.offer.reset();
        }
        e.recovery.promptPending = e.recovery.offer.has_value();
    } else {
        auto project = projectFromFiles({path});
        if (!project) {
            return std::unexpected(project.error());
        }
        e.doc = Document(std::move(*project), {});
    }
    resetEditing(e);
    e.pictures.loadedImageList.clear();
    e.pictures.images.reset();
    e.status = "opened " + path.string();
    testLog(e, "opened %s\n", path.string().c_str());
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
    auto project = projectFromFiles(paths);
    if (!project) {
        showError(e, project.error().message);
        return false;
    }
    e.doc = Document(std::move(*project), {});
    resetEditing(e);
    e.pictures.loadedImageList.clear();
    e.pictures.images.reset();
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
    e.recovery.autosaved.reset();
    e.doc.markSavedAs(std::move(p), path); // the same pictures, named from the new folder
    e.settings.addRecent(path);
    saveSettings(e.settings);
    e.status = "saved " + path.string();
    if (rewritten > 0) {
        e.status += " (" + std::to_string(rewritten) + " image path" + (rewritten == 1 ? "" : "s") +
                    " rewritten relative to " + folder.string() + ")";
    }
    testLog(e, "saved %s rewritten %d\n", path.string().c_str(), rewritten);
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
    auto clip = probeImageFile(path);
    if (!clip) {
        return std::unexpected(clip.error());
    }
    const Project& p = e.doc.project();
    if (p.images.empty()) {
        auto project = projectFromFiles({path});
        if (!project) {
            return std::unexpected(project.error());
        }
        e.doc = Document(std::move(*project), {});
        resetEditing(e);
        return {};
    }
    std::error_code ec;
    const std::filesystem::path abs = std::filesystem::absolute(path, ec);
    const std::filesystem::path rel = abs.lexically_relative(std::filesystem::absolute(p.baseDir, ec));
    ProjectImage img;
    img.id = imageIdForFile(path);
    img.path = (rel.empty() || rel.string().starts_with("..")) ? abs.string() : rel.string();
    img.video = *clip; // footage joins with its clip; the project's fps and duration stay
    AddImage add(img);
    const std::string id = add.resolvedId(p);
    if (auto ok = e.history.execute(e.doc, add); !ok) {
        return fail(add.name() + ": " + ok.error().message);
    }
    e.canvas.sourceImage = static_cast<int>(e.doc.project().images.size()) - 1;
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
    std::string name = mode == BrowserMode::SaveAs ? (e.doc.path().empty() ? std::string("untitled.simplicia.json")
                                                                           : e.doc.path().filename().string())
                                                   : std::string();
    std::snprintf(e.browser.fileName, sizeof e.browser.fileName, "%s", name.c_str());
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
    testLog(e, "status %s\n", e.status.c_str());
}

void undo(Editor& e)
{
    e.canvas.drag.reset();
    e.canvas.pending.clear();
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
    e.canvas.drag.reset();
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
    const double axis = e.canvas.mirrorAxis >= 0.0 ? e.canvas.mirrorAxis : 0.5 * canvasWidth(e);
    runCommand(e, Mirror(e.selection, axis, true));
}

bool isSelected(const Editor& e, const std::string& featureId)
{
    return std::find(e.selection.begin(), e.selection.end(), featureId) != e.selection.end();
}

void selectOnly(Editor& e, const std::string& featureId)
{
    e.timeline.selectedKey.reset();
    e.selection = {featureId};
}

int canvasWidth(const Editor& e)
{
    return e.pictures.images ? e.pictures.images->canvas.width : 0;
}

int canvasHeight(const Editor& e)
{
    return e.pictures.images ? e.pictures.images->canvas.height : 0;
}

} // namespace simplicia::ui
