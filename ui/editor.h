#pragma once
// The interactive editor (`simplicia edit`): a GLFW window with Dear ImGui panels over the GL renderer.
#include <string>
#include <vector>

namespace simplicia::ui {

struct EditorOptions {
    std::vector<std::string> inputs; ///< one project file, or image files (a new project); empty: an empty editor
    int width = 0;                   ///< window size; 0: from the settings (or 1400 x 900)
    int height = 0;
    /// Testing hooks. captureResult: write the result at 1:1 without overlays to this PNG once it is first drawn,
    /// then quit. captureOnSave: every save also writes that picture here. testLog: print the canvas panes' view
    /// transforms to stdout whenever they change ("view PANE RECT_X RECT_Y OFFSET_X OFFSET_Y ZOOM").
    std::string captureResult;
    std::string captureOnSave;
    bool testLog = false;
};

/// Runs the editor until it is closed. Returns a process exit status (0, or 2 when the window or the GL renderer
/// cannot be had, with the reason on stderr). Never throws.
int runEditor(const EditorOptions& options);

} // namespace simplicia::ui
