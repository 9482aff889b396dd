// The CPU renderers: forward grid rasteriser and per-pixel inverse warp.
#include "core/forward_grid.h"
#include "core/frame.h"
#include "core/image_io.h"
#include "core/raster.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <optional>
#include <random>

using namespace simplicia;

namespace {

std::string facePath()
{
    return std::string(SIMPLICIA_SOURCE_DIR) + "/examples/faces/grace_hopper.jpg";
}

Feature feature(const std::string& id, SimplexKind kind, std::vector<Vec2> src, std::vector<Vec2> dst = {})
{
    Feature f;
    f.id = id;
    f.kind = kind;
    f.source = {{"a", src}};
    if (!dst.empty()) {
        GeometryKey k;
        k.points = std::move(dst);
        f.target = {k};
    }
    return f;
}

Project oneImageProject(int w, int h)
{
    Project p;
    p.canvas = Canvas{w, h, {0, 0, 0, 1}};
    ProjectImage img;
    img.id = "a";
    img.path = "unused";
    p.images = {img};
    return p;
}

int to8(float v)
{
    return static_cast<int>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}

// A plain per-pixel FBIM (Beier & Neely 1992, multiple lines), written from the paper in double precision.
// Returns the source point X' for destination pixel X.
Vec2 plainFbim(const std::vector<SimplexPair>& pairs, Vec2 X, double a, double b, double p)
{
    Vec2 dsum(0.0);
    double wsum = 0.0;
    for (const SimplexPair& pr : pairs) {
        const Vec2 P = pr.target.v[0], Q = pr.target.v[1];   // the line in the destination
        const Vec2 Ps = pr.source.v[0], Qs = pr.source.v[1]; // the line in the source
        const Vec2 PQ = Q - P;
        const double len = std::sqrt(PQ.x * PQ.x + PQ.y * PQ.y);
        const double u = ((X.x - P.x) * PQ.x + (X.y - P.y) * PQ.y) / (len * len);
        const double v = ((X.x - P.x) * -PQ.y + (X.y - P.y) * PQ.x) / len;
        const Vec2 PQs = Qs - Ps;
        const double lens = std::sqrt(PQs.x * PQs.x + PQs.y * PQs.y);
        const Vec2 Xs = Ps + u * PQs + v * Vec2(-PQs.y, PQs.x) / lens;
        double dist;
        if (u < 0) {
            dist = std::sqrt((X.x - P.x) * (X.x - P.x) + (X.y - P.y) * (X.y - P.y));
        } else if (u > 1) {
            dist = std::sqrt((X.x - Q.x) * (X.x - Q.x) + (X.y - Q.y) * (X.y - Q.y));
        } else {
            dist = std::abs(v);
        }
        const double w = std::pow(std::pow(len, p) / (a + dist), b);
        dsum += w * (Xs - X);
        wsum += w;
    }
    return X + dsum / wsum;
}

} // namespace

TEST(Render, IdentityReproducesEightBitInputExactlyBothMappings)
{
    auto tex = readImage(facePath());
    ASSERT_TRUE(tex) << tex.error().message;
    Project p = oneImageProject(tex->width, tex->height);
    // Targets equal sources, one of each kind.
    p.features = {feature("pt", SimplexKind::Point, {{100, 100}}, {{100, 100}}),
                  feature("ln", SimplexKind::Line, {{200, 150}, {300, 170}}, {{200, 150}, {300, 170}}),
                  feature("tr", SimplexKind::Triangle, {{220, 300}, {300, 310}, {260, 360}},
                          {{220, 300}, {300, 310}, {260, 360}})};
    ProjectImages images{{*tex}, *p.canvas, {}};
    for (Mapping m : {Mapping::Forward, Mapping::Inverse}) {
        p.defaults.mapping = m;
        // The default filter (footprint, 4 coverage samples) and one bilinear tap a pixel: where the warp does not
        // minify the footprint filter is one tap at the preimage, so both reproduce the image.
        const Image out = renderFrameCpu(p, images, 0.0);
        const Image plain = renderFrameCpu(p, images, 0.0, RasterOptions{TextureFilter::Bilinear, 1});
        int differing = 0;
        for (std::size_t i = 0; i < out.rgba.size(); ++i) {
            differing += to8(out.rgba[i]) != to8(tex->rgba[i]) ? 1 : 0;
            differing += to8(plain.rgba[i]) != to8(tex->rgba[i]) ? 1 : 0;
        }
        EXPECT_EQ(differing, 0) << "mapping " << mappingName(m); // tolerance: exact at 8 bits
    }
}

