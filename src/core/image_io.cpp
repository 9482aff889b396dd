#include "core/image_io.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdint>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>
#include <fcntl.h>
#include <unistd.h>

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

// libjpeg decodes a truncated JPEG without an error (it pads the missing rows with grey and warns), so check for
// the end-of-image marker ourselves. Entropy-coded data stuffs every 0xFF with 0x00 and restart markers are
// 0xFFD0-0xFFD7, so 0xFFD9 in the last kilobyte means the file ends where a JPEG should.
bool jpegLooksTruncated(const std::filesystem::path& path)
{
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) {
        return false;
    }
    unsigned char head[2] = {0, 0};
    const bool isJpeg = std::fread(head, 1, 2, f) == 2 && head[0] == 0xFF && head[1] == 0xD8;
    bool truncated = false;
    if (isJpeg) {
        std::fseek(f, 0, SEEK_END);
        const long size = std::ftell(f);
        const long tail = std::min<long>(size, 1024);
        std::fseek(f, size - tail, SEEK_SET);
        std::vector<unsigned char> buf(static_cast<std::size_t>(tail));
        const std::size_t got = std::fread(buf.data(), 1, buf.size(), f);
        truncated = true;
        for (std::size_t i = 0; i + 1 < got; ++i) {
            if (buf[i] == 0xFF && buf[i + 1] == 0xD9) {
                truncated = false;
                break;
            }
        }
    }
    std::fclose(f);
    return truncated;
}

// libpng (inside OpenImageIO) prints its own "libpng error: ..." line to stderr before OpenImageIO reports the
// same error to us; we report it once, in our words. Silence fd 2 while a decoder runs.
class ScopedStderrSilence {
public:
    ScopedStderrSilence()
    {
        std::fflush(stderr);
        m_saved = ::dup(2);
        const int devNull = ::open("/dev/null", O_WRONLY);
        if (m_saved >= 0 && devNull >= 0) {
            ::dup2(devNull, 2);
        }
        if (devNull >= 0) {
            ::close(devNull);
        }
    }
    ~ScopedStderrSilence()
    {
        std::fflush(stderr);
        if (m_saved >= 0) {
            ::dup2(m_saved, 2);
            ::close(m_saved);
        }
    }
    ScopedStderrSilence(const ScopedStderrSilence&) = delete;
    ScopedStderrSilence& operator=(const ScopedStderrSilence&) = delete;

private:
    int m_saved = -1;
};

bool orientationSwapsAxes(int orientation)
{
    return orientation >= 5 && orientation <= 8;
}

Expected<OIIO::ImageSpec> openSpec(const std::filesystem::path& path)
{
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
        return fail(quoted(path) + ": image file not found");
    }
    if (std::filesystem::is_directory(path, ec)) {
        return fail(quoted(path) + ": is a folder, not an image file");
    }
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) {
        std::string why = firstLine(OIIO::geterror());
        return fail(quoted(path) + ": cannot read image" + (why.empty() ? "" : " (" + why + ")"));
    }
    OIIO::ImageSpec spec = in->spec();
    in->close();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) {
        return fail(quoted(path) + ": image has zero size");
    }
    const std::int64_t pixels = static_cast<std::int64_t>(spec.width) * spec.height;
    if (spec.width > kMaxSide || spec.height > kMaxSide || pixels > kMaxPixels) {
        return fail(quoted(path) + ": image is " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                    ", larger than the limit of " + std::to_string(kMaxPixels) + " pixels (" + std::to_string(kMaxSide) +
                    " per side); scale it down first");
    }
    return spec;
}

} // namespace

Expected<ImageInfo> readImageInfo(const std::filesystem::path& path)
{
    auto spec = openSpec(path);
    if (!spec) {
        return std::unexpected(spec.error());
    }
    ImageInfo info{spec->width, spec->height, spec->nchannels};
    if (orientationSwapsAxes(spec->get_int_attribute("Orientation", 1))) {
        std::swap(info.width, info.height);
    }
    return info;
}

