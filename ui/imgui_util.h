#pragma once
// Small helpers between the model's doubles and ImGui's floats (ImGui is included by the panels only).
#include "core/simplex.h"

#include <imgui.h>

namespace simplicia::ui {

inline ImVec2 im(Vec2 v)
{
    return ImVec2(static_cast<float>(v.x), static_cast<float>(v.y));
}

inline Vec2 vec(ImVec2 v)
{
    return Vec2(v.x, v.y);
}

/// A tooltip on the last item when it is hovered.
inline void tooltip(const char* text)
{
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("%s", text);
    }
}

/// The fixed, unmovable window of one panel.
inline bool beginPanel(const char* name, Vec2 pos, Vec2 size, ImGuiWindowFlags extra = 0)
{
    ImGui::SetNextWindowPos(im(pos));
    ImGui::SetNextWindowSize(im(size));
    return ImGui::Begin(name, nullptr,
                        ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                            ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoSavedSettings | extra);
}

} // namespace simplicia::ui