TEST(Render, PlacementMovesThePictureExactly)
{
    const Image tex = test::random8BitImage(40, 30, 3);
    Project p = oneImageProject(80, 70);
    p.images[0].placement = Placement{1.0, 0.0, Vec2(10, 5)};
    ProjectImages images{{tex}, *p.canvas, {}};
    // The default filter: a translation and a magnifying turn never minify, so each pixel is one bilinear tap.
    const RasterOptions exact{};
    const Image out = renderFrameCpu(p, images, 0.0, exact);
    for (int y = 0; y < tex.height; ++y) {
        for (int x = 0; x < tex.width; ++x) {
            const glm::vec4 a = out.at(x + 10, y + 5), b = tex.at(x, y);
            ASSERT_EQ(to8(a.r), to8(b.r)) << x << "," << y; // tolerance: exact at 8 bits
            ASSERT_EQ(to8(a.g), to8(b.g));
        }
    }
    // A scaled, rotated placement: every covered pixel shows the texture at the inverse-placed pixel centre.
    p.images[0].placement = Placement{1.7, 30.0, Vec2(30, -5)};
    const Image rotated = renderFrameCpu(p, images, 0.0, exact);
    int checked = 0;
    for (int y = 0; y < 70; ++y) {
        for (int x = 0; x < 80; ++x) {
            const Vec2 q = p.images[0].placement->applyInverse(Vec2(x + 0.5, y + 0.5));
            if (q.x < 1 || q.y < 1 || q.x > tex.width - 1 || q.y > tex.height - 1) {
                continue;
            }
            const glm::vec4 e = tex.sampleBilinear(q.x, q.y);
            const glm::vec4 a = rotated.at(x, y);
            // tolerance: 8-bit texels are interpolated with weights in steps of 1/127 across and 1/2048 down, so a
            // tap moves by up to 1/254 texel across: 1/254 of the difference of two texels, and a little more
            ASSERT_NEAR(a.r, e.r, 1.0 / 254.0 + 1.0 / 4096.0) << x << "," << y;
            ++checked;
        }
    }
    EXPECT_GT(checked, 1000);
}

TEST(Render, InverseWithLinesEqualsPlainFbim)
{
    // Three lines; the sample grid reaches far beyond their ends, where u < 0 and u > 1 decide the distance.
    const double a = 2.0, b = 1.5, pw = 0.5;
    WeightKernel k{KernelKind::BeierNeely};
    k.a = a;
    k.b = b;
    k.p = pw;
    k.l = 1.0;
    std::vector<SimplexPair> pairs = {{Simplex{SimplexKind::Line, {Vec2(60, 60), Vec2(140, 70)}},
                                       Simplex{SimplexKind::Line, {Vec2(55, 50), Vec2(150, 80)}}, k},
                                      {Simplex{SimplexKind::Line, {Vec2(100, 120), Vec2(110, 180)}},
                                       Simplex{SimplexKind::Line, {Vec2(95, 130), Vec2(120, 170)}}, k},
                                      {Simplex{SimplexKind::Line, {Vec2(30, 150), Vec2(60, 190)}},
                                       Simplex{SimplexKind::Line, {Vec2(20, 160), Vec2(70, 185)}}, k}};
    const TranslationField inv = TranslationField::inverseOf(pairs);
    int beyond = 0;
    double worst = 0.0;
    for (int y = -50; y < 250; y += 3) {
        for (int x = -50; x < 250; x += 3) {
            const Vec2 X(x + 0.5, y + 0.5);
            const Vec2 expect = plainFbim(pairs, X, a, b, pw);
            const Vec2 got = inv(X);
            worst = std::max(worst, glm::length(got - expect));
            const Vec2 P = pairs[0].target.v[0], Q = pairs[0].target.v[1];
            const double u = glm::dot(X - P, Q - P) / glm::dot(Q - P, Q - P);
            beyond += (u < 0 || u > 1) ? 1 : 0;
        }
    }
    EXPECT_LT(worst, 1e-3); // px of displacement
    EXPECT_GT(beyond, 1000);
}

