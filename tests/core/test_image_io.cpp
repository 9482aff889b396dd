// Image I/O: channel expansion, bit depths, EXIF orientation, atomic writes, refusal of huge declared sizes.
#include "core/file_io.h"
#include "core/image_io.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

using namespace simplicia;
namespace fs = std::filesystem;

namespace {

fs::path outDir()
{
    fs::path d = fs::path(SIMPLICIA_TEST_OUTPUT_DIR) / "image_io";
    fs::create_directories(d);
    return d;
}

// Writes a w x h image with `channels` channels of `type`, value at (x, y, c) = (x + 10 y + 50 c) / 255.
void writeTestImage(const fs::path& path, int w, int h, int channels, OIIO::TypeDesc type, int orientation = 1)
{
    auto out = OIIO::ImageOutput::create(path.string());
    ASSERT_TRUE(out);
    OIIO::ImageSpec spec(w, h, channels, type);
    if (orientation != 1) {
        spec.attribute("Orientation", orientation);
    }
    std::vector<float> px(static_cast<std::size_t>(w * h * channels));
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            for (int c = 0; c < channels; ++c) {
                px[static_cast<std::size_t>((y * w + x) * channels + c)] =
                    static_cast<float>(x + 10 * y + 50 * c) / 255.0f;
            }
        }
    }
    ASSERT_TRUE(out->open(path.string(), spec));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
    ASSERT_TRUE(out->close());
}

} // namespace

TEST(ImageIo, GreyAndRgbExpandToRgba)
{
    const fs::path grey = outDir() / "grey.png";
    writeTestImage(grey, 6, 4, 1, OIIO::TypeDesc::UINT8);
    auto g = readImage(grey);
    ASSERT_TRUE(g) << g.error().message;
    const glm::vec4 p = g->at(3, 2); // value (3 + 20) / 255 in every colour channel, opaque
    EXPECT_NEAR(p.r, 23.0f / 255.0f, 1e-6);
    EXPECT_NEAR(p.g, 23.0f / 255.0f, 1e-6);
    EXPECT_NEAR(p.b, 23.0f / 255.0f, 1e-6);
    EXPECT_EQ(p.a, 1.0f);
    const fs::path rgb16 = outDir() / "rgb16.tif";
    writeTestImage(rgb16, 6, 4, 3, OIIO::TypeDesc::UINT16);
    auto r = readImage(rgb16);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_NEAR(r->at(5, 3).b, (5 + 30 + 100) / 255.0f, 1e-4); // 16-bit quantisation
    EXPECT_EQ(r->at(5, 3).a, 1.0f);
    const fs::path exr = outDir() / "float.exr";
    writeTestImage(exr, 6, 4, 4, OIIO::TypeDesc::FLOAT);
    auto f = readImage(exr);
    ASSERT_TRUE(f) << f.error().message;
    EXPECT_NEAR(f->at(1, 1).g, (1 + 10 + 50) / 255.0f, 1e-6);
}

TEST(ImageIo, ExifOrientationTurnsThePhotoUpright)
{
    // Orientation 6: the stored picture must be turned 90 degrees clockwise to be upright. Stored 6 x 4 becomes
    // 4 x 6, and the stored top-left pixel lands at the top-right.
    const fs::path rotated = outDir() / "orientation6.tif";
    writeTestImage(rotated, 6, 4, 3, OIIO::TypeDesc::UINT8, 6);
    auto info = readImageInfo(rotated);
    ASSERT_TRUE(info) << info.error().message;
    EXPECT_EQ(info->width, 4);
    EXPECT_EQ(info->height, 6);
    auto img = readImage(rotated);
    ASSERT_TRUE(img) << img.error().message;
    ASSERT_EQ(img->width, 4);
    ASSERT_EQ(img->height, 6);
    EXPECT_NEAR(img->at(3, 0).r, 0.0f, 1e-6);           // stored (0, 0)
    EXPECT_NEAR(img->at(0, 0).r, 30.0f / 255.0f, 1e-6); // stored (0, 3): the bottom-left comes to the top-left
    EXPECT_NEAR(img->at(3, 5).r, 5.0f / 255.0f, 1e-6);  // stored (5, 0)
}

TEST(ImageIo, WriteIsAtomicAndKeepsAlpha)
{
    Image img(3, 2, glm::vec4(0.25f, 0.5f, 0.0f, 0.5f)); // premultiplied: colour <= alpha
    const fs::path out = outDir() / "alpha.png";
    ASSERT_TRUE(writeImage(out, img));
    EXPECT_FALSE(fs::exists(tempPathFor(out)));
    auto back = readImage(out);
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_NEAR(back->at(1, 1).a, 0.5f, 1.0f / 255.0f);
    EXPECT_NEAR(back->at(1, 1).g, 0.5f, 2.0f / 255.0f);
    // An unknown extension fails with nothing written.
    const auto bad = writeImage(outDir() / "x.notaformat", img);
    ASSERT_FALSE(bad);
    EXPECT_FALSE(fs::exists(outDir() / "x.notaformat"));
}

