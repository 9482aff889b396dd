#pragma once
// The parts the Editor (editor_state.h) is made of, one state struct per room: the timeline, the canvas (view and
// interaction), the pictures, the export dialog, faces and recovery. A part that belongs to the open document
// resets itself for a new one (reset()); its preferences (tools, overlays, playback options) stay.
#include "core/frame.h"
#include "core/project.h"
#include "core/warp_cache.h"
#include "render/gl_renderer.h"
#include "ui/commands.h"
#include "ui/curves.h"
#include "ui/export_job.h"
#include "ui/view.h"
#include "video/clip_frames.h"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace simplicia::ui {

struct FoldScan;      // panel_export.cpp
struct FaceDetectJob; // panel_face.cpp

enum class Tool { Select, Point, Line, Triangle };
enum class ViewMode { SideBySide, Source, Result };
/// Which picture a canvas pane shows: the source image with its sources, or the live result with its targets.
enum class Pane { Source, Result };

/// A vertex handle under the mouse or being dragged.
struct HandleHit {
    VertexRef ref;
    Pane pane = Pane::Source;
};

/// A key being dragged in time.
struct KeyDrag {
    TrackRef track = kBlendTrack;
    double time = 0.0;    ///< where the key is now
    std::uint64_t id = 0; ///< the drag's undo step
};

/// The timeline (panel_timeline.cpp): playback, the selected and the copied key, a key dragged in time, the key
/// menu and the curve view.
struct TimelineState {
    bool playing = false;
    bool loop = true;
    bool autoKey = true;           ///< moving a target at a time without a key adds one there
    bool onionSkin = false;        ///< the previous and next keys' targets, faint, in the result pane
    double playOrigin = 0.0;       ///< the time playback started from
    double playStartSeconds = 0.0; ///< glfwGetTime() then; the playhead follows the wall clock
    std::optional<std::pair<TrackRef, double>> selectedKey; ///< track and key time
    std::optional<KeyClip> keyClip;                         ///< the key Ctrl+C copied
    bool showCurves = false; ///< the timeline shows the warp and dissolve curves instead of the tracks
    TimelineCurves curves;   ///< ... computed for this project and selection
    std::optional<Project> curveProject;
    std::vector<std::string> curveSelection;
    std::optional<KeyDrag> keyDrag;
    bool scrubbing = false;
    TrackRef keyMenuTrack = kBlendTrack; ///< the key the right-click menu edits
    double keyMenuTime = 0.0;
    std::uint64_t fieldDragId = 0; ///< the undo step of the fps / duration field being dragged
    double loggedTime = -1.0;      ///< --test-log: the playhead last printed

    /// A new document: stopped, no key selected or dragged (the options and the copied key stay).
    void reset()
    {
        playing = false;
        selectedKey.reset();
        keyDrag.reset();
    }
};

/// A handle being dragged: which one, the drag's undo step, and where the drag started.
struct HandleDrag {
    HandleHit handle;
    std::uint64_t id = 0;            ///< the drag's undo step
    Vec2 grab{0.0};                  ///< handle position minus the mouse, in canvas pixels
    bool whole = false;              ///< Shift+drag: the handle's whole simplex moves
    Vec2 startPoint{0.0};            ///< canvas point where the drag started
    std::vector<Vec2> startVertices; ///< the simplex's vertices then (image pixels for a source)
};

/// The canvas (panel_canvas.cpp, canvas_input.cpp): the view of both panes, what they show, the tools and what
/// the mouse is doing (a handle drag, a box selection, a pan, a feature being placed).
struct CanvasState {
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
    int sourceImage = 0;      ///< index into project.images shown in the source pane
    double mirrorAxis = -1.0; ///< canvas x; < 0: the canvas centre
    bool showHandles = true;
    bool showGrid = false;
    bool showFolds = true;
    std::set<std::string> hiddenGroups; ///< groups whose simplices the canvas does not show (view state, not saved)
    std::set<std::string> lockedGroups; ///< groups whose handles the canvas does not let move or select

    std::vector<Vec2> pending;    ///< canvas points of the feature being placed
    std::string placingSourceFor; ///< non-empty: the clicks place this feature's source on the shown image
    std::optional<HandleHit> hover;
    std::optional<HandleDrag> drag;
    std::optional<Vec2> boxStart; ///< canvas point where a box selection started
    Pane boxPane = Pane::Source;
    bool panning = false;

    /// A new document: nothing placed, hovered or dragged, the first image shown, fitted to its face at the next
    /// draw, every group shown and unlocked (the tool, view mode and overlays stay).
    void reset()
    {
        pending.clear();
        placingSourceFor.clear();
        hover.reset();
        drag.reset();
        sourceImage = 0;
        fitPending = true;
        fitWholeCanvas = false;
        hiddenGroups.clear();
        lockedGroups.clear();
    }
};

