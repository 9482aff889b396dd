// simplicia edit [PROJECT | IMAGE ...]: the interactive editor (ui/editor.h). An image may be footage (a video
// file): it opens as a new project on the clip, its fps, duration and canvas the clip's.
#include "app/commands.h"

#include "ui/editor.h"

#include <memory>

namespace simplicia::app {

Runner addEditCommand(CLI::App& app)
{
    auto* cmd = app.add_subcommand("edit", "Open the editor on a project, or on images as a new project");
    auto options = std::make_shared<ui::EditorOptions>();
    cmd->add_option("inputs", options->inputs, "A project (*.simplicia.json), or image or footage files");
    cmd->add_option("--width", options->width, "Window width in pixels (default: as last time)");
    cmd->add_option("--height", options->height, "Window height in pixels (default: as last time)");
    cmd->add_option("--capture-result", options->captureResult,
                    "Testing: write the result at 1:1 without overlays to this PNG once drawn, then quit");
    cmd->add_option("--test-capture-on-save", options->captureOnSave,
                    "Testing: every save also writes the result at 1:1 without overlays to this PNG");
    cmd->add_flag("--test-log", options->testLog, "Testing: print the canvas panes' view transforms to stdout");
    return [options]() -> int {
        if (options->inputs.size() > 1) {
            for (const std::string& in : options->inputs) {
                if (in.ends_with(".json")) {
                    return badInput("edit: give one project, or image files, not both");
                }
            }
        }
        return ui::runEditor(*options);
    };
}

} // namespace simplicia::app
