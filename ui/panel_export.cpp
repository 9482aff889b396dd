// The export dialog: a clip (MP4, WebM, GIF, PNG sequence) or the current frame (PNG, JPEG, TIFF, EXR), with size,
// fps, quality and path. The work is `simplicia render` of a snapshot of the project, run by ExportJob in a child
// process watched by a worker thread (export_job.h), so the frames are those of `simplicia render` and the editor
// stays responsive; progress, ETA and cancel are shown here.
#include "ui/editor_state.h"
#include "ui/imgui_util.h"

#include <GLFW/glfw3.h>

#include "core/forward_grid.h"
#include "core/frame.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace simplicia::ui {

namespace {

constexpr const char* kVideoFormats[] = {"MP4 (H.264)", "WebM (VP9)", "GIF", "PNG sequence"};
constexpr const char* kStillFormats[] = {"PNG", "JPEG", "TIFF", "EXR"};

std::string defaultOutput(const Editor& e, bool still, int format)
{
    const std::filesystem::path& path = e.doc.path();
    const std::filesystem::path folder = path.empty() ? e.doc.project().baseDir : path.parent_path();
    std::string stem = path.empty() ? std::string("untitled") : path.filename().string();
    if (const std::size_t dot = stem.find('.'); dot != std::string::npos && dot > 0) {
        stem.resize(dot);
    }
    if (still) {
        static constexpr const char* kExt[] = {".png", ".jpg", ".tif", ".exr"};
        char frame[32];
        std::snprintf(frame, sizeof frame, "-frame%04lld", static_cast<long long>(currentFrame(e)));
        return (folder / (stem + frame + kExt[format])).string();
    }
    static constexpr const char* kExt[] = {".mp4", ".webm", ".gif", ""};
    if (format == 3) {
        return (folder / (stem + "-frames") / "frame_%04d.png").string();
    }
    std::filesystem::path out = folder / (stem + kExt[format]);
    // A project made from footage is often named after it (clip.mp4 -> clip.simplicia.json): its default output
    // must not be the footage itself.
    for (const ProjectImage& img : e.doc.project().images) {
        std::error_code ec;
        const std::filesystem::path image = e.doc.project().resolvedImagePath(img);
        if (std::filesystem::weakly_canonical(image, ec) == std::filesystem::weakly_canonical(out, ec)) {
            out = folder / (stem + "-edit" + kExt[format]);
        }
    }
    return out.string();
}

std::string clockText(double seconds)
{
    const auto s = static_cast<long long>(std::max(seconds, 0.0) + 0.5);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%lld:%02lld", s / 60, s % 60);
    return buf;
}

/// A PNG sequence's file for frame k: the pattern's one %d (with an optional 0-padded width) filled in.
std::string sequenceFile(const std::string& pattern, long long k)
{
    const std::size_t percent = pattern.find('%');
    if (percent == std::string::npos) {
        return pattern;
    }
    std::size_t end = percent + 1;
    int width = 0;
    while (end < pattern.size() && pattern[end] >= '0' && pattern[end] <= '9') {
        width = width * 10 + (pattern[end] - '0');
        ++end;
    }
    if (end >= pattern.size() || pattern[end] != 'd') {
        return pattern;
    }
    std::string number = std::to_string(k);
    if (static_cast<int>(number.size()) < width) {
        number.insert(0, static_cast<std::size_t>(width) - number.size(), '0');
    }
    return pattern.substr(0, percent) + number + pattern.substr(end + 1);
}

/// The file an export would replace: the output, or a PNG sequence's first frame. Empty when there is none.
std::filesystem::path existingOutput(const Editor& e)
{
    const bool sequence = !e.exportDialog.still && e.exportDialog.format == 3;
    const std::filesystem::path file = sequence ? std::filesystem::path(sequenceFile(e.exportDialog.path, 0))
                                                : std::filesystem::path(e.exportDialog.path);
    std::error_code ec;
    return std::filesystem::exists(file, ec) ? file : std::filesystem::path();
}

/// The encoded size of a video format that pads odd sizes (H.264 and VP9 in yuv420p), else the size itself.
void encodedSize(const Editor& e, int& width, int& height)
{
    width = e.exportDialog.width > 0 ? e.exportDialog.width : canvasWidth(e);
    height = e.exportDialog.height > 0 ? e.exportDialog.height : canvasHeight(e);
    if (!e.exportDialog.still && (e.exportDialog.format == 0 || e.exportDialog.format == 1)) {
        width = (width + 1) / 2 * 2;
        height = (height + 1) / 2 * 2;
    }
}

void logExport(const Editor& e, const std::string& line)
{
    testLog(e, "export %s\n", line.c_str());
}

} // namespace

