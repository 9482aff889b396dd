#pragma once
// High-frequency scenes for the texture filter, shared by the core and GL tests: a checkerboard sheared, rotated,
// strongly minified and strongly magnified by local warps (features with anchors, the project's default weights),
// and the supersampled reference each renderer is measured against.
#include "core/forward_grid.h"
#include "core/frame.h"
#include "core/raster.h"
#include "core/texture.h"

#include <algorithm>
#include <limits>

#include <cmath>
#include <string>
#include <vector>

namespace simplicia::test {

/// An opaque checkerboard of 8-bit colours (as a decoded PNG would hold), squares of `square` px: the
/// highest-contrast, highest-frequency picture a warp can alias.
inline Image checkerboard(int w, int h, int square)
{
    Image img(w, h);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const bool on = ((x / square) + (y / square)) % 2 == 1;
            img.set(x, y,
                    on ? glm::vec4(230 / 255.f, 154 / 255.f, 128 / 255.f, 1.f)
                       : glm::vec4(20 / 255.f, 40 / 255.f, 60 / 255.f, 1.f));
        }
    }
    return img;
}

struct FilterScene {
    std::string name;
    Project project;
    ProjectImages images;
};

inline Feature filterFeature(const std::string& id, SimplexKind kind, std::vector<Vec2> source,
                             std::vector<Vec2> target = {})
{
    Feature f;
    f.id = id;
    f.kind = kind;
    f.source = {{"a", std::move(source)}};
    if (!target.empty()) {
        GeometryKey k;
        k.points = std::move(target);
        f.target = {k};
    }
    return f;
}

/// The scenes on a 192 x 192 checkerboard of 6 px squares, anchored at the corners and edge midpoints, project
/// defaults otherwise (exp weights, mu = 40; 4 px grid; clamp border):
///   shear      a triangle sheared by x' = x + 0.8 (y - 70),
///   rotation   a line turned 35 degrees about its middle, and a point,
///   minify     a triangle shrunk to a third (the caricature's shrunk mouth, stronger),
///   magnify    a triangle grown 3 times.
inline std::vector<FilterScene> filterScenes()
{
    const int size = 192;
    std::vector<FilterScene> out;
    const auto base = [&](const std::string& name) {
        FilterScene s;
        s.name = name;
        s.project.canvas = Canvas{size, size, {0, 0, 0, 1}};
        ProjectImage pi;
        pi.id = "a";
        pi.path = "checkerboard";
        s.project.images = {pi};
        s.images.images = {checkerboard(size, size, 6)};
        s.images.canvas = *s.project.canvas;
        const double w = size, h = size;
        const std::vector<Vec2> anchors = {{0, 0},     {w / 2, 0}, {w, 0},     {0, h / 2},
                                           {w, h / 2}, {0, h},     {w / 2, h}, {w, h}};
        for (std::size_t i = 0; i < anchors.size(); ++i) {
            s.project.features.push_back(filterFeature("anchor" + std::to_string(i), SimplexKind::Point, {anchors[i]}));
        }
        return s;
    };
    {
        FilterScene s = base("shear");
        const std::vector<Vec2> src = {{60, 70}, {130, 70}, {95, 130}};
        std::vector<Vec2> dst;
        for (const Vec2& p : src) {
            dst.push_back(Vec2(p.x + 0.8 * (p.y - 70), p.y));
        }
        s.project.features.push_back(filterFeature("tri", SimplexKind::Triangle, src, dst));
        out.push_back(std::move(s));
    }
    {
        FilterScene s = base("rotation");
        const Vec2 p(60, 96), q(132, 96), c = (p + q) * 0.5;
        const double a = 35.0 * M_PI / 180.0;
        const auto turn = [&](Vec2 v) {
            const Vec2 d = v - c;
            return c + Vec2(std::cos(a) * d.x - std::sin(a) * d.y, std::sin(a) * d.x + std::cos(a) * d.y);
        };
        s.project.features.push_back(filterFeature("line", SimplexKind::Line, {p, q}, {turn(p), turn(q)}));
        s.project.features.push_back(filterFeature("point", SimplexKind::Point, {{96, 150}}, {{100, 146}}));
        out.push_back(std::move(s));
    }
    {
        FilterScene s = base("minify");
        const std::vector<Vec2> src = {{50, 60}, {142, 60}, {96, 140}};
        const Vec2 c(96, 87);
        std::vector<Vec2> dst;
        for (const Vec2& p : src) {
            dst.push_back(c + (p - c) / 3.0);
        }
        s.project.features.push_back(filterFeature("tri", SimplexKind::Triangle, src, dst));
        out.push_back(std::move(s));
    }
    {
        FilterScene s = base("magnify");
        const std::vector<Vec2> src = {{84, 84}, {108, 84}, {96, 106}};
        const Vec2 c(96, 91);
        std::vector<Vec2> dst;
        for (const Vec2& p : src) {
            dst.push_back(c + (p - c) * 3.0);
        }
        s.project.features.push_back(filterFeature("tri", SimplexKind::Triangle, src, dst));
        out.push_back(std::move(s));
    }
    return out;
}

