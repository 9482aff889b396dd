#include "core/image_io.h"

#include "core/file_io.h"
#include "core/image_signature.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace simplicia {

namespace OIIO = OIIO_NAMESPACE;

namespace {

std::string quoted(const std::filesystem::path& p)
{
    return p.string();
}

std::string firstLine(std::string s)
{
    if (auto pos = s.find('\n'); pos != std::string::npos) {
        s.resize(pos);
    }
    return s;
}

/// The decoder's error and what its library printed on stderr meanwhile (libpng's "libpng error: ..."), one line.
std::string decoderReason(const std::string& error, const std::string& printed)
{
    std::string why = firstLine(error);
    if (!printed.empty() && why.find(printed) == std::string::npos) {
        why += (why.empty() ? "" : "; ") + printed;
    }
    return why;
}

std::string inParentheses(const std::string& why)
{
    return why.empty() ? std::string() : " (" + why + ")";
}

// libjpeg decodes a truncated JPEG without an error (it pads the missing rows with grey and warns), so check for
// the end-of-image marker ourselves. Entropy-coded data stuffs every 0xFF with 0x00 and restart markers are
// 0xFFD0-0xFFD7, so 0xFFD9 in the last kilobyte means the file ends where a JPEG should.
bool jpegLooksTruncated(const InputFile& file)
{
    const std::uintmax_t tail = std::min<std::uintmax_t>(file.size(), 1024);
    auto bytes = file.readAt(file.size() - tail, static_cast<std::size_t>(tail));
    if (!bytes) {
        return false; // the decoder reports an unreadable file itself
    }
    for (std::size_t i = 0; i + 1 < bytes->size(); ++i) {
        if (static_cast<unsigned char>((*bytes)[i]) == 0xFF && static_cast<unsigned char>((*bytes)[i + 1]) == 0xD9) {
            return false;
        }
    }
    return true;
}

bool orientationSwapsAxes(int orientation)
{
    return orientation >= 5 && orientation <= 8;
}

/// An image file opened by the one OpenImageIO reader its signature names (never the search through every
/// reader that OpenImageIO makes when the extension's one fails), with its declared size checked.
struct OpenedImage {
    InputFile file;
    ImageFormat format;
    std::unique_ptr<OIIO::ImageInput> input;
    OIIO::ImageSpec spec;
};

Expected<OpenedImage> openImage(const std::filesystem::path& path)
{
    auto file = InputFile::open(path, kImageInput);
    if (!file) {
        return std::unexpected(file.error());
    }
    auto head = file->head(kImageSignatureBytes);
    if (!head) {
        return std::unexpected(head.error());
    }
    if (head->empty()) {
        return std::unexpected(file->error("the file is empty"));
    }
    const std::string extension = path.extension().string();
    const std::optional<ImageFormat> format = detectImageFormat(*head, extension);
    if (!format) {
        if (const auto named = imageFormatForExtension(extension)) {
            const std::string name(named->name);
            return std::unexpected(
                file->error("not a " + name + " file: it does not start with the " + name + " signature"));
        }
        return std::unexpected(
            file->error("not an image in a format Simplicia reads (" + supportedImageFormats() + ")"));
    }
    auto input = OIIO::ImageInput::create(format->plugin);
    if (!input) {
        (void)OIIO::geterror();
        return std::unexpected(
            file->error("this build of OpenImageIO has no " + std::string(format->name) + " reader"));
    }
    OIIO::ImageSpec spec;
    StderrCapture capture;
    const bool opened = input->open(path.string(), spec);
    const std::string printed = capture.finish();
    if (!opened) {
        return std::unexpected(file->error(decoderReason(input->geterror(), printed)));
    }
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) {
        return fail(quoted(path) + ": image has zero size");
    }
    const std::int64_t pixels = static_cast<std::int64_t>(spec.width) * spec.height;
    if (spec.width > kMaxSide || spec.height > kMaxSide || pixels > kMaxPixels) {
        return fail(quoted(path) + ": image is " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                    ", larger than the limit of " + std::to_string(kMaxPixels) + " pixels (" +
                    std::to_string(kMaxSide) + " per side); scale it down first");
    }
    return OpenedImage{std::move(*file), *format, std::move(input), std::move(spec)};
}

} // namespace