TEST(Render, ForwardAndInverseAgreeForMildWarp)
{
    const int w = 160, h = 140;
    const Image tex = test::coordinateImage(w, h);
    Project p = oneImageProject(w, h);
    p.defaults.weight = WeightKernel{KernelKind::Exp, 40.0};
    p.features = {feature("ln", SimplexKind::Line, {{50, 50}, {110, 60}}, {{52, 47}, {112, 63}}),
                  feature("pt", SimplexKind::Point, {{80, 110}}, {{83, 107}}),
                  feature("anchor", SimplexKind::Point, {{10, 10}})};
    p.defaults.gridSpacing = 2.0;
    ProjectImages images{{tex}, *p.canvas, {}};
    p.defaults.mapping = Mapping::Forward;
    const Image fwd = renderFrameCpu(p, images, 0.0);
    p.defaults.mapping = Mapping::Inverse;
    const Image inv = renderFrameCpu(p, images, 0.0);
    // Decode the source point each pixel shows, and compare the two mappings' answers.
    double worst = 0.0, sum = 0.0;
    int n = 0;
    for (int y = 8; y < h - 8; ++y) {
        for (int x = 8; x < w - 8; ++x) {
            const Vec2 sf(fwd.at(x, y).r * w, fwd.at(x, y).g * h);
            const Vec2 si(inv.at(x, y).r * w, inv.at(x, y).g * h);
            const double d = glm::length(sf - si);
            worst = std::max(worst, d);
            sum += d;
            ++n;
        }
    }
    // The forward field and the target-based inverse field are not exact inverses; for a warp of ~4 px they differ
    // by a fraction of a pixel.
    EXPECT_LT(worst, 0.75);   // px
    EXPECT_LT(sum / n, 0.25); // px, mean
}

TEST(Render, GridRasteriserMatchesExactForwardField)
{
    const int w = 128, h = 128;
    const Image tex = test::coordinateImage(w, h);
    std::vector<SimplexPair> pairs = {{Simplex{SimplexKind::Line, {Vec2(30, 40), Vec2(90, 50)}},
                                       Simplex{SimplexKind::Line, {Vec2(25, 45), Vec2(100, 40)}},
                                       WeightKernel{KernelKind::Exp, 30.0}},
                                      {Simplex{SimplexKind::Triangle, {Vec2(40, 80), Vec2(90, 85), Vec2(60, 115)}},
                                       Simplex{SimplexKind::Triangle, {Vec2(45, 80), Vec2(95, 90), Vec2(70, 120)}},
                                       WeightKernel{KernelKind::Exp, 30.0}}};
    const TranslationField field(pairs);
    const ForwardGrid grid = buildForwardGrid(w, h, w, h, Placement{}, field, GridOptions{1.0, Border::Clamp});
    Image layer(w, h);
    rasterizeGrid(grid, tex, layer);
    double worst = 0.0;
    int n = 0;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const Vec2 src(layer.at(x, y).r * w, layer.at(x, y).g * h);
            if (src.x < 1 || src.y < 1 || src.x > w - 1 || src.y > h - 1) {
                continue;
            }
            worst = std::max(worst, glm::length(field(src) - Vec2(x + 0.5, y + 0.5)));
            ++n;
        }
    }
    EXPECT_GT(n, w * h / 2);
    EXPECT_LT(worst, 0.05); // px: piecewise-linear grid at 1 px spacing vs the exact field
}

TEST(Render, ClampBorderCoversCanvasWhenEdgesArePulledIn)
{
    const Image tex = test::random8BitImage(64, 64, 5);
    Project p = oneImageProject(64, 64);
    p.canvas->background = {1, 0, 1, 1};
    // Shrink everything towards the centre: without a margin the background would show at the borders.
    p.features = {feature("t", SimplexKind::Triangle, {{0, 0}, {64, 0}, {0, 64}}, {{16, 16}, {48, 16}, {16, 48}})};
    ProjectImages images{{tex}, *p.canvas, {}};
    const Image out = renderFrameCpu(p, images, 0.0);
    for (int y = 0; y < 64; ++y) {
        for (int x = 0; x < 64; ++x) {
            ASSERT_FLOAT_EQ(out.at(x, y).a, 1.0f);
            const glm::vec4 c = out.at(x, y);
            ASSERT_FALSE(c.r == 1.0f && c.g == 0.0f && c.b == 1.0f) << "background shows at " << x << "," << y;
        }
    }
    // Transparent border: the same warp leaves the outside transparent over a transparent background.
    p.defaults.border = Border::Transparent;
    p.canvas->background = {0, 0, 0, 0};
    images.canvas.background = {0, 0, 0, 0};
    const Image tr = renderFrameCpu(p, images, 0.0);
    EXPECT_FLOAT_EQ(tr.at(2, 2).a, 0.0f);
    EXPECT_FLOAT_EQ(tr.at(32, 32).a, 1.0f);
}

