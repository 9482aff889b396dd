#pragma once
// Export: a project rendered to a still, an image sequence or a video, optionally with the warp as UV maps
// (docs/video.md). One library call behind both `simplicia render` and the editor's export dialog, so both write
// the same bytes. First planExport checks everything that can be checked before the first pixel (an ExportPlan or
// one error line), then runExport renders and writes, reporting progress and stopping when asked.
#include "core/expected.h"
#include "core/project.h"
#include "video/video_encoder.h"

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

namespace simplicia {

/// What to export: the options of `simplicia render`, as its command line gives them (docs/video.md). Errors
/// name the option ("--frames 3-1: ...").
struct ExportOptions {
    std::string output;             ///< .png .jpg .tif .exr (a still), DIR/frame_%04d.png (a sequence), .mp4 ...
    std::optional<double> time;     ///< a still's time in seconds (default 0)
    std::optional<long long> frame; ///< or its frame index
    std::string frames;             ///< "A-B" of a sequence or video (default all)
    std::string size;               ///< "WxH": the canvas scaled to fit and letterboxed (default the canvas)
    std::optional<double> fps;      ///< overrides the project's
    int quality = video::kDefaultQuality;
    std::string preset = "medium"; ///< x264 preset
    std::string audio;             ///< audio file to mux (.mp4, .webm); default: the first video image's sound
    bool noAudio = false;          ///< no sound, not even the footage's
    std::string stmap;             ///< UV maps: FILE.exr for a still, DIR/uv_%04d.exr for a sequence or video
    std::string backend = "auto";  ///< auto, gl or cpu (makeFrameRenderer)
    bool stats = false;            ///< a line per frame (triangles, folds, time) through ExportCallbacks::log
    bool quiet = false;            ///< no notices (the padding note, the GL fallback)
};

/// A printf-style frame number in a path: exactly one %d, %Nd or %0Nd, and no other '%'.
struct FramePattern {
    std::string prefix;
    std::string suffix;
    int width = 0;
    bool zero = false;

    std::string format(std::int64_t k) const;
};

enum class OutputKind { Still, Sequence, Video };

/// An export checked and resolved: the output's kind, frames and size. Made by planExport only.
struct ExportPlan {
    ExportOptions options;
    Project project;    ///< with --fps applied
    std::string source; ///< the project's name in messages (its file, as given)
    OutputKind kind = OutputKind::Still;
    std::optional<FramePattern> pattern; ///< a sequence's frame files
    video::VideoFormat videoFormat = video::VideoFormat::Mp4;
    std::int64_t first = 0; ///< frames first..last (a sequence or video)
    std::int64_t last = 0;
    double stillTime = 0.0;
    int width = 0; ///< output size (the canvas, or --size)
    int height = 0;
    std::optional<FramePattern> stmapPattern;
};

/// Checks the options against the project and resolves them; `source` names the project in messages. Reads the
/// first image's header (the canvas size may come from it) and checks --audio; writes nothing, but clears stale
/// temporaries (core/file_io.h) from the output folders. Errors are one line.
Expected<ExportPlan> planExport(Project project, std::string source, ExportOptions options);

struct ExportCallbacks {
    /// After each unit of work: `done` of `total` (frames, plus a GIF's palette samples), first with done = 0
    /// when the renderer, the images and the encoder are ready. Called on the exporting thread.
    std::function<void(std::int64_t done, std::int64_t total)> progress;
    /// Checked between frames; when set, the export stops, leaving what a cancel leaves (docs/video.md).
    const std::atomic<bool>* cancel = nullptr;
    /// Lines for stderr: the padding note, --stats lines (already formatted; none when quiet).
    std::function<void(const std::string& line)> log;
    /// Once, before the first frame: the renderer that draws ("gl" or "cpu", FrameRenderer::name), for the progress
    /// line. --stats also logs it with the reason `auto` chose it.
    std::function<void(const std::string& name)> renderer;
};

enum class ExportOutcome { Done, Cancelled };

struct ExportError {
    std::string message;
    /// The export failed midway (an encoder or a write failed after frames were rendered), rather than being
    /// refused before any output: `simplicia render` exits 1 for these, 2 for the others.
    bool midway = false;
};

/// Renders and writes the plan. A still or a video appears complete or not at all (AtomicFile); a sequence's
/// frames appear one by one, each complete. Cancelled, a video leaves nothing and a sequence the frames it
/// finished.
std::expected<ExportOutcome, ExportError> runExport(const ExportPlan& plan, const ExportCallbacks& callbacks);

} // namespace simplicia
