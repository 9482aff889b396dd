// The texture filter both renderers share (core/texture.h) and the CPU rasteriser's coverage samples: the mip
// chain, the footprint filter's inner loops against their scalar reference, multisampled coverage against a plain
// per-sample test, and pictures against a supersampled reference on high-frequency scenes.
#include "core/forward_grid.h"
#include "core/frame.h"
#include "core/image_io.h"
#include "core/raster.h"
#include "core/raster_kernel.h"
#include "core/texture.h"
#include "filter_scenes.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <vector>
#include <algorithm>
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

// An 8-bit level halving exactly is each texel's 2 x 2 mean rounded half up, (a + b + c + d + 2) >> 2, the float
// path's result (the vector rows take two texels at a time: 19 texels a row leaves one for the scalar tail).
TEST(Filter, EightBitHalvingIsTheRoundedMeanOfFourTexels)
{
    Image img(38, 6);
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> byte(0, 255);
    for (float& v : img.rgba) {
        v = static_cast<float>(byte(rng)) / 255.0f;
    }
    const MipTexture mips(img);
    ASSERT_TRUE(mips.eightBit());
    const MipLevel& top = mips.level(0);
    const MipLevel& half = mips.level(1);
    ASSERT_EQ(half.width, 19);
    ASSERT_EQ(half.height, 3);
    int wrong = 0;
    for (int y = 0; y < half.height; ++y) {
        for (int x = 0; x < half.width; ++x) {
            for (int c = 0; c < 4; ++c) {
                const auto at = [&](int tx, int ty) {
                    return static_cast<int>(top.texels8[(static_cast<std::size_t>(ty) * top.stride + tx) * 4 + c]);
                };
                const int mean =
                    (at(2 * x, 2 * y) + at(2 * x + 1, 2 * y) + at(2 * x, 2 * y + 1) + at(2 * x + 1, 2 * y + 1) + 2) >>
                    2;
                wrong += half.texels8[(static_cast<std::size_t>(y) * half.stride + x) * 4 + c] != mean ? 1 : 0;
            }
        }
    }
    EXPECT_EQ(wrong, 0) << "of " << half.width * half.height * 4 << " values";
}

