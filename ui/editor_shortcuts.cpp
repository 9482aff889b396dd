// The editor's keyboard shortcuts (ui/README.md, "Using it"), taken from the input queue a frame at a time.
#include "ui/editor_internal.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_internal.h>

#include <vector>

namespace simplicia::ui {

namespace {

/// Ctrl+key: the file, edit, key-clipboard and face commands.
void handleControlShortcut(Editor& e, int key, bool shift)
{
    if (key == GLFW_KEY_Z) {
        shift ? redo(e) : undo(e);
    } else if (key == GLFW_KEY_Y) {
        redo(e);
    } else if (key == GLFW_KEY_S) {
        shift ? saveAs(e) : save(e);
    } else if (key == GLFW_KEY_O || key == GLFW_KEY_N) {
        openBrowser(e, BrowserMode::Open);
    } else if (key == GLFW_KEY_E) {
        openExport(e, shift);
    } else if (key == GLFW_KEY_D) {
        duplicateSelection(e);
    } else if (key == GLFW_KEY_M) {
        mirrorSelection(e);
    } else if (key == GLFW_KEY_Q) {
        requestQuit(e);
    } else if (key == GLFW_KEY_C && shift) {
        copyFrameToClipboard(e);
    } else if (key == GLFW_KEY_C) {
        if (!copySelectedKey(e)) {
            e.status = "Nothing to copy: click a key diamond on the timeline first";
        }
    } else if (key == GLFW_KEY_V) {
        pasteKey(e);
    } else if (key == GLFW_KEY_L) {
        startFaceDetection(e);
    } else if (key == GLFW_KEY_RIGHT_BRACKET) {
        stepExaggeration(e, 1.0);
    } else if (key == GLFW_KEY_LEFT_BRACKET) {
        stepExaggeration(e, -1.0);
    }
}

/// A key without Ctrl: tools, the playhead, keys, view toggles.
void handlePlainShortcut(Editor& e, int key, bool shift)
{
    switch (key) {
    case GLFW_KEY_DELETE:
    case GLFW_KEY_BACKSPACE:
        if (!deleteSelectedKey(e)) {
            deleteSelection(e);
        }
        break;
    case GLFW_KEY_ENTER:
        if (!e.exportDialog.open) { // the export dialog takes Enter
            togglePlay(e);
        }
        break;
    case GLFW_KEY_LEFT:
        seekFrame(e, currentFrame(e) - 1);
        break;
    case GLFW_KEY_RIGHT:
        seekFrame(e, currentFrame(e) + 1);
        break;
    case GLFW_KEY_HOME:
        seekFrame(e, 0);
        break;
    case GLFW_KEY_END:
        seekFrame(e, e.doc.project().frameCount() - 1);
        break;
    case GLFW_KEY_K:
        keySelection(e);
        break;
    case GLFW_KEY_O:
        e.timeline.onionSkin = !e.timeline.onionSkin;
        break;
    case GLFW_KEY_C:
        e.timeline.showCurves = !e.timeline.showCurves;
        break;
    case GLFW_KEY_ESCAPE:
        e.canvas.pending.clear();
        e.canvas.placingSourceFor.clear();
        break;
    case GLFW_KEY_V:
        e.canvas.tool = Tool::Select;
        e.canvas.pending.clear();
        break;
    case GLFW_KEY_P:
        e.canvas.tool = Tool::Point;
        e.canvas.pending.clear();
        break;
    case GLFW_KEY_L:
        e.canvas.tool = Tool::Line;
        e.canvas.pending.clear();
        break;
    case GLFW_KEY_T:
        e.canvas.tool = Tool::Triangle;
        e.canvas.pending.clear();
        break;
    case GLFW_KEY_F:
        shift ? fitCanvas(e) : fitFace(e);
        break;
    case GLFW_KEY_H:
        e.canvas.showHandles = !e.canvas.showHandles;
        e.status = e.canvas.showHandles ? "handles shown (H hides them)" : "handles hidden (H shows them)";
        break;
    case GLFW_KEY_1:
        actualSize(e);
        break;
    case GLFW_KEY_TAB:
        e.canvas.viewMode = e.canvas.viewMode == ViewMode::SideBySide ? ViewMode::Source
                            : e.canvas.viewMode == ViewMode::Source   ? ViewMode::Result
                                                                      : ViewMode::SideBySide;
        break;
    case GLFW_KEY_G:
        e.canvas.showGrid = !e.canvas.showGrid;
        e.pictures.renderedProject.reset();
        break;
    default:
        break;
    }
}

void handleShortcut(Editor& e, const KeyPress& press)
{
    const bool shift = (press.mods & GLFW_MOD_SHIFT) != 0;
    if ((press.mods & GLFW_MOD_CONTROL) != 0) {
        handleControlShortcut(e, press.key, shift);
    } else {
        handlePlainShortcut(e, press.key, shift);
    }
}

} // namespace

void handleShortcuts(Editor& e)
{
    const std::vector<KeyPress> presses = e.input.takeKeyPresses();
    // Whether a text field has the keyboard now, as this frame's keys arrive (the panels have not yet run).
    // ImGui's io.WantTextInput is a frame late: a field that let the keyboard go on Enter still asks for it in the
    // next frame, which would drop a Ctrl+S typed right after the Enter.
    const ImGuiContext& g = *GImGui;
    const bool typing = g.ActiveId != 0 && g.InputTextState.ID == g.ActiveId;
    if (typing || ImGui::GetTopMostPopupModal() != nullptr) {
        return; // a text field or a modal dialog has the keyboard
    }
    for (const KeyPress& press : presses) {
        // An open menu (or combo, or context menu) closes on a key: Esc only closes it, a shortcut then acts.
        if (ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId)) {
            ImGui::ClosePopupToLevel(0, true);
            testLog(e, "closed menus\n");
            if (press.key == GLFW_KEY_ESCAPE) {
                continue;
            }
        }
        handleShortcut(e, press);
    }
}

} // namespace simplicia::ui