/// The folded triangles of every frame the export would write, counted on the lattice the export builds (the
/// clip-wide adaptive grid of `simplicia render`, moved by the forward field or the flow), a few frames per editor
/// frame while the dialog is open.
struct FoldScan {
    Project project;                 ///< what was scanned, with the export's fps
    std::int64_t next = 0;           ///< the next frame to count
    std::vector<std::int64_t> folds; ///< per frame
    WarpCache cache{GridKind::Adaptive, 0.25, true};
    bool done() const { return next >= project.frameCount(); }
};

namespace {

/// Counts frames for about `budgetMs` (at least one frame).
void advanceFoldScan(Editor& e, double budgetMs)
{
    Project wanted = e.doc.project();
    wanted.fps = e.exportDialog.fps > 0.0 ? e.exportDialog.fps : wanted.fps;
    if (!e.pictures.images || wanted.defaults.mapping == Mapping::Inverse) {
        e.exportDialog.foldScan.reset(); // no grid to fold (the inverse mapping draws per pixel)
        return;
    }
    if (!e.exportDialog.foldScan || e.exportDialog.foldScan->project != wanted ||
        e.exportDialog.foldScan->project.baseDir != wanted.baseDir) {
        e.exportDialog.foldScan = std::make_shared<FoldScan>();
        e.exportDialog.foldScan->project = std::move(wanted);
        e.exportDialog.foldScanLogged = false;
    }
    FoldScan& scan = *e.exportDialog.foldScan;
    const auto start = std::chrono::steady_clock::now();
    while (!scan.done()) {
        std::int64_t folded = 0;
        for (const ImageLayer& layer : frameLayers(scan.project, scan.project.frameTime(scan.next))) {
            folded += countFoldedTriangles(scan.cache.grid(scan.project, *e.pictures.images, layer));
        }
        scan.folds.push_back(folded);
        ++scan.next;
        if (std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() > budgetMs) {
            break;
        }
    }
}

/// "75-88, 90" for the frames with folds.
std::string frameRanges(const std::vector<std::int64_t>& folds, std::size_t maxRanges)
{
    std::string out;
    std::size_t ranges = 0;
    for (std::size_t k = 0; k < folds.size(); ++k) {
        if (folds[k] == 0 || (k > 0 && folds[k - 1] > 0)) {
            continue;
        }
        std::size_t last = k;
        while (last + 1 < folds.size() && folds[last + 1] > 0) {
            ++last;
        }
        if (++ranges > maxRanges) {
            out += ", ...";
            break;
        }
        if (!out.empty()) {
            out += ", ";
        }
        out += std::to_string(k);
        if (last > k) {
            out += '-';
            out += std::to_string(last);
        }
    }
    return out;
}

/// The fold warning of the dialog: how many frames of the clip fold, which, and how badly.
void drawFoldWarning(Editor& e)
{
    if (e.exportDialog.still) {
        if (e.pictures.stats.folded > 0) {
            ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.35f, 1.0f),
                               "This frame has %lld folded triangles (ringed in red "
                               "in the result pane).",
                               static_cast<long long>(e.pictures.stats.folded));
        }
        return;
    }
    advanceFoldScan(e, 6.0);
    if (!e.exportDialog.foldScan) {
        return;
    }
    const FoldScan& scan = *e.exportDialog.foldScan;
    if (!scan.done()) {
        ImGui::TextDisabled("Looking for folds: frame %lld of %lld...", static_cast<long long>(scan.next),
                            static_cast<long long>(scan.project.frameCount()));
        return;
    }
    const auto folding = std::count_if(scan.folds.begin(), scan.folds.end(), [](std::int64_t f) { return f > 0; });
    const auto worst = std::max_element(scan.folds.begin(), scan.folds.end());
    const std::string ranges = frameRanges(scan.folds, 6);
    if (!e.exportDialog.foldScanLogged) {
        e.exportDialog.foldScanLogged = true;
        logExport(e, "folds " + std::to_string(folding) + " of " + std::to_string(scan.folds.size()) + " frames" +
                         (folding > 0 ? ": " + ranges : std::string()));
    }
    if (folding == 0) {
        ImGui::TextDisabled("No frame folds.");
        return;
    }
    const auto worstFrame = static_cast<std::int64_t>(worst - scan.folds.begin());
    ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + 540.0f);
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.35f, 1.0f),
                       "%lld of %zu frames fold: frames %s (up to %lld folded triangles, at frame %lld). The video "
                       "will show them.",
                       static_cast<long long>(folding), scan.folds.size(), ranges.c_str(),
                       static_cast<long long>(*worst), static_cast<long long>(worstFrame));
    ImGui::PopTextWrapPos();
    if (ImGui::SmallButton("Show the worst frame")) {
        seekFrame(e, static_cast<std::int64_t>(std::llround(scan.project.frameTime(worstFrame) * e.doc.project().fps)));
    }
    tooltip("Moves the playhead there: the result pane rings the folds in red");
}