Expected<ImageInfo> readImageInfo(const std::filesystem::path& path)
{
    auto opened = openImage(path);
    if (!opened) {
        return std::unexpected(opened.error());
    }
    const OIIO::ImageSpec& spec = opened->spec;
    ImageInfo info{spec.width, spec.height, spec.nchannels};
    if (orientationSwapsAxes(spec.get_int_attribute("Orientation", 1))) {
        std::swap(info.width, info.height);
    }
    return info;
}

Expected<Image> readImage(const std::filesystem::path& path)
{
    auto opened = openImage(path);
    if (!opened) {
        return std::unexpected(opened.error());
    }
    if (opened->format.plugin == "jpeg" && jpegLooksTruncated(opened->file)) {
        return fail(quoted(path) + ": cannot decode image (the JPEG data ends early); the file is truncated");
    }
    OIIO::ImageSpec& spec = opened->spec;
    const int nc = spec.nchannels;
    std::vector<float> src(static_cast<std::size_t>(spec.width) * spec.height * nc);
    StderrCapture capture;
    const bool decoded = opened->input->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, src.data());
    const std::string printed = capture.finish();
    if (!decoded || opened->input->has_error()) {
        return fail(quoted(path) + ": cannot decode image" +
                    inParentheses(decoderReason(opened->input->geterror(), printed)) +
                    "; the file may be truncated or corrupt");
    }
    opened->input->close();
    const int orientation = spec.get_int_attribute("Orientation", 1);
    if (orientation != 1) {
        spec.set_format(OIIO::TypeDesc::FLOAT);
        const OIIO::ImageBuf read(spec, src.data());
        OIIO::ImageBuf upright = OIIO::ImageBufAlgo::reorient(read);
        if (upright.has_error()) {
            return fail(quoted(path) + ": cannot apply EXIF orientation (" + firstLine(upright.geterror()) + ")");
        }
        const OIIO::ImageSpec& u = upright.spec();
        spec.width = u.width;
        spec.height = u.height;
        src.assign(static_cast<std::size_t>(u.width) * u.height * nc, 0.0f);
        if (!upright.get_pixels(OIIO::ROI(u.x, u.x + u.width, u.y, u.y + u.height, 0, 1, 0, nc), OIIO::TypeDesc::FLOAT,
                                src.data())) {
            return fail(quoted(path) + ": cannot decode image (" + firstLine(upright.geterror()) + ")");
        }
    }
    const OIIO::ImageSpec& s = spec;
    Image img(s.width, s.height);
    const int alphaChannel = s.alpha_channel >= 0 ? s.alpha_channel : (nc == 2 ? 1 : (nc >= 4 ? 3 : -1));
    const std::size_t n = static_cast<std::size_t>(s.width) * s.height;
    for (std::size_t i = 0; i < n; ++i) {
        const float* p = &src[i * nc];
        float* q = &img.rgba[i * 4];
        if (nc <= 2) {
            q[0] = q[1] = q[2] = p[0];
        } else {
            q[0] = p[0];
            q[1] = p[1];
            q[2] = p[2];
        }
        q[3] = alphaChannel >= 0 ? p[alphaChannel] : 1.0f;
    }
    return img;
}

bool canWriteImageFormat(const std::filesystem::path& path)
{
    std::string ext = path.extension().string();
    if (ext.size() < 2) {
        return false;
    }
    auto out = OIIO::ImageOutput::create(path.string());
    return out != nullptr;
}