// Where the warp minifies (or turns) the footprint filter is measured against the supersampled truth; where the
// pixel's square fits within a texel it is one exact tap, so it is measured against one bilinear tap a pixel (the
// picture before any filtering). Over the whole canvas the box-filtered truth also blurs the unwarped squares (an
// identity warp's truth is each pixel's square averaged, 25 dB from the image on these boards), so that figure is
// printed, not asserted.
TEST(Filter, CheckerboardScenesAreCloseToTheSupersampledTruth)
{
    for (const test::FilterScene& s : test::filterScenes()) {
        const Rendered filtered = renderScene(s, RasterOptions{});
        const Rendered plain = renderScene(s, RasterOptions{TextureFilter::Bilinear, 1});
        WarpCache cache;
        const ForwardGrid& grid = cache.grid(s.project, s.images, frameLayers(s.project, 0.0)[0]);
        const std::vector<std::uint8_t> mask = test::filteredMask(grid, s.images.canvas.width, s.images.canvas.height);
        const double minified = test::maskedPsnr(filtered.cpu, filtered.reference, mask, 1);
        const double exact = test::maskedPsnr(filtered.cpu, plain.cpu, mask, 0);
        std::printf("[ filter   ] %-9s filtered %4.1f%% of the canvas: %6.2f dB vs truth there (one tap %6.2f dB); "
                    "elsewhere %6.2f dB vs one tap; whole canvas %6.2f dB vs truth (one tap %6.2f dB)\n",
                    s.name.c_str(), 100.0 * test::maskShare(mask), minified,
                    test::maskedPsnr(plain.cpu, plain.reference, mask, 1), exact,
                    test::psnr(filtered.cpu, filtered.reference), test::psnr(plain.cpu, plain.reference));
        EXPECT_GE(minified, 36.0) << s.name;
        EXPECT_GE(exact, 50.0) << s.name;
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

// Where the pixel's square fits within a texel (identity, magnification, a quarter turn) the footprint filter is one
// bilinear tap at the preimage; past that its taps open out continuously, so a warp that goes from not minifying to
// minifying shows no seam.
TEST(Filter, FootprintIsOneTapWithinATexelAndOpensOutContinuously)
{
    const Image image = test::random8BitImage(32, 32, 9);
    const MipTexture mips(image);
    const Vec2 uv(13.5, 17.5); // a texel centre: one tap there is the texel itself
    float one[4];
    sampleLevel(mips, 0, static_cast<float>(uv.x), static_cast<float>(uv.y), one);
    for (const auto& [a, b] : {std::pair{Vec2(1, 0), Vec2(0, 1)}, std::pair{Vec2(0.3, 0), Vec2(0, 0.4)},
                               std::pair{Vec2(0, -1), Vec2(1, 0)}, std::pair{Vec2(0.6, 0.3), Vec2(-0.3, 0.6)}}) {
        const FootprintPlan plan = planFootprint(a, b, mips.levelCount());
        EXPECT_EQ(plan.nx * plan.ny, 1);
        float out[4];
        sampleFootprint(mips, plan, uv, a, b, out);
        for (int k = 0; k < 4; ++k) {
            EXPECT_EQ(out[k], one[k]) << a.x << "," << a.y;
        }
    }
    // A turn by 0 to 40 degrees with a scale of 1 to 1.2: the extent grows from 1 to 1.7 texels, through the span
    // where the taps open out. Each step of 1/400 of that range must move the colour by a small part of what the
    // full footprint at the start of the sweep (the identity's square averaged) differs from the one tap there.
    float boxed[4];
    const Vec2 ia(1, 0), ib(0, 1);
    FootprintPlan full; // what the plan is just above kFullSpread, for a unit square: 2 x 2 taps of level 0
    full.nx = 2;
    full.ny = 2;
    full.spread = 1.0f;
    sampleFootprint(mips, full, uv, ia, ib, boxed);
    double jump = 0.0;
    for (int k = 0; k < 4; ++k) {
        jump = std::max(jump, static_cast<double>(std::abs(boxed[k] - one[k])));
    }
    float last[4];
    std::copy(one, one + 4, last);
    double worst = 0.0;
    for (int i = 1; i <= 400; ++i) {
        const double f = i / 400.0, turn = f * 40.0 * M_PI / 180.0, scale = 1.0 + 0.2 * f;
        const Vec2 a(scale * std::cos(turn), scale * std::sin(turn)),
            b(-scale * std::sin(turn), scale * std::cos(turn));
        const FootprintPlan plan = planFootprint(a, b, mips.levelCount());
        float out[4];
        sampleFootprint(mips, plan, uv, a, b, out);
        for (int k = 0; k < 4; ++k) {
            worst = std::max(worst, static_cast<double>(std::abs(out[k] - last[k])));
            last[k] = out[k];
        }
    }
    std::printf("[ filter   ] largest step of the colour over the sweep %.4f; one tap to the whole footprint %.4f\n",
                worst, jump);
    EXPECT_GT(jump, 0.05); // the two filters differ here, so a switch between them would show
    EXPECT_LT(worst, jump / 10.0);
}

// The kernel that shades a narrow triangle's rows in one call (detail::TriangleRows) against the row kernel it stands
// in for, on both instruction sets, for the plans the footprint filter makes (1 to 8 taps, one level or two), with
// and without the composite, on 8-bit and float texels: the covered pixels are exactly those whose three edge values
// (a x + b y) + c are >= 0 at the pixel centre, each is shaded bit for bit as shadeSpan shades its row's run (the same
// arithmetic, so no tolerance), and no other pixel or mask byte is touched. The two instruction sets agree within the
// 8-bit path's fixed-point weights (1/254 texel across, 1/4096 down: below 1/127 of a full-range texel step) and
// within float rounding on float texels (1e-5).
TEST(Filter, TriangleKernelShadesExactlyTheRowKernelsRuns)
{
    std::mt19937 rng(23);
    std::uniform_int_distribution<int> byte(0, 255);
    Image eight(96, 80), floats(96, 80);
    std::uniform_real_distribution<float> value(0.0f, 1.0f);
    for (std::size_t i = 0; i < eight.rgba.size(); ++i) {
        eight.rgba[i] = static_cast<float>(byte(rng)) / 255.0f; // alpha too: the composite counts
        floats.rgba[i] = value(rng);
    }
    struct Isa {
        const char* name;
        detail::ShadeTriangleFn triangle;
        detail::ShadeSpanFn span;
    };
    std::vector<Isa> isas{{"baseline", detail::shadeTriangleBaseline, detail::shadeSpanBaseline}};
    if (__builtin_cpu_supports("avx2")) {
        isas.push_back({"avx2", detail::shadeTriangleAvx2, detail::shadeSpanAvx2});
    } else {
        std::printf("[ kernels  ] this CPU has no AVX2: the baseline kernels alone are checked\n");
    }
    constexpr int kWidth = 40, kRows = 32, kBandY0 = 64; // a band of rows 64-95, 40 pixels wide
    constexpr float kUntouched = -7.0f;
    std::uniform_real_distribution<double> px(-2.0, 32.0), py(kBandY0 - 3.0, kBandY0 + kRows + 3.0);
    std::uniform_real_distribution<double> scale(0.3, 7.0), turn(0.0, 6.2831853), shift(0.0, 90.0);
    std::set<std::pair<int, int>> plans; // (taps, levels)
    int shaded = 0;
    for (const Image* texture : {&eight, &floats}) {
        const MipTexture mips(*texture);
        ASSERT_EQ(mips.eightBit(), texture == &eight);
        for (int trial = 0; trial < 300; ++trial) {
            Vec2 v[3] = {{px(rng), py(rng)}, {px(rng), py(rng)}, {px(rng), py(rng)}};
            if ((v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[1].y - v[0].y) * (v[2].x - v[0].x) < 0.0) {
                std::swap(v[1], v[2]); // clockwise on screen (y down): inside has all three edge values >= 0
            }
            detail::TriangleRows t{};
            for (int j = 0; j < 3; ++j) {
                const Vec2 p = v[(j + 1) % 3], q = v[(j + 2) % 3];
                t.a[j] = -(q.y - p.y);
                t.b[j] = q.x - p.x;
                t.c[j] = -(t.a[j] * p.x + t.b[j] * p.y);
            }
            const double minX = std::min({v[0].x, v[1].x, v[2].x}), maxX = std::max({v[0].x, v[1].x, v[2].x});
            const double minY = std::min({v[0].y, v[1].y, v[2].y}), maxY = std::max({v[0].y, v[1].y, v[2].y});
            t.x0 = std::max(0, static_cast<int>(std::ceil(minX - 0.5)));
            t.x1 = std::min(kWidth - 1, static_cast<int>(std::floor(maxX - 0.5)));
            t.y0 = std::max(kBandY0, static_cast<int>(std::ceil(minY - 0.5)));
            t.y1 = std::min(kBandY0 + kRows - 1, static_cast<int>(std::floor(maxY - 0.5)));
            if (t.x0 > t.x1 || t.y0 > t.y1) {
                continue;
            }
            ASSERT_LT(t.x1 - t.x0, detail::TriangleRows::kMaxBox);
            // A Jacobian that turns and scales each axis on its own: magnified to strongly minified (two levels).
            const double th = turn(rng), sa = scale(rng), sb = scale(rng);
            const Vec2 ja(sa * std::cos(th), sa * std::sin(th)), jb(-sb * std::sin(th), sb * std::cos(th));
            t.gxx = ja.x;
            t.gxy = ja.y;
            t.gyx = jb.x;
            t.gyy = jb.y;
            t.g0x = shift(rng) - ja.x * 20.0 - jb.x * (kBandY0 + 16.0);
            t.g0y = shift(rng) - ja.y * 20.0 - jb.y * (kBandY0 + 16.0);
            detail::SpanSampler sampler;
            detail::planSampler(mips, TextureFilter::Footprint, ja, jb, sampler);
            sampler.over = trial % 2 == 1;
            for (float& b : sampler.background) {
                b = value(rng);
            }
            plans.insert({sampler.taps, sampler.levels});
            std::vector<std::vector<float>> results;
            for (const Isa& isa : isas) {
                std::vector<float> band(kWidth * kRows * 4, kUntouched), want = band;
                std::vector<std::uint8_t> mask(kWidth * kRows, 0), wantMask = mask;
                isa.triangle(sampler, t, kBandY0, kWidth, band.data(), mask.data(), 0x1F);
                for (int y = t.y0; y <= t.y1; ++y) {
                    const double cy = y + 0.5;
                    int lo = t.x1 + 1, hi = t.x0 - 1;
                    for (int x = t.x0; x <= t.x1; ++x) {
                        const double cx = x + 0.5;
                        bool inside = true;
                        for (int j = 0; j < 3; ++j) {
                            inside = inside && t.a[j] * cx + t.b[j] * cy + t.c[j] >= 0.0;
                        }
                        if (inside) {
                            ASSERT_TRUE(hi < t.x0 || hi == x - 1) << "a row's covered pixels are one run";
                            lo = std::min(lo, x);
                            hi = x;
                        }
                    }
                    if (lo > hi) {
                        continue;
                    }
                    const std::size_t at =
                        static_cast<std::size_t>(y - kBandY0) * kWidth + static_cast<std::size_t>(lo);
                    const double c0 = lo + 0.5;
                    isa.span(sampler, (t.g0x + t.gyx * cy) + t.gxx * c0, (t.g0y + t.gyy * cy) + t.gxy * c0, t.gxx,
                             t.gxy, hi - lo + 1, want.data() + at * 4);
                    std::fill_n(wantMask.begin() + static_cast<std::ptrdiff_t>(at), hi - lo + 1, std::uint8_t{0x1F});
                    shaded += hi - lo + 1;
                }
                ASSERT_EQ(mask, wantMask) << isa.name << ", trial " << trial;
                ASSERT_EQ(0, std::memcmp(band.data(), want.data(), band.size() * sizeof(float)))
                    << isa.name << ", trial " << trial << ": " << sampler.taps << " taps, " << sampler.levels
                    << " levels";
                results.push_back(std::move(band));
            }
            for (std::size_t k = 1; k < results.size(); ++k) {
                double worst = 0.0;
                for (std::size_t i = 0; i < results[0].size(); ++i) {
                    worst = std::max(worst, static_cast<double>(std::abs(results[0][i] - results[k][i])));
                }
                EXPECT_LT(worst, mips.eightBit() ? 1.0 / 127.0 : 1e-5) << "trial " << trial;
            }
        }
    }
    // Every tap count the plan makes (up to 4 along the longer axis, 2 along the shorter) and both level counts came up.
    for (const int taps : {1, 2, 3, 4, 6, 8}) {
        EXPECT_TRUE(plans.count({taps, 1}) + plans.count({taps, 2}) > 0) << taps << " taps";
    }
    EXPECT_TRUE(plans.count({1, 1}) && plans.count({4, 2}) > 0);
    EXPECT_GT(shaded, 20000);
    std::printf("[ kernels  ] %zu plans, %d pixels shaded per instruction set\n", plans.size(),
                shaded / static_cast<int>(isas.size()));
}