/// Starts the export, or asks first: a project without a duration (a one-frame video, or a still?), an output
/// that exists (replace it?).
void startExport(Editor& e)
{
    if (!e.exportDialog.still && !(e.doc.project().duration > 0.0) && !e.exportDialog.confirmedNoDuration) {
        e.exportDialog.question = ExportQuestion::NoDuration;
        e.exportDialog.questionFrame = ImGui::GetFrameCount();
        logExport(e, "question no-duration");
        return;
    }
    const std::filesystem::path existing = existingOutput(e);
    if (!existing.empty() && e.exportDialog.confirmedReplace != existing) {
        e.exportDialog.question = ExportQuestion::Replace;
        e.exportDialog.questionFrame = ImGui::GetFrameCount();
        logExport(e, "question replace " + existing.string());
        return;
    }
    e.exportDialog.question = ExportQuestion::None;
    ExportRequest request;
    request.output = e.exportDialog.path;
    request.width =
        e.exportDialog.width == canvasWidth(e) && e.exportDialog.height == canvasHeight(e) ? 0 : e.exportDialog.width;
    request.height = request.width == 0 ? 0 : e.exportDialog.height;
    request.fps = e.exportDialog.fps == e.doc.project().fps ? 0.0 : e.exportDialog.fps;
    request.quality = e.exportDialog.quality;
    request.still = e.exportDialog.still;
    request.time = e.time;
    std::error_code ec;
    if (request.output.has_parent_path() && !e.exportDialog.still && e.exportDialog.format == 3) {
        std::filesystem::create_directories(request.output.parent_path(), ec);
    }
    if (!e.exportDialog.job) {
        e.exportDialog.job = std::make_unique<ExportJob>();
    }
    std::string error;
    if (!e.exportDialog.job->start(e.doc.project(), request, error)) {
        showError(e, "Cannot export: " + error);
    } else {
        e.exportDialog.reported = false;
        e.status = "exporting " + request.output.string();
        logExport(e, std::string("started ") + (e.exportDialog.still ? "still " : "video ") + request.output.string());
    }
}

/// A key answering the dialog's question: not in the frame it was asked (the Enter that asked it).
bool answerKey(const Editor& e, int key)
{
    return ImGui::GetFrameCount() > e.exportDialog.questionFrame && ImGui::IsKeyPressed(key, false);
}