/// The truth a renderer is measured against: the same moved grid rasterised with one bilinear tap of the
/// full-resolution image at each of k x k sample points a pixel (an ordered grid; 8 x 8 = 64 by default), boxed
/// down to the canvas. Opaque layers only (the scenes' clamp border covers the canvas).
inline Image supersampledReference(const ForwardGrid& grid, const Image& texture, int width, int height, int k = 8)
{
    ForwardGrid big = grid;
    for (Vec2& p : big.moved) {
        p *= static_cast<double>(k);
    }
    Image fine(width * k, height * k);
    rasterizeGrid(big, texture, fine);
    Image out(width, height);
    const float norm = 1.0f / static_cast<float>(k * k);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            glm::vec4 sum(0.0f);
            for (int j = 0; j < k; ++j) {
                for (int i = 0; i < k; ++i) {
                    sum += fine.at(x * k + i, y * k + j);
                }
            }
            out.set(x, y, sum * norm);
        }
    }
    return out;
}

/// Which pixels the footprint filter filters: 1 where the pixel centre lies in a moved triangle whose footprint
/// exceeds a texel along one of the image's axes (extent > FootprintPlan::kExact: the warp minifies or turns there),
/// 0 where it fits within a texel (one exact tap) or nothing covers the pixel. The last triangle in index order
/// that holds the centre decides, as the rasterisers draw.
inline std::vector<std::uint8_t> filteredMask(const ForwardGrid& grid, int width, int height)
{
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
    for (std::size_t t = 0; t < grid.triangleCount(); ++t) {
        const std::uint32_t i0 = grid.indices[3 * t], i1 = grid.indices[3 * t + 1], i2 = grid.indices[3 * t + 2];
        const Vec2 p0 = grid.moved[i0], p1 = grid.moved[i1], p2 = grid.moved[i2];
        const Vec2 e1 = p1 - p0, e2 = p2 - p0, f1 = grid.uv[i1] - grid.uv[i0], f2 = grid.uv[i2] - grid.uv[i0];
        const double det = e1.x * e2.y - e1.y * e2.x;
        if (std::abs(det) < 1e-12) {
            continue;
        }
        // d(uv)/dx and d(uv)/dy of the affine map that carries the moved triangle onto its texels.
        const Vec2 a = (f1 * e2.y - f2 * e1.y) / det, b = (f2 * e1.x - f1 * e2.x) / det;
        const double extent = std::max(std::abs(a.x) + std::abs(b.x), std::abs(a.y) + std::abs(b.y));
        const std::uint8_t value = extent > FootprintPlan::kExact ? 1 : 0;
        const int x0 = std::max(0, static_cast<int>(std::floor(std::min({p0.x, p1.x, p2.x}))));
        const int x1 = std::min(width - 1, static_cast<int>(std::ceil(std::max({p0.x, p1.x, p2.x}))));
        const int y0 = std::max(0, static_cast<int>(std::floor(std::min({p0.y, p1.y, p2.y}))));
        const int y1 = std::min(height - 1, static_cast<int>(std::ceil(std::max({p0.y, p1.y, p2.y}))));
        const double sign = det > 0 ? 1.0 : -1.0;
        const auto side = [&](Vec2 u, Vec2 v, Vec2 q) {
            return sign * ((v.x - u.x) * (q.y - u.y) - (v.y - u.y) * (q.x - u.x));
        };
        for (int y = y0; y <= y1; ++y) {
            for (int x = x0; x <= x1; ++x) {
                const Vec2 q(x + 0.5, y + 0.5);
                if (side(p0, p1, q) >= 0 && side(p1, p2, q) >= 0 && side(p2, p0, q) >= 0) {
                    mask[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)] =
                        value;
                }
            }
        }
    }
    return mask;
}

/// PSNR of a against b over the pixels where mask equals `which` (all four channels); infinity when they are equal
/// there, NaN when no pixel is selected.
inline double maskedPsnr(const Image& a, const Image& b, const std::vector<std::uint8_t>& mask, std::uint8_t which)
{
    double se = 0.0;
    std::size_t n = 0;
    for (std::size_t p = 0; p < mask.size(); ++p) {
        if (mask[p] != which) {
            continue;
        }
        for (std::size_t c = 0; c < 4; ++c) {
            const double d = static_cast<double>(a.rgba[4 * p + c]) - static_cast<double>(b.rgba[4 * p + c]);
            se += d * d;
        }
        n += 4;
    }
    if (n == 0) {
        return std::numeric_limits<double>::quiet_NaN();
    }
    if (se == 0.0) {
        return std::numeric_limits<double>::infinity();
    }
    return 10.0 * std::log10(static_cast<double>(n) / se);
}

/// The fraction of the mask's pixels that are 1.
inline double maskShare(const std::vector<std::uint8_t>& mask)
{
    std::size_t n = 0;
    for (const std::uint8_t m : mask) {
        n += m;
    }
    return mask.empty() ? 0.0 : static_cast<double>(n) / static_cast<double>(mask.size());
}

} // namespace simplicia::test
