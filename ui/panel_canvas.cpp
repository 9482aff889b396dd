// The canvas panel: the source image with its source simplices and the live result with its target simplices,
// side by side or one at a time, with the toolbar, the fitted view and the overlays (grid, folds, mirror axis, the
// feature being placed). The mouse on the panes is canvas_input.cpp.
#include "core/track.h"
#include "render/display.h"
#include "ui/canvas_internal.h"
#include "ui/imgui_util.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace simplicia::ui {

namespace {

constexpr double kHandleRadius = 6.0; // screen px
constexpr ImU32 kSourceColor = IM_COL32(80, 200, 255, 255);
constexpr ImU32 kTargetColor = IM_COL32(255, 170, 40, 255);
constexpr ImU32 kSelectedColor = IM_COL32(255, 255, 255, 255);
constexpr ImU32 kPendingColor = IM_COL32(120, 255, 120, 255);

constexpr ImU32 kPaneColor = IM_COL32(38, 38, 42, 255);

/// The part of the pane [a, b] outside the picture [c0, c1], in up to four rectangles.
void fillAround(ImDrawList* dl, ImVec2 a, ImVec2 b, ImVec2 c0, ImVec2 c1, ImU32 color)
{
    const float top = std::clamp(c0.y, a.y, b.y);
    const float bottom = std::clamp(c1.y, a.y, b.y);
    const float left = std::clamp(c0.x, a.x, b.x);
    const float right = std::clamp(c1.x, a.x, b.x);
    auto fill = [&](float x0, float y0, float x1, float y1) {
        if (x1 > x0 && y1 > y0) {
            dl->AddRectFilled(ImVec2(x0, y0), ImVec2(x1, y1), color);
        }
    };
    fill(a.x, a.y, b.x, top);
    fill(a.x, bottom, b.x, b.y);
    fill(a.x, top, left, bottom);
    fill(right, top, b.x, bottom);
}

/// ImGui draw callback: the next commands draw without blending (until ImDrawCallback_ResetRenderState).
void beginOpaqueImage(const ImDrawList*, const ImDrawCmd*)
{
    display::beginOpaqueImage();
}

const char* toolName(Tool t)
{
    switch (t) {
    case Tool::Select:
        return "Select";
    case Tool::Point:
        return "Point";
    case Tool::Line:
        return "Line";
    case Tool::Triangle:
        return "Triangle";
    }
    return "";
}

/// The view fitFace / fitCanvas ask for: the shown image's face (its landmarks' box with room for the forehead and
/// the hair, carried onto the canvas), else the whole canvas; the canvas too when the face fills it anyway.
View fittedView(const Editor& e, Vec2 paneSize)
{
    const View canvas = fitView(paneSize, canvasWidth(e), canvasHeight(e));
    const ProjectImage& img = e.doc.project().images[static_cast<std::size_t>(shownImageIndex(e))];
    if (e.canvas.fitWholeCanvas || img.landmarks.size() != 68) {
        return canvas;
    }
    const Placement placement = img.placement.value_or(Placement{});
    Vec2 lo(1e300);
    Vec2 hi(-1e300);
    for (const Vec2& l : img.landmarks) {
        const Vec2 c = placement.apply(l);
        lo = glm::min(lo, c);
        hi = glm::max(hi, c);
    }
    // The 68 points run from the brows to the chin: the forehead and hair above are about half as tall again.
    const Vec2 size = hi - lo;
    const double side = std::max(size.x, size.y) * 1.7;
    const Vec2 centre(0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y) - 0.12 * size.y);
    const View face = fitRectView(paneSize, centre - Vec2(0.5 * side), centre + Vec2(0.5 * side));
    return face.zoom > canvas.zoom ? face : canvas;
}