Expected<Image> readImage(const std::filesystem::path& path)
{
    auto spec = openSpec(path);
    if (!spec) {
        return std::unexpected(spec.error());
    }
    if (jpegLooksTruncated(path)) {
        return fail(quoted(path) + ": cannot decode image (the JPEG data ends early); the file is truncated");
    }
    OIIO::ImageBuf buf(path.string());
    bool decoded;
    {
        ScopedStderrSilence quiet;
        decoded = buf.read(0, 0, true, OIIO::TypeDesc::FLOAT) && !buf.has_error();
    }
    if (!decoded) {
        std::string why = firstLine(buf.geterror());
        return fail(quoted(path) + ": cannot decode image" + (why.empty() ? "" : " (" + why + ")") +
                    "; the file may be truncated or corrupt");
    }
    const int orientation = buf.spec().get_int_attribute("Orientation", 1);
    if (orientation != 1) {
        OIIO::ImageBuf upright = OIIO::ImageBufAlgo::reorient(buf);
        if (upright.has_error()) {
            return fail(quoted(path) + ": cannot apply EXIF orientation (" + firstLine(upright.geterror()) + ")");
        }
        buf = std::move(upright);
    }
    const OIIO::ImageSpec& s = buf.spec();
    const int nc = s.nchannels;
    std::vector<float> src(static_cast<std::size_t>(s.width) * s.height * nc);
    if (!buf.get_pixels(OIIO::ROI(s.x, s.x + s.width, s.y, s.y + s.height, 0, 1, 0, nc), OIIO::TypeDesc::FLOAT,
                        src.data())) {
        return fail(quoted(path) + ": cannot decode image (" + firstLine(buf.geterror()) + ")");
    }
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

std::filesystem::path tempPathFor(const std::filesystem::path& target)
{
    const std::string stem = target.stem().string();
    const std::string ext = target.extension().string();
    return target.parent_path() / ("." + stem + ".simplicia-tmp-" + std::to_string(::getpid()) + ext);
}

namespace {

/// Writes bytes to a new file, checking every write, the fsync and the close (a full disk shows up in one of them).
Expected<void> writeFileChecked(const std::filesystem::path& file, const std::vector<unsigned char>& bytes)
{
    const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
        return fail(std::string("cannot create file (") + std::strerror(errno) + ")");
    }
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n <= 0) {
            const int err = n < 0 ? errno : ENOSPC;
            ::close(fd);
            return fail(std::string("writing failed (") + std::strerror(err) + ")");
        }
        done += static_cast<std::size_t>(n);
    }
    if (::fsync(fd) != 0) {
        const int err = errno;
        ::close(fd);
        return fail(std::string("writing failed (") + std::strerror(err) + ")");
    }
    if (::close(fd) != 0) {
        return fail(std::string("writing failed (") + std::strerror(errno) + ")");
    }
    return {};
}

} // namespace

Expected<void> writeImage(const std::filesystem::path& path, const Image& image)
{
    if (image.empty()) {
        return fail(quoted(path) + ": nothing to write (empty image)");
    }
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    const std::filesystem::path tmp = tempPathFor(path);
    auto out = OIIO::ImageOutput::create(tmp.string());
    if (!out) {
        return fail(quoted(path) + ": cannot write images with extension '" + ext +
                    "' (use .png, .jpg, .tif or .exr)");
    }
    const bool jpeg = ext == ".jpg" || ext == ".jpeg";
    const int channels = jpeg ? 3 : 4;
    OIIO::TypeDesc type = OIIO::TypeDesc::UINT8;
    if (ext == ".exr") {
        type = OIIO::TypeDesc::HALF;
    } else if (ext == ".tif" || ext == ".tiff") {
        type = OIIO::TypeDesc::UINT16;
    }
    OIIO::ImageSpec spec(image.width, image.height, channels, type);
    if (channels == 4) {
        spec.alpha_channel = 3;
    }
    if (jpeg) {
        spec.attribute("Compression", "jpeg:95");
    }
    std::vector<float> pixels;
    const float* data = image.rgba.data();
    if (channels == 3) {
        // Premultiplied colour over black is the colour itself: drop alpha.
        const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
        pixels.resize(n * 3);
        for (std::size_t i = 0; i < n; ++i) {
            pixels[i * 3 + 0] = image.rgba[i * 4 + 0];
            pixels[i * 3 + 1] = image.rgba[i * 4 + 1];
            pixels[i * 3 + 2] = image.rgba[i * 4 + 2];
        }
        data = pixels.data();
    }
    auto cleanup = [&] {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
    };
    // Encode into memory where the format's writer takes an I/O proxy (PNG, JPEG, TIFF, EXR do), then write the
    // bytes ourselves: some writers do not report a failed write (libpng's on a full disk left a truncated PNG and
    // said nothing), and here every write() and the fsync() are checked.
    std::vector<unsigned char> encoded;
    OIIO::Filesystem::IOVecOutput memory(encoded);
    const bool inMemory = out->supports("ioproxy") && out->set_ioproxy(&memory);
    if (!out->open(tmp.string(), spec)) {
        std::string why = firstLine(out->geterror());
        cleanup();
        return fail(quoted(path) + ": cannot create file" + (why.empty() ? "" : " (" + why + ")"));
    }
    if (!out->write_image(OIIO::TypeDesc::FLOAT, data) || !out->close()) {
        std::string why = firstLine(out->geterror());
        out.reset();
        cleanup();
        return fail(quoted(path) + ": writing failed" + (why.empty() ? "" : " (" + why + ")"));
    }
    out.reset();
    if (inMemory) {
        if (auto written = writeFileChecked(tmp, encoded); !written) {
            cleanup();
            return fail(quoted(path) + ": " + written.error().message);
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        cleanup();
        return fail(quoted(path) + ": cannot move the finished file into place (" + ec.message() + ")");
    }
    return {};
}

} // namespace simplicia
