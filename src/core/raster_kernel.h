#pragma once
// The rasteriser's inner loop (internal to core): the footprint filter's taps for a run of pixels along a row of
// one triangle. Compiled twice, for the baseline x86-64 and for AVX2 (raster_kernel.inc), and chosen at run time.
#include "core/texture.h"

#include <cstddef>
#include <cstdint>

namespace simplicia::detail {

struct SpanLevel {
    const std::uint8_t* texels8 = nullptr; ///< one of the two is set (MipLevel)
    const float* texelsF = nullptr;
    std::size_t rowStep = 0; ///< stride * 4: values (bytes or floats) from one row to the next
    float scaleX = 1.f, scaleY = 1.f;
    float maxX = 0.f, maxY = 0.f; ///< width - 1, height - 1
};

/// A triangle's taps: offsets from the pixel's texture coordinate in level-0 texels, the levels they are taken
/// from and each level's weight (its trilinear share over the tap count, and 1/255 for 8-bit texels).
struct SpanSampler {
    static constexpr int kMaxTaps = FootprintPlan::kMaxTaps * FootprintPlan::kMaxTaps;
    int taps = 1;
    alignas(16) float ox[kMaxTaps] = {};
    alignas(16) float oy[kMaxTaps] = {};
    int levels = 1;
    SpanLevel level[2];
    float weight[2] = {1.f, 0.f};
    /// shadeSpan only: composite each colour over `background` (premultiplied): c + (1 - c.a) background.
    bool over = false;
    alignas(16) float background[4] = {0, 0, 0, 0};
};

/// The sampler of a triangle whose texture coordinate moves by a per canvas pixel along x and b along y (its
/// Jacobian): planFootprint's taps (one, without the footprint filter) as offsets, levels and weights.
void planSampler(const MipTexture& texture, TextureFilter filter, Vec2 a, Vec2 b, SpanSampler& s);

/// out[4 i .. 4 i + 3] = the filtered colour at texture coordinate (u[i], v[i]) (level-0 texels), i < n.
using ShadeFn = void (*)(const SpanSampler& s, const float* u, const float* v, int n, float* out);

/// A triangle's three edge functions E(x, y) = (a x + b y) + c, evaluated in that order (raster.cpp's Edge), so
/// that two triangles sharing an edge get exactly opposite values at every sample point. An edge that is not
/// `perSample` is evaluated at the pixel centre for every sample (the neighbour across it does the same).
struct TriangleEdges {
    double a[3], b[3], c[3];
    bool perSample[3] = {true, true, true};
};

/// masks[x - x0] for x in [x0, x1]: bit k set when sample k of pixel x on row y, the point (x + sampleX[k],
/// y + sampleY[k]) (or the pixel centre, for an edge that is not per-sample), has all three edge values >= 0.
/// `samples` is 1 or 4.
using CoverRowFn = void (*)(const TriangleEdges& e, const double* sampleX, const double* sampleY, int samples, int y,
                            int x0, int x1, std::uint8_t* masks);

void coverRowBaseline(const TriangleEdges& e, const double* sampleX, const double* sampleY, int samples, int y, int x0,
                      int x1, std::uint8_t* masks);
void coverRowAvx2(const TriangleEdges& e, const double* sampleX, const double* sampleY, int samples, int y, int x0,
                  int x1, std::uint8_t* masks);
CoverRowFn coverRowFunction();

void shadeBaseline(const SpanSampler& s, const float* u, const float* v, int n, float* out);
void shadeAvx2(const SpanSampler& s, const float* u, const float* v, int n, float* out);

/// out[4 i .. 4 i + 3] = the filtered colour at (u0 + i du, v0 + i dv), i < n, composited if s.over says so: a run
/// of pixels along a row, written straight into the layer.
using ShadeSpanFn = void (*)(const SpanSampler& s, double u0, double v0, double du, double dv, int n, float* out);
void shadeSpanBaseline(const SpanSampler& s, double u0, double v0, double du, double dv, int n, float* out);
void shadeSpanAvx2(const SpanSampler& s, double u0, double v0, double du, double dv, int n, float* out);

/// One triangle on the pixel-centre path (no coverage samples), its box at most kMaxBox pixels wide: for
/// each row y in [y0, y1], the pixels x in [x0, x1] whose centre (x + 0.5, y + 0.5) has all three edge values
/// (a x + b y) + c >= 0 (raster.cpp's rowRun, exactly) are shaded as shadeSpan shades them, from the texture
/// coordinate (g0 + gy py) + gx px, into `band` (row y - bandY0, `width` pixels of RGBA floats) and marked `full`
/// in `mask` (one byte a pixel, the same rows). The sampler's plan is chosen once for all the rows.
struct TriangleRows {
    static constexpr int kMaxBox = 32;
    double a[3], b[3], c[3];
    double g0x, g0y, gxx, gxy, gyx, gyy;
    int x0, x1, y0, y1;
};
using ShadeTriangleFn = void (*)(const SpanSampler& s, const TriangleRows& t, int bandY0, int width, float* band,
                                 std::uint8_t* mask, std::uint8_t full);
void shadeTriangleBaseline(const SpanSampler& s, const TriangleRows& t, int bandY0, int width, float* band,
                           std::uint8_t* mask, std::uint8_t full);
void shadeTriangleAvx2(const SpanSampler& s, const TriangleRows& t, int bandY0, int width, float* band,
                       std::uint8_t* mask, std::uint8_t full);

/// The best of the two for this CPU.
ShadeFn shadeFunction();
ShadeSpanFn shadeSpanFunction();
ShadeTriangleFn shadeTriangleFunction();

} // namespace simplicia::detail
