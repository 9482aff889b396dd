#pragma once
// --test-log: the lines the editor's end-to-end tests read from stdout (ui/README.md, "Testing hooks"). Every such
// line goes through here, so the editor prints nothing when the option is off and each line is flushed whole.
#include <string>

namespace simplicia::ui {

struct Editor;

/// True when --test-log is on (for lines that cost something to build).
bool testLogging(const Editor& e);

/// Prints one or more whole lines (the format ends in "\n") when --test-log is on, and flushes them.
[[gnu::format(printf, 2, 3)]] void testLog(const Editor& e, const char* format, ...);

/// Prints `text` (whole lines) only when it differs from what was printed last under `key`, so that a test sees
/// only what changed.
void testLogChanged(Editor& e, const std::string& key, const std::string& text);

/// Prints "widget NAME X Y" (a point of the last ImGui item, window pixels: xFraction of the way across, half way
/// down) when it moves, so that a test can click it.
void logWidget(Editor& e, const std::string& name, float xFraction = 0.5f);

/// At the end of a frame: the panes' view transforms ("view PANE RECT_X RECT_Y OFFSET_X OFFSET_Y ZOOM"), the undo
/// steps, the folds of the shown frame, the selection, whether handles are shown and the playhead, each line
/// printed when it changes.
void logFrame(Editor& e);

} // namespace simplicia::ui
