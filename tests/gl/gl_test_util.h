#pragma once
// Shared by the GL tests: the one headless renderer, the opt-out, GL error checks, and golden-image comparison
// with OpenImageIO's idiff thresholds (STYLE.md).
#include "core/image.h"
#include "core/frame.h"
#include "core/image_io.h"
#include "core/project_io.h"
#include "render/gl_check.h"
#include "render/gl_renderer.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>

namespace simplicia::test {

inline bool envIs(const char* name, const char* value)
{
    const char* v = std::getenv(name);
    return v != nullptr && std::strcmp(v, value) == 0;
}

/// GL errors fail the test that made them (instead of aborting, the default).
inline void failOnGlError(const std::string& message)
{
    ADD_FAILURE() << "OpenGL error: " << message;
}

inline void enableGlChecks()
{
    gl::setChecksEnabled(true);
    gl::setErrorHandler(&failOnGlError);
}

/// The renderer every GL test shares (one headless context for the whole run), or the reason there is none.
struct SharedGl {
    std::unique_ptr<GlRenderer> renderer;
    std::string error;
};

inline SharedGl& sharedGl()
{
    static SharedGl shared = [] {
        enableGlChecks();
        SharedGl s;
        auto r = GlRenderer::createHeadless();
        if (r) {
            s.renderer = std::move(*r);
        } else {
            s.error = r.error().message;
        }
        return s;
    }();
    enableGlChecks();
    return shared;
}

/// The repository's caricature example (examples/hopper_caricature.simplicia.json, 512x600) with its images, in
/// the given mapping (the forward grid's tests and figures take it with `forward`; the example itself is `flow`).
struct Example {
    Project project;
    ProjectImages images;
};
inline Expected<Example> caricatureExample(Mapping mapping = Mapping::Forward)
{
    auto loaded = loadProject(std::string(SIMPLICIA_SOURCE_DIR) + "/examples/hopper_caricature.simplicia.json");
    if (!loaded) {
        return std::unexpected(loaded.error());
    }
    loaded->project.defaults.mapping = mapping;
    auto images = loadProjectImages(loaded->project);
    if (!images) {
        return std::unexpected(images.error());
    }
    return Example{std::move(loaded->project), std::move(*images)};
}

inline std::filesystem::path outputDir()
{
    std::filesystem::path dir(SIMPLICIA_TEST_OUTPUT_DIR);
    std::filesystem::create_directories(dir);
    return dir;
}

} // namespace simplicia::test

/// A GL test without a context fails, unless SIMPLICIA_SKIP_GL=1 says to skip it (and then it says so).
#define SIMPLICIA_REQUIRE_GL()                                                                                         \
    do {                                                                                                               \
        const ::simplicia::test::SharedGl& requireGlShared = ::simplicia::test::sharedGl();                            \
        if (!requireGlShared.renderer) {                                                                               \
            if (::simplicia::test::envIs("SIMPLICIA_SKIP_GL", "1")) {                                                  \
                GTEST_SKIP() << "GL test skipped because SIMPLICIA_SKIP_GL=1: " << requireGlShared.error;              \
            }                                                                                                          \
            FAIL() << requireGlShared.error << " (set SIMPLICIA_SKIP_GL=1 to skip the GL tests explicitly)";           \
        }                                                                                                              \
    } while (0)

namespace simplicia::test {

/// idiff's rule: a pixel fails when any channel differs by more than `failThreshold`; the comparison fails when
/// more than `failPercent` % of pixels fail or any channel differs by more than `hardFail`.
struct Thresholds {
    double failThreshold = 0.004;
    double failPercent = 0.02;
    double hardFail = 0.012;
};

struct Comparison {
    bool sameSize = false;
    double maxDiff = 0.0;
    std::int64_t failing = 0;
    std::int64_t pixels = 0;
    bool pass = false;

