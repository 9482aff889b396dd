#pragma once
// The canvas view transform of the editor: screen = rectMin + (canvas - offset) * zoom. No ImGui here.
#include "core/simplex.h"

namespace simplicia::ui {

struct View {
    Vec2 offset{0.0};  ///< canvas point at the top-left corner of the view rectangle
    double zoom = 1.0; ///< screen pixels per canvas pixel

    Vec2 toScreen(Vec2 rectMin, Vec2 canvas) const { return rectMin + (canvas - offset) * zoom; }
    Vec2 toCanvas(Vec2 rectMin, Vec2 screen) const { return offset + (screen - rectMin) / zoom; }
};

inline constexpr double kMinZoom = 1.0 / 64.0;
inline constexpr double kMaxZoom = 64.0;

/// The whole canvas (w x h) centred in a rectangle of `rectSize` screen pixels, with a small margin.
View fitView(Vec2 rectSize, int canvasW, int canvasH);
/// The canvas rectangle [lo, hi] centred in a rectangle of `rectSize` screen pixels, filling it but for the same
/// small margin (a face, say).
View fitRectView(Vec2 rectSize, Vec2 lo, Vec2 hi);
/// 1:1 (zoom 1), keeping the canvas point at the rectangle's centre where it is.
View actualSizeView(const View& view, Vec2 rectSize);
/// Zooms by `factor` (clamped to [kMinZoom, kMaxZoom]) keeping the canvas point under `cursor` (relative to the
/// rectangle's top-left) fixed.
View zoomAbout(const View& view, Vec2 cursor, double factor);

} // namespace simplicia::ui