/// The pictures (editor_pictures.cpp): the result renderer draws the live warp, the source renderer the chosen
/// image unwarped; the overlays are computed with the result when they are on. Footage is opened once with the
/// images (`clips`, one reader per video image) and brought to the playhead's frame before a draw when the time
/// changed: only a video image whose frame changes is decoded (forward reads; a jump seeks) and uploaded again.
struct Pictures {
    std::unique_ptr<GlRenderer> resultRenderer;
    std::unique_ptr<GlRenderer> sourceRenderer;
    std::optional<ProjectImages> images;            ///< decoded images of the project (nullopt: none or failed)
    std::unique_ptr<video::ClipFrames> clips;       ///< the footage of the video images (null: the project has none)
    double framesTime = -1.0;                       ///< the time `images` holds the video frames of
    std::string frameError;                         ///< the last footage read that failed (said once)
    std::vector<std::int64_t> renderedSourceFrames; ///< the video frames the source texture shows
    std::uint64_t framesDecoded = 0;                ///< video frames decoded since the project's images loaded
    std::vector<ProjectImage> loadedImageList;      ///< what `images` was decoded from
    std::filesystem::path loadedBaseDir;
    std::optional<Project> renderedProject;       ///< what the result texture shows ...
    double renderedTime = -1.0;                   ///< ... at this time
    bool renderedPreview = false;                 ///< ... drawn as a drag preview (no MSAA)
    std::optional<Project> renderedSourceProject; ///< what the source texture shows
    FrameStats stats;
    std::vector<std::string> mirrored; ///< flow mapping: features that drop out of the shown frame (their map mirrors)
    GlTimings timings;
    double warpMs = 0.0;
    std::uint64_t resultDraws = 0; ///< how many times the result was drawn (for SIMPLICIA_FRAME_LOG)

    std::vector<Vec2> gridLines;     ///< pairs of canvas points
    std::vector<Vec2> foldTriangles; ///< triples of canvas points
    std::vector<Vec2> foldMarks;     ///< centres of the 24 px canvas cells with folded triangles (ringed)
    WarpCache overlayCache;          ///< the renderer's lattice, for outlining folded triangles

    /// A new document: both pictures are drawn again (the decoded images stay until the image list changes).
    void reset()
    {
        renderedProject.reset();
        renderedSourceProject.reset();
        renderedTime = -1.0;
        renderedSourceFrames.clear();
    }
};

/// What the export dialog asks before it starts: a project without duration (a one-frame video, or a still?),
/// an output that exists (replace it?).
enum class ExportQuestion { None, NoDuration, Replace };

/// The export dialog (panel_export.cpp) and the export it runs.
struct ExportDialogState {
    bool open = false;
    bool still = false; ///< the dialog exports the current frame
    int format = 0;     ///< video: mp4, webm, gif, png sequence; still: png, jpg, tif, exr
    char path[1024] = {};
    int width = 0;
    int height = 0;
    double fps = 0.0;
    int quality = 75;
    std::unique_ptr<ExportJob> job;
    bool reported = false;                          ///< the finished job's result went to the status bar
    std::int64_t logged = -1;                       ///< --test-log: the progress last printed
    ExportQuestion question = ExportQuestion::None; ///< asked in place of the Export button
    int questionFrame = 0;                  ///< the ImGui frame it was asked in (its keys answer from the next one)
    bool confirmedNoDuration = false;       ///< a one-frame video of a project without duration was asked for
    std::filesystem::path confirmedReplace; ///< the existing output the user chose to replace
    std::string noticeLogged;               ///< --test-log: the size notice last printed
    std::shared_ptr<FoldScan> foldScan;     ///< the clip's folded triangles per frame
    bool foldScanLogged = false;
};

/// Faces (panel_face.cpp).
struct FaceState {
    std::shared_ptr<FaceDetectJob> job;        ///< "Detect face" running in the background
    std::optional<std::vector<Vec2>> meanFace; ///< dlib's mean face, read once
    std::string meanFaceError;                 ///< why it could not be read (names libdlib-data)
    bool sectionOpen = false;                  ///< the Properties panel's Face section is unfolded
    bool keyAtPlayhead = true;                 ///< the sliders key at the playhead (animated projects)
};

/// Autosave and recovery (recovery.h).
struct RecoveryState {
    double lastAutosave = -1.0;       ///< steady-clock seconds of the last autosave (< 0: none yet)
    std::optional<Project> autosaved; ///< what the recovery file holds
    std::optional<Project> offer;     ///< a recovered project the start-up prompt offers
    bool promptPending = false;
};

} // namespace simplicia::ui
