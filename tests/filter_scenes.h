#pragma once
// High-frequency scenes for the texture filter, shared by the core and GL tests: a checkerboard sheared, rotated,
// strongly minified and strongly magnified by local warps (features with anchors, the project's default weights),
// and the supersampled reference each renderer is measured against.
#include "core/forward_grid.h"
#include "core/frame.h"
#include "core/raster.h"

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

} // namespace simplicia::test