    std::string summary() const
    {
        if (!sameSize) {
            return "sizes differ";
        }
        std::ostringstream s;
        s << "max channel difference " << maxDiff << ", " << failing << " of " << pixels << " pixels over the fail "
          << "threshold (" << (pixels > 0 ? 100.0 * static_cast<double>(failing) / static_cast<double>(pixels) : 0.0)
          << " %)";
        return s.str();
    }
};

inline Comparison compareImages(const Image& actual, const Image& expected, const Thresholds& t = {})
{
    Comparison c;
    c.sameSize = actual.width == expected.width && actual.height == expected.height;
    if (!c.sameSize) {
        return c;
    }
    c.pixels = static_cast<std::int64_t>(actual.width) * actual.height;
    for (std::size_t i = 0; i < actual.rgba.size(); i += 4) {
        double worst = 0.0;
        for (int ch = 0; ch < 4; ++ch) {
            worst = std::max(worst, std::abs(static_cast<double>(actual.rgba[i + ch]) - expected.rgba[i + ch]));
        }
        c.maxDiff = std::max(c.maxDiff, worst);
        c.failing += worst > t.failThreshold ? 1 : 0;
    }
    c.pass = c.maxDiff <= t.hardFail &&
             static_cast<double>(c.failing) <= t.failPercent / 100.0 * static_cast<double>(c.pixels);
    return c;
}

/// |a - b| per channel, scaled so that the hard-fail threshold is white; opaque.
inline Image differenceImage(const Image& a, const Image& b, double scale = 1.0 / 0.012)
{
    Image d(a.width, a.height, glm::vec4(0, 0, 0, 1));
    if (a.width != b.width || a.height != b.height) {
        return d;
    }
    for (std::size_t i = 0; i < a.rgba.size(); i += 4) {
        for (int ch = 0; ch < 3; ++ch) {
            const double diff = std::max(std::abs(static_cast<double>(a.rgba[i + ch]) - b.rgba[i + ch]),
                                         std::abs(static_cast<double>(a.rgba[i + 3]) - b.rgba[i + 3]));
            d.rgba[i + ch] = static_cast<float>(std::min(1.0, diff * scale));
        }
    }
    return d;
}

/// Writes `image` to SIMPLICIA_TEST_OUTPUT_DIR/<name>.png (8-bit, for looking at) and says where.
inline std::string writeOutput(const Image& image, const std::string& name)
{
    const std::filesystem::path path = outputDir() / (name + ".png");
    auto ok = writeImage(path, image);
    return ok ? path.string() : ok.error().message;
}

/// Compares `actual` with tests/golden/<name>.png. The references are 8-bit PNGs (small, and viewable), so the
/// actual image goes through the same 8-bit PNG encoding (written to SIMPLICIA_TEST_OUTPUT_DIR/<name>.actual.png
/// and read back) before the comparison: an unchanged render matches exactly, and a real change shows at the
/// 1/255 granularity idiff's thresholds are meant for. SIMPLICIA_UPDATE_GOLDEN=1 rewrites the reference instead.
/// On failure the actual and the difference images are left in SIMPLICIA_TEST_OUTPUT_DIR.
inline void expectMatchesGolden(const Image& actual, const std::string& name, const Thresholds& t = {})
{
    const std::filesystem::path golden =
        std::filesystem::path(SIMPLICIA_SOURCE_DIR) / "tests" / "golden" / (name + ".png");
    if (envIs("SIMPLICIA_UPDATE_GOLDEN", "1")) {
        std::filesystem::create_directories(golden.parent_path());
        auto ok = writeImage(golden, actual);
        ASSERT_TRUE(ok) << ok.error().message;
        std::printf("[ golden   ] updated %s\n", golden.string().c_str());
        return;
    }
    const std::filesystem::path actualPath = outputDir() / (name + ".actual.png");
    auto written = writeImage(actualPath, actual);
    ASSERT_TRUE(written) << written.error().message;
    auto quantised = readImage(actualPath);
    ASSERT_TRUE(quantised) << quantised.error().message;
    auto expected = readImage(golden);
    if (!expected) {
        ADD_FAILURE() << "golden image " << golden << " is missing or unreadable (" << expected.error().message
                      << "); run with SIMPLICIA_UPDATE_GOLDEN=1 to create it. Actual: " << actualPath.string();
        return;
    }
    const Comparison c = compareImages(*quantised, *expected, t);
    if (c.pass) {
        std::filesystem::remove(actualPath);
        return;
    }
    ADD_FAILURE() << name << " differs from " << golden << ": " << c.summary() << ". Actual: " << actualPath.string()
                  << ", difference: " << writeOutput(differenceImage(*quantised, *expected), name + ".diff");
}

} // namespace simplicia::test