void drawSimplex(ImDrawList* dl, const std::vector<ImVec2>& pts, ImU32 color, float thickness)
{
    if (pts.size() == 2) {
        dl->AddLine(pts[0], pts[1], color, thickness);
    } else if (pts.size() == 3) {
        dl->AddTriangleFilled(pts[0], pts[1], pts[2], (color & 0x00FFFFFFu) | 0x30000000u);
        dl->AddTriangle(pts[0], pts[1], pts[2], color, thickness);
    }
}

void drawHandle(ImDrawList* dl, ImVec2 c, Pane pane, ImU32 color, bool hovered)
{
    const float r = static_cast<float>(kHandleRadius) * (hovered ? 1.35f : 1.0f);
    if (pane == Pane::Source) {
        // 10 segments: round at this radius, and half of ImGui's automatic count (llvmpipe sets up every triangle).
        dl->AddCircleFilled(c, r, IM_COL32(0, 0, 0, 160), 10);
        dl->AddCircle(c, r, color, 10, 2.0f);
    } else {
        dl->AddRectFilled(ImVec2(c.x - r, c.y - r), ImVec2(c.x + r, c.y + r), IM_COL32(0, 0, 0, 160));
        dl->AddRect(ImVec2(c.x - r, c.y - r), ImVec2(c.x + r, c.y + r), color, 0.0f, 0, 2.0f);
    }
    if (hovered) {
        dl->AddCircle(c, r + 4.0f, kSelectedColor, 16, 1.0f);
    }
}

/// Onion skin: each feature's previous and next keys' targets, drawn faintly (previous green, next red).
void drawOnionSkin(const Editor& e, ImDrawList* dl, Vec2 rectMin)
{
    const Project& p = e.doc.project();
    for (const Feature& f : p.features) {
        const GeometryKey* prev = nullptr;
        const GeometryKey* next = nullptr;
        for (const GeometryKey& k : f.target) {
            if (k.t < e.time - kKeyTimeTolerance) {
                prev = &k;
            } else if (k.t > e.time + kKeyTimeTolerance && next == nullptr) {
                next = &k;
            }
        }
        const std::pair<const GeometryKey*, ImU32> faint[] = {{prev, IM_COL32(90, 255, 120, 110)},
                                                              {next, IM_COL32(255, 90, 90, 110)}};
        for (const auto& [key, color] : faint) {
            if (key == nullptr) {
                continue;
            }
            std::vector<ImVec2> pts;
            for (const Vec2& v : keyGeometry(p, f, *key)) {
                pts.push_back(im(e.canvas.view.toScreen(rectMin, v)));
            }
            drawSimplex(dl, pts, color, 1.0f);
            for (const ImVec2& c : pts) {
                dl->AddCircle(c, 3.0f, color, 8, 1.0f);
            }
        }
    }
}

void drawFeatures(Editor& e, ImDrawList* dl, Pane pane, Vec2 rectMin)
{
    const Project& p = e.doc.project();
    if (pane == Pane::Result && e.timeline.onionSkin) {
        drawOnionSkin(e, dl, rectMin);
    }
    for (const Feature& f : p.features) {
        if (featureHidden(e, f)) {
            continue;
        }
        const std::vector<Vec2> verts = paneVertices(e, f, pane);
        if (verts.empty()) {
            continue;
        }
        const bool selected = isSelected(e, f.id);
        // A locked feature is drawn faint: it warps the picture but its handles do not move.
        const ImU32 base = featureLocked(e, f)    ? (pane == Pane::Source ? kSourceColor : kTargetColor) & 0x70FFFFFFu
                           : pane == Pane::Source ? kSourceColor
                                                  : kTargetColor;
        const ImU32 color = selected ? kSelectedColor : base;
        std::vector<ImVec2> pts;
        for (const Vec2& v : verts) {
            pts.push_back(im(e.canvas.view.toScreen(rectMin, v)));
        }
        drawSimplex(dl, pts, color, selected ? 2.5f : 1.5f);
        for (std::size_t v = 0; v < pts.size(); ++v) {
            const bool hovered = e.canvas.hover && e.canvas.hover->pane == pane &&
                                 e.canvas.hover->ref.featureId == f.id &&
                                 e.canvas.hover->ref.vertex == static_cast<int>(v);
            drawHandle(dl, pts[v], pane, selected ? kSelectedColor : base, hovered);
        }
        if (selected || (e.canvas.hover && e.canvas.hover->ref.featureId == f.id)) {
            dl->AddText(ImVec2(pts[0].x + 9.0f, pts[0].y - 18.0f), color, f.id.c_str());
        }
    }
}