TEST(Render, FoldedTrianglesAreCounted)
{
    // A 16x8 image at 4 px spacing: 4x2 cells, 16 triangles. Mirror the right half's vertices about x = 8:
    // the 8 triangles there reverse orientation.
    ForwardGrid g =
        buildForwardGrid(16, 8, 16, 8, Placement{}, TranslationField{}, GridOptions{4.0, Border::Transparent});
    ASSERT_EQ(g.triangleCount(), 16u);
    EXPECT_EQ(countFoldedTriangles(g), 0);
    for (std::size_t i = 0; i < g.rest.size(); ++i) {
        if (g.rest[i].x > 8) {
            g.moved[i].x = 16 - g.rest[i].x;
        }
    }
    EXPECT_EQ(countFoldedTriangles(g), 8);
}

TEST(Render, FoldsDrawInRestOrder)
{
    // Fold the right half back over the left: where they overlap, the right half (later in rest order) shows.
    const int w = 32, h = 8;
    const Image tex = test::coordinateImage(w, h);
    ForwardGrid g =
        buildForwardGrid(w, h, w, h, Placement{}, TranslationField{}, GridOptions{4.0, Border::Transparent});
    for (std::size_t i = 0; i < g.rest.size(); ++i) {
        if (g.rest[i].x > 16) {
            g.moved[i].x = 32 - g.rest[i].x;
        }
    }
    Image layer(w, h);
    rasterizeGrid(g, tex, layer);
    // Pixel (10, 4) is covered by rest x = 10.5 and by rest x = 21.5 (mirrored); the later one wins.
    EXPECT_NEAR(layer.at(10, 4).r * w, 21.5, 1e-3);
}

TEST(Render, RasteriserCoversExactlyThePixelCentresInsideTheTriangles)
{
    // A 64x64 grid at 4 px with every vertex jittered by up to 3 px (folds and overlaps), some cells pinched
    // into slivers, against a plain per-pixel reference: the last triangle in index order whose closed area
    // holds the pixel centre, and its affine texture coordinate. The covered set must match exactly and the
    // colours to 1e-5 (float sampling of coordinates that agree to ~1e-12 px).
    const int w = 64, h = 64;
    const Image tex = test::coordinateImage(w, h);
    ForwardGrid g =
        buildForwardGrid(w, h, w, h, Placement{}, TranslationField{}, GridOptions{4.0, Border::Transparent});
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jitter(-3.0, 3.0);
    for (Vec2& v : g.moved) {
        v += Vec2(jitter(rng), jitter(rng));
    }
    for (std::size_t t = 0; t < g.triangleCount(); t += 17) { // slivers: one vertex nearly onto the opposite edge
        Vec2& c = g.moved[g.indices[3 * t + 2]];
        const Vec2 a = g.moved[g.indices[3 * t]], b = g.moved[g.indices[3 * t + 1]];
        c = 0.5 * (a + b) + 1e-3 * Vec2(jitter(rng), jitter(rng));
    }
    Image layer(w, h);
    rasterizeGrid(g, tex, layer);
    const auto cross = [](Vec2 o, Vec2 p, Vec2 q) { return (p.x - o.x) * (q.y - o.y) - (p.y - o.y) * (q.x - o.x); };
    int covered = 0, mismatches = 0;
    double worst = 0.0;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const Vec2 p(x + 0.5, y + 0.5);
            std::optional<Vec2> uv;
            for (std::size_t t = 0; t < g.triangleCount(); ++t) {
                const std::uint32_t i0 = g.indices[3 * t], i1 = g.indices[3 * t + 1], i2 = g.indices[3 * t + 2];
                const Vec2 a = g.moved[i0], b = g.moved[i1], c = g.moved[i2];
                const double area = cross(a, b, c);
                if (area == 0.0) {
                    continue;
                }
                const double s = area > 0.0 ? 1.0 : -1.0;
                const double wa = s * cross(b, c, p), wb = s * cross(c, a, p), wc = s * cross(a, b, p);
                if (wa >= 0.0 && wb >= 0.0 && wc >= 0.0) {
                    uv = (wa * g.uv[i0] + wb * g.uv[i1] + wc * g.uv[i2]) / (wa + wb + wc);
                }
            }
            const glm::vec4 got = layer.at(x, y);
            if (!uv) {
                mismatches += got.a != 0.0f ? 1 : 0;
                continue;
            }
            ++covered;
            const glm::vec4 want = tex.sampleBilinear(uv->x, uv->y);
            mismatches += got.a == 0.0f ? 1 : 0;
            for (int c = 0; c < 4; ++c) {
                worst = std::max(worst, static_cast<double>(std::abs(got[c] - want[c])));
            }
        }
    }
    EXPECT_GT(covered, w * h * 9 / 10);
    EXPECT_EQ(mismatches, 0);
    EXPECT_LT(worst, 1e-5);
}

