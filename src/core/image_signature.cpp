#include "core/image_signature.h"

#include <algorithm>
#include <array>
#include <cctype>

namespace simplicia {

namespace {

using namespace std::string_view_literals;

/// Bytes at an offset; a signature is one or two of them, all of which must match.
struct Mark {
    std::size_t offset = 0;
    std::string_view bytes;
};

/// A format's signature is one or two marks, all of which must match; a format may have several signatures.
struct Signature {
    std::string_view plugin;
    Mark first;
    Mark second; ///< empty bytes: none
};

enum class Detect {
    Signature,        ///< the signature alone decides
    SignatureAndName, ///< the signature is shared with another format: the extension must name this one too
    HeaderAndName,    ///< no signature: the extension names it and the header has plausible values
};

struct FormatEntry {
    ImageFormat format;
    std::string_view extensions; ///< space-separated, lower case, without dots
    Detect detect = Detect::Signature;
};

// Order matters only among formats that share a signature: the extension-bound one (camera raw) comes first.
constexpr std::array<FormatEntry, 21> kFormats = {{
    {{"raw", "camera raw"},
     "bay bmq cr2 cr3 crw cs1 dc2 dcr dng erf fff k25 kdc mdc mos mrw nef orf pef pxn raf raw rdc sr2 srf x3f arw 3fr "
     "cine ia kc2 mef nrw qtk rw2 sti rwl srw drf dsc ptx cap iiq rwz",
     Detect::SignatureAndName},
    {{"png", "PNG"}, "png"},
    {{"jpeg", "JPEG"}, "jpg jpe jpeg jif jfif jfi"},
    {{"tiff", "TIFF"}, "tif tiff tx env sm vsm"},
    {{"openexr", "OpenEXR"}, "exr sxr mxr"},
    {{"bmp", "BMP"}, "bmp dib"},
    {{"gif", "GIF"}, "gif"},
    {{"webp", "WebP"}, "webp"},
    {{"hdr", "Radiance HDR"}, "hdr rgbe"},
    {{"pnm", "PNM"}, "ppm pgm pbm pnm pfm"},
    {{"psd", "Photoshop PSD"}, "psd pdd psb"},
    {{"dpx", "DPX"}, "dpx"},
    {{"cineon", "Cineon"}, "cin"},
    {{"sgi", "SGI"}, "sgi rgb rgba bw int inta"},
    {{"ico", "ICO"}, "ico"},
    {{"jpeg2000", "JPEG 2000"}, "jp2 j2k j2c"},
    {{"heif", "HEIF"}, "heic heif heics avif"},
    {{"dds", "DDS"}, "dds"},
    {{"fits", "FITS"}, "fits"},
    {{"iff", "Maya IFF"}, "iff z"},
    {{"targa", "Targa"}, "tga tpic", Detect::HeaderAndName},
}};

// A TIFF starts with its byte-order mark and version: classic TIFF (42) and BigTIFF (43), either byte order; most
// camera raw files are TIFFs too.
constexpr std::array<Signature, 50> kSignatures = {{
    {"raw", {0, "II*\0"sv}, {}},
    {"raw", {0, "MM\0*"sv}, {}},
    {"raw", {0, "IIRO"sv}, {}},
    {"raw", {0, "IIRS"sv}, {}},
    {"raw", {0, "IIU\0"sv}, {}},
    {"raw", {0, "FUJIFILM"sv}, {}},
    {"raw", {0, "FOVb"sv}, {}},
    {"raw", {0, "\0MRM"sv}, {}},
    {"raw", {4, "ftypcrx "sv}, {}},
    {"raw", {0, "II\x1a\0\0\0HEAPCCDR"sv}, {}},
    {"png", {0, "\x89PNG\r\n\x1a\n"sv}, {}},
    {"jpeg", {0, "\xff\xd8\xff"sv}, {}},
    {"tiff", {0, "II*\0"sv}, {}},
    {"tiff", {0, "MM\0*"sv}, {}},
    {"tiff", {0, "II+\0"sv}, {}},
    {"tiff", {0, "MM\0+"sv}, {}},
    {"openexr", {0, "\x76\x2f\x31\x01"sv}, {}},
    {"bmp", {0, "BM"sv}, {}},
    {"gif", {0, "GIF87a"sv}, {}},
    {"gif", {0, "GIF89a"sv}, {}},
    {"webp", {0, "RIFF"sv}, {8, "WEBP"sv}},
    {"hdr", {0, "#?"sv}, {}},
    {"pnm", {0, "P1"sv}, {}},
    {"pnm", {0, "P2"sv}, {}},
    {"pnm", {0, "P3"sv}, {}},
    {"pnm", {0, "P4"sv}, {}},
    {"pnm", {0, "P5"sv}, {}},
    {"pnm", {0, "P6"sv}, {}},
    {"pnm", {0, "Pf"sv}, {}},
    {"pnm", {0, "PF"sv}, {}},
    {"psd", {0, "8BPS"sv}, {}},
    {"dpx", {0, "SDPX"sv}, {}},
    {"dpx", {0, "XPDS"sv}, {}},
    {"cineon", {0, "\x80\x2a\x5f\xd7"sv}, {}},
    {"cineon", {0, "\xd7\x5f\x2a\x80"sv}, {}},
    {"sgi", {0, "\x01\xda"sv}, {}},
    {"ico", {0, "\0\0\1\0"sv}, {}},
    {"jpeg2000", {0, "\0\0\0\x0cjP  \r\n\x87\n"sv}, {}},
    {"jpeg2000", {0, "\xff\x4f\xff\x51"sv}, {}},
    {"heif", {4, "ftypheic"sv}, {}},
    {"heif", {4, "ftypheix"sv}, {}},
    {"heif", {4, "ftypheim"sv}, {}},
    {"heif", {4, "ftypheis"sv}, {}},
    {"heif", {4, "ftyphevc"sv}, {}},
    {"heif", {4, "ftypmif1"sv}, {}},
    {"heif", {4, "ftypmsf1"sv}, {}},
    {"heif", {4, "ftypavif"sv}, {}},
    {"dds", {0, "DDS "sv}, {}},
    {"fits", {0, "SIMPLE  ="sv}, {}},
    {"iff", {0, "FOR4"sv}, {8, "CIMG"sv}},
}};

bool matches(std::string_view head, const Mark& mark)
{
    return mark.bytes.empty() || (head.size() >= mark.offset + mark.bytes.size() &&
                                  head.substr(mark.offset, mark.bytes.size()) == mark.bytes);
}

bool signatureMatches(std::string_view head, const FormatEntry& entry)
{
    const bool marked = std::any_of(kSignatures.begin(), kSignatures.end(), [&](const Signature& s) {
        return s.plugin == entry.format.plugin && matches(head, s.first) && matches(head, s.second);
    });
    if (marked && entry.format.plugin == "jpeg") {
        // The start-of-image marker is followed by another marker, 0xFF and a code in 0xC0..0xFE (APPn, DQT, SOF,
        // COM, ...); without this, libjpeg given gigabytes of zeros after FF D8 FF searches them all for one.
        const auto code = head.size() > 3 ? static_cast<unsigned char>(head[3]) : 0u;
        return code >= 0xC0 && code <= 0xFE;
    }
    return marked;
}

/// A Targa header (18 bytes) with values a Targa file can have: a colour map type of 0 or 1, an image type of
/// colour-mapped, true-colour or grey (plain or run-length encoded), and a usual pixel depth.
bool plausibleTarga(std::string_view head)
{
    if (head.size() < 18) {
        return false;
    }
    const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(head[i]); };
    const unsigned colourMap = byte(1);
    const unsigned type = byte(2);
    const unsigned depth = byte(16);
    const bool knownType = type == 1 || type == 2 || type == 3 || type == 9 || type == 10 || type == 11;
    const bool knownDepth = depth == 8 || depth == 15 || depth == 16 || depth == 24 || depth == 32;
    const unsigned width = byte(12) | (byte(13) << 8);
    const unsigned height = byte(14) | (byte(15) << 8);
    return colourMap <= 1 && knownType && knownDepth && width > 0 && height > 0;
}

std::string lowerExtension(std::string_view extension)
{
    std::string ext(extension.substr(extension.starts_with('.') ? 1 : 0));
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

bool namesFormat(const FormatEntry& entry, const std::string& ext)
{
    if (ext.empty()) {
        return false;
    }
    std::string_view list = entry.extensions;
    while (!list.empty()) {
        const std::size_t space = list.find(' ');
        if (list.substr(0, space) == ext) {
            return true;
        }
        list = space == std::string_view::npos ? std::string_view() : list.substr(space + 1);
    }
    return false;
}

} // namespace

std::optional<ImageFormat> detectImageFormat(std::string_view head, std::string_view extension)
{
    const std::string ext = lowerExtension(extension);
    // The extension's own format first, so that of two formats sharing a signature the named one wins.
    for (const FormatEntry& entry : kFormats) {
        if (!namesFormat(entry, ext)) {
            continue;
        }
        const bool ok = entry.detect == Detect::HeaderAndName ? plausibleTarga(head) : signatureMatches(head, entry);
        if (ok) {
            return entry.format;
        }
    }
    for (const FormatEntry& entry : kFormats) {
        if (entry.detect == Detect::Signature && signatureMatches(head, entry)) {
            return entry.format;
        }
    }
    return std::nullopt;
}

std::optional<ImageFormat> imageFormatForExtension(std::string_view extension)
{
    const std::string ext = lowerExtension(extension);
    for (const FormatEntry& entry : kFormats) {
        if (namesFormat(entry, ext)) {
            return entry.format;
        }
    }
    return std::nullopt;
}

std::string supportedImageFormats()
{
    std::string out;
    for (const FormatEntry& entry : kFormats) {
        out += out.empty() ? "" : ", ";
        out += entry.format.name;
    }
    return out;
}

} // namespace simplicia
