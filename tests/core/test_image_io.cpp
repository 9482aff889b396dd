// Image I/O: channel expansion, bit depths, EXIF orientation, atomic writes, refusal of huge declared sizes.
#include "core/file_io.h"
#include "core/image_io.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <filesystem>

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
