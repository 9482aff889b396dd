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

/// The fixed, unmovable window of one panel. The panels tile the window, so they draw no background of their own:
/// the frame is cleared to the style's window colour (panelBackground) instead, which costs llvmpipe one clear
/// rather than one blended full-window layer (bench/README.md, "Editor").
inline bool beginPanel(const char* name, Vec2 pos, Vec2 size, ImGuiWindowFlags extra = 0)
{
    ImGui::SetNextWindowPos(im(pos));
    ImGui::SetNextWindowSize(im(size));
    return ImGui::Begin(name, nullptr,
                        ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                            ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoSavedSettings |
                            ImGuiWindowFlags_NoBackground | extra);
}

/// The colour a panel's background would have: the style's WindowBg composited over `under`.
inline ImVec4 panelBackground(ImVec4 under)
{
    const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
    return ImVec4(bg.x * bg.w + under.x * (1.0f - bg.w), bg.y * bg.w + under.y * (1.0f - bg.w),
                  bg.z * bg.w + under.z * (1.0f - bg.w), 1.0f);
}

} // namespace simplicia::ui
