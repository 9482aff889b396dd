#pragma once
// The CPU rasteriser of the moved grid (the twin of the GL renderer) and the per-pixel inverse warp (FBIM).
#include "core/forward_grid.h"
#include "core/image.h"
#include "core/project.h"
#include "core/translation_field.h"

#include <cstdint>
#include <span>

namespace simplicia {

/// Draws the moved grid textured with `texture` into `layer` (canvas-sized, premultiplied RGBA), overwriting.
/// A pixel is covered when its centre (x+0.5, y+0.5) lies inside a moved triangle (edges included); its texture
/// coordinate is the affine interpolation of the vertices' uv and is sampled bilinearly with clamp-to-edge.
/// Triangles are drawn in index order, so where the grid folds, the later triangle in rest order wins.
/// Threaded over horizontal bands of the canvas; the result does not depend on the thread count.
void rasterizeGrid(const ForwardGrid& grid, const Image& texture, Image& layer);

/// rasterizeGrid's picture composited over `background` (premultiplied) and quantised to opaque 8-bit RGBA, into
/// `out` (width * height * 4 bytes, rows top-down): byte for byte what rasterizing into a zeroed float layer, the
/// background composite of renderFrameCpu and video::toRgba8 give, without the float frame.
void rasterizeGridRgba8(const ForwardGrid& grid, const Image& texture, glm::vec4 background, int width, int height,
                        std::span<std::uint8_t> out);

/// Inverse mapping: for each canvas pixel centre y, x = inverseField(y) in canvas space, carried into the image by
/// the inverse placement and sampled bilinearly. With Border::Transparent, points outside the image are
/// transparent; with Border::Clamp they take the nearest edge pixel.
void inverseWarp(const TranslationField& inverseField, const Image& texture, const Placement& placement, Border border,
                 Image& layer);

} // namespace simplicia
