// The mouse on the canvas's panes: handles hit and dragged (Shift: the whole simplex), features placed vertex by
// vertex on the source pane, box selection, pan and zoom.
#include "core/track.h"
#include "core/warp_point.h"
#include "ui/canvas_internal.h"
#include "ui/imgui_util.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace simplicia::ui {

namespace {

constexpr double kHitRadius = 9.0; // screen px

int toolVertexCount(Tool t)
{
    return t == Tool::Point ? 1 : t == Tool::Line ? 2 : t == Tool::Triangle ? 3 : 0;
}
std::optional<HandleHit> hitTest(const Editor& e, Pane pane, Vec2 rectMin, Vec2 mouse)
{
    std::optional<HandleHit> best;
    double bestDist = kHitRadius;
    const Project& p = e.doc.project();
    // Selected features first, so that a selected handle wins over one beneath it.
    for (int pass = 0; pass < 2; ++pass) {
        for (const Feature& f : p.features) {
            if (isSelected(e, f.id) != (pass == 0) || featureHidden(e, f) || featureLocked(e, f)) {
                continue;
            }
            const std::vector<Vec2> verts = paneVertices(e, f, pane);
            for (std::size_t v = 0; v < verts.size(); ++v) {
                const double d = glm::length(e.canvas.view.toScreen(rectMin, verts[v]) - mouse);
                if (d < bestDist) {
                    bestDist = d;
                    HandleHit hit;
                    hit.pane = pane;
                    hit.ref.featureId = f.id;
                    hit.ref.role = pane == Pane::Source ? Role::Source : Role::Target;
                    hit.ref.imageId = pane == Pane::Source ? shownImageId(e) : std::string();
                    hit.ref.vertex = static_cast<int>(v);
                    best = hit;
                }
            }
        }
        if (best) {
            return best;
        }
    }
    return best;
}
/// The clicks of "Place on image": the selected feature's source on the shown image (a morph's second face).
void placeSourceVertex(Editor& e, Vec2 canvasPoint)
{
    const int index = featureIndex(e.doc.project(), e.canvas.placingSourceFor);
    if (index < 0) {
        e.canvas.placingSourceFor.clear();
        e.canvas.pending.clear();
        return;
    }
    e.canvas.pending.push_back(canvasPoint);
    const SimplexKind kind = e.doc.project().features[static_cast<std::size_t>(index)].kind;
    if (static_cast<int>(e.canvas.pending.size()) < vertexCount(kind)) {
        return;
    }
    const Placement placement = shownPlacement(e);
    std::vector<Vec2> source;
    for (const Vec2& c : e.canvas.pending) {
        source.push_back(placement.applyInverse(c));
    }
    const std::string id = e.canvas.placingSourceFor;
    e.canvas.pending.clear();
    e.canvas.placingSourceFor.clear();
    if (runCommand(e, SetSource(id, shownImageId(e), source))) {
        e.status = "placed " + id + " on " + shownImageId(e);
    }
}

void placeVertex(Editor& e, Vec2 canvasPoint)
{
    if (!e.canvas.placingSourceFor.empty()) {
        placeSourceVertex(e, canvasPoint);
        return;
    }
    e.canvas.pending.push_back(canvasPoint);
    const int n = toolVertexCount(e.canvas.tool);
    if (static_cast<int>(e.canvas.pending.size()) < n) {
        return;
    }
    Feature f;
    f.kind = e.canvas.tool == Tool::Point  ? SimplexKind::Point
             : e.canvas.tool == Tool::Line ? SimplexKind::Line
                                           : SimplexKind::Triangle;
    const Placement placement = shownPlacement(e);
    std::vector<Vec2> source;
    for (const Vec2& c : e.canvas.pending) {
        source.push_back(placement.applyInverse(c));
    }
    f.source = {{shownImageId(e), source}};
    // The target starts where the warp already shows the source, so that the new pair changes the picture as
    // little as a pair can (a target equal to the source would pin that part of the face back to the photo). On an
    // animated project it does so at the playhead and at every key time of the clip, following the warp.
    const Project& p = e.doc.project();
    std::vector<double> times = {e.time};
    for (const Feature& other : p.features) {
        for (const GeometryKey& k : other.target) {
            times.push_back(k.t);
        }
    }
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end(),
                            [](double a, double b) { return std::abs(a - b) <= kKeyTimeTolerance; }),
                times.end());
    for (double t : times) {
        GeometryKey key;
        key.t = std::abs(t - e.time) <= kKeyTimeTolerance ? e.time : t;
        key.points = warpPoints(p, static_cast<std::size_t>(shownImageIndex(e)), key.t, e.canvas.pending);
        f.target.push_back(key);
    }
    AddFeature add(f);
    const std::string id = add.resolvedId(p);
    e.canvas.pending.clear();
    if (runCommand(e, add)) {
        selectOnly(e, id);
        e.status =
            "added " + id +
            (times.size() > 1 ? " (keyed at " + std::to_string(times.size()) + " times: its target follows the warp)"
                              : std::string());
    }
}

