// One picture on both backends: GL and the CPU twin with their defaults (the footprint filter, 4 coverage samples)
// on high-frequency scenes (tests/filter_scenes.h), against each other and against the supersampled truth; and
// GL's multisample positions, which the CPU twin's coverage copies.
#include "core/frame.h"
#include "core/still.h"
#include "filter_scenes.h"
#include "gl_test_util.h"
#include "render/gl.h"
#include "render/gl_objects.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace simplicia;

namespace {

constexpr double kMinGlVsCpu = 40.0;     // dB, GL vs CPU with the defaults
constexpr double kMinVsReference = 36.0; // dB, each against the 64-sample reference where the filter filters

} // namespace

TEST(GlFilter, BothBackendsGiveOnePictureCloseToTheTruth)
{
    SIMPLICIA_REQUIRE_GL();
    GlRenderer& r = *test::sharedGl().renderer;
    const GlOptions saved = r.options();
    r.setOptions(GlOptions{});
    for (const test::FilterScene& s : test::filterScenes()) {
        // Both draw a one-off still on its grid (core/still.h); the truth is that grid supersampled.
        const std::vector<ImageLayer> layers = frameLayers(s.project, 0.0);
        const StillGrid still = buildStillGrid(s.project, s.images, layers[0]);
        const Image reference =
            test::supersampledReference(still.grid, s.images.images[0], s.images.canvas.width, s.images.canvas.height);
        const Image cpu = renderFrameCpu(s.project, s.images, 0.0);
        auto gl = r.render(s.project, s.images, 0.0);
        ASSERT_TRUE(gl) << gl.error().message;
        // The truth is measured where the footprint filter filters (the warp minifies or turns); where the pixel's
        // square fits within a texel both draw one exact tap, against which the box-filtered truth is blurred
        // (tests/core/test_filter.cpp), so the whole canvas's figure is printed, not asserted.
        const std::vector<std::uint8_t> mask =
            test::filteredMask(still.grid, s.images.canvas.width, s.images.canvas.height);
        const double both = test::psnr(*gl, cpu);
        const double glTruth = test::maskedPsnr(*gl, reference, mask, 1);
        const double cpuTruth = test::maskedPsnr(cpu, reference, mask, 1);
        std::printf("[ filter   ] %-9s GL vs CPU %6.2f dB; against the truth where filtered (%4.1f%%): GL %6.2f dB, "
                    "CPU %6.2f dB; whole canvas: GL %6.2f dB, CPU %6.2f dB\n",
                    s.name.c_str(), both, 100.0 * test::maskShare(mask), glTruth, cpuTruth, test::psnr(*gl, reference),
                    test::psnr(cpu, reference));
        EXPECT_GE(both, kMinGlVsCpu) << s.name << ": "
                                     << test::writeOutput(test::differenceImage(*gl, cpu, 20.0),
                                                          "filter_" + s.name + ".gl_vs_cpu");
        EXPECT_GE(glTruth, kMinVsReference) << s.name;
        EXPECT_GE(cpuTruth, kMinVsReference) << s.name;
        test::expectMatchesGolden(cpu, "filter_" + s.name + ".cpu");
        test::expectMatchesGolden(*gl, "filter_" + s.name + ".gl");
    }
    r.setOptions(saved);
}

// The CPU twin's 4 coverage samples sit where GL's 4x multisampling puts them (mirrored: the canvas's y runs down).
TEST(GlFilter, MultisamplePositionsAreTheStandardOnes)
{
    SIMPLICIA_REQUIRE_GL();
    (void)test::sharedGl().renderer->description(); // the shared context is current
    gl::Texture texture(GL_TEXTURE_2D_MULTISAMPLE);
    texture.bind(0);
    glTexImage2DMultisample(GL_TEXTURE_2D_MULTISAMPLE, 4, GL_RGBA8, 8, 8, GL_TRUE);
    gl::Framebuffer fbo;
    fbo.attachColor(texture);
    GLint samples = 0;
    glGetIntegerv(GL_SAMPLES, &samples);
    ASSERT_EQ(samples, 4);
    const float expected[4][2] = {{0.375f, 0.125f}, {0.875f, 0.375f}, {0.125f, 0.625f}, {0.625f, 0.875f}};
    for (GLuint i = 0; i < 4; ++i) {
        GLfloat p[2] = {0, 0};
        glGetMultisamplefv(GL_SAMPLE_POSITION, i, p);
        EXPECT_EQ(p[0], expected[i][0]) << "sample " << i; // tolerance: exact (binary fractions)
        EXPECT_EQ(p[1], expected[i][1]) << "sample " << i;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}
