// The GL renderer against its CPU twin (renderFrameCpu) and against stored golden images.
//
// Scenes are built in code on small images copied into tests/data/ (see tests/data/SOURCES.md). Each is rendered
// by the CPU twin and by GL with their defaults (the footprint filter and 4 coverage samples) and with filtering and
// multisampling off (one bilinear tap, the pixel centre's coverage); the two backends must agree at PSNR >= 40 dB
// either way, and each is compared with its own golden file under tests/golden/ (with the defaults).
#include "core/forward_grid.h"
#include "core/frame.h"
#include "core/image_io.h"
#include "core/project_io.h"
#include "gl_test_util.h"
#include "render/gl.h"
#include "render/gl_objects.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

using namespace simplicia;

namespace {

constexpr double kMinPsnrExact = 40.0;    // dB, GL vs CPU, both with filtering and multisampling off
constexpr double kMinPsnrDefaults = 40.0; // dB, GL vs CPU, both with their defaults: one picture on both backends

// The CPU twin's counterpart of exactOptions(): one bilinear tap, coverage at the pixel centre.
const RasterOptions kCpuExact{TextureFilter::Bilinear, 1};

const Image& dataImage(const std::string& file)
{
    static std::map<std::string, Image> cache;
    auto it = cache.find(file);
    if (it == cache.end()) {
        auto img = readImage(std::string(SIMPLICIA_SOURCE_DIR) + "/tests/data/" + file);
        EXPECT_TRUE(img) << img.error().message;
        it = cache.emplace(file, img ? std::move(*img) : Image(8, 8, glm::vec4(1, 0, 1, 1))).first;
    }
    return it->second;
}

WeightKernel expKernel(double mu)
{
    WeightKernel k;
    k.kind = KernelKind::Exp;
    k.mu = mu;
    return k;
}

Feature feature(const std::string& id, SimplexKind kind, std::vector<std::pair<std::string, std::vector<Vec2>>> source,
                std::vector<Vec2> target = {})
{
    Feature f;
    f.id = id;
    f.kind = kind;
    f.source = std::move(source);
    if (!target.empty()) {
        GeometryKey k;
        k.points = std::move(target);
        f.target = {k};
    }
    return f;
}

// Anchors at the corners and edge midpoints of a w x h image: they hold the frame still far from the features.
void addAnchors(Project& p, const std::string& imageId, double w, double h)
{
    const std::vector<Vec2> points = {{0, 0}, {w / 2, 0}, {w, 0}, {0, h / 2}, {w, h / 2}, {0, h}, {w / 2, h}, {w, h}};
    for (std::size_t i = 0; i < points.size(); ++i) {
        p.features.push_back(
            feature(imageId + "-anchor" + std::to_string(i), SimplexKind::Point, {{imageId, {points[i]}}}));
    }
}

Vec2 rotateAbout(Vec2 p, Vec2 c, double degrees)
{
    const double a = degrees * M_PI / 180.0;
    const Vec2 d = p - c;
    return c + Vec2(std::cos(a) * d.x - std::sin(a) * d.y, std::sin(a) * d.x + std::cos(a) * d.y);
}

struct Scene {
    std::string name;
    Project project;
    ProjectImages images;
    double t = 0.0;
};

Scene oneImage(const std::string& name, const std::string& file, glm::dvec4 background = {0, 0, 0, 1})
{
    Scene s;
    s.name = name;
    const Image& img = dataImage(file);
    s.project.canvas = Canvas{img.width, img.height, background};
    ProjectImage pi;
    pi.id = "a";
    pi.path = file;
    s.project.images = {pi};
    s.project.defaults.weight = expKernel(40.0);
    s.project.defaults.gridSpacing = 4.0;
    s.images.images = {img};
    s.images.canvas = *s.project.canvas;
    return s;
}

// Einstein (180x220): eyes at about (75, 97) and (106, 96), nose tip (90, 120), mouth (90, 131), chin (90, 150).
// Curie (180x220): eyes (74, 105) and (102, 104), mouth (89, 131), chin (89, 148).
// Hopper (160x188): pupils (69, 64) and (95, 63), nose (82, 66)-(82, 82), mouth (71, 90)-(93, 89), chin (82, 108).
std::vector<Scene> scenes()
{
    std::vector<Scene> out;
    {
        Scene s = oneImage("identity", "einstein_solvay1927.png");
        out.push_back(std::move(s));
    }
    {
        Scene s = oneImage("point", "einstein_solvay1927.png");
        s.project.features.push_back(feature("nose", SimplexKind::Point, {{"a", {{90, 120}}}}, {{97, 110}}));
        addAnchors(s.project, "a", 180, 220);
        out.push_back(std::move(s));
    }
    {
        Scene s = oneImage("line_rotation", "einstein_solvay1927.png");
        const Vec2 p(75, 97), q(106, 96), c = (p + q) * 0.5;
        s.project.features.push_back(
            feature("eyes", SimplexKind::Line, {{"a", {p, q}}}, {rotateAbout(p, c, 25), rotateAbout(q, c, 25)}));
        addAnchors(s.project, "a", 180, 220);
        out.push_back(std::move(s));
    }
    {
        Scene s = oneImage("triangle_shear", "einstein_solvay1927.png");
        // x' = x + 0.6 (y - 96): a horizontal shear of the eyes-mouth triangle.
        s.project.features.push_back(feature("face", SimplexKind::Triangle, {{"a", {{75, 97}, {106, 96}, {90, 131}}}},
                                             {{75.6, 97}, {106, 96}, {111, 131}}));
        addAnchors(s.project, "a", 180, 220);
        out.push_back(std::move(s));
    }
    {
        Scene s = oneImage("caricature", "grace_hopper_160.jpg");
        s.project.defaults.weight = expKernel(20.0);
        const Vec2 l(69, 64), r(95, 63), c = (l + r) * 0.5;
        s.project.features.push_back(
            feature("eyes", SimplexKind::Line, {{"a", {l, r}}}, {c + 1.5 * (l - c), c + 1.5 * (r - c)}));
        s.project.features.push_back(feature("nose", SimplexKind::Point, {{"a", {{82, 80}}}}, {{82, 88}}));
        s.project.features.push_back(feature("chin", SimplexKind::Triangle, {{"a", {{71, 98}, {94, 97.5}, {82, 108}}}},
                                             {{68, 102}, {97, 101.5}, {82, 122}}));
        addAnchors(s.project, "a", 160, 188);
        out.push_back(std::move(s));
    }
    {
        // A mid-morph: targets half way from Einstein's geometry to Curie's, the blend at 50/50.
        Scene s = oneImage("blend_50_50", "einstein_solvay1927.png");
        ProjectImage b;
        b.id = "b";
        b.path = "curie_solvay1927.png";
        s.project.images.push_back(b);
        s.images.images.push_back(dataImage("curie_solvay1927.png"));
        auto morph = [](const std::string& id, SimplexKind kind, std::vector<Vec2> a, std::vector<Vec2> bb) {
            Feature f = feature(id, kind, {{"a", std::move(a)}, {"b", std::move(bb)}});
            GeometryKey k0;
            k0.t = 0.0;
            k0.from = "a";
            GeometryKey k1;
            k1.t = 1.0;
            k1.from = "b";
            f.target = {k0, k1};
            return f;
        };
        s.project.features.push_back(morph("eyes", SimplexKind::Line, {{75, 97}, {106, 96}}, {{74, 105}, {102, 104}}));
        s.project.features.push_back(morph("mouth", SimplexKind::Point, {{90, 131}}, {{89, 131}}));
        s.project.features.push_back(morph("chin", SimplexKind::Point, {{90, 150}}, {{89, 148}}));
        addAnchors(s.project, "a", 180, 220);
        addAnchors(s.project, "b", 180, 220);
        BlendKey k0;
        k0.t = 0.0;
        k0.weights = {{"a", 1.0}, {"b", 0.0}};
        BlendKey k1;
        k1.t = 1.0;
        k1.weights = {{"a", 0.0}, {"b", 1.0}};
        s.project.blend = {k0, k1};
        s.project.duration = 1.0;
        s.t = 0.5;
        out.push_back(std::move(s));
    }
    {
        // A second image placed by a similarity (scaled, rotated, moved), blended 60/40, each with its own warp.
        Scene s = oneImage("placed_second_image", "einstein_solvay1927.png", {0.1, 0.2, 0.3, 1.0});
        s.project.canvas->width = 200;
        s.images.canvas = *s.project.canvas;
        ProjectImage b;
        b.id = "b";
        b.path = "grace_hopper_160.jpg";
        b.placement = Placement{0.8, 20.0, Vec2(70, 40)};
        s.project.images.push_back(b);
        s.images.images.push_back(dataImage("grace_hopper_160.jpg"));
        s.project.features.push_back(feature("a-nose", SimplexKind::Point, {{"a", {{90, 120}}}}, {{94, 114}}));
        // Hopper's nose tip (82, 82) carried onto the canvas by her placement, then moved in canvas space.
        const Vec2 hopperNose = b.placement->apply(Vec2(82, 82));
        s.project.features.push_back(
            feature("b-nose", SimplexKind::Point, {{"b", {{82, 82}}}}, {hopperNose + Vec2(6, 6)}));
        addAnchors(s.project, "a", 180, 220);
        addAnchors(s.project, "b", 160, 188);
        BlendKey k;
        k.weights = {{"a", 0.6}, {"b", 0.4}};
        s.project.blend = {k};
        out.push_back(std::move(s));
    }
    {
        // Transparent border on a transparent canvas: the placed, warped image keeps its alpha.
        Scene s = oneImage("transparent_border", "grace_hopper_160.jpg", {0, 0, 0, 0});
        s.project.canvas->width = 200;
        s.project.canvas->height = 200;
        s.images.canvas = *s.project.canvas;
        s.project.images[0].placement = Placement{0.9, 25.0, Vec2(60, 10)};
        s.project.defaults.border = Border::Transparent;
        const Placement& pl = *s.project.images[0].placement;
        const Vec2 l = pl.apply(Vec2(69, 64)), r = pl.apply(Vec2(95, 63));
        s.project.features.push_back(
            feature("eyes", SimplexKind::Line, {{"a", {{69, 64}, {95, 63}}}}, {l + Vec2(-6, -4), r + Vec2(6, -4)}));
        addAnchors(s.project, "a", 160, 188);
        out.push_back(std::move(s));
    }
    {
        // Inverse mapping (FBIM): GL blends the CPU-warped layer.
        Scene s = oneImage("inverse_mapping", "einstein_solvay1927.png");
        s.project.defaults.mapping = Mapping::Inverse;
        const Vec2 p(75, 97), q(106, 96), c = (p + q) * 0.5;
        s.project.features.push_back(
            feature("eyes", SimplexKind::Line, {{"a", {p, q}}}, {rotateAbout(p, c, -20), rotateAbout(q, c, -20)}));
        addAnchors(s.project, "a", 180, 220);
        out.push_back(std::move(s));
    }
    return out;
}

// Mipmaps and MSAA off, the default (RGBA8) framebuffers.
GlOptions exactOptions()
{
    GlOptions o;
    o.mipmaps = false;
    o.msaaSamples = 0;
    return o;
}

Image renderGl(const Scene& s, const GlOptions& options, FrameStats* stats = nullptr)
{
    GlRenderer& r = *test::sharedGl().renderer;
    r.setOptions(options);
    auto img = r.render(s.project, s.images, s.t, stats);
    EXPECT_TRUE(img) << img.error().message;
    return img ? std::move(*img) : Image();
}

bool keepImages()
{
    return test::envIs("SIMPLICIA_TEST_KEEP_IMAGES", "1");
}

class GlScene : public ::testing::TestWithParam<std::string> {};

} // namespace

