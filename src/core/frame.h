#pragma once
// One frame of a project: evaluate tracks at t, warp each image to the shared targets, blend (ARCHITECTURE.md §4).
#include "core/frame_layers.h"
#include "core/raster.h"
#include "core/texture.h"
#include "core/warp_cache.h"

#include <cstdint>
#include <span>

namespace simplicia {

struct FrameStats {
    std::int64_t triangles = 0;
    std::int64_t folded = 0;
};

/// The CPU renderer (the reference twin of the GL one, and the fallback). Output: premultiplied RGBA, canvas size,
/// composited over the background. Forward-mapped layers are drawn by rasterizeGridFiltered with `options` (by
/// default the footprint filter and 4 coverage samples, as the GL renderer's defaults).
/// `cache` (optional) keeps grids and field caches across calls, as a clip or the editor wants them; without it the
/// call is a one-off still, and a forward-mapped layer is drawn on buildStillGrid's grid (core/still.h: a uniform
/// lattice with the field evaluated directly, cheaper once and within 50 dB of the cached path's picture).
/// `textures` (optional) keeps the images' mip chains across calls; without it each call builds them.
Image renderFrameCpu(const Project& project, const ProjectImages& images, double t, const RasterOptions& options,
                     FrameStats* stats = nullptr, WarpCache* cache = nullptr, TextureCache* textures = nullptr);
/// The same with the default RasterOptions.
Image renderFrameCpu(const Project& project, const ProjectImages& images, double t, FrameStats* stats = nullptr,
                     WarpCache* cache = nullptr);

/// renderFrameCpu's frame quantised to opaque 8-bit RGBA (as video::toRgba8 turns it, byte for byte), drawn straight
/// into `out` (canvas width * height * 4 bytes) without the float frame: for a frame of one image at full weight
/// through the forward grid. Any other frame (a blend, the inverse mapping) returns false and leaves `out` alone.
bool renderFrameCpuRgba8(const Project& project, const ProjectImages& images, double t, std::span<std::uint8_t> out,
                         FrameStats* stats = nullptr, WarpCache* cache = nullptr, TextureCache* textures = nullptr,
                         const RasterOptions& options = RasterOptions{});

} // namespace simplicia
