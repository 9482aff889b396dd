#pragma once
// The editor's state and the free functions that draw its panels (STYLE.md: one panel per file). Panels read the
// Editor and change the model only through runCommand() (commands.h), which is what gives undo/redo.
#include "core/frame.h"
#include "render/gl_renderer.h"
#include "ui/commands.h"
#include "ui/curves.h"
#include "ui/editor.h"
#include "ui/export_job.h"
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

enum class Tool { Select, Point, Line, Triangle };
enum class ViewMode { SideBySide, Source, Result };
/// Which picture a canvas pane shows: the source image with its sources, or the live result with its targets.
enum class Pane { Source, Result };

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

/// What the export dialog asks before it starts: a project without duration (a one-frame video, or a still?),
/// an output that exists (replace it?).
enum class ExportQuestion { None, NoDuration, Replace };

/// What the unsaved-changes prompt was asked for, done once the changes are saved or discarded.
enum class AfterPrompt { None, Quit, Open };

/// A typed value of a numeric field (Ctrl+click or double-click to type), applied as one command when the field
/// is left (Enter, Tab, a click elsewhere); Esc drops it (numeric_field.cpp).
struct HeldField {
    unsigned id = 0;                    ///< the ImGui item being typed into
    std::function<void(Editor&)> apply; ///< runs the command with the typed value
};

/// A vertex handle under the mouse or being dragged.
struct HandleHit {
    VertexRef ref;
    Pane pane = Pane::Source;
};

struct Editor {
    EditorOptions options;
    Settings settings;
    GLFWwindow* window = nullptr;
    InputQueue input; ///< the window's keys, characters, mouse buttons and dropped files, a frame's share at a time

    Document doc;
    History history;
    double time = 0.0; ///< the time being edited and shown (the timeline's playhead), seconds

    // Timeline (panel_timeline.cpp).
    bool playing = false;
    bool loop = true;
    bool autoKey = true;           ///< moving a target at a time without a key adds one there
    bool onionSkin = false;        ///< the previous and next keys' targets, faint, in the result pane
    double playOrigin = 0.0;       ///< the time playback started from
    double playStartSeconds = 0.0; ///< glfwGetTime() then; the playhead follows the wall clock
    std::optional<std::pair<std::string, double>> selectedKey; ///< track (kBlendTrack: blend) and key time
    std::optional<KeyClip> keyClip;                            ///< the key Ctrl+C copied
    bool showCurves = false; ///< the timeline shows the warp and dissolve curves instead of the tracks
    TimelineCurves curves;   ///< ... computed for this project and selection
    std::optional<Project> curveProject;
    std::vector<std::string> curveSelection;
    std::string keyDragTrack;    ///< the key being dragged in time ...
    double keyDragTime = 0.0;    ///< ... where it is now
    std::uint64_t keyDragId = 0; ///< 0: no key drag
    bool scrubbing = false;
    std::string keyMenuTrack; ///< the key the right-click menu edits
    double keyMenuTime = 0.0;
    std::uint64_t timelineFieldDragId = 0;
    double renderedTime = -1.0; ///< the time the result texture shows

    // Autosave and recovery (recovery.h).
    double lastAutosave = -1.0;           ///< steady-clock seconds of the last autosave (< 0: none yet)
    std::optional<Project> autosaved;     ///< what the recovery file holds
    std::optional<Project> recoveryOffer; ///< a recovered project the start-up prompt offers
    bool recoveryPromptPending = false;
    double loggedTime = -1.0; ///< --test-log: the playhead last printed

    // Export (panel_export.cpp).
    bool exportOpen = false;
    bool exportStill = false; ///< the dialog exports the current frame
    int exportFormat = 0;     ///< video: mp4, webm, gif, png sequence; still: png, jpg, tif, exr
    char exportPath[1024] = {};
    int exportWidth = 0;
    int exportHeight = 0;
    double exportFps = 0.0;
    int exportQuality = 75;
    std::unique_ptr<ExportJob> exportJob;
    bool exportReported = false;                          ///< the finished job's result went to the status bar
    std::int64_t exportLogged = -1;                       ///< --test-log: the progress last printed
    ExportQuestion exportQuestion = ExportQuestion::None; ///< asked in place of the Export button
    int exportQuestionFrame = 0;            ///< the ImGui frame it was asked in (its keys answer from the next one)
    bool exportConfirmedNoDuration = false; ///< a one-frame video of a project without duration was asked for
    std::filesystem::path exportConfirmedReplace; ///< the existing output the user chose to replace
    std::string exportNoticeLogged;               ///< --test-log: the size notice last printed
    std::shared_ptr<struct FoldScan> foldScan;    ///< the clip's folded triangles per frame (panel_export.cpp)
    bool foldScanLogged = false;

    // The clipboard (clipboard_x11.h): the frame Ctrl+Shift+C copied, offered until another client takes it.
    std::shared_ptr<class ImageClipboard> clipboard;