TEST_P(GlScene, MatchesCpuTwinAndGoldenImages)
{
    SIMPLICIA_REQUIRE_GL();
    const std::vector<Scene> all = scenes();
    const auto it = std::find_if(all.begin(), all.end(), [&](const Scene& s) { return s.name == GetParam(); });
    ASSERT_NE(it, all.end());
    const Scene& scene = *it;

    FrameStats cpuStats;
    const Image cpuExact = renderFrameCpu(scene.project, scene.images, scene.t, kCpuExact, &cpuStats);
    const Image cpu = renderFrameCpu(scene.project, scene.images, scene.t);
    FrameStats glStats;
    const Image gl = renderGl(scene, exactOptions(), &glStats);
    ASSERT_EQ(gl.width, scene.images.canvas.width);
    ASSERT_EQ(gl.height, scene.images.canvas.height);
    EXPECT_EQ(glStats.triangles, cpuStats.triangles);
    EXPECT_EQ(glStats.folded, cpuStats.folded);

    // The same with float framebuffers: only the interpolation's arithmetic separates the two backends (GL's in
    // float; the CPU's of 8-bit texels in weights of 1/127, 70-80 dB from it on these scenes).
    GlOptions exact32 = exactOptions();
    exact32.format = FramebufferFormat::Rgba32F;
    const double float32 = test::psnr(renderGl(scene, exact32), cpuExact);
    EXPECT_GE(float32, 65.0) << "GL (mipmaps, MSAA off, RGBA32F) vs CPU";

    const double exact = test::psnr(gl, cpuExact);
    EXPECT_GE(exact, kMinPsnrExact) << "GL vs CPU, filtering and multisampling off; difference: "
                                    << test::writeOutput(test::differenceImage(gl, cpuExact, 20.0),
                                                         scene.name + ".gl_vs_cpu.diff")
                                    << ", GL: " << test::writeOutput(gl, scene.name + ".gl_exact")
                                    << ", CPU: " << test::writeOutput(cpuExact, scene.name + ".cpu_exact");

    const Image glDefaults = renderGl(scene, GlOptions{});
    const double defaults = test::psnr(glDefaults, cpu);
    EXPECT_GE(defaults, kMinPsnrDefaults)
        << "GL vs CPU, both with their defaults; difference: "
        << test::writeOutput(test::differenceImage(glDefaults, cpu, 20.0), scene.name + ".gl_vs_cpu_defaults.diff");
    std::printf("[ psnr     ] %-20s GL vs CPU: exact %6.2f dB (RGBA32F %6.2f dB), defaults %6.2f dB; %lld triangles, "
                "%lld folded\n",
                scene.name.c_str(), exact, float32, defaults, static_cast<long long>(glStats.triangles),
                static_cast<long long>(glStats.folded));
    RecordProperty("psnr_exact_db", std::to_string(exact));
    RecordProperty("psnr_exact_rgba32f_db", std::to_string(float32));
    RecordProperty("psnr_defaults_db", std::to_string(defaults));
    if (keepImages()) {
        test::writeOutput(cpu, scene.name + ".cpu");
        test::writeOutput(gl, scene.name + ".gl_exact");
        test::writeOutput(glDefaults, scene.name + ".gl");
    }

    test::expectMatchesGolden(cpu, scene.name + ".cpu");
    test::expectMatchesGolden(glDefaults, scene.name + ".gl");
}