void drawPane(Editor& e, Pane pane, Vec2 rectMin, Vec2 rectSize)
{
    ImGui::SetCursorScreenPos(im(rectMin));
    ImGui::InvisibleButton(pane == Pane::Source ? "##source" : "##result", im(rectSize),
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonMiddle |
                               ImGuiButtonFlags_MouseButtonRight);
    const bool hovered = ImGui::IsItemHovered();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 a = im(rectMin);
    const ImVec2 b = im(rectMin + rectSize);
    dl->PushClipRect(a, b, true);
    const unsigned tex = !e.pictures.images     ? 0u
                         : pane == Pane::Source ? e.pictures.sourceRenderer->canvasTexture()
                                                : e.pictures.resultRenderer->canvasTexture();
    if (tex == 0) {
        dl->AddRectFilled(a, b, kPaneColor); // no picture (yet): the whole pane
    }
    if (e.pictures.images) {
        const Vec2 c0 = e.canvas.view.toScreen(rectMin, Vec2(0.0));
        const Vec2 c1 = e.canvas.view.toScreen(rectMin, Vec2(canvasWidth(e), canvasHeight(e)));
        if (tex != 0) {
            // Filtered for the zoom it is shown at (mipmaps when zoomed well out).
            (pane == Pane::Source ? *e.pictures.sourceRenderer : *e.pictures.resultRenderer)
                .prepareDisplay(e.canvas.view.zoom);
            // A software rasteriser pays for every pixel ImGui fills (bench/README.md, "Editor"), so the pane's grey
            // goes only around the picture, and an opaque picture is drawn unblended.
            fillAround(dl, a, b, im(c0), im(c1), kPaneColor);
            const bool opaque = e.pictures.images->canvas.background.a >= 1.0;
            if (opaque) {
                dl->AddCallback(beginOpaqueImage, nullptr);
            }
            // GL's row 0 is at the bottom: flip v.
            dl->AddImage(reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(tex)), im(c0), im(c1),
                         ImVec2(0.0f, 1.0f), ImVec2(1.0f, 0.0f));
            if (opaque) {
                dl->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
            }
        }
        dl->AddRect(im(c0), im(c1), IM_COL32(90, 90, 90, 255));
        if (pane == Pane::Result) {
            for (std::size_t i = 0; i + 1 < e.pictures.gridLines.size(); i += 2) {
                dl->AddLine(im(e.canvas.view.toScreen(rectMin, e.pictures.gridLines[i])),
                            im(e.canvas.view.toScreen(rectMin, e.pictures.gridLines[i + 1])),
                            IM_COL32(255, 255, 255, 70));
            }
            for (std::size_t i = 0; i + 2 < e.pictures.foldTriangles.size(); i += 3) {
                dl->AddTriangleFilled(im(e.canvas.view.toScreen(rectMin, e.pictures.foldTriangles[i])),
                                      im(e.canvas.view.toScreen(rectMin, e.pictures.foldTriangles[i + 1])),
                                      im(e.canvas.view.toScreen(rectMin, e.pictures.foldTriangles[i + 2])),
                                      IM_COL32(255, 0, 0, 170));
            }
            // Rings around where folds are, and a note in the corner: a fold of slivers is easy to miss.
            const float ring = std::max(9.0f, static_cast<float>(12.0 * e.canvas.view.zoom));
            for (const Vec2& m : e.pictures.foldMarks) {
                const ImVec2 c = im(e.canvas.view.toScreen(rectMin, m));
                dl->AddCircle(c, ring, IM_COL32(0, 0, 0, 200), 16, 4.0f);
                dl->AddCircle(c, ring, IM_COL32(255, 40, 40, 255), 16, 2.0f);
            }
            if (e.pictures.stats.folded > 0 && e.canvas.showFolds) {
                char note[96];
                std::snprintf(note, sizeof note, "%lld folded triangles (ringed in red)",
                              static_cast<long long>(e.pictures.stats.folded));
                const ImVec2 at(a.x + 8.0f, a.y + 8.0f);
                const ImVec2 size = ImGui::CalcTextSize(note);
                dl->AddRectFilled(ImVec2(at.x - 4.0f, at.y - 2.0f), ImVec2(at.x + size.x + 4.0f, at.y + size.y + 2.0f),
                                  IM_COL32(120, 0, 0, 230));
                dl->AddText(at, IM_COL32(255, 255, 255, 255), note);
            }
        }
        if (pane == Pane::Source && e.canvas.mirrorAxis >= 0.0) {
            const double x = e.canvas.view.toScreen(rectMin, Vec2(e.canvas.mirrorAxis, 0.0)).x;
            dl->AddLine(ImVec2(static_cast<float>(x), a.y), ImVec2(static_cast<float>(x), b.y),
                        IM_COL32(255, 80, 200, 160), 1.0f);
        }
        if (e.canvas.showHandles) {
            drawFeatures(e, dl, pane, rectMin);
        }
        if (pane == Pane::Source && !e.canvas.pending.empty()) {
            std::vector<ImVec2> pts;
            for (const Vec2& v : e.canvas.pending) {
                pts.push_back(im(e.canvas.view.toScreen(rectMin, v)));
            }
            pts.push_back(ImGui::GetIO().MousePos);
            for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
                dl->AddLine(pts[i], pts[i + 1], kPendingColor, 1.5f);
            }
            for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
                dl->AddCircleFilled(pts[i], 4.0f, kPendingColor);
            }
        }
        handlePaneInput(e, pane, rectMin, hovered);
    } else {
        dl->AddText(ImVec2(a.x + 12.0f, a.y + 12.0f), IM_COL32(200, 200, 200, 255),
                    "No image. Open a project or an image (Ctrl+O), or drop one onto the window.");
    }
    dl->AddText(ImVec2(a.x + 6.0f, b.y - 20.0f), IM_COL32(220, 220, 220, 200),
                pane == Pane::Source ? "source" : "result");
    dl->PopClipRect();
}

