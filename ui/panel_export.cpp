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
    return (folder / (stem + kExt[format])).string();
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
    const bool sequence = !e.exportStill && e.exportFormat == 3;
    const std::filesystem::path file =
        sequence ? std::filesystem::path(sequenceFile(e.exportPath, 0)) : std::filesystem::path(e.exportPath);
    std::error_code ec;
    return std::filesystem::exists(file, ec) ? file : std::filesystem::path();
}

/// The encoded size of a video format that pads odd sizes (H.264 and VP9 in yuv420p), else the size itself.
void encodedSize(const Editor& e, int& width, int& height)
{
    width = e.exportWidth > 0 ? e.exportWidth : canvasWidth(e);
    height = e.exportHeight > 0 ? e.exportHeight : canvasHeight(e);
    if (!e.exportStill && (e.exportFormat == 0 || e.exportFormat == 1)) {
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
    wanted.fps = e.exportFps > 0.0 ? e.exportFps : wanted.fps;
    if (!e.images || wanted.defaults.mapping == Mapping::Inverse) {
        e.foldScan.reset(); // no grid to fold (the inverse mapping draws per pixel)
        return;
    }
    if (!e.foldScan || e.foldScan->project != wanted || e.foldScan->project.baseDir != wanted.baseDir) {
        e.foldScan = std::make_shared<FoldScan>();
        e.foldScan->project = std::move(wanted);
        e.foldScanLogged = false;
    }
    FoldScan& scan = *e.foldScan;
    const auto start = std::chrono::steady_clock::now();
    while (!scan.done()) {
        std::int64_t folded = 0;
        for (const ImageLayer& layer : frameLayers(scan.project, scan.project.frameTime(scan.next))) {
            folded += countFoldedTriangles(scan.cache.grid(scan.project, *e.images, layer));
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
    if (e.exportStill) {
        if (e.stats.folded > 0) {
            ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.35f, 1.0f),
                               "This frame has %lld folded triangles (ringed in red "
                               "in the result pane).",
                               static_cast<long long>(e.stats.folded));
        }
        return;
    }
    advanceFoldScan(e, 6.0);
    if (!e.foldScan) {
        return;
    }
    const FoldScan& scan = *e.foldScan;
    if (!scan.done()) {
        ImGui::TextDisabled("Looking for folds: frame %lld of %lld...", static_cast<long long>(scan.next),
                            static_cast<long long>(scan.project.frameCount()));
        return;
    }
    const auto folding = std::count_if(scan.folds.begin(), scan.folds.end(), [](std::int64_t f) { return f > 0; });
    const auto worst = std::max_element(scan.folds.begin(), scan.folds.end());
    const std::string ranges = frameRanges(scan.folds, 6);
    if (!e.foldScanLogged) {
        e.foldScanLogged = true;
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
    if (!e.exportStill && !(e.doc.project().duration > 0.0) && !e.exportConfirmedNoDuration) {
        e.exportQuestion = ExportQuestion::NoDuration;
        e.exportQuestionFrame = ImGui::GetFrameCount();
        logExport(e, "question no-duration");
        return;
    }
    const std::filesystem::path existing = existingOutput(e);
    if (!existing.empty() && e.exportConfirmedReplace != existing) {
        e.exportQuestion = ExportQuestion::Replace;
        e.exportQuestionFrame = ImGui::GetFrameCount();
        logExport(e, "question replace " + existing.string());
        return;
    }
    e.exportQuestion = ExportQuestion::None;
    ExportRequest request;
    request.output = e.exportPath;
    request.width = e.exportWidth == canvasWidth(e) && e.exportHeight == canvasHeight(e) ? 0 : e.exportWidth;
    request.height = request.width == 0 ? 0 : e.exportHeight;
    request.fps = e.exportFps == e.doc.project().fps ? 0.0 : e.exportFps;
    request.quality = e.exportQuality;
    request.still = e.exportStill;
    request.time = e.time;
    std::error_code ec;
    if (request.output.has_parent_path() && !e.exportStill && e.exportFormat == 3) {
        std::filesystem::create_directories(request.output.parent_path(), ec);
    }
    if (!e.exportJob) {
        e.exportJob = std::make_unique<ExportJob>();
    }
    std::string error;
    if (!e.exportJob->start(e.doc.project(), request, error)) {
        showError(e, "Cannot export: " + error);
    } else {
        e.exportReported = false;
        e.status = "exporting " + request.output.string();
        logExport(e, std::string("started ") + (e.exportStill ? "still " : "video ") + request.output.string());
    }
}

/// A key answering the dialog's question: not in the frame it was asked (the Enter that asked it).
bool answerKey(const Editor& e, int key)
{
    return ImGui::GetFrameCount() > e.exportQuestionFrame && ImGui::IsKeyPressed(key, false);
}

/// The question in place of the Export button; true while one is asked.
bool drawQuestion(Editor& e)
{
    if (e.exportQuestion == ExportQuestion::None) {
        return false;
    }
    const ImVec4 ask(1.0f, 0.8f, 0.3f, 1.0f);
    if (e.exportQuestion == ExportQuestion::NoDuration) {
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
            e.exportQuestion = ExportQuestion::None;
            openExport(e, true); // the dialog becomes Export frame, PNG
            startExport(e);
            if (e.exportJob && e.exportJob->running()) {
                e.status =
                    "the project has no duration: exporting the frame as a PNG still, " + std::string(e.exportPath);
            }
        } else if (video) {
            e.exportQuestion = ExportQuestion::None;
            e.exportConfirmedNoDuration = true;
            startExport(e);
        } else if (cancel) {
            e.exportQuestion = ExportQuestion::None;
        }
        return true;
    }
    const std::filesystem::path existing = existingOutput(e);
    ImGui::TextColored(ask, "%s exists.", existing.filename().string().c_str());
    const bool replace = ImGui::Button("Replace it (Enter)", ImVec2(150.0f, 0.0f)) || answerKey(e, GLFW_KEY_ENTER);
    ImGui::SameLine();
    const bool cancel = ImGui::Button("Cancel (Esc)", ImVec2(110.0f, 0.0f)) || answerKey(e, GLFW_KEY_ESCAPE);
    if (replace) {
        e.exportConfirmedReplace = existing;
        startExport(e);
    } else if (cancel) {
        e.exportQuestion = ExportQuestion::None;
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
    if (!e.exportOpen || e.exportStill != still) {
        e.exportStill = still;
        e.exportFormat = 0;
        const std::string out = defaultOutput(e, still, 0);
        std::snprintf(e.exportPath, sizeof e.exportPath, "%s", out.c_str());
        e.exportWidth = canvasWidth(e);
        e.exportHeight = canvasHeight(e);
        e.exportFps = e.doc.project().fps;
    }
    e.exportOpen = true;
    logExport(e, std::string("dialog opened ") + (still ? "still " : "video ") + e.exportPath);
    e.exportQuestion = ExportQuestion::None;
    e.exportConfirmedNoDuration = false;
    e.exportConfirmedReplace.clear();
}

void drawExportDialog(Editor& e)
{
    ExportJob* job = e.exportJob.get();
    if (job != nullptr && job->finished() && !e.exportReported) {
        e.exportReported = true;
        const std::string r = job->result();
        e.status = r.empty() ? std::string("exported ") + e.exportPath : "export: " + r;
        testLog(e, "export done %s\n", r.empty() ? "ok" : r.c_str());
        if (!r.empty() && r != "cancelled") {
            showError(e, "Export failed: " + r);
        }
    }
    if (!e.exportOpen) {
        return;
    }
    ImGui::SetNextWindowSize(ImVec2(560.0f, 0.0f), ImGuiCond_Appearing);
    ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    const char* title = e.exportStill ? "Export frame###export" : "Export video###export";
    if (ImGui::Begin(title, &e.exportOpen, ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_AlwaysAutoResize)) {
        const bool busy = job != nullptr && job->running();
        const bool asking = e.exportQuestion != ExportQuestion::None;
        ImGui::BeginDisabled(busy || asking);
        const auto& formats = e.exportStill ? kStillFormats : kVideoFormats;
        const int before = e.exportFormat;
        ImGui::SetNextItemWidth(200.0f);
        ImGui::Combo("format", &e.exportFormat, formats, 4);
        if (e.exportFormat != before) {
            const std::string out = defaultOutput(e, e.exportStill, e.exportFormat);
            std::snprintf(e.exportPath, sizeof e.exportPath, "%s", out.c_str());
        }
        ImGui::SetNextItemWidth(440.0f);
        ImGui::InputText("path", e.exportPath, sizeof e.exportPath);
        tooltip("A PNG sequence is a pattern DIR/frame_%04d.png (numbered by frame)");
        int size[2] = {e.exportWidth, e.exportHeight};
        ImGui::SetNextItemWidth(200.0f);
        if (ImGui::InputInt2("size (px)", size)) {
            e.exportWidth = std::clamp(size[0], 0, 16384);
            e.exportHeight = std::clamp(size[1], 0, 16384);
        }
        tooltip("The canvas is scaled to fit and letterboxed; 0 x 0: the canvas size");
        int encodedW = 0;
        int encodedH = 0;
        encodedSize(e, encodedW, encodedH);
        const int askedW = e.exportWidth > 0 ? e.exportWidth : canvasWidth(e);
        const int askedH = e.exportHeight > 0 ? e.exportHeight : canvasHeight(e);
        if (encodedW != askedW || encodedH != askedH) {
            ImGui::TextColored(
                ImVec4(1.0f, 0.8f, 0.3f, 1.0f),
                "%d x %d is encoded as %d x %d: %s in yuv420p needs even sizes (a padding row or column).", askedW,
                askedH, encodedW, encodedH, e.exportFormat == 0 ? "H.264" : "VP9");
            char note[96];
            std::snprintf(note, sizeof note, "notice even %dx%d %dx%d", askedW, askedH, encodedW, encodedH);
            if (e.exportNoticeLogged != note) {
                e.exportNoticeLogged = note;
                logExport(e, note);
            }
        }
        if (e.exportStill) {
            ImGui::Text("frame %lld, t = %.3f s", static_cast<long long>(currentFrame(e)), e.time);
        } else {
            ImGui::SetNextItemWidth(200.0f);
            ImGui::InputDouble("fps", &e.exportFps, 0.0, 0.0, "%.3f");
            e.exportFps = std::clamp(e.exportFps, 0.0, 1000.0);
            ImGui::SetNextItemWidth(200.0f);
            ImGui::SliderInt("quality", &e.exportQuality, 0, 100);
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
            if (testLogging(e) && done != e.exportLogged) {
                e.exportLogged = done;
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
                e.exportOpen = false;
            }
        }
        // Esc closes the dialog (an export goes on: the status bar reports it), unless it answers a question or
        // leaves a text field.
        if (!asking && ImGui::IsWindowFocused(ImGuiFocusedFlags_RootAndChildWindows) && !ImGui::GetIO().WantTextInput &&
            ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false)) {
            e.exportOpen = false;
        }
        if (!e.exportOpen) {
            logExport(e, "dialog closed");
        }
    }
    ImGui::End();
}

} // namespace simplicia::ui