namespace {

std::string lowerExtension(const std::filesystem::path& path)
{
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

// writeImage's file: `data` holds width x height pixels of `pixelType` (FLOAT or UINT8), `xstride` bytes apart,
// rows packed; the file's channels are the first of each pixel: RGBA, or RGB for a format without alpha (JPEG,
// Radiance HDR, PNM, PFM: premultiplied colour, which is the colour over black).
Expected<void> writePixels(const std::filesystem::path& path, int width, int height, OIIO::TypeDesc pixelType,
                           const void* data, OIIO::stride_t xstride)
{
    const std::string ext = lowerExtension(path);
    // The writer is chosen by the temporary's name, which keeps the extension.
    auto out = OIIO::ImageOutput::create(tempPathFor(path).string());
    if (!out) {
        return fail(quoted(path) + ": cannot write images with extension '" + ext + "' (use .png, .jpg, .tif or .exr)");
    }
    const bool jpeg = ext == ".jpg" || ext == ".jpeg";
    const int channels = out->supports("alpha") ? 4 : 3;
    OIIO::TypeDesc type = OIIO::TypeDesc::UINT8;
    if (ext == ".exr") {
        type = OIIO::TypeDesc::HALF;
    } else if (ext == ".tif" || ext == ".tiff") {
        type = OIIO::TypeDesc::UINT16;
    } else if (ext == ".hdr" || ext == ".pfm") {
        type = OIIO::TypeDesc::FLOAT; // float formats: what they keep of the frame
    }
    OIIO::ImageSpec spec(width, height, channels, type);
    if (channels == 4) {
        spec.alpha_channel = 3;
    }
    if (jpeg) {
        spec.attribute("Compression", "jpeg:95");
    }
    // Encode into memory where the format's writer takes an I/O proxy (PNG, JPEG, TIFF, EXR do), then write the
    // bytes ourselves: some writers do not report a failed write (libpng's on a full disk left a truncated PNG and
    // said nothing), and AtomicFile checks every write() and the fsync(). Other writers fill the temporary by name.
    std::vector<unsigned char> encoded;
    OIIO::Filesystem::IOVecOutput memory(encoded);
    const bool inMemory = out->supports("ioproxy") && out->set_ioproxy(&memory);
    auto file = AtomicFile::create(path);
    if (!file) {
        return fail(quoted(path) + ": cannot write image (" + file.error().message + ")");
    }
    if (!out->open(file->temporary().string(), spec)) {
        return fail(quoted(path) + ": cannot create file" + inParentheses(firstLine(out->geterror())));
    }
    if (!out->write_image(pixelType, data, xstride) || !out->close()) {
        std::string why = firstLine(out->geterror());
        out.reset();
        return fail(quoted(path) + ": writing failed" + inParentheses(why));
    }
    out.reset();
    if (inMemory) {
        if (auto written = file->write(encoded.data(), encoded.size()); !written) {
            return fail(quoted(path) + ": writing failed (" + written.error().message + ")");
        }
    }
    if (auto committed = file->commit(); !committed) {
        return fail(quoted(path) + ": writing failed (" + committed.error().message + ")");
    }
    return {};
}

} // namespace

Expected<void> writeImage(const std::filesystem::path& path, const Image& image)
{
    if (image.empty()) {
        return fail(quoted(path) + ": nothing to write (empty image)");
    }
    // A format without alpha takes the first three channels of each pixel: premultiplied colour over black is the
    // colour itself.
    return writePixels(path, image.width, image.height, OIIO::TypeDesc::FLOAT, image.rgba.data(), 4 * sizeof(float));
}

bool writesEightBit(const std::filesystem::path& path)
{
    // Named formats only: a writer may store more than the UINT8 asked of it (Radiance HDR and PFM keep floats),
    // and then the float image is what it must get.
    const std::string ext = lowerExtension(path);
    return ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

Expected<void> writeImageRgba8(const std::filesystem::path& path, int width, int height,
                               std::span<const std::uint8_t> rgba)
{
    if (width <= 0 || height <= 0 || rgba.size() != static_cast<std::size_t>(width) * height * 4) {
        return fail(quoted(path) + ": nothing to write (empty image)");
    }
    if (!writesEightBit(path)) {
        return fail(quoted(path) + ": not an 8-bit format (write it from floats: writeImage)");
    }
    return writePixels(path, width, height, OIIO::TypeDesc::UINT8, rgba.data(), 4);
}

} // namespace simplicia
