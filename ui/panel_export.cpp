// The export dialog: a clip (MP4, WebM, GIF, PNG sequence) or the current frame (PNG, JPEG, TIFF, EXR), with size,
// fps, quality and path. The work is `simplicia render` of a snapshot of the project, run by ExportJob in a child
// process watched by a worker thread (export_job.h), so the frames are those of `simplicia render` and the editor
// stays responsive; progress, ETA and cancel are shown here.
#include "ui/editor_state.h"
#include "ui/imgui_util.h"

#include <GLFW/glfw3.h>

#include <algorithm>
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
}

void drawExportDialog(Editor& e)
{
    ExportJob* job = e.exportJob.get();
    if (job != nullptr && job->finished() && !e.exportReported) {
        e.exportReported = true;
        const std::string r = job->result();
        e.status = r.empty() ? std::string("exported ") + e.exportPath : "export: " + r;
        if (e.options.testLog) {
            std::printf("export done %s\n", r.empty() ? "ok" : r.c_str());
            std::fflush(stdout);
        }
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
        ImGui::BeginDisabled(busy);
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
        if (e.exportStill) {
            ImGui::Text("frame %lld, t = %.3f s", static_cast<long long>(currentFrame(e)), e.time);
        } else {
            ImGui::SetNextItemWidth(200.0f);
            ImGui::InputDouble("fps", &e.exportFps, 0.0, 0.0, "%.3f");
            e.exportFps = std::clamp(e.exportFps, 0.0, 1000.0);
            ImGui::SetNextItemWidth(200.0f);
            ImGui::SliderInt("quality", &e.exportQuality, 0, 100);
            tooltip("0-100, 100 best (for MP4: CRF = round(51 - 0.41 q))");
        }
        ImGui::EndDisabled();
        ImGui::Separator();
        if (busy) {
            const std::int64_t total = job->total();
            const std::int64_t done = job->done();
            if (e.options.testLog && done != e.exportLogged) {
                e.exportLogged = done;
                std::printf("export progress %lld/%lld\n", static_cast<long long>(done), static_cast<long long>(total));
                std::fflush(stdout);
            }
            const float fraction = total > 0 ? static_cast<float>(static_cast<double>(done) / static_cast<double>(total)) : 0.0f;
            char overlay[96];
            const double elapsed = job->elapsed();
            const double eta = done > 0 ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
            std::snprintf(overlay, sizeof overlay, "%lld / %lld frames, ETA %s", static_cast<long long>(done),
                          static_cast<long long>(total), done > 0 ? clockText(eta).c_str() : "...");
            ImGui::ProgressBar(fraction, ImVec2(440.0f, 0.0f), overlay);
            if (ImGui::Button("Cancel", ImVec2(120.0f, 0.0f))) {
                job->cancel();
            }
        } else {
            if (job != nullptr && job->finished()) {
                const std::string r = job->result();
                ImGui::TextUnformatted(r.empty() ? "Done." : r.c_str());
            }
            const bool enter = ImGui::IsWindowFocused(ImGuiFocusedFlags_RootAndChildWindows) &&
                               !ImGui::GetIO().WantTextInput && ImGui::IsKeyPressed(GLFW_KEY_ENTER, false);
            if (ImGui::Button("Export (Enter)", ImVec2(140.0f, 0.0f)) || enter) {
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
                }
            }
            ImGui::SameLine();
            if (ImGui::Button("Close", ImVec2(120.0f, 0.0f))) {
                e.exportOpen = false;
            }
        }
    }
    ImGui::End();
}

} // namespace simplicia::ui
