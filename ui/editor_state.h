#pragma once
// The editor's state and the free functions that draw its panels (STYLE.md: one panel per file). The Editor holds
// what every room shares (the document, its history, the playhead, the selection, messages) and one part per room
// (editor_parts.h). Panels read the Editor and change the model only through runCommand() (commands.h), which is
// what gives undo/redo.
#include "core/frame.h"
#include "render/gl_renderer.h"
#include "ui/commands.h"
#include "ui/editor.h"
#include "ui/editor_parts.h"
#include "ui/input_queue.h"
#include "ui/settings.h"
#include "ui/test_log.h"
#include "ui/view.h"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

struct GLFWwindow;

namespace simplicia::ui {

struct Editor;

enum class BrowserMode { Open, SaveAs, AddImage };

struct FileBrowserState {
    bool open = false; ///< true for the frame that asks the popup to open
    BrowserMode mode = BrowserMode::Open;
    std::filesystem::path folder;
    char fileName[512] = {};
    std::string error;                    ///< why the last Open / Save did not happen, shown in the browser
    std::string loggedError;              ///< --test-log: the error last printed
    bool shown = false;                   ///< --test-log: the browser was drawn last frame
    bool focusName = false;               ///< give the name field the keyboard (after a change of folder) ...
    bool selectName = false;              ///< ... with its text selected
    std::filesystem::path confirmReplace; ///< Save as: the existing file a second Save replaces
};

/// What the unsaved-changes prompt was asked for, done once the changes are saved or discarded.
enum class AfterPrompt { None, Quit, Open };

/// A typed value of a numeric field (Ctrl+click or double-click to type), applied as one command when the field
/// is left (Enter, Tab, a click elsewhere); Esc drops it (numeric_field.cpp).
struct HeldField {
    unsigned id = 0;                    ///< the ImGui item being typed into
    std::function<void(Editor&)> apply; ///< runs the command with the typed value
};

struct Editor {
    EditorOptions options;
    Settings settings;
    GLFWwindow* window = nullptr;
    InputQueue input; ///< the window's keys, characters, mouse buttons and dropped files, a frame's share at a time

    Document doc;
    History history;
    double time = 0.0; ///< the time being edited and shown (the timeline's playhead), seconds

    // The rooms, each its own state (editor_parts.h).
    TimelineState timeline;
    CanvasState canvas;
    Pictures pictures;
    ExportDialogState exportDialog;
    FaceState face;
    RecoveryState recovery;
    /// The frame Ctrl+Shift+C copied (clipboard_x11.h), offered until another client takes it.
    std::shared_ptr<class ImageClipboard> clipboard;

    // The loop's timings (editor.cpp, shown in the status bar and written by SIMPLICIA_FRAME_LOG).
    double frameMs = 0.0;   ///< one frame's work: pictures, panels, present (not the wait for input)
    double uiMs = 0.0;      ///< building the panels (includes the commands a drag runs)
    double presentMs = 0.0; ///< ImGui's draw and the buffer swap

    // Numeric fields (numeric_field.cpp) and the properties panel's text fields.
    std::uint64_t widgetDragId = 0;     ///< the undo step of the numeric field being dragged (0: none)
    unsigned widgetActiveId = 0;        ///< ... and its ImGui item: another item starts another step
    std::optional<HeldField> heldField; ///< a value being typed into a numeric field
    char idField[256] = {};             ///< the properties panel's id and group fields
    char groupField[256] = {};
    std::string fieldsShow;             ///< the feature id and group the fields were filled from
    std::vector<std::string> selection; ///< the selected features' ids

