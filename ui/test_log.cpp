#include "ui/test_log.h"

#include "ui/editor_state.h"

#include <imgui.h>

#include <cstdarg>
#include <cstdio>

namespace simplicia::ui {

bool testLogging(const Editor& e)
{
    return e.options.testLog;
}

void testLog(const Editor& e, const char* format, ...)
{
    if (!e.options.testLog) {
        return;
    }
    std::va_list args;
    va_start(args, format);
    std::vprintf(format, args);
    va_end(args);
    std::fflush(stdout);
}

void testLogChanged(Editor& e, const std::string& key, const std::string& text)
{
    if (!e.options.testLog) {
        return;
    }
    std::string& last = e.testLogLast[key];
    if (last != text) {
        last = text;
        testLog(e, "%s", text.c_str());
    }
}

void logWidget(Editor& e, const std::string& name, float xFraction)
{
    if (!e.options.testLog) {
        return;
    }
    const ImVec2 a = ImGui::GetItemRectMin();
    const ImVec2 b = ImGui::GetItemRectMax();
    char line[256];
    std::snprintf(line, sizeof line, "widget %s %.0f %.0f\n", name.c_str(), a.x + xFraction * (b.x - a.x),
                  0.5 * (a.y + b.y));
    testLogChanged(e, name, line);
}

void logFrame(Editor& e)
{
    if (!e.options.testLog) {
        return;
    }
    // The panes' screen rectangles, for tests that click on canvas points.
    char line[512];
    std::snprintf(line, sizeof line, "view source %.3f %.3f %.6f %.6f %.9f\nview result %.3f %.3f %.6f %.6f %.9f\n",
                  e.canvas.sourcePaneMin.x, e.canvas.sourcePaneMin.y, e.canvas.view.offset.x, e.canvas.view.offset.y,
                  e.canvas.view.zoom, e.canvas.resultPaneMin.x, e.canvas.resultPaneMin.y, e.canvas.view.offset.x,
                  e.canvas.view.offset.y, e.canvas.view.zoom);
    testLogChanged(e, "#view", line);
    std::string selection;
    for (const std::string& id : e.selection) {
        selection += (selection.empty() ? "" : ",") + id;
    }
    std::snprintf(line, sizeof line, "history undo %zu redo %zu\n", e.history.undoCount(), e.history.redoCount());
    testLogChanged(e, "#history", line);
    std::snprintf(line, sizeof line, "folds %lld\n", static_cast<long long>(e.pictures.stats.folded));
    testLogChanged(e, "#folds", line);
    testLogChanged(e, "#selection", "selection " + (selection.empty() ? std::string("-") : selection) + "\n");
    testLogChanged(e, "#handles", std::string("handles ") + (e.canvas.showHandles ? "on" : "off") + "\n");
    if (e.time != e.timeline.loggedTime) {
        e.timeline.loggedTime = e.time;
        testLog(e, "time %.6f frame %lld%s\n", e.time, static_cast<long long>(currentFrame(e)),
                e.timeline.playing ? " playing" : "");
    }
}

} // namespace simplicia::ui
