// Numeric fields (drags and sliders) and the undo history: a drag of a field applies as it goes and is one undo
// step; a value typed into it (Ctrl+click or double-click) is held until the field is left, then applied once, so
// that typing "235" is one undo step and one key, not "2", "23" and "235".
#include "ui/editor_state.h"

#include <imgui.h>
#include <imgui_internal.h>

namespace simplicia::ui {

void numericField(Editor& e, bool changed, const std::function<void(Editor&, std::uint64_t)>& apply)
{
    const ImGuiContext& g = *GImGui;
    const bool typing = ImGui::IsItemActive() && g.TempInputId != 0 && g.TempInputId == g.ActiveId;
    const bool leftNow = ImGui::IsItemDeactivated();
    if (leftNow && e.heldField && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false)) {
        e.heldField.reset(); // Esc: the field shows the model's value again, and nothing is applied
        return;
    }
    if (!changed) {
        return;
    }
    if (typing || (leftNow && e.heldField)) {
        const unsigned id = typing ? g.ActiveId : e.heldField->id;
        e.heldField = HeldField{id, [apply](Editor& editor) { apply(editor, 0); }};
        return;
    }
    if (g.ActiveId == 0) {
        apply(e, 0); // a change without a held item (a key on a focused field): a step of its own
        return;
    }
    if (e.widgetDragId == 0 || g.ActiveId != e.widgetActiveId) {
        e.history.endDrag();
        e.widgetActiveId = g.ActiveId;
        e.widgetDragId = e.history.newDragId();
    }
    apply(e, e.widgetDragId);
}

void settleNumericFields(Editor& e)
{
    const ImGuiContext& g = *GImGui;
    if (e.heldField && g.ActiveId != e.heldField->id) {
        const HeldField held = std::move(*e.heldField);
        e.heldField.reset();
        held.apply(e);
    }
    if (e.widgetDragId != 0 && g.ActiveId != e.widgetActiveId) {
        e.history.endDrag();
        e.widgetDragId = 0;
        e.widgetActiveId = 0;
    }
}

} // namespace simplicia::ui