    // Messages, files, closing.
    std::string error; ///< shown in a popup until dismissed
    bool errorPopupPending = false;
    std::string status; ///< last notice in the status bar
    FileBrowserState browser;
    bool closePrompt = false;                    ///< the unsaved-changes prompt is asked for ...
    AfterPrompt afterPrompt = AfterPrompt::None; ///< ... for quitting or opening these files
    std::vector<std::filesystem::path> pendingOpen;
    std::string loggedError;                        ///< --test-log: the error popup's text last printed
    std::map<std::string, std::string> testLogLast; ///< --test-log: the lines last printed, by what they show
    bool quit = false;                              ///< leave the main loop
    bool shortcutsOpen = false;                     ///< Help > Shortcuts is shown
    std::string title;                              ///< the window title last set
};

// Actions (editor_actions.cpp; the clipboard copy in editor_pictures.cpp).
/// Runs a command through the history; a failure becomes the editor's error. True on success.
bool runCommand(Editor& e, const Command& command);
void showError(Editor& e, std::string message);
/// Opens a project file, or an image as a new project. try*: the reason on failure (the browser shows it);
/// the others show it in the error popup.
Expected<void> tryOpen(Editor& e, const std::filesystem::path& path);
bool openPath(Editor& e, const std::filesystem::path& path);
/// One file as openPath; several images as a new project (a morph).
bool openFiles(Editor& e, const std::vector<std::filesystem::path>& paths);
/// openFiles, after the unsaved-changes prompt (Save / Discard / Cancel) when there are unsaved changes.
void requestOpen(Editor& e, std::vector<std::filesystem::path> paths);
/// Saves to `path`; into another folder, relative image paths are rewritten for it (and the status says so).
Expected<void> trySave(Editor& e, const std::filesystem::path& path);
bool saveTo(Editor& e, const std::filesystem::path& path);
/// Adds an image file to the project (a new project when there is none), its id named after the file.
Expected<void> tryAddImageFile(Editor& e, const std::filesystem::path& path);
bool addImageFile(Editor& e, const std::filesystem::path& path);
void save(Editor& e);
void saveAs(Editor& e);
void openBrowser(Editor& e, BrowserMode mode);
void requestQuit(Editor& e);
/// Renders the current frame as a still (the renderer's defaults) and offers it on the clipboard as a PNG.
void copyFrameToClipboard(Editor& e);
void undo(Editor& e);
void redo(Editor& e);
void deleteSelection(Editor& e);
void duplicateSelection(Editor& e);
void mirrorSelection(Editor& e);
bool isSelected(const Editor& e, const std::string& featureId);
void selectOnly(Editor& e, const std::string& featureId);
/// e.canvas.sourceImage clamped to the project's images (a command in this frame may have removed one); 0 without images.
inline int shownImageIndex(const Editor& e)
{
    const int n = static_cast<int>(e.doc.project().images.size());
    return e.canvas.sourceImage < 0 || e.canvas.sourceImage >= n ? 0 : e.canvas.sourceImage;
}
/// Hidden features are not drawn on the canvas; locked ones are drawn but cannot be dragged or box-selected there.
inline bool featureHidden(const Editor& e, const Feature& f)
{
    return e.canvas.hiddenGroups.count(f.group) > 0;
}
inline bool featureLocked(const Editor& e, const Feature& f)
{
    return e.canvas.lockedGroups.count(f.group) > 0;
}
/// The canvas size (0 x 0 without images).
int canvasWidth(const Editor& e);
int canvasHeight(const Editor& e);

/// Fits the view (at the next draw) to the shown image's face when it has landmarks, else to the canvas; or to
/// the whole canvas.
void fitFace(Editor& e);
void fitCanvas(Editor& e);
/// 1:1 at the pane's centre (the view is no longer a fit).
void actualSize(Editor& e);

/// After a numeric ImGui field (drag or slider; `changed` is what it returned): a drag applies at once, all of one
/// activation being one undo step; a typed value (Ctrl+click, double-click) is held until the field is left and
/// then applied once, Esc dropping it. apply(e, dragId) runs the command (dragId 0: a step of its own). Capture
/// values, not references: a held apply runs in a later frame (numeric_field.cpp).
void numericField(Editor& e, bool changed, const std::function<void(Editor&, std::uint64_t)>& apply);
/// At the start of a frame: applies a held value whose field is no longer typed into, and ends the undo step of a
/// field that is no longer dragged.
void settleNumericFields(Editor& e);

// Panels, one file each.
void drawCanvasPanel(Editor& e, Vec2 pos, Vec2 size);     // panel_canvas.cpp
void drawFeaturesPanel(Editor& e, Vec2 pos, Vec2 size);   // panel_features.cpp
void drawPropertiesPanel(Editor& e, Vec2 pos, Vec2 size); // panel_properties.cpp
void drawStatusBar(Editor& e, Vec2 pos, Vec2 size);       // panel_status.cpp
void drawFileBrowser(Editor& e);                          // file_browser.cpp
void drawTimelinePanel(Editor& e, Vec2 pos, Vec2 size);   // panel_timeline.cpp
void drawExportDialog(Editor& e);                         // panel_export.cpp
/// Opens the export dialog for a clip (still = false) or the current frame.
void openExport(Editor& e, bool still);

// Face actions (panel_face.cpp).
/// Detects the faces of every image in a background thread; pollFaceDetection adds their features when done.
void startFaceDetection(Editor& e);
void pollFaceDetection(Editor& e);
bool faceDetectionRunning(const Editor& e);
/// Asks a running detection to stop (tracking footage stops after its current frame; the project is left as it
/// is); pollFaceDetection reports it.
void cancelFaceDetection(Editor& e);
/// Cancels and joins a running detection and drops it (a new document, quitting): nothing is applied.
void stopFaceDetection(Editor& e);
/// Tracking footage: the frames tracked so far and the clip's frames; none when no footage is being tracked.
std::optional<std::pair<std::int64_t, std::int64_t>> faceTrackingProgress(const Editor& e);
/// Raises (delta > 0) or lowers the exaggeration of every face feature to the next multiple of 0.5.
void stepExaggeration(Editor& e, double delta);
void resetExaggeration(Editor& e);
/// The whole face's exaggeration at the playhead (as the "all" slider shows it); none without face features, or
/// when the targets are not an exaggeration of the face (a morph's).
std::optional<double> currentExaggeration(Editor& e);
/// The Face section of the Properties panel: Detect face and the exaggeration sliders.
void drawFaceSection(Editor& e);

// Timeline actions (panel_timeline.cpp).
/// Advances the playhead by the wall clock while playing (frames are dropped when drawing is slow).
void updatePlayback(Editor& e);
void togglePlay(Editor& e);
/// Moves the playhead to frame k (clamped to the clip).
void seekFrame(Editor& e, std::int64_t k);
/// The frame the playhead is on.
std::int64_t currentFrame(const Editor& e);
/// Keys the selected features (or, with none, the blend track of a morph) at the playhead.
void keySelection(Editor& e);
/// Deletes the selected key; false when none is selected.
bool deleteSelectedKey(Editor& e);
/// Copies the selected key (its geometry or weights, interpolation and motion); false when none is selected.
bool copySelectedKey(Editor& e);
/// Pastes the copied key at the playhead: a blend key on the blend track; a target key on each selected feature,
/// or on the track it came from when none is selected. One undo step.
void pasteKey(Editor& e);

} // namespace simplicia::ui