void drawToolbar(Editor& e)
{
    static constexpr Tool kTools[] = {Tool::Select, Tool::Point, Tool::Line, Tool::Triangle};
    static constexpr const char* kTips[] = {
        "Select and drag handles (V). Circles are sources, squares are targets.",
        "Point pair (P): click once on the source image.",
        "Line pair (L): click the two ends on the source image.",
        "Triangle pair (T): click the three corners on the source image.",
    };
    for (int i = 0; i < 4; ++i) {
        if (i > 0) {
            ImGui::SameLine();
        }
        if (ImGui::RadioButton(toolName(kTools[i]), e.canvas.tool == kTools[i])) {
            e.canvas.tool = kTools[i];
            e.canvas.pending.clear();
        }
        tooltip(kTips[i]);
    }
    ImGui::SameLine(0.0f, 24.0f);
    if (ImGui::Button("Fit")) {
        fitFace(e);
    }
    tooltip("Fit the face into the view when there is one, else the canvas (F; Shift+F: the whole canvas)");
    ImGui::SameLine();
    if (ImGui::Button("1:1")) {
        actualSize(e);
    }
    tooltip("One canvas pixel per screen pixel (1)");
    ImGui::SameLine();
    const char* modes[] = {"Side by side", "Source", "Result"};
    int mode = static_cast<int>(e.canvas.viewMode);
    ImGui::SetNextItemWidth(120.0f);
    if (ImGui::Combo("##mode", &mode, modes, 3)) {
        e.canvas.viewMode = static_cast<ViewMode>(mode);
    }
    tooltip("What the canvas shows (Tab)");
    const Project& p = e.doc.project();
    if (p.images.size() > 1) {
        ImGui::SameLine();
        ImGui::SetNextItemWidth(100.0f);
        if (ImGui::BeginCombo("##image", p.images[static_cast<std::size_t>(shownImageIndex(e))].id.c_str())) {
            for (std::size_t i = 0; i < p.images.size(); ++i) {
                if (ImGui::Selectable(p.images[i].id.c_str(), static_cast<int>(i) == e.canvas.sourceImage)) {
                    e.canvas.sourceImage = static_cast<int>(i);
                }
            }
            ImGui::EndCombo();
        }
        tooltip("The image shown in the source pane (and that new features are placed on)");
    }
    ImGui::SameLine(0.0f, 24.0f);
    ImGui::SetNextItemWidth(90.0f);
    double axis = e.canvas.mirrorAxis >= 0.0 ? e.canvas.mirrorAxis : 0.5 * canvasWidth(e);
    if (ImGui::DragScalar("mirror x", ImGuiDataType_Double, &axis, 0.5f, nullptr, nullptr, "%.1f")) {
        e.canvas.mirrorAxis = std::max(axis, 0.0);
    }
    tooltip("The vertical axis x = a that Mirror (Ctrl+M) reflects the selection across (shown in magenta)");
}

} // namespace

