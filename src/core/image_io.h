#pragma once
// Image files through OpenImageIO. Pixels in memory are RGBA floats with premultiplied (associated) alpha,
// as OpenImageIO delivers them; grey, grey+alpha and RGB files are expanded to RGBA.
#include "core/expected.h"
#include "core/image.h"

#include <cstdint>
#include <filesystem>
#include <span>

namespace simplicia {

struct ImageInfo {
    int width = 0;
    int height = 0;
    int channels = 0;
};

/// The size of an image file after EXIF orientation, without decoding its pixels. The file is read as an
/// InputFile (a regular file within kImageInput's bound) and opened only by the reader its signature names
/// (core/image_signature.h). Fails for a missing, unreadable or unrecognised file, and for a declared size above
/// kMaxPixels / kMaxSide.
Expected<ImageInfo> readImageInfo(const std::filesystem::path& path);

/// Decodes a whole image (8/16-bit or float; the formats of core/image_signature.h), turned upright by its EXIF
/// orientation. A truncated or corrupt file is an error, not a partial image; what the decoder's library prints
/// on stderr becomes part of that one-line error.
Expected<Image> readImage(const std::filesystem::path& path);

/// True when OpenImageIO can write a file with this path's extension.
bool canWriteImageFormat(const std::filesystem::path& path);

/// Writes the image (8-bit for PNG/JPEG/..., 16-bit for TIFF, half float for EXR; JPEG drops alpha by
/// compositing over black). The file appears atomically (an AtomicFile, core/file_io.h); on failure nothing is
/// left behind.
Expected<void> writeImage(const std::filesystem::path& path, const Image& image);

/// True for the formats writeImage stores in 8 bits a channel whatever the writer (PNG, JPEG): writeImageRgba8's.
bool writesEightBit(const std::filesystem::path& path);

/// The same as writeImage for 8-bit RGBA (`rgba`: width * height * 4 bytes, rows from the top; JPEG drops the
/// alpha byte), stored as they are, for the formats writesEightBit names (others fail). writeImage stores the
/// float image these bytes quantise (quantizeUnit8) as the same bytes, but for a value of exactly the float below
/// 0.5 / 255 (quantizeUnit8 gives 1, OpenImageIO 0): a renderer's 8-bit frame gives the file its float frame would
/// (test ImageIo.EightBitFrameWritesThePixelsItsFloatFrameWrites).
Expected<void> writeImageRgba8(const std::filesystem::path& path, int width, int height,
                               std::span<const std::uint8_t> rgba);

} // namespace simplicia