namespace {

// renderFrameCpu's frame quantised as the video encoder's toRgba8 does it for an opaque output.
std::vector<std::uint8_t> quantizedFrame(const Image& frame)
{
    std::vector<std::uint8_t> out(frame.rgba.size());
    for (std::size_t i = 0; i < out.size(); i += 4) {
        for (int c = 0; c < 3; ++c) {
            out[i + c] = quantizeUnit8(frame.rgba[i + c]);
        }
        out[i + 3] = 255;
    }
    return out;
}

} // namespace

TEST(Render, EightBitFrameIsTheFloatFrameQuantised)
{
    // The 8-bit path must give exactly the bytes of the float frame after quantisation (tolerance 0): a shear, a
    // rotated line and a point on a random 8-bit image, with the clamp margin over an opaque background, then with
    // a transparent border over a half-transparent one (uncovered and partly covered pixels), then folded, then
    // through the flow mapping.
    const Image tex = test::random8BitImage(96, 80, 11);
    Project p = oneImageProject(90, 84);
    p.canvas->background = {0.2, 0.4, 0.9, 1.0};
    p.features = {feature("t", SimplexKind::Triangle, {{10, 10}, {60, 12}, {20, 70}}, {{20, 14}, {80, 30}, {6, 60}}),
                  feature("l", SimplexKind::Line, {{40, 40}, {70, 50}}, {{42, 30}, {60, 66}}),
                  feature("p", SimplexKind::Point, {{80, 70}}, {{70, 76}})};
    ProjectImages images{{tex}, *p.canvas, {}};
    std::vector<std::uint8_t> out(static_cast<std::size_t>(90) * 84 * 4);
    for (int scene = 0; scene < 4; ++scene) {
        if (scene == 1) {
            p.defaults.border = Border::Transparent;
            p.canvas->background = {0.8, 0.1, 0.3, 0.5};
            images.canvas.background = p.canvas->background;
        }
        if (scene == 2) { // the point pulled far across: the grid folds
            p.features[2].target[0].points = {{5, 5}};
        }
        if (scene == 3) {
            p.defaults.mapping = Mapping::Flow;
        }
        FrameStats floatStats, byteStats;
        const Image frame = renderFrameCpu(p, images, 0.0, &floatStats);
        std::fill(out.begin(), out.end(), std::uint8_t{7});
        ASSERT_TRUE(renderFrameCpuRgba8(p, images, 0.0, out, &byteStats)) << "scene " << scene;
        const std::vector<std::uint8_t> want = quantizedFrame(frame);
        std::size_t differ = 0;
        for (std::size_t i = 0; i < out.size(); ++i) {
            differ += out[i] != want[i] ? 1 : 0;
        }
        EXPECT_EQ(differ, 0u) << "scene " << scene;
        EXPECT_EQ(byteStats.triangles, floatStats.triangles);
        EXPECT_EQ(byteStats.folded, floatStats.folded);
        if (scene == 2) {
            EXPECT_GT(byteStats.folded, 0) << "the scene was meant to fold";
        }
    }
    // A blend of two images and the inverse mapping are not drawn in 8 bits: false, and the buffer is left alone.
    std::fill(out.begin(), out.end(), std::uint8_t{7});
    Project inverse = p;
    inverse.defaults.mapping = Mapping::Inverse;
    EXPECT_FALSE(renderFrameCpuRgba8(inverse, images, 0.0, out));
    Project blend = p;
    ProjectImage second = blend.images[0];
    second.id = "b";
    blend.images.push_back(second);
    blend.blend = {BlendKey{0.0, {{"a", 0.5}, {"b", 0.5}}, Interp::Linear}};
    ProjectImages two{{tex, tex}, *p.canvas, {}};
    EXPECT_FALSE(renderFrameCpuRgba8(blend, two, 0.0, out));
    std::vector<std::uint8_t> wrongSize(16);
    EXPECT_FALSE(renderFrameCpuRgba8(p, images, 0.0, wrongSize));
    EXPECT_TRUE(std::all_of(out.begin(), out.end(), [](std::uint8_t v) { return v == 7; }));
}
