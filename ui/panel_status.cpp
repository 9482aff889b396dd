// The status bar: frame time, warp time, features, folds, and the last notice.
#include "ui/editor_state.h"
#include "ui/imgui_util.h"

namespace simplicia::ui {

void drawStatusBar(Editor& e, Vec2 pos, Vec2 size)
{
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8.0f, 3.0f));
    if (beginPanel("##status", pos, size, ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar)) {
        const Project& p = e.doc.project();
        ImGui::Text("frame %5.1f ms (ui %.1f, present %.1f) | warp %5.1f ms (field %.1f, upload %.1f, draw %.1f) | "
                    "%zu features |",
                    e.frameMs, e.uiMs, e.presentMs, e.pictures.warpMs, e.pictures.timings.grid,
                    e.pictures.timings.upload, e.pictures.timings.draw, p.features.size());
        ImGui::SameLine();
        if (e.pictures.stats.folded > 0) {
            // A fold is a flaw in the picture: it is not said in the grey of the timings.
            ImGui::TextColored(ImVec4(1.0f, 0.35f, 0.3f, 1.0f), "FOLDED: %lld of %lld triangles",
                               static_cast<long long>(e.pictures.stats.folded),
                               static_cast<long long>(e.pictures.stats.triangles));
            tooltip("Parts of the picture are folded over (ringed in red in the result pane): lower the exaggeration "
                    "there, widen the kernel (mu), or add a pair that holds the region");
        } else {
            ImGui::Text("no folds (%lld triangles)", static_cast<long long>(e.pictures.stats.triangles));
        }
        ImGui::SameLine();
        ImGui::Text("| zoom %.0f%%%s", 100.0 * e.canvas.view.zoom, e.doc.dirty() ? " | modified" : "");
        if (!e.pictures.mirrored.empty()) {
            // Named as folds are counted: these pairs have no real logarithm, so the flow leaves them out.
            std::string names;
            for (const std::string& id : e.pictures.mirrored) {
                names += (names.empty() ? "" : ", ") + id;
            }
            ImGui::SameLine();
            ImGui::TextColored(ImVec4(1.0f, 0.55f, 0.3f, 1.0f), "| mirrored, not in the flow: %s", names.c_str());
        }
        if (!e.status.empty()) {
            ImGui::SameLine();
            ImGui::TextDisabled("| %s", e.status.c_str());
        }
    }
    ImGui::End();
    ImGui::PopStyleVar();
}

} // namespace simplicia::ui
