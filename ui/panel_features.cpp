// The feature list: select (Ctrl+click adds), delete, duplicate, mirror; per group (the format's `group`): select
// the group, hide it on the canvas, lock it against canvas edits.
#include "ui/editor_state.h"
#include "ui/imgui_util.h"

#include <algorithm>
#include <cstdio>
#include <string>

namespace simplicia::ui {

namespace {

/// A group's header: its name (click selects the group, Ctrl+click adds it), then hide and lock toggles. Appends
/// its --test-log line ("group NAME HIDE_X HIDE_Y LOCK_X LOCK_Y") to `groupLog`.
void drawGroupHeader(Editor& e, const std::string& group, std::string& groupLog)
{
    const Project& p = e.doc.project();
    ImGui::PushID(("group:" + group).c_str());
    const bool hidden = e.canvas.hiddenGroups.count(group) > 0;
    const bool locked = e.canvas.lockedGroups.count(group) > 0;
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    const float width = std::max(ImGui::GetContentRegionAvail().x - 96.0f, 40.0f);
    if (ImGui::Selectable(group.empty() ? "(no group)" : group.c_str(), false, 0, ImVec2(width, 0.0f))) {
        if (!ImGui::GetIO().KeyCtrl) {
            e.selection.clear();
        }
        for (const Feature& f : p.features) {
            if (f.group == group && !isSelected(e, f.id)) {
                e.selection.push_back(f.id);
            }
        }
        e.timeline.selectedKey.reset();
    }
    ImGui::PopStyleColor();
    tooltip("Click selects the group (Ctrl+click adds it to the selection)");
    ImGui::SameLine();
    const ImVec2 hidePos = ImGui::GetCursorScreenPos();
    if (ImGui::SmallButton(hidden ? "show" : "hide")) {
        if (hidden) {
            e.canvas.hiddenGroups.erase(group);
        } else {
            e.canvas.hiddenGroups.insert(group);
        }
    }
    tooltip(hidden ? "Show this group's simplices on the canvas again"
                   : "Hide this group's simplices on the canvas (they still warp the picture)");
    ImGui::SameLine();
    const ImVec2 lockPos = ImGui::GetCursorScreenPos();
    if (ImGui::SmallButton(locked ? "unlock" : "lock")) {
        if (locked) {
            e.canvas.lockedGroups.erase(group);
        } else {
            e.canvas.lockedGroups.insert(group);
        }
    }
    tooltip(locked ? "Let this group's handles be dragged and box-selected again"
                   : "Lock this group: its handles cannot be dragged or box-selected on the canvas");
    char line[256];
    const float h = ImGui::GetFrameHeight() * 0.5f;
    std::snprintf(line, sizeof line, "group %s %.0f %.0f %.0f %.0f\n", group.empty() ? "-" : group.c_str(),
                  hidePos.x + 12.0f, hidePos.y + h, lockPos.x + 12.0f, lockPos.y + h);
    groupLog += line;
    ImGui::PopID();
}

} // namespace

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
            std::string groupLog; // --test-log: the group headers' lines of this frame
            for (const Feature& f : p.features) {
                if (f.group != lastGroup) {
                    lastGroup = f.group;
                    drawGroupHeader(e, f.group, groupLog);
                }
                const bool dim = featureHidden(e, f) || featureLocked(e, f);
                if (dim) {
                    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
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
                if (dim) {
                    ImGui::PopStyleColor();
                }
            }
            testLogChanged(e, "#groups", groupLog);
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
