// The editor's menu bar (File, Edit, View, Face, Help) and the Help > Shortcuts window.
#include "ui/editor_internal.h"

#include <imgui.h>

#include <filesystem>
#include <string>

namespace simplicia::ui {

namespace {

void drawFileMenu(Editor& e)
{
    const bool fileMenu = ImGui::BeginMenu("File");
    logWidget(e, "menu-file");
    if (fileMenu) {
        if (ImGui::MenuItem("Open...", "Ctrl+O")) {
            openBrowser(e, BrowserMode::Open);
        }
        if (ImGui::BeginMenu("Open recent", !e.settings.recentFiles.empty())) {
            for (const std::string& r : e.settings.recentFiles) {
                if (ImGui::MenuItem(r.c_str())) {
                    const std::filesystem::path path = r; // opening edits the list
                    requestOpen(e, {path});
                    break;
                }
            }
            ImGui::EndMenu();
        }
        if (ImGui::MenuItem("Add image...", nullptr, false, !e.doc.project().images.empty())) {
            openBrowser(e, BrowserMode::AddImage);
        }
        logWidget(e, "menu-add-image");
        ImGui::Separator();
        if (ImGui::MenuItem("Save", "Ctrl+S")) {
            save(e);
        }
        if (ImGui::MenuItem("Export video...", "Ctrl+E", false, !e.doc.project().images.empty())) {
            openExport(e, false);
        }
        if (ImGui::MenuItem("Export frame...", "Ctrl+Shift+E", false, !e.doc.project().images.empty())) {
            openExport(e, true);
        }
        if (ImGui::MenuItem("Save as...", "Ctrl+Shift+S")) {
            saveAs(e);
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Quit", "Ctrl+Q")) {
            requestQuit(e);
        }
        ImGui::EndMenu();
    }
}

void drawEditMenu(Editor& e)
{
    if (ImGui::BeginMenu("Edit")) {
        const std::string undoLabel = "Undo " + e.history.undoName();
        const std::string redoLabel = "Redo " + e.history.redoName();
        if (ImGui::MenuItem(undoLabel.c_str(), "Ctrl+Z", false, e.history.canUndo())) {
            undo(e);
        }
        if (ImGui::MenuItem(redoLabel.c_str(), "Ctrl+Shift+Z / Ctrl+Y", false, e.history.canRedo())) {
            redo(e);
        }
        ImGui::Separator();
        const bool any = !e.selection.empty();
        if (ImGui::MenuItem("Delete", "Del", false, any)) {
            deleteSelection(e);
        }
        if (ImGui::MenuItem("Duplicate", "Ctrl+D", false, any)) {
            duplicateSelection(e);
        }
        if (ImGui::MenuItem("Mirror copy across the axis", "Ctrl+M", false, any)) {
            mirrorSelection(e);
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Copy key", "Ctrl+C", false, e.timeline.selectedKey.has_value())) {
            copySelectedKey(e);
        }
        if (ImGui::MenuItem("Paste key at the playhead", "Ctrl+V", false, e.timeline.keyClip.has_value())) {
            pasteKey(e);
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Copy frame to the clipboard", "Ctrl+Shift+C", false, e.pictures.images.has_value())) {
            copyFrameToClipboard(e);
        }
        ImGui::EndMenu();
    }
}

void drawViewMenu(Editor& e)
{
    if (ImGui::BeginMenu("View")) {
        if (ImGui::MenuItem("Side by side", "Tab", e.canvas.viewMode == ViewMode::SideBySide)) {
            e.canvas.viewMode = ViewMode::SideBySide;
        }
        if (ImGui::MenuItem("Source only", nullptr, e.canvas.viewMode == ViewMode::Source)) {
            e.canvas.viewMode = ViewMode::Source;
        }
        if (ImGui::MenuItem("Result only", nullptr, e.canvas.viewMode == ViewMode::Result)) {
            e.canvas.viewMode = ViewMode::Result;
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Fit (the face when there is one)", "F")) {
            fitFace(e);
        }
        if (ImGui::MenuItem("Fit the whole canvas", "Shift+F")) {
            fitCanvas(e);
        }
        if (ImGui::MenuItem("1:1", "1")) {
            actualSize(e);
        }
        ImGui::Separator();
        ImGui::MenuItem("Handles", "H", &e.canvas.showHandles);
        if (ImGui::MenuItem("Grid", "G", &e.canvas.showGrid) ||
            ImGui::MenuItem("Folded triangles", nullptr, &e.canvas.showFolds)) {
            e.pictures.renderedProject.reset();
        }
        ImGui::EndMenu();
    }
}

void drawFaceMenu(Editor& e)
{
    if (ImGui::BeginMenu("Face")) {
        const bool haveImages = !e.doc.project().images.empty();
        if (ImGui::MenuItem("Detect face", "Ctrl+L", false, haveImages && !faceDetectionRunning(e))) {
            startFaceDetection(e);
        }
        if (faceTrackingProgress(e) && ImGui::MenuItem("Cancel tracking")) {
            cancelFaceDetection(e);
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Exaggerate more", "Ctrl+]", false, haveImages)) {
            stepExaggeration(e, 1.0);
        }
        if (ImGui::MenuItem("Exaggerate less", "Ctrl+[", false, haveImages)) {
            stepExaggeration(e, -1.0);
        }
        if (ImGui::MenuItem("Reset to the face", nullptr, false, haveImages)) {
            resetExaggeration(e);
        }
        if (ImGui::MenuItem("Exaggeration sliders", nullptr, e.face.sectionOpen)) {
            e.face.sectionOpen = !e.face.sectionOpen;
        }
        ImGui::EndMenu();
    }
}

} // namespace

