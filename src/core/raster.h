#pragma once
// The CPU rasteriser of the moved grid (the twin of the GL renderer) and the per-pixel inverse warp (FBIM).
#include "core/forward_grid.h"
#include "core/image.h"
#include "core/project.h"
#include "core/texture.h"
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

/// How rasterizeGridFiltered samples the texture and covers pixels. The defaults are both backends' defaults (the
/// GL renderer's GlOptions::mipmaps and msaaSamples = 4).
struct RasterOptions {
    TextureFilter filter = TextureFilter::Footprint;
    /// Coverage samples per pixel, 1 or 4. With 4, edges are resolved as GL's 4x multisampling does: four samples at
    /// GL's standard positions (mirrored, canvas y being down), the colour computed once per pixel and triangle at
    /// the pixel centre, each sample keeping the colour of the last triangle in draw order that covers it, the
    /// pixel the mean of its samples (an uncovered sample counts as transparent). With 1, a pixel is covered when
    /// its centre is (rasterizeGrid's rule).
    int samples = 4;
};

/// The moved grid drawn into `layer` (canvas-sized, premultiplied RGBA) with `texture`, the mip chain of the image
/// the grid's uv (image pixels) refer to. Every pixel of `layer` is written: those no triangle covers become
/// transparent. Triangles are drawn in index order (folds resolve as in rasterizeGrid); the texture coordinate is
/// the affine interpolation of the vertices' uv at the pixel centre, filtered as options.filter says with the
/// triangle's own Jacobian. Threaded over bands of rows; the result does not depend on the thread count.
/// With `over` (premultiplied RGBA), each pixel is composited over it as it is resolved (out = c + (1 - c.a) over),
/// which saves renderFrameCpu a pass over the frame.
void rasterizeGridFiltered(const ForwardGrid& grid, const MipTexture& texture, const RasterOptions& options,
                           Image& layer, const glm::vec4* over = nullptr);
/// rasterizeGridFiltered's picture composited over `background` (premultiplied) and quantised to opaque 8-bit RGBA
/// into `out` (width * height * 4 bytes, rows top-down): byte for byte what video::toRgba8 makes of the float layer
/// drawn with `over` = &background, without the float frame (each worker resolves a band of rows at a time).
void rasterizeGridFilteredRgba8(const ForwardGrid& grid, const MipTexture& texture, const RasterOptions& options,
                                glm::vec4 background, int width, int height, std::span<std::uint8_t> out);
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