// A format without an alpha channel (Radiance HDR, PNM) gets the frame's colour (premultiplied: the colour over
// black) in three channels, and HDR keeps floats above 1; an opaque pixel reads back as it was written. Tolerance:
// HDR's shared-exponent RGB keeps 8 bits of mantissa (1/128 of the pixel's brightest channel, relative); PPM 8 bits
// (half a step, 0.5/255, plus float rounding).
TEST(ImageIo, FormatsWithoutAlphaGetTheColour)
{
    Image img(4, 3, glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
    img.set(1, 1, glm::vec4(2.5f, 1.25f, 0.5f, 1.0f)); // brighter than white: HDR keeps it
    img.set(2, 1, glm::vec4(0.2f, 0.1f, 0.0f, 0.5f));  // half covered: its colour over black
    for (const char* name : {"colour.hdr", "colour.ppm"}) {
        const fs::path out = outDir() / name;
        ASSERT_TRUE(writeImage(out, img)) << name;
        auto spec = OIIO::ImageInput::open(out.string());
        ASSERT_TRUE(spec) << name;
        EXPECT_EQ(spec->spec().nchannels, 3) << name;
        spec.reset();
        auto back = readImage(out);
        ASSERT_TRUE(back) << back.error().message;
        const bool hdr = out.extension() == ".hdr";
        const auto near = [&](glm::vec4 got, glm::vec4 want) {
            const float brightest = std::max({want.r, want.g, want.b});
            const float tol = hdr ? brightest / 128.0f : 0.5f / 255.0f + 1e-6f;
            for (int c = 0; c < 3; ++c) {
                EXPECT_NEAR(got[c], hdr ? want[c] : std::min(want[c], 1.0f), tol) << name << " channel " << c;
            }
            EXPECT_EQ(got.a, 1.0f) << name;
        };
        near(back->at(0, 0), img.at(0, 0));
        near(back->at(1, 1), img.at(1, 1));
        near(back->at(2, 1), img.at(2, 1));
    }
}

// The export writes an opaque still's 8-bit frame (renderFrameCpuRgba8, quantizeUnit8's bytes) instead of its float
// frame: the file must hold the same pixels. Values at, just below and just above every rounding boundary
// (k + 0.5) / 255, and outside [0, 1]; alpha 1. Tolerance: none, but for one value: the float just below 0.5 / 255,
// whose v * 255 + 0.5 quantizeUnit8 rounds up to 1.0f (0.49999997 + 0.5) where OpenImageIO rounds v * 255 to 0.
// Every other value just below a boundary is exact in that sum. The video path and the SIMD quantisers share
// quantizeUnit8's arithmetic, so it stays as it is.
TEST(ImageIo, EightBitFrameWritesThePixelsItsFloatFrameWrites)
{
    const int w = 255, h = 3;
    Image img(w, h, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const float boundary = (static_cast<float>(x) + 0.5f) / 255.0f;
            const float v = y == 0   ? boundary
                            : y == 1 ? std::nextafter(boundary, 0.0f)
                                     : std::nextafter(boundary, 2.0f);
            float* p = img.rgba.data() + img.index(x, y);
            p[0] = v;
            p[1] = x % 2 == 0 ? -0.25f : 1.5f;
            p[2] = static_cast<float>(x) / 255.0f;
        }
    }
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(w) * h * 4);
    for (std::size_t i = 0; i < bytes.size(); ++i) {
        bytes[i] = quantizeUnit8(img.rgba[i]);
    }
    const std::size_t odd = img.index(0, 1); // red of (0, 1): just below 0.5 / 255
    for (const char* ext : {".png", ".jpg"}) {
        const fs::path fromFloat = outDir() / (std::string("from_float") + ext);
        const fs::path fromBytes = outDir() / (std::string("from_bytes") + ext);
        ASSERT_TRUE(writeImage(fromFloat, img));
        const auto written = writeImageRgba8(fromBytes, w, h, bytes);
        ASSERT_TRUE(written) << written.error().message;
        auto a = readImage(fromFloat);
        auto b = readImage(fromBytes);
        ASSERT_TRUE(a && b);
        ASSERT_EQ(a->rgba.size(), b->rgba.size());
        int differing = 0;
        for (std::size_t i = 0; i < a->rgba.size(); ++i) {
            if (a->rgba[i] != b->rgba[i]) {
                ++differing;
                EXPECT_EQ(i, odd) << ext << ": sample " << i << " differs";
                EXPECT_NEAR(a->rgba[i], b->rgba[i], 1.0f / 255.0f + 1e-6f) << ext;
            }
        }
        EXPECT_LE(differing, 1) << ext;
    }
    EXPECT_EQ(bytes[odd], 1); // the one value, as quantizeUnit8 rounds it
    EXPECT_TRUE(writesEightBit("a.png"));
    EXPECT_TRUE(writesEightBit("a.JPEG"));
    EXPECT_FALSE(writesEightBit("a.EXR"));
    EXPECT_FALSE(writesEightBit("a.hdr"));                          // Radiance keeps floats
    EXPECT_FALSE(writeImageRgba8(outDir() / "a.tif", w, h, bytes)); // 16-bit TIFF: from floats only
    EXPECT_FALSE(fs::exists(outDir() / "a.tif"));
}

TEST(ImageIo, RefusesDeclaredSizeAboveTheLimitBeforeDecoding)
{
    // A valid TIFF header that declares 40000 x 10 (over kMaxSide) — tiny on disk.
    const fs::path wide = outDir() / "wide.tif";
    writeTestImage(wide, 40000, 1, 1, OIIO::TypeDesc::UINT8);
    auto r = readImage(wide);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("larger than the limit"), std::string::npos) << r.error().message;
    auto missing = readImage(outDir() / "does-not-exist.png");
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().message.find("cannot read image (No such file or directory)"), std::string::npos)
        << missing.error().message;
}