/// A press on a handle: the drag starts (Shift: the whole simplex), and the feature is selected (Ctrl toggles it).
void startHandleDrag(Editor& e, Pane pane, Vec2 canvasPoint)
{
    const ImGuiIO& io = ImGui::GetIO();
    HandleDrag drag;
    drag.handle = *e.canvas.hover;
    drag.id = e.history.newDragId();
    const Feature& f =
        e.doc.project().features[static_cast<std::size_t>(featureIndex(e.doc.project(), drag.handle.ref.featureId))];
    drag.startVertices = paneVertices(e, f, pane);
    drag.grab = drag.startVertices[static_cast<std::size_t>(drag.handle.ref.vertex)] - canvasPoint;
    drag.whole = io.KeyShift;
    drag.startPoint = canvasPoint;
    e.canvas.drag = std::move(drag);
    if (io.KeyCtrl) {
        if (isSelected(e, f.id)) {
            std::erase(e.selection, f.id);
        } else {
            e.selection.push_back(f.id);
        }
    } else if (!isSelected(e, f.id)) {
        selectOnly(e, f.id);
    }
}

/// The dragged handle (or its whole simplex) to the mouse: one MoveVertices of the drag's undo step.
void moveDraggedHandle(Editor& e, Vec2 canvasPoint)
{
    const HandleDrag& drag = *e.canvas.drag;
    std::vector<VertexMove> moves;
    const Placement placement = shownPlacement(e);
    const auto toModel = [&](Vec2 c) { return drag.handle.ref.role == Role::Source ? placement.applyInverse(c) : c; };
    if (drag.whole) {
        const Vec2 delta = canvasPoint - drag.startPoint;
        for (std::size_t v = 0; v < drag.startVertices.size(); ++v) {
            VertexRef ref = drag.handle.ref;
            ref.vertex = static_cast<int>(v);
            moves.push_back({ref, toModel(drag.startVertices[v] + delta)});
        }
    } else {
        moves.push_back({drag.handle.ref, toModel(canvasPoint + drag.grab)});
    }
    runCommand(e, MoveVertices(moves, e.time, drag.id, e.timeline.autoKey));
}

/// The box selection being dragged in this pane: drawn while the button is down; on release, the features whose
/// shown vertices are all inside join the selection.
void updateBoxSelection(Editor& e, Pane pane, Vec2 rectMin, Vec2 canvasPoint)
{
    const Vec2 lo = glm::min(*e.canvas.boxStart, canvasPoint);
    const Vec2 hi = glm::max(*e.canvas.boxStart, canvasPoint);
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
        ImDrawList* dl = ImGui::GetWindowDrawList();
        dl->AddRectFilled(im(e.canvas.view.toScreen(rectMin, lo)), im(e.canvas.view.toScreen(rectMin, hi)),
                          IM_COL32(120, 160, 255, 40));
        dl->AddRect(im(e.canvas.view.toScreen(rectMin, lo)), im(e.canvas.view.toScreen(rectMin, hi)),
                    IM_COL32(120, 160, 255, 200));
    } else {
        // A feature is in the box when all its vertices shown in this pane are.
        for (const Feature& f : e.doc.project().features) {
            if (featureHidden(e, f) || featureLocked(e, f)) {
                continue;
            }
            const std::vector<Vec2> verts = paneVertices(e, f, pane);
            bool inside = !verts.empty() && glm::length(hi - lo) * e.canvas.view.zoom > 3.0;
            for (const Vec2& v : verts) {
                inside = inside && v.x >= lo.x && v.x <= hi.x && v.y >= lo.y && v.y <= hi.y;
            }
            if (inside && !isSelected(e, f.id)) {
                e.selection.push_back(f.id);
            }
        }
        e.canvas.boxStart.reset();
    }
}

} // namespace

const std::string& shownImageId(const Editor& e)
{
    return e.doc.project().images[static_cast<std::size_t>(shownImageIndex(e))].id;
}

