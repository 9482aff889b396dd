#include "ui/view.h"

#include <algorithm>

namespace simplicia::ui {

View fitView(Vec2 rectSize, int canvasW, int canvasH)
{
    if (canvasW <= 0 || canvasH <= 0) {
        return View{};
    }
    return fitRectView(rectSize, Vec2(0.0), Vec2(canvasW, canvasH));
}

View fitRectView(Vec2 rectSize, Vec2 lo, Vec2 hi)
{
    View v;
    const Vec2 size = hi - lo;
    if (!(size.x > 0.0) || !(size.y > 0.0) || rectSize.x <= 1.0 || rectSize.y <= 1.0) {
        return v;
    }
    const double margin = 0.96;
    v.zoom = std::clamp(margin * std::min(rectSize.x / size.x, rectSize.y / size.y), kMinZoom, kMaxZoom);
    v.offset = 0.5 * (lo + hi) - 0.5 * rectSize / v.zoom;
    return v;
}

View actualSizeView(const View& view, Vec2 rectSize)
{
    return zoomAbout(view, 0.5 * rectSize, 1.0 / view.zoom);
}

View zoomAbout(const View& view, Vec2 cursor, double factor)
{
    View v = view;
    const Vec2 anchor = view.offset + cursor / view.zoom;
    v.zoom = std::clamp(view.zoom * factor, kMinZoom, kMaxZoom);
    v.offset = anchor - cursor / v.zoom;
    return v;
}

} // namespace simplicia::ui
