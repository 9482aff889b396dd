#pragma once
// The warp itself as a UV map (STMap), for compositors (docs/video.md, "UV maps").
#include "core/expected.h"
#include "core/frame.h"
#include "core/image.h"
#include "core/project.h"

#include <filesystem>

namespace simplicia::video {

/// The UV map of the first image's warp at t, canvas-sized: for each canvas pixel, the source point it shows, as
/// R = u = x / imageWidth and G = v = 1 - y / imageHeight (normalised 0-1, v measured bottom-up: the STMap
/// convention of Nuke's STMap node), B = 0, A = coverage (1 where the warped image covers the pixel). Computed by
/// rasterising the forward grid (or the inverse warp, for `mapping: inverse`) with the source coordinates as
/// its texture, so it matches the rendered frame's geometry. The image's placement is included.
Image stmapImage(const Project& project, const ProjectImages& images, double t);

/// Writes RGBA as a 32-bit float OpenEXR file (channels R, G, B, A; ZIP compression) through FFmpeg's EXR
/// encoder, atomically (an AtomicFile, core/file_io.h).
Expected<void> writeExrFloat(const std::filesystem::path& path, const Image& image);

} // namespace simplicia::video