    // Faces (panel_face.cpp).
    std::shared_ptr<struct FaceDetectJob> faceJob; ///< "Detect face" running in the background
    std::optional<std::vector<Vec2>> meanFace;     ///< dlib's mean face, read once
    std::string meanFaceError;                     ///< why it could not be read (names libdlib-data)
    bool faceSectionOpen = false;                  ///< the Properties panel's Face section is unfolded
    bool faceKeyAtPlayhead = true;                 ///< the sliders key at the playhead (animated projects)

    // Pictures. The result renderer draws the live warp; the source renderer draws the chosen image unwarped.
    std::unique_ptr<GlRenderer> resultRenderer;
    std::unique_ptr<GlRenderer> sourceRenderer;
    std::optional<ProjectImages> images;       ///< decoded images of the project (nullopt: none or failed)
    std::vector<ProjectImage> loadedImageList; ///< what `images` was decoded from
    std::filesystem::path loadedBaseDir;
    std::optional<Project> renderedProject;       ///< what the result texture shows
    bool renderedPreview = false;                 ///< ... drawn as a drag preview (no MSAA)
    std::optional<Project> renderedSourceProject; ///< what the source texture shows
    FrameStats stats;
    std::vector<std::string> mirrored; ///< flow mapping: features that drop out of the shown frame (their map mirrors)
    GlTimings timings;
    double warpMs = 0.0;
    double frameMs = 0.0;          ///< one frame's work: pictures, panels, present (not the wait for input)
    double uiMs = 0.0;             ///< building the panels (includes the commands a drag runs)
    double presentMs = 0.0;        ///< ImGui's draw and the buffer swap
    std::uint64_t resultDraws = 0; ///< how many times the result was drawn (for SIMPLICIA_FRAME_LOG)

    // Overlays, computed with the result when they are on.
    bool showHandles = true;
    bool showGrid = false;
    bool showFolds = true;
    std::vector<Vec2> gridLines;     ///< pairs of canvas points
    std::vector<Vec2> foldTriangles; ///< triples of canvas points
    std::vector<Vec2> foldMarks;     ///< centres of the 24 px canvas cells with folded triangles (ringed)
    WarpCache overlayCache;          ///< the renderer's lattice, for outlining folded triangles

    // Canvas interaction.
    Tool tool = Tool::Select;
    ViewMode viewMode = ViewMode::SideBySide;
    View view;
    bool fitPending = true;      ///< fit the view at the next draw ...
    bool fitWholeCanvas = false; ///< ... to the whole canvas (Shift+F), else to the face when there is one (F)
    bool viewFitted = false;     ///< the view is a fit (a new pane size, as Tab gives, fits it again) ...
    Vec2 fittedPaneSize{0.0};    ///< ... of a pane this size; zoom, pan and 1:1 end it
    Vec2 paneSize{0.0};
    Vec2 sourcePaneMin{-1.0}; ///< screen top-left of each pane this frame (-1: not shown)
    Vec2 resultPaneMin{-1.0};
    int sourceImage = 0; ///< index into project.images shown in the source pane
    std::vector<std::string> selection;
    std::set<std::string> hiddenGroups; ///< groups whose simplices the canvas does not show (view state, not saved)
    std::set<std::string> lockedGroups; ///< groups whose handles the canvas does not let move or select
    std::vector<Vec2> pending;          ///< canvas points of the feature being placed
    std::string placingSourceFor;       ///< non-empty: the clicks place this feature's source on the shown image
    std::optional<HandleHit> hover;
    std::optional<HandleHit> drag;
    std::uint64_t dragId = 0;
    Vec2 dragGrab{0.0};                  ///< handle position minus the mouse, in canvas pixels
    bool dragWhole = false;              ///< Shift+drag: the handle's whole simplex moves
    Vec2 dragStartPoint{0.0};            ///< canvas point where a whole-simplex drag started
    std::vector<Vec2> dragStartVertices; ///< the simplex's vertices then (image pixels for a source)
    std::optional<Vec2> boxStart;        ///< canvas point where a box selection started
    Pane boxPane = Pane::Source;
    std::uint64_t widgetDragId = 0;     ///< the undo step of the numeric field being dragged (0: none)
    unsigned widgetActiveId = 0;        ///< ... and its ImGui item: another item starts another step
    std::optional<HeldField> heldField; ///< a value being typed into a numeric field
    char idField[256] = {};             ///< the properties panel's id and group fields
    char groupField[256] = {};
    std::string fieldsShow; ///< the feature id and group the fields were filled from
    bool panning = false;
    double mirrorAxis = -1.0; ///< canvas x; < 0: the canvas centre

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
/// e.sourceImage clamped to the project's images (a command in this frame may have removed one); 0 without images.
inline int shownImageIndex(const Editor& e)
{
    const int n = static_cast<int>(e.doc.project().images.size());
    return e.sourceImage < 0 || e.sourceImage >= n ? 0 : e.sourceImage;
}
/// Hidden features are not drawn on the canvas; locked ones are drawn but cannot be dragged or box-selected there.
inline bool featureHidden(const Editor& e, const Feature& f)
{
    return e.hiddenGroups.count(f.group) > 0;
}
inline bool featureLocked(const Editor& e, const Feature& f)
{
    return e.lockedGroups.count(f.group) > 0;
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