void fitFace(Editor& e)
{
    e.canvas.fitPending = true;
    e.canvas.fitWholeCanvas = false;
}

void fitCanvas(Editor& e)
{
    e.canvas.fitPending = true;
    e.canvas.fitWholeCanvas = true;
}

void actualSize(Editor& e)
{
    e.canvas.view = actualSizeView(e.canvas.view, e.canvas.paneSize);
    e.canvas.viewFitted = false;
}

void drawCanvasPanel(Editor& e, Vec2 pos, Vec2 size)
{
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8.0f, 8.0f));
    if (beginPanel("Canvas", pos, size,
                   ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse)) {
        drawToolbar(e);
        const Vec2 origin = vec(ImGui::GetCursorScreenPos());
        const Vec2 avail = vec(ImGui::GetContentRegionAvail());
        const double gap = 4.0;
        const bool both = e.canvas.viewMode == ViewMode::SideBySide;
        const Vec2 paneSize(both ? std::floor((avail.x - gap) / 2.0) : avail.x, std::max(avail.y, 50.0));
        e.canvas.paneSize = paneSize;
        if (e.canvas.viewFitted && paneSize != e.canvas.fittedPaneSize) {
            e.canvas.fitPending = true; // another view mode, or a resized window: the fit follows the pane
        }
        if (e.canvas.fitPending && e.pictures.images) {
            e.canvas.view = fittedView(e, paneSize);
            e.canvas.fitPending = false;
            e.canvas.viewFitted = true;
            e.canvas.fittedPaneSize = paneSize;
        }
        e.canvas.sourcePaneMin = Vec2(-1.0);
        e.canvas.resultPaneMin = Vec2(-1.0);
        if (both || e.canvas.viewMode == ViewMode::Source) {
            e.canvas.sourcePaneMin = origin;
            drawPane(e, Pane::Source, origin, paneSize);
        }
        if (both || e.canvas.viewMode == ViewMode::Result) {
            e.canvas.resultPaneMin = origin + Vec2(both ? paneSize.x + gap : 0.0, 0.0);
            drawPane(e, Pane::Result, e.canvas.resultPaneMin, paneSize);
        }
        finishCanvasInput(e);
    }
    ImGui::End();
    ImGui::PopStyleVar();
}

} // namespace simplicia::ui