/// The question in place of the Export button; true while one is asked.
bool drawQuestion(Editor& e)
{
    if (e.exportDialog.question == ExportQuestion::None) {
        return false;
    }
    const ImVec4 ask(1.0f, 0.8f, 0.3f, 1.0f);
    if (e.exportDialog.question == ExportQuestion::NoDuration) {
        ImGui::TextColored(ask, "The project has no duration (0 s), so its clip is one frame.");
        ImGui::TextUnformatted("Set a duration in the timeline for an animation. Export now:");
        const bool still =
            ImGui::Button("The frame as a PNG still (Enter)", ImVec2(250.0f, 0.0f)) || answerKey(e, GLFW_KEY_ENTER);
        ImGui::SameLine();
        const bool video = ImGui::Button("A one-frame video", ImVec2(150.0f, 0.0f));
        logWidget(e, "export-one-frame-video");
        ImGui::SameLine();
        const bool cancel = ImGui::Button("Cancel (Esc)", ImVec2(110.0f, 0.0f)) || answerKey(e, GLFW_KEY_ESCAPE);
        if (still) {
            e.exportDialog.question = ExportQuestion::None;
            openExport(e, true); // the dialog becomes Export frame, PNG
            startExport(e);
            if (e.exportDialog.job && e.exportDialog.job->running()) {
                e.status = "the project has no duration: exporting the frame as a PNG still, " +
                           std::string(e.exportDialog.path);
            }
        } else if (video) {
            e.exportDialog.question = ExportQuestion::None;
            e.exportDialog.confirmedNoDuration = true;
            startExport(e);
        } else if (cancel) {
            e.exportDialog.question = ExportQuestion::None;
        }
        return true;
    }
    const std::filesystem::path existing = existingOutput(e);
    ImGui::TextColored(ask, "%s exists.", existing.filename().string().c_str());
    const bool replace = ImGui::Button("Replace it (Enter)", ImVec2(150.0f, 0.0f)) || answerKey(e, GLFW_KEY_ENTER);
    ImGui::SameLine();
    const bool cancel = ImGui::Button("Cancel (Esc)", ImVec2(110.0f, 0.0f)) || answerKey(e, GLFW_KEY_ESCAPE);
    if (replace) {
        e.exportDialog.confirmedReplace = existing;
        startExport(e);
    } else if (cancel) {
        e.exportDialog.question = ExportQuestion::None;
    }
    return true;
}

} // namespace

void openExport(Editor& e, bool still)
{
    if (e.doc.project().images.empty()) {
        showError(e, "Nothing to export: the project has no image");
        return;
    }
    if (!e.exportDialog.open || e.exportDialog.still != still) {
        e.exportDialog.still = still;
        e.exportDialog.format = 0;
        const std::string out = defaultOutput(e, still, 0);
        std::snprintf(e.exportDialog.path, sizeof e.exportDialog.path, "%s", out.c_str());
        e.exportDialog.width = canvasWidth(e);
        e.exportDialog.height = canvasHeight(e);
        e.exportDialog.fps = e.doc.project().fps;
    }
    e.exportDialog.open = true;
    logExport(e, std::string("dialog opened ") + (still ? "still " : "video ") + e.exportDialog.path);
    e.exportDialog.question = ExportQuestion::None;
    e.exportDialog.confirmedNoDuration = false;
    e.exportDialog.confirmedReplace.clear();
}

