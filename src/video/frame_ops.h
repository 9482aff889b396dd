#pragma once
// Frame operations for export: fitting a frame into an output size (letterbox) and 8-bit conversion.
#include "core/image.h"

#include <glm/vec4.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace simplicia::video {

/// Where a canvas of (srcW, srcH) lands inside an output of (dstW, dstH) when scaled to fit with its aspect kept:
/// scale = min(dstW / srcW, dstH / srcH), size rounded to whole pixels, centred (the rest is letterbox).
struct FitRect {
    int x = 0;
    int y = 0;
    int width = 0;
    int height = 0;
};
FitRect fitRect(int srcW, int srcH, int dstW, int dstH);

/// The frame scaled to fit (dstW, dstH) as fitRect says, resampled with a tent filter as wide as the scale step
/// (an area average when shrinking, bilinear when enlarging), in premultiplied RGBA; the letterbox bars are `pad`
/// (premultiplied). Returns `src` unchanged when the sizes are equal.
Image fitImage(const Image& src, int dstW, int dstH, glm::vec4 pad);

/// 8-bit RGBA of a premultiplied float frame, rows top-down, `outW` x `outH` (>= the frame's size; the extra
/// columns and rows repeat the last ones). `straight`: un-premultiply (for an alpha channel that is kept);
/// otherwise the colour is taken as it is (a frame composited over its background, as over black).
void toRgba8(const Image& src, bool straight, int outW, int outH, std::vector<std::uint8_t>& out);
/// The same into `out`, which holds outW * outH * 4 bytes.
void toRgba8(const Image& src, bool straight, int outW, int outH, std::span<std::uint8_t> out);

} // namespace simplicia::video
