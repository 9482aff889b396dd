// The feature list: select (Ctrl+click adds), delete, duplicate, mirror.
#include "ui/editor_state.h"
#include "ui/imgui_util.h"

#include <string>

namespace simplicia::ui {

void drawFeaturesPanel(Editor& e, Vec2 pos, Vec2 size)
{
    if (beginPanel("Features", pos, size)) {
        const Project& p = e.doc.project();
        const bool any = !e.selection.empty();
        ImGui::BeginDisabled(!any);
        if (ImGui::Button("Delete")) {
            deleteSelection(e);
        }
        tooltip("Delete the selected features (Del)");
        ImGui::SameLine();
        if (ImGui::Button("Duplicate")) {
            duplicateSelection(e);
        }
        tooltip("Copy the selected features, moved a little (Ctrl+D)");
        ImGui::SameLine();
        if (ImGui::Button("Mirror")) {
            mirrorSelection(e);
        }
        tooltip("Add mirrored copies across the vertical axis set in the toolbar (Ctrl+M): one brow becomes a pair");
        ImGui::EndDisabled();
        ImGui::Separator();
        if (ImGui::BeginChild("##list")) {
            std::string lastGroup = "\x01";
            for (const Feature& f : p.features) {
                if (f.group != lastGroup) {
                    lastGroup = f.group;
                    ImGui::TextDisabled("%s", f.group.empty() ? "(no group)" : f.group.c_str());
                }
                const std::string label = std::string(f.kind == SimplexKind::Point  ? "o  "
                                                      : f.kind == SimplexKind::Line ? "/  "
                                                                                    : "^  ") +
                                          f.id + (f.target.empty() ? "  (anchor)" : "");
                ImGui::PushID(f.id.c_str());
                if (ImGui::Selectable(label.c_str(), isSelected(e, f.id))) {
                    if (ImGui::GetIO().KeyCtrl) {
                        if (isSelected(e, f.id)) {
                            std::erase(e.selection, f.id);
                        } else {
                            e.selection.push_back(f.id);
                        }
                    } else {
                        selectOnly(e, f.id);
                    }
                }
                if (ImGui::IsItemHovered()) {
                    ImGui::SetTooltip("%s %s: click selects, Ctrl+click adds to the selection",
                                      std::string(simplexKindName(f.kind)).c_str(), f.id.c_str());
                }
                ImGui::PopID();
            }
            if (p.features.empty()) {
                ImGui::TextWrapped("No features yet. Pick the Point, Line or Triangle tool and click on the source "
                                   "image.");
            }
        }
        ImGui::EndChild();
    }
    ImGui::End();
}

} // namespace simplicia::ui
