// The texture filter both renderers share (core/texture.h) and the CPU rasteriser's coverage samples: the mip
// chain, the footprint filter's inner loops against their scalar reference, multisampled coverage against a plain
// per-sample test, and pictures against a supersampled reference on high-frequency scenes.
#include "core/forward_grid.h"
#include "core/frame.h"
#include "core/image_io.h"
#include "core/raster.h"
#include "core/texture.h"
#include "filter_scenes.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <random>
#include <optional>
#include <utility>

using namespace simplicia;

namespace {

// The scene's picture from the CPU renderer and its supersampled truth, on the same moved grid.
struct Rendered {
    Image cpu;
    Image reference;
    std::int64_t triangles = 0;
};

Rendered renderScene(const test::FilterScene& s, const RasterOptions& options)
{
    WarpCache cache;
    const std::vector<ImageLayer> layers = frameLayers(s.project, 0.0);
    const ForwardGrid& grid = cache.grid(s.project, s.images, layers[0]);
    Rendered r;
    r.triangles = static_cast<std::int64_t>(grid.triangleCount());
    r.reference = test::supersampledReference(grid, s.images.images[0], s.images.canvas.width, s.images.canvas.height);
    r.cpu = renderFrameCpu(s.project, s.images, 0.0, options, nullptr, &cache);
    return r;
}

} // namespace

TEST(Filter, CheckerboardScenesAreCloseToTheSupersampledTruth)
{
    for (const test::FilterScene& s : test::filterScenes()) {
        const Rendered filtered = renderScene(s, RasterOptions{});
        const Rendered plain = renderScene(s, RasterOptions{TextureFilter::Bilinear, 1});
        const double p = test::psnr(filtered.cpu, filtered.reference);
        std::printf("[ filter   ] %-9s footprint + 4 samples %6.2f dB, one bilinear tap %6.2f dB (%lld triangles)\n",
                    s.name.c_str(), p, test::psnr(plain.cpu, plain.reference),
                    static_cast<long long>(filtered.triangles));
        EXPECT_GE(p, 36.0) << s.name;
        if (const char* keep = std::getenv("SIMPLICIA_TEST_KEEP_IMAGES"); keep && std::string(keep) == "1") {
            const std::string dir = SIMPLICIA_TEST_OUTPUT_DIR;
            (void)writeImage(dir + "/filter_" + s.name + ".footprint.png", filtered.cpu);
            (void)writeImage(dir + "/filter_" + s.name + ".bilinear.png", plain.cpu);
            (void)writeImage(dir + "/filter_" + s.name + ".reference.png", filtered.reference);
        }
    }
}

