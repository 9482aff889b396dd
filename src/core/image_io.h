#pragma once
// Image files through OpenImageIO. Pixels in memory are RGBA floats with premultiplied (associated) alpha,
// as OpenImageIO delivers them; grey, grey+alpha and RGB files are expanded to RGBA.
#include "core/expected.h"
#include "core/image.h"

#include <filesystem>

namespace simplicia {

struct ImageInfo {
    int width = 0;
    int height = 0;
    int channels = 0;
};

/// The size of an image file after EXIF orientation, without decoding its pixels. Fails for a missing or
/// unreadable file, and for a declared size above kMaxPixels / kMaxSide.
Expected<ImageInfo> readImageInfo(const std::filesystem::path& path);

/// Decodes a whole image (8/16-bit or float; any format OpenImageIO reads), turned upright by its EXIF
/// orientation. A truncated or corrupt file is an error, not a partial image.
Expected<Image> readImage(const std::filesystem::path& path);

/// True when OpenImageIO can write a file with this path's extension.
bool canWriteImageFormat(const std::filesystem::path& path);

/// Writes the image (8-bit for PNG/JPEG/..., 16-bit for TIFF, half float for EXR; JPEG drops alpha by
/// compositing over black). The file appears atomically: it is written to a temporary name beside the target
/// (tempPathFor) and renamed over it only when complete; on failure nothing is left behind.
Expected<void> writeImage(const std::filesystem::path& path, const Image& image);

/// The temporary name beside `target` that Simplicia writes to before renaming: it keeps the extension (so
/// writers can tell the format) and carries the process id, e.g. `out.png` -> `.out.simplicia-tmp-1234.png`.
std::filesystem::path tempPathFor(const std::filesystem::path& target);

} // namespace simplicia