void drawMenuBar(Editor& e)
{
    if (!ImGui::BeginMainMenuBar()) {
        return;
    }
    drawFileMenu(e);
    drawEditMenu(e);
    drawViewMenu(e);
    drawFaceMenu(e);
    if (ImGui::BeginMenu("Help")) {
        if (ImGui::MenuItem("Shortcuts")) {
            e.shortcutsOpen = true;
        }
        ImGui::EndMenu();
    }
    ImGui::EndMainMenuBar();
}

void drawShortcutsWindow(Editor& e)
{
    if (!e.shortcutsOpen) {
        return;
    }
    ImGui::SetNextWindowSize(ImVec2(420.0f, 0.0f), ImGuiCond_FirstUseEver);
    if (ImGui::Begin("Shortcuts", &e.shortcutsOpen)) {
        static constexpr const char* kRows[][2] = {
            {"Ctrl+O", "open a project or image(s)"},
            {"Ctrl+S / Ctrl+Shift+S", "save / save as"},
            {"Ctrl+Z", "undo"},
            {"Ctrl+Shift+Z, Ctrl+Y", "redo"},
            {"V P L T", "select, point, line, triangle tool"},
            {"click (P/L/T)", "place a vertex on the source image"},
            {"drag a handle", "move a source (circle) or target (square) vertex"},
            {"Del", "delete the selection"},
            {"Ctrl+D", "duplicate the selection"},
            {"Ctrl+M", "mirror copy across the axis"},
            {"wheel", "zoom about the cursor"},
            {"middle drag, Space+drag", "pan"},
            {"F / 1", "fit / 1:1"},
            {"Tab", "side by side, source, result"},
            {"G", "grid overlay"},
            {"Esc", "cancel the feature being placed"},
            {"Ctrl+Q", "quit"},
            {"Enter", "play / pause"},
            {"Left / Right", "previous / next frame"},
            {"Home / End", "first / last frame"},
            {"K", "key the selection at the playhead"},
            {"Del (key selected)", "delete the key"},
            {"double-click a track", "add a key there"},
            {"drag a key", "move it in time"},
            {"right-click a key", "interpolation, motion, spin"},
            {"Ctrl+E / Ctrl+Shift+E", "export the clip / the current frame"},
            {"O", "onion skin (previous / next keys)"},
            {"C", "timeline: curves (warp and dissolve) / key tracks"},
            {"Ctrl+C / Ctrl+V", "copy the selected key / paste it at the playhead"},
            {"Ctrl+Shift+C", "copy the current frame to the clipboard (PNG)"},
            {"Ctrl+L", "detect the face (adds face features)"},
            {"Ctrl+] / Ctrl+[", "exaggerate the face more / less (by 0.5)"},
        };
        if (ImGui::BeginTable("keys", 2)) {
            for (const auto& row : kRows) {
                ImGui::TableNextRow();
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(row[0]);
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(row[1]);
            }
            ImGui::EndTable();
        }
    }
    ImGui::End();
}

} // namespace simplicia::ui