INSTANTIATE_TEST_SUITE_P(Scenes, GlScene,
                         ::testing::Values("identity", "point", "line_rotation", "triangle_shear", "caricature",
                                           "blend_50_50", "placed_second_image", "transparent_border",
                                           "inverse_mapping"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(GlRender, IdentityReproducesTheImage)
{
    SIMPLICIA_REQUIRE_GL();
    const Scene s = scenes().front();
    const Image gl = renderGl(s, exactOptions());
    const Image& input = s.images.images[0];
    const test::Comparison c = test::compareImages(gl, input, {1e-4, 0.0, 1e-4});
    // tolerance: 1e-4 per channel; 8-bit input through RGBA8 framebuffers comes back exactly but for float
    // interpolation at texel centres, far below half a step of 8 bits
    EXPECT_TRUE(c.pass) << c.summary();
}

TEST(GlRender, TransparentBorderKeepsAlpha)
{
    SIMPLICIA_REQUIRE_GL();
    const std::vector<Scene> all = scenes();
    const Scene& s =
        *std::find_if(all.begin(), all.end(), [](const Scene& x) { return x.name == "transparent_border"; });
    for (const GlOptions& o : {exactOptions(), GlOptions{}}) {
        const Image gl = renderGl(s, o);
        EXPECT_EQ(gl.at(1, 198).a, 0.0f);           // a corner the rotated image does not reach
        EXPECT_NEAR(gl.at(100, 100).a, 1.0f, 1e-6); // inside the image
        int partial = 0;
        for (std::size_t i = 3; i < gl.rgba.size(); i += 4) {
            partial += gl.rgba[i] > 0.0f && gl.rgba[i] < 1.0f ? 1 : 0;
            ASSERT_LE(gl.rgba[i - 1], gl.rgba[i] + 1e-6f) << "premultiplied: colour <= alpha";
        }
        if (o.msaaSamples > 1) {
            EXPECT_GT(partial, 100) << "MSAA antialiases the image's edge";
        }
    }
}

TEST(GlRender, RendersAreRepeatableAndTexturesAreReused)
{
    SIMPLICIA_REQUIRE_GL();
    const std::vector<Scene> all = scenes();
    const Scene& s = all[4];
    const Image first = renderGl(s, GlOptions{});
    const double firstUpload = test::sharedGl().renderer->lastTimings().upload;
    const Image second = renderGl(s, GlOptions{});
    EXPECT_EQ(first.rgba, second.rgba); // tolerance: bit-exact on the same driver
    // A changed image (same storage, new content) must not show the stale texture.
    Scene changed = s;
    for (float& v : changed.images.images[0].rgba) {
        v *= 0.5f;
    }
    const Image third = renderGl(changed, GlOptions{});
    EXPECT_LT(test::psnr(third, first), 30.0);
    std::printf("[ timings  ] upload first %.3f ms, reused %.3f ms\n", firstUpload,
                test::sharedGl().renderer->lastTimings().upload);
}

TEST(GlRender, LeavesTheCallersStateAsItFoundIt)
{
    SIMPLICIA_REQUIRE_GL();
    const Scene s = scenes()[1];
    GlRenderer& r = *test::sharedGl().renderer;
    ASSERT_TRUE(r.draw(s.project, s.images, 0.0)); // makes the renderer's context current
    // The caller's own framebuffer, viewport and blending, as an editor with ImGui would have them.
    gl::Texture texture(GL_TEXTURE_2D);
    texture.bind(0);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 8, 8, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    gl::Framebuffer fbo;
    fbo.attachColor(texture);
    glViewport(3, 4, 5, 6);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    ASSERT_TRUE(r.render(s.project, s.images, 0.0));
    GLint drawFbo = 0;
    GLint viewport[4] = {};
    GLint src = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &drawFbo);
    glGetIntegerv(GL_VIEWPORT, viewport);
    glGetIntegerv(GL_BLEND_SRC_RGB, &src);
    EXPECT_EQ(static_cast<GLuint>(drawFbo), fbo.id());
    EXPECT_EQ(viewport[0], 3);
    EXPECT_EQ(viewport[3], 6);
    EXPECT_EQ(glIsEnabled(GL_BLEND), GL_TRUE);
    EXPECT_EQ(src, GL_SRC_ALPHA);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDisable(GL_BLEND);
}

TEST(GlRender, CanvasLargerThanGlAllowsIsAnError)
{
    SIMPLICIA_REQUIRE_GL();
    Scene s = scenes().front();
    s.project.canvas->width = 1 << 20;
    s.images.canvas = *s.project.canvas;
    auto img = test::sharedGl().renderer->render(s.project, s.images, 0.0);
    ASSERT_FALSE(img);
    EXPECT_NE(img.error().message.find("larger than"), std::string::npos) << img.error().message;
}

// Folds: a grid folded on purpose, counted by hand, and drawn in rest order by both backends.
TEST(GlFolds, CountsTheTrianglesFoldedOnPurpose)
{
    // 2 x 1 cells, 4 triangles: T1 (0,1,4), T2 (0,4,3) in the left cell, T3 (1,2,5), T4 (1,5,4) in the right.
    ForwardGrid g;
    g.cols = 2;
    g.rows = 1;
    g.rest = {{0, 0}, {10, 0}, {20, 0}, {0, 10}, {10, 10}, {20, 10}};
    g.uv = g.rest;
    g.indices = {0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4};
    g.moved = g.rest;
    EXPECT_EQ(countFoldedTriangles(g), 0);
    // The top middle vertex past the top right one: T3 (25,0) (20,0) (20,10) turns over; T1 and T4 do not.
    g.moved[1] = Vec2(25, 0);
    EXPECT_EQ(countFoldedTriangles(g), 1);
    // The bottom middle vertex above the top row: T1 (0,0) (25,0) (10,-5) turns over too; T2 and T4 do not.
    g.moved[4] = Vec2(10, -5);
    EXPECT_EQ(countFoldedTriangles(g), 2);
    // The bottom middle vertex onto vertex 0: T1 and T2 collapse (counted), T3 stays turned over.
    g.moved[4] = Vec2(0, 0);
    EXPECT_EQ(countFoldedTriangles(g), 3);
}

TEST(GlFolds, FoldedProjectMatchesCpuAndReportsFolds)
{
    SIMPLICIA_REQUIRE_GL();
    Scene s = oneImage("folded", "einstein_solvay1927.png");
    // Two points swapped past each other: the grid between them must fold over.
    s.project.features.push_back(feature("left", SimplexKind::Point, {{"a", {{70, 110}}}}, {{115, 110}}));
    s.project.features.push_back(feature("right", SimplexKind::Point, {{"a", {{110, 110}}}}, {{65, 110}}));
    s.project.features[0].weight = expKernel(8.0);
    s.project.features[1].weight = expKernel(8.0);
    addAnchors(s.project, "a", 180, 220);
    FrameStats cpuStats;
    const Image cpu = renderFrameCpu(s.project, s.images, 0.0, kCpuExact, &cpuStats);
    FrameStats glStats;
    const Image gl = renderGl(s, exactOptions(), &glStats);
    EXPECT_GT(cpuStats.folded, 50);
    EXPECT_EQ(glStats.folded, cpuStats.folded);
    EXPECT_EQ(glStats.triangles, cpuStats.triangles);
    const double psnr = test::psnr(gl, cpu);
    EXPECT_GE(psnr, kMinPsnrExact) << "folds are drawn in the same (rest) order";
    std::printf("[ folds    ] %lld of %lld triangles folded, GL vs CPU %.2f dB\n",
                static_cast<long long>(glStats.folded), static_cast<long long>(glStats.triangles), psnr);
    if (keepImages()) {
        test::writeOutput(cpu, "folded.cpu");
        test::writeOutput(gl, "folded.gl_exact");
    }
    test::expectMatchesGolden(gl, "folded.gl_exact");
}

// The repository's example (examples/hopper_caricature.simplicia.json, 512x600), each option against the CPU twin
// with the same: 40 dB; the numbers are printed for bench/README.md.
TEST(GlRender, ExampleWithDefaultOptionsIsCloseToCpu)
{
    SIMPLICIA_REQUIRE_GL();
    auto example = test::caricatureExample();
    ASSERT_TRUE(example) << example.error().message;
    Scene s{"example", example->project, example->images, 0.0};
    const Image cpu = renderFrameCpu(s.project, s.images, 0.0);
    const Image cpuExact = renderFrameCpu(s.project, s.images, 0.0, kCpuExact);
    const Image cpuMip = renderFrameCpu(s.project, s.images, 0.0, RasterOptions{TextureFilter::Footprint, 1});
    const Image cpuMsaa = renderFrameCpu(s.project, s.images, 0.0, RasterOptions{TextureFilter::Bilinear, 4});
    const Image exact = renderGl(s, exactOptions());
    const Image defaults = renderGl(s, GlOptions{});
    GlOptions mipOnly = exactOptions();
    mipOnly.mipmaps = true;
    const Image mip = renderGl(s, mipOnly);
    GlOptions msaaOnly = exactOptions();
    msaaOnly.msaaSamples = 4;
    const Image msaa = renderGl(s, msaaOnly);
    GlOptions float32 = exactOptions();
    float32.format = FramebufferFormat::Rgba32F;
    const Image exact32 = renderGl(s, float32);
    float32.mipmaps = true;
    float32.msaaSamples = 4;
    const Image defaults32 = renderGl(s, float32);
    const double pExact = test::psnr(exact, cpuExact);
    const double pDefaults = test::psnr(defaults, cpu);
    const double pMip = test::psnr(mip, cpuMip);
    const double pMsaa = test::psnr(msaa, cpuMsaa);
    std::printf("[ psnr     ] example 512x600, GL vs CPU with the same options: exact %.2f dB, defaults %.2f dB "
                "(footprint filter only %.2f dB, 4x coverage only %.2f dB); RGBA32F: exact %.2f dB, defaults %.2f dB\n",
                pExact, pDefaults, pMip, pMsaa, test::psnr(exact32, cpuExact), test::psnr(defaults32, cpu));
    RecordProperty("psnr_exact_db", std::to_string(pExact));
    RecordProperty("psnr_defaults_db", std::to_string(pDefaults));
    EXPECT_GE(pExact, kMinPsnrExact);
    EXPECT_GE(pDefaults, kMinPsnrDefaults);
    EXPECT_GE(pMip, kMinPsnrDefaults);
    EXPECT_GE(pMsaa, kMinPsnrDefaults);
    if (keepImages()) {
        test::writeOutput(cpu, "example.cpu");
        test::writeOutput(defaults, "example.gl");
    }
}

// The flow mapping draws the same moved lattice on both backends (its squaring runs on the CPU for both): the
// example in flow, GL against the CPU twin with the same bars as forward, and the same fold and triangle counts.
TEST(GlRender, FlowExampleIsCloseToCpu)
{
    SIMPLICIA_REQUIRE_GL();
    auto example = test::caricatureExample(Mapping::Flow);
    ASSERT_TRUE(example) << example.error().message;
    Scene s{"example-flow", example->project, example->images, 0.0};
    FrameStats cpuStats, glStats;
    const Image cpu = renderFrameCpu(s.project, s.images, 0.0, &cpuStats);
    const Image exact = renderGl(s, exactOptions(), &glStats);
    const Image defaults = renderGl(s, GlOptions{});
    const double pExact = test::psnr(exact, cpu);
    const double pDefaults = test::psnr(defaults, cpu);
    std::printf("[ psnr     ] example in flow, GL vs CPU: exact %.2f dB, defaults %.2f dB\n", pExact, pDefaults);
    RecordProperty("psnr_exact_db", std::to_string(pExact));
    EXPECT_GE(pExact, kMinPsnrExact);
    EXPECT_GE(pDefaults, kMinPsnrDefaults);
    EXPECT_EQ(glStats.triangles, cpuStats.triangles);
    EXPECT_EQ(glStats.folded, 0);
    EXPECT_EQ(cpuStats.folded, 0);
    // The flow is not the forward picture (the comparison would pass trivially if the mapping were ignored).
    auto forward = test::caricatureExample(Mapping::Forward);
    ASSERT_TRUE(forward);
    const Image cpuForward = renderFrameCpu(forward->project, forward->images, 0.0);
    EXPECT_LT(test::psnr(cpuForward, cpu), 60.0);
}

// The editor's drag preview (GlOptions::previewSpacing / previewScale): a uniform 16 px lattice drawn at half the
// canvas size, against the full frame box-filtered to the same size; the project's own grid is left as it was.
TEST(GlRender, DragPreviewIsACoarseSmallVersionOfTheFrame)
{
    SIMPLICIA_REQUIRE_GL();
    auto example = test::caricatureExample();
    ASSERT_TRUE(example) << example.error().message;
    Scene s{"example", example->project, example->images, 0.0};
    FrameStats fullStats, previewStats;
    const Image full = renderGl(s, exactOptions(), &fullStats);
    GlOptions preview = exactOptions();
    preview.previewSpacing = 16.0;
    preview.previewScale = 0.5;
    const Image small = renderGl(s, preview, &previewStats);
    ASSERT_EQ(small.width, 256);  // ceil(512 * 0.5)
    ASSERT_EQ(small.height, 300); // ceil(600 * 0.5)
    Image boxed(small.width, small.height, glm::vec4(0.0f));
    for (int y = 0; y < small.height; ++y) {
        for (int x = 0; x < small.width; ++x) {
            glm::vec4 sum(0.0f);
            for (int dy = 0; dy < 2; ++dy) {
                for (int dx = 0; dx < 2; ++dx) {
                    sum += full.at(std::min(2 * x + dx, full.width - 1), std::min(2 * y + dy, full.height - 1));
                }
            }
            boxed.set(x, y, sum * 0.25f);
        }
    }
    const double p = test::psnr(small, boxed);
    std::printf("[ preview  ] 16 px uniform lattice at half size: %lld triangles (full grid %lld), %.2f dB against the "
                "full frame box-filtered\n",
                static_cast<long long>(previewStats.triangles), static_cast<long long>(fullStats.triangles), p);
    EXPECT_LT(previewStats.triangles * 2, fullStats.triangles); // the point of the preview
    EXPECT_GE(p, 32.0); // dB (36.6 measured): a preview (coarser lattice, half the pixels, no box filter)
    if (keepImages()) {
        test::writeOutput(small, "example.preview");
        test::writeOutput(boxed, "example.full_boxed");
    }
    // The full frame afterwards is the same as before: the preview has its own lattice and cache.
    const Image again = renderGl(s, exactOptions());
    EXPECT_EQ(again.rgba, full.rgba); // tolerance: bit-exact on the same driver
}

TEST(GlRender, PrepareDisplayFiltersForTheZoomAndLeavesTheFrame)
{
    // The editor shows canvasTexture() zoomed: nearest from 1:1 up, linear below, trilinear mipmaps below 1/2.
    // The mipmaps are made from the frame (level 1 is the 2x2 average of level 0, within 1.5/255 of RGBA8 rounding)
    // and the frame read back afterwards is the same, bit for bit.
    SIMPLICIA_REQUIRE_GL();
    auto ex = test::caricatureExample();
    ASSERT_TRUE(ex) << ex.error().message;
    GlRenderer& r = *test::sharedGl().renderer;
    const GlOptions saved = r.options();
    r.setOptions(GlOptions{});
    ASSERT_TRUE(r.draw(ex->project, ex->images, 0.0));
    const Image before = r.readback();
    const auto params = [&] {
        GLint min = 0, mag = 0, maxLevel = 0;
        glBindTexture(GL_TEXTURE_2D, r.canvasTexture());
        glGetTexParameteriv(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, &min);
        glGetTexParameteriv(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, &mag);
        glGetTexParameteriv(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, &maxLevel);
        glBindTexture(GL_TEXTURE_2D, 0);
        return std::array<GLint, 3>{min, mag, maxLevel};
    };
    r.prepareDisplay(2.0);
    EXPECT_EQ(params(), (std::array<GLint, 3>{GL_NEAREST, GL_NEAREST, 0}));
    r.prepareDisplay(0.75);
    EXPECT_EQ(params(), (std::array<GLint, 3>{GL_LINEAR, GL_LINEAR, 0}));
    r.prepareDisplay(0.25);
    EXPECT_EQ(params(), (std::array<GLint, 3>{GL_LINEAR_MIPMAP_LINEAR, GL_LINEAR, 1000}));

    const int w = ex->images.canvas.width, h = ex->images.canvas.height;
    std::vector<float> level0(static_cast<std::size_t>(w) * h * 4),
        level1(static_cast<std::size_t>(w / 2) * (h / 2) * 4);
    glBindTexture(GL_TEXTURE_2D, r.canvasTexture());
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_FLOAT, level0.data());
    glGetTexImage(GL_TEXTURE_2D, 1, GL_RGBA, GL_FLOAT, level1.data());
    glBindTexture(GL_TEXTURE_2D, 0);
    double worst = 0.0;
    for (int y = 0; y < h / 2; ++y) {
        for (int x = 0; x < w / 2; ++x) {
            for (int c = 0; c < 4; ++c) {
                const auto at = [&](int xx, int yy) { return level0[(static_cast<std::size_t>(yy) * w + xx) * 4 + c]; };
                const double box =
                    0.25 * (at(2 * x, 2 * y) + at(2 * x + 1, 2 * y) + at(2 * x, 2 * y + 1) + at(2 * x + 1, 2 * y + 1));
                worst = std::max(worst, std::abs(level1[(static_cast<std::size_t>(y) * (w / 2) + x) * 4 + c] - box));
            }
        }
    }
    EXPECT_LT(worst, 1.5 / 255.0);
    const Image after = r.readback();
    EXPECT_EQ(before.rgba, after.rgba);
    r.prepareDisplay(1.0);
    r.setOptions(saved);
}