Placement shownPlacement(const Editor& e)
{
    return e.doc.project().images[static_cast<std::size_t>(shownImageIndex(e))].placement.value_or(Placement{});
}

std::vector<Vec2> paneVertices(const Editor& e, const Feature& f, Pane pane)
{
    if (pane == Pane::Source) {
        return sourceOnCanvas(e.doc.project(), f, shownImageId(e), e.time); // footage: its source at the playhead
    }
    if (f.sourceOn(shownImageId(e)) == nullptr && f.source.empty()) {
        return {};
    }
    return evaluateTarget(e.doc.project(), f, e.time);
}
void handlePaneInput(Editor& e, Pane pane, Vec2 rectMin, bool hovered)
{
    const ImGuiIO& io = ImGui::GetIO();
    const Vec2 mouse = vec(io.MousePos);
    const Vec2 canvasPoint = e.canvas.view.toCanvas(rectMin, mouse);
    const bool space = ImGui::IsKeyDown(GLFW_KEY_SPACE) && !io.WantTextInput;

    if (hovered && io.MouseWheel != 0.0f) {
        e.canvas.view = zoomAbout(e.canvas.view, mouse - rectMin, std::pow(1.15, static_cast<double>(io.MouseWheel)));
        e.canvas.viewFitted = false;
    }
    if (hovered && !e.canvas.drag &&
        (ImGui::IsMouseClicked(ImGuiMouseButton_Middle) || (space && ImGui::IsMouseClicked(ImGuiMouseButton_Left)))) {
        e.canvas.panning = true;
    }
    if (e.canvas.panning) {
        return; // drawCanvasPanel moves the view once for both panes
    }
    if (hovered && !e.canvas.drag) {
        auto hit = e.canvas.showHandles ? hitTest(e, pane, rectMin, mouse) : std::nullopt;
        if (hit) {
            e.canvas.hover = hit;
        } else if (e.canvas.hover && e.canvas.hover->pane == pane) {
            e.canvas.hover.reset();
        }
    }
    if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left) && !space) {
        if (e.canvas.hover && featureIndex(e.doc.project(), e.canvas.hover->ref.featureId) < 0) {
            e.canvas.hover.reset(); // deleted since it was found
        }
        if (e.canvas.hover && e.canvas.hover->pane == pane && e.canvas.pending.empty() &&
            e.canvas.placingSourceFor.empty()) {
            startHandleDrag(e, pane, canvasPoint);
        } else if ((e.canvas.tool != Tool::Select || !e.canvas.placingSourceFor.empty()) && pane == Pane::Source) {
            placeVertex(e, canvasPoint);
        } else if (e.canvas.tool != Tool::Select) {
            e.status = "place features on the source image (left pane)";
        } else {
            e.canvas.boxStart = canvasPoint;
            e.canvas.boxPane = pane;
            if (!io.KeyCtrl) {
                e.selection.clear();
            }
        }
    }
    if (e.canvas.drag && e.canvas.drag->handle.pane == pane) {
        if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
            if (ImGui::IsMouseDragging(ImGuiMouseButton_Left, 1.0f)) {
                moveDraggedHandle(e, canvasPoint);
            }
            ImGui::SetMouseCursor(e.canvas.drag->whole ? ImGuiMouseCursor_ResizeAll : ImGuiMouseCursor_Hand);
        } else {
            e.history.endDrag();
            e.canvas.drag.reset();
        }
    } else if (hovered && e.canvas.hover && e.canvas.hover->pane == pane) {
        ImGui::SetMouseCursor(io.KeyShift ? ImGuiMouseCursor_ResizeAll : ImGuiMouseCursor_Hand);
    } else if (hovered && e.canvas.tool != Tool::Select && pane == Pane::Source) {
        ImGui::SetMouseCursor(ImGuiMouseCursor_TextInput); // the I-beam is ImGui 1.86's nearest to a crosshair
    }
    if (e.canvas.boxStart && e.canvas.boxPane == pane) {
        updateBoxSelection(e, pane, rectMin, canvasPoint);
    }
}

void finishCanvasInput(Editor& e)
{
    if (e.canvas.panning) {
        if (ImGui::IsMouseDown(ImGuiMouseButton_Middle) || ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
            e.canvas.view.offset -= vec(ImGui::GetIO().MouseDelta) / e.canvas.view.zoom;
            e.canvas.viewFitted = false;
            ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeAll);
        } else {
            e.canvas.panning = false;
        }
    }
    if (e.canvas.drag && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
        e.history.endDrag();
        e.canvas.drag.reset();
    }
}

} // namespace simplicia::ui
