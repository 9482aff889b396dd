#pragma once
// What the editor's own files share, beyond the actions and panels of editor_state.h: the loop (editor.cpp) calls
// the pictures (editor_pictures.cpp), the shortcuts (editor_shortcuts.cpp), the menu bar (editor_menu.cpp) and the
// prompts (editor_prompts.cpp); the actions (editor_actions.cpp) start and reset documents for all of them.
#include "ui/editor_state.h"

#include <chrono>
#include <filesystem>
#include <vector>

namespace simplicia::ui {

using Clock = std::chrono::steady_clock;

/// Samples of the shown result when no handle is dragged.
inline constexpr int kResultMsaa = 4;

inline double msSince(Clock::time_point start)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Actions (editor_actions.cpp).
/// A project file (.json, any case), as opposed to an image.
bool isProjectFile(const std::filesystem::path& p);
/// Forgets what belonged to the previous document: history, selection, drags, the shown pictures, the playhead.
void resetEditing(Editor& e);
/// A new project of the given images (ids named after their files), relative to the first image's folder.
Project projectFromImages(const std::vector<std::filesystem::path>& paths);
/// projectFromImages, with footage made footage: each video file's clip recorded (its reader's description), and
/// the project's fps and duration the first image's clip's (core/footage.h). An error names the file.
Expected<Project> projectFromFiles(const std::vector<std::filesystem::path>& paths);
/// Writes the recovery file when there are unsaved changes it does not hold and the interval has passed.
void autosave(Editor& e);

// Pictures (editor_pictures.cpp).
/// Draws the result (and the source picture) again when the project changed since the last draw.
void refreshPictures(Editor& e);
/// The result at 1:1 without overlays, as `simplicia render` draws it (no MSAA, no mipmaps).
Expected<void> writeCapture(Editor& e, const std::filesystem::path& path);

// Input and dialogs.
/// This frame's key presses as shortcuts, unless a text field or a modal dialog has the keyboard
/// (editor_shortcuts.cpp).
void handleShortcuts(Editor& e);
void drawMenuBar(Editor& e);         // editor_menu.cpp
void drawShortcutsWindow(Editor& e); // editor_menu.cpp
/// The recovery prompt, the error popup and the unsaved-changes prompt (editor_prompts.cpp).
void drawPrompts(Editor& e);

} // namespace simplicia::ui