void drawExportDialog(Editor& e)
{
    ExportJob* job = e.exportDialog.job.get();
    if (job != nullptr && job->finished() && !e.exportDialog.reported) {
        e.exportDialog.reported = true;
        const std::string r = job->result();
        e.status = r.empty() ? std::string("exported ") + e.exportDialog.path : "export: " + r;
        testLog(e, "export done %s\n", r.empty() ? "ok" : r.c_str());
        if (!r.empty() && r != "cancelled") {
            showError(e, "Export failed: " + r);
        }
    }
    if (!e.exportDialog.open) {
        return;
    }
    ImGui::SetNextWindowSize(ImVec2(560.0f, 0.0f), ImGuiCond_Appearing);
    ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    const char* title = e.exportDialog.still ? "Export frame###export" : "Export video###export";
    if (ImGui::Begin(title, &e.exportDialog.open, ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_AlwaysAutoResize)) {
        const bool busy = job != nullptr && job->running();
        const bool asking = e.exportDialog.question != ExportQuestion::None;
        ImGui::BeginDisabled(busy || asking);
        const auto& formats = e.exportDialog.still ? kStillFormats : kVideoFormats;
        const int before = e.exportDialog.format;
        ImGui::SetNextItemWidth(200.0f);
        ImGui::Combo("format", &e.exportDialog.format, formats, 4);
        if (e.exportDialog.format != before) {
            const std::string out = defaultOutput(e, e.exportDialog.still, e.exportDialog.format);
            std::snprintf(e.exportDialog.path, sizeof e.exportDialog.path, "%s", out.c_str());
        }
        ImGui::SetNextItemWidth(440.0f);
        ImGui::InputText("path", e.exportDialog.path, sizeof e.exportDialog.path);
        tooltip("A PNG sequence is a pattern DIR/frame_%04d.png (numbered by frame)");
        int size[2] = {e.exportDialog.width, e.exportDialog.height};
        ImGui::SetNextItemWidth(200.0f);
        if (ImGui::InputInt2("size (px)", size)) {
            e.exportDialog.width = std::clamp(size[0], 0, 16384);
            e.exportDialog.height = std::clamp(size[1], 0, 16384);
        }
        tooltip("The canvas is scaled to fit and letterboxed; 0 x 0: the canvas size");
        int encodedW = 0;
        int encodedH = 0;
        encodedSize(e, encodedW, encodedH);
        const int askedW = e.exportDialog.width > 0 ? e.exportDialog.width : canvasWidth(e);
        const int askedH = e.exportDialog.height > 0 ? e.exportDialog.height : canvasHeight(e);
        if (encodedW != askedW || encodedH != askedH) {
            ImGui::TextColored(
                ImVec4(1.0f, 0.8f, 0.3f, 1.0f),
                "%d x %d is encoded as %d x %d: %s in yuv420p needs even sizes (a padding row or column).", askedW,
                askedH, encodedW, encodedH, e.exportDialog.format == 0 ? "H.264" : "VP9");
            char note[96];
            std::snprintf(note, sizeof note, "notice even %dx%d %dx%d", askedW, askedH, encodedW, encodedH);
            if (e.exportDialog.noticeLogged != note) {
                e.exportDialog.noticeLogged = note;
                logExport(e, note);
            }
        }
        if (e.exportDialog.still) {
            ImGui::Text("frame %lld, t = %.3f s", static_cast<long long>(currentFrame(e)), e.time);
        } else {
            ImGui::SetNextItemWidth(200.0f);
            ImGui::InputDouble("fps", &e.exportDialog.fps, 0.0, 0.0, "%.3f");
            e.exportDialog.fps = std::clamp(e.exportDialog.fps, 0.0, 1000.0);
            ImGui::SetNextItemWidth(200.0f);
            ImGui::SliderInt("quality", &e.exportDialog.quality, 0, 100);
            tooltip("0-100, 100 best (for MP4: CRF = round(51 - 0.41 q))");
            if (!(e.doc.project().duration > 0.0)) {
                ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f),
                                   "The project has no duration: the clip is one frame (set one in the timeline).");
            }
        }
        ImGui::EndDisabled();
        drawFoldWarning(e);
        ImGui::Separator();
        if (busy) {
            const std::int64_t total = job->total();
            const std::int64_t done = job->done();
            if (testLogging(e) && done != e.exportDialog.logged) {
                e.exportDialog.logged = done;
                testLog(e, "export progress %lld/%lld\n", static_cast<long long>(done), static_cast<long long>(total));
            }
            const float fraction =
                total > 0 ? static_cast<float>(static_cast<double>(done) / static_cast<double>(total)) : 0.0f;
            char overlay[96];
            const double elapsed = job->elapsed();
            const double eta = done > 0 ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
            std::snprintf(overlay, sizeof overlay, "%lld / %lld frames, ETA %s", static_cast<long long>(done),
                          static_cast<long long>(total), done > 0 ? clockText(eta).c_str() : "...");
            ImGui::ProgressBar(fraction, ImVec2(440.0f, 0.0f), overlay);
            if (ImGui::Button("Cancel", ImVec2(120.0f, 0.0f))) {
                job->cancel();
            }
        } else if (!drawQuestion(e)) {
            if (job != nullptr && job->finished()) {
                const std::string r = job->result();
                ImGui::TextUnformatted(r.empty() ? "Done." : r.c_str());
            }
            const bool focused = ImGui::IsWindowFocused(ImGuiFocusedFlags_RootAndChildWindows);
            const bool enter = focused && !ImGui::GetIO().WantTextInput && ImGui::IsKeyPressed(GLFW_KEY_ENTER, false);
            if (ImGui::Button("Export (Enter)", ImVec2(140.0f, 0.0f)) || enter) {
                startExport(e);
            }
            ImGui::SameLine();
            if (ImGui::Button("Close (Esc)", ImVec2(120.0f, 0.0f))) {
                e.exportDialog.open = false;
            }
        }
        // Esc closes the dialog (an export goes on: the status bar reports it), unless it answers a question or
        // leaves a text field.
        if (!asking && ImGui::IsWindowFocused(ImGuiFocusedFlags_RootAndChildWindows) && !ImGui::GetIO().WantTextInput &&
            ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false)) {
            e.exportDialog.open = false;
        }
        if (!e.exportDialog.open) {
            logExport(e, "dialog closed");
        }
    }
    ImGui::End();
}

} // namespace simplicia::ui
