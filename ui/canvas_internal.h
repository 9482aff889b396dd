#pragma once
// What the canvas's two files share: the panel with its panes, toolbar and overlays (panel_canvas.cpp), and the
// mouse on a pane: handles hit and dragged, features placed, box selection, pan and zoom (canvas_input.cpp).
#include "ui/editor_state.h"

#include <string>
#include <vector>

namespace simplicia::ui {

/// The id of the image the source pane shows, and its placement on the canvas.
const std::string& shownImageId(const Editor& e);
Placement shownPlacement(const Editor& e);
/// The vertices a pane shows for a feature: its source on the shown image, or its target at the editor's time.
std::vector<Vec2> paneVertices(const Editor& e, const Feature& f, Pane pane);

/// The mouse on one pane this frame (`hovered`: the pane's item is): the wheel zooms about the cursor, a press
/// starts a pan, a handle drag, a vertex of the feature being placed or a box selection, and a drag moves them.
void handlePaneInput(Editor& e, Pane pane, Vec2 rectMin, bool hovered);
/// After both panes: moves the view while panning (once for both), and ends a handle drag whose button was let
/// go where no pane saw it.
void finishCanvasInput(Editor& e);

} // namespace simplicia::ui