namespace {

// A plain per-pixel reference of rasterizeGridFiltered with 4 coverage samples: each sample (at GL's positions,
// mirrored; at the pixel centre for an edge between two vertices that are neither on the grid's boundary nor on a
// folded triangle) takes the last triangle in index order that holds it, whose colour is the footprint filter at the
// pixel centre with that triangle's own Jacobian; the pixel is the mean of its samples, an empty one transparent.
Image referenceRaster(const ForwardGrid& g, const MipTexture& mips, int w, int h)
{
    const double sx[4] = {0.375, 0.875, 0.125, 0.625}, sy[4] = {0.875, 0.625, 0.375, 0.125};
    std::vector<bool> sharp(g.vertexCount(), false);
    for (const std::uint32_t v : g.boundary) {
        sharp[v] = true;
    }
    for (std::size_t t = 0; t < g.triangleCount(); ++t) {
        const std::uint32_t a = g.indices[3 * t], b = g.indices[3 * t + 1], c = g.indices[3 * t + 2];
        if (!(signedArea2(g.rest[a], g.rest[b], g.rest[c]) * signedArea2(g.moved[a], g.moved[b], g.moved[c]) > 0.0)) {
            sharp[a] = sharp[b] = sharp[c] = true;
        }
    }
    const auto cross = [](Vec2 o, Vec2 p, Vec2 q) { return (p.x - o.x) * (q.y - o.y) - (p.y - o.y) * (q.x - o.x); };
    Image out(w, h);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const Vec2 centre(x + 0.5, y + 0.5);
            glm::vec4 sum(0.0f);
            for (int k = 0; k < 4; ++k) {
                std::optional<glm::vec4> colour;
                for (std::size_t t = 0; t < g.triangleCount(); ++t) {
                    const std::uint32_t i[3] = {g.indices[3 * t], g.indices[3 * t + 1], g.indices[3 * t + 2]};
                    const Vec2 a = g.moved[i[0]], b = g.moved[i[1]], c = g.moved[i[2]];
                    const double area = cross(a, b, c);
                    if (area == 0.0) {
                        continue;
                    }
                    const bool any =
                        (sharp[i[1]] && sharp[i[2]]) || (sharp[i[2]] && sharp[i[0]]) || (sharp[i[0]] && sharp[i[1]]);
                    // Within a pixel of the triangle's box: an edge decided at the centre lets the triangle claim
                    // a sample just outside it, and the rasteriser looks one pixel further than its samples reach.
                    const double lo = std::min({a.x, b.x, c.x}), hi = std::max({a.x, b.x, c.x});
                    const double top = std::min({a.y, b.y, c.y}), bottom = std::max({a.y, b.y, c.y});
                    if (x + 0.125 - 1.0 > hi || x + 0.875 + 1.0 < lo || y + 0.125 - 1.0 > bottom ||
                        y + 0.875 + 1.0 < top) {
                        continue;
                    }
                    const auto at = [&](std::uint32_t u, std::uint32_t v) {
                        return any && sharp[u] && sharp[v] ? Vec2(x + sx[k], y + sy[k]) : centre;
                    };
                    const double s = area > 0.0 ? 1.0 : -1.0;
                    if (s * cross(b, c, at(i[1], i[2])) >= 0.0 && s * cross(c, a, at(i[2], i[0])) >= 0.0 &&
                        s * cross(a, b, at(i[0], i[1])) >= 0.0) {
                        // The triangle's affine texture coordinate and its Jacobian (uv per canvas px along x, y).
                        const Vec2 e1 = b - a, e2 = c - a;
                        const Vec2 f1 = g.uv[i[1]] - g.uv[i[0]], f2 = g.uv[i[2]] - g.uv[i[0]];
                        const double det = e1.x * e2.y - e1.y * e2.x;
                        const Vec2 jx = (f1 * e2.y - f2 * e1.y) / det, jy = (f2 * e1.x - f1 * e2.x) / det;
                        const Vec2 uv = g.uv[i[0]] + jx * (centre.x - a.x) + jy * (centre.y - a.y);
                        glm::vec4 c4;
                        sampleFootprint(mips, planFootprint(jx, jy, mips.levelCount()), uv, jx, jy, &c4[0]);
                        colour = c4;
                    }
                }
                if (colour) {
                    sum += *colour;
                }
            }
            out.set(x, y, sum * 0.25f);
        }
    }
    return out;
}

} // namespace

// The rasteriser's coverage samples and its inner loops (both texel formats) against the plain reference above, on
// a grid jittered into folds and overlaps, with a transparent border (so the outline's samples count too).
TEST(Filter, RasteriserMatchesAPlainPerSampleReference)
{
    const int w = 48, h = 40;
    ForwardGrid g =
        buildForwardGrid(w, h, w, h, Placement{}, TranslationField{}, GridOptions{4.0, Border::Transparent});
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> jitter(-2.5, 2.5);
    for (Vec2& v : g.moved) {
        v = Vec2(v.x * 0.9 + 2.0, v.y * 1.1 - 1.0) + Vec2(jitter(rng), jitter(rng)); // squeezed, stretched, folded
    }
    Image floats(w, h);
    std::uniform_real_distribution<float> value(0.0f, 1.0f);
    for (std::size_t i = 0; i < floats.rgba.size(); ++i) {
        floats.rgba[i] = i % 4 == 3 ? 1.0f : value(rng); // opaque: a partial alpha is partial coverage
    }
    // tolerance: float texels: the coordinates' rounding (1e-4); 8-bit texels: their fixed-point weights (1/127
    // across: up to 1/127 of a texel difference of 1, summed over the taps' average)
    for (const auto& [texture, tolerance] :
         {std::pair{floats, 1e-4}, std::pair{test::random8BitImage(w, h, 2), 1.0 / 127.0}}) {
        const MipTexture mips(texture);
        Image layer = Image::uninitialized(w, h);
        rasterizeGridFiltered(g, mips, RasterOptions{}, layer);
        const Image want = referenceRaster(g, mips, w, h);
        double worst = 0.0;
        int partial = 0;
        for (std::size_t i = 0; i < layer.rgba.size(); ++i) {
            worst = std::max(worst, static_cast<double>(std::abs(layer.rgba[i] - want.rgba[i])));
            partial += i % 4 == 3 && want.rgba[i] > 0.0f && want.rgba[i] < 1.0f ? 1 : 0;
        }
        EXPECT_GT(partial, 50) << "the outline and the folds are covered in part";
        EXPECT_LT(worst, tolerance) << (mips.eightBit() ? "8-bit" : "float") << " texels";
        std::printf("[ raster   ] %s texels: worst %.2g against the per-sample reference, %d pixels in part covered\n",
                    mips.eightBit() ? "8-bit" : "float", worst, partial);
    }
    EXPECT_GT(countFoldedTriangles(g), 10);
}
