#pragma once
// Which image format a file is, from its first bytes. OpenImageIO, given a file its extension's reader refuses,
// tries every other reader in turn, and some of them read a hostile file (a device, gigabytes of zeros) for
// minutes; Simplicia checks the signature first and opens the file with that one reader.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace simplicia {

struct ImageFormat {
    std::string_view plugin; ///< OpenImageIO's format name, e.g. "png", "openexr"
    std::string_view name;   ///< for messages, e.g. "PNG", "OpenEXR"
};

/// Bytes of a file's start that detectImageFormat looks at.
inline constexpr std::size_t kImageSignatureBytes = 64;

/// The format of a file that starts with `head` (its first kImageSignatureBytes bytes, or the whole file when
/// shorter), or nullopt when no supported format's signature matches. The content decides, not the name: a PNG
/// named .jpg is a PNG. `extension` (".cr2", any case) only chooses between formats that share a signature (a
/// camera raw file starts like a TIFF) and admits the one format without a signature (Targa, whose header is
/// checked for plausible values instead).
std::optional<ImageFormat> detectImageFormat(std::string_view head, std::string_view extension);

/// The format an extension names (".png" -> PNG), or nullopt.
std::optional<ImageFormat> imageFormatForExtension(std::string_view extension);

/// "PNG, JPEG, TIFF, ...": the formats detectImageFormat knows, for messages and docs.
std::string supportedImageFormats();

} // namespace simplicia
