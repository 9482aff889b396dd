// FieldEval::Shader (shaders/grid_field.vert): the field evaluated per grid vertex on the GPU, held against the CPU.
//   positions: the shader's moved positions, captured by transform feedback, against core's float fast path
//   (evaluateFieldFast) and the double reference (TranslationField), for points, lines, triangles and mixed sets
//   under all three kernels, including the extreme parameters that need the online log-sum-exp and the caps;
//   picture: the example rendered with the field in the shader against the field on the CPU.
#include "core/field_cache.h"
#include "core/frame.h"
#include "core/project_io.h"
#include "gl_test_util.h"
#include "render/field_shader.h"
#include "test_util.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace simplicia {
namespace {

// Both evaluate the same float formulas from the same float constants; they differ by float rounding only (GLSL's
// exp/log against core's polynomial ones, a different summation order: online log-sum-exp against max-then-sum,
// and FMA contraction). Coordinates here are at most ~1300 px, where a float ulp is 1.2e-4 px: 1e-3 px is about
// 8 ulps of the output, and more than 100 times below what a pixel-level difference in the picture would need.
constexpr double kMaxErrorVsFloatPath = 1e-3; // px
// The CPU float path's own documented bound against the double reference (field_cache.h), the same float
// arithmetic: the shader must meet it too.
constexpr double kMaxErrorVsDouble = 0.01; // px

WeightKernel kernel(KernelKind kind, double mu, double a, double b, double p = 0.0, double l = 1.0)
{
    WeightKernel k;
    k.kind = kind;
    k.mu = mu;
    k.a = a;
    k.b = b;
    k.p = p;
    k.l = l;
    return k;
}

struct KernelCase {
    const char* name;
    WeightKernel kernel;
    // Against the float path. A log-weight error e (float log of a + d ~ 1e3: e ~ 1e-6) changes a weight by the
    // factor exp(b e), so the position by about b e D, D the spread of the pairs' mapped positions (~100 px):
    // 2e-4 px at b = 2, 5e-3 px at b = 50. Hence 1e-3 px, and for b = 50 the float path's own 0.01 px.
    double tolerance = kMaxErrorVsFloatPath;
};

std::vector<KernelCase> kernelCases()
{
    return {
        {"exp mu=40", kernel(KernelKind::Exp, 40.0, 0.5, 2.0)},
        {"exp mu=1e-3", kernel(KernelKind::Exp, 1e-3, 0.5, 2.0)},
        {"exp mu=1e-300 (capped)", kernel(KernelKind::Exp, 1e-300, 0.5, 2.0)},
        {"hermite mu=120 a=0.05", kernel(KernelKind::Hermite, 120.0, 0.05, 2.0)},
        {"hermite mu=1e-3 a=1e-6", kernel(KernelKind::Hermite, 1e-3, 1e-6, 2.0)},
        {"beier-neely a=4 b=2", kernel(KernelKind::BeierNeely, 0.0, 4.0, 2.0)},
        {"beier-neely a=1e-3 b=50 p=1 l=3", kernel(KernelKind::BeierNeely, 0.0, 1e-3, 50.0, 1.0, 3.0),
         kMaxErrorVsDouble},
    };
}

Simplex randomSimplex(SimplexKind kind, std::mt19937& rng)
{
    std::uniform_real_distribution<double> pos(40.0, 480.0);
    std::uniform_real_distribution<double> edge(-60.0, 60.0);
    Simplex s;
    s.kind = kind;
    s.v[0] = Vec2(pos(rng), pos(rng));
    for (;;) {
        s.v[1] = s.v[0] + Vec2(edge(rng), edge(rng));
        s.v[2] = s.v[0] + Vec2(edge(rng), edge(rng));
        const bool fat = kind != SimplexKind::Triangle || std::abs(signedArea2(s.v[0], s.v[1], s.v[2])) > 50.0;
        if (validateSource(s).empty() && fat) {
            return s;
        }
    }
}

// Targets: the source moved, turned and scaled a little, as an exaggeration does.
Simplex moved(const Simplex& s, std::mt19937& rng)
{
    std::uniform_real_distribution<double> shift(-25.0, 25.0);
    std::uniform_real_distribution<double> angle(-0.3, 0.3);
    std::uniform_real_distribution<double> scale(0.8, 1.3);
    const Vec2 d(shift(rng), shift(rng));
    const double a = angle(rng), k = scale(rng);
    Simplex t = s;
    for (int v = 0; v < vertexCount(s.kind); ++v) {
        const Vec2 r = s.v[v] - s.v[0];
        t.v[v] = s.v[0] + d + k * Vec2(std::cos(a) * r.x - std::sin(a) * r.y, std::sin(a) * r.x + std::cos(a) * r.y);
    }
    return t;
}

std::vector<SimplexPair> pairSet(const std::string& kinds, const WeightKernel& k, unsigned seed)
{
    std::mt19937 rng(seed);
    std::vector<SimplexPair> pairs;
    for (char c : kinds) {
        const SimplexKind kind = c == 'p' ? SimplexKind::Point : c == 'l' ? SimplexKind::Line : SimplexKind::Triangle;
        SimplexPair p;
        p.source = randomSimplex(kind, rng);
        p.target = moved(p.source, rng);
        p.weight = k;
        pairs.push_back(p);
    }
    return pairs;
}

// A 24 x 24 lattice over the features and a margin around them (576 points), at rest positions a renderer would
// upload: rounded to float, so that every evaluator sees the same input.
std::vector<Vec2> latticePoints()
{
    std::vector<Vec2> points;
    for (int j = 0; j < 24; ++j) {
        for (int i = 0; i < 24; ++i) {
            const Vec2 p(-200.0 + i * 53.37, -180.0 + j * 51.91);
            points.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
        }
    }
    // Far from every feature, where the exp weights of small mu all underflow without the log-sum-exp.
    points.emplace_back(1250.0f, -190.0f);
    points.emplace_back(-230.0f, 1290.0f);
    return points;
}

double maxDistance(const std::vector<Vec2>& a, const std::vector<Vec2>& b, std::size_t* worst = nullptr)
{
    double m = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const double d = glm::length(a[i] - b[i]);
        if (!(d <= m)) { // NaN counts as worst
            m = std::isnan(d) ? INFINITY : d;
            if (worst != nullptr) {
                *worst = i;
            }
        }
    }
    return m;
}

TEST(GlFieldShader, PositionsMatchTheCpuFieldForAllKindsAndKernels)
{
    SIMPLICIA_REQUIRE_GL();
    const std::vector<Vec2> points = latticePoints();
    const char* const sets[] = {"ppppp", "lllll", "ttttt", "pltpltplt", "l"};
    double worstFloat = 0.0, worstFloatB50 = 0.0, worstDouble = 0.0, worstFastVsDouble = 0.0;
    unsigned seed = 1;
    for (const KernelCase& kc : kernelCases()) {
        for (const char* kinds : sets) {
            const std::vector<SimplexPair> pairs = pairSet(kinds, kc.kernel, seed++);
            auto gpu = gl::evaluateFieldOnGpu(points, pairs);
            ASSERT_TRUE(gpu) << gpu.error().message;
            std::vector<Vec2> fast(points.size());
            evaluateFieldFast(points, pairs, fast);
            std::vector<Vec2> exact(points.size());
            TranslationField(pairs).evaluate(points, exact);
            std::size_t iF = 0, iD = 0;
            const double eF = maxDistance(*gpu, fast, &iF);
            const double eD = maxDistance(*gpu, exact, &iD);
            (kc.tolerance > kMaxErrorVsFloatPath ? worstFloatB50 : worstFloat) =
                std::max(kc.tolerance > kMaxErrorVsFloatPath ? worstFloatB50 : worstFloat, eF);
            worstDouble = std::max(worstDouble, eD);
            worstFastVsDouble = std::max(worstFastVsDouble, maxDistance(fast, exact));
            EXPECT_LE(eF, kc.tolerance) << kc.name << ", pairs " << kinds << ": shader vs evaluateFieldFast at ("
                                        << points[iF].x << ", " << points[iF].y << "): " << (*gpu)[iF].x << ", "
                                        << (*gpu)[iF].y << " vs " << fast[iF].x << ", " << fast[iF].y << " (tolerance "
                                        << kc.tolerance << " px)";
            EXPECT_LE(eD, kMaxErrorVsDouble)
                << kc.name << ", pairs " << kinds << ": shader vs TranslationField at (" << points[iD].x << ", "
                << points[iD].y << "): " << (*gpu)[iD].x << ", " << (*gpu)[iD].y << " vs " << exact[iD].x << ", "
                << exact[iD].y << " (tolerance " << kMaxErrorVsDouble << " px)";
        }
    }
    std::printf("[ field    ] grid_field.vert over %zu points, %zu kernels x %zu pair sets: max |shader - float path| "
                "%.3g px (tolerance %g; beier-neely b=50: %.3g px, tolerance %g), max |shader - double| %.3g px "
                "(tolerance %g); the float path's own max |fast - double| %.3g px\n",
                points.size(), kernelCases().size(), std::size(sets), worstFloat, kMaxErrorVsFloatPath, worstFloatB50,
                kMaxErrorVsDouble, worstDouble, kMaxErrorVsDouble, worstFastVsDouble);
    RecordProperty("max_error_vs_float_px", std::to_string(worstFloat));
    RecordProperty("max_error_vs_double_px", std::to_string(worstDouble));
}

// Without pairs the field is the identity, and the shader must not divide 0 by 0.
TEST(GlFieldShader, NoPairsIsTheIdentity)
{
    SIMPLICIA_REQUIRE_GL();
    const std::vector<Vec2> points = latticePoints();
    auto gpu = gl::evaluateFieldOnGpu(points, {});
    ASSERT_TRUE(gpu) << gpu.error().message;
    EXPECT_EQ(maxDistance(*gpu, points), 0.0);
}

// The comparison is able to fail: a target moved by 0.1 px is seen (0.1 px >> the 1e-3 px tolerance).
TEST(GlFieldShader, ComparisonSeesATenthOfAPixel)
{
    SIMPLICIA_REQUIRE_GL();
    const std::vector<Vec2> points = latticePoints();
    std::vector<SimplexPair> pairs = pairSet("pltplt", kernelCases()[0].kernel, 99);
    std::vector<Vec2> fast(points.size());
    evaluateFieldFast(points, pairs, fast);
    for (SimplexPair& p : pairs) {
        p.target.v[0].x += 0.1;
        p.target.v[1].x += 0.1;
        p.target.v[2].x += 0.1;
    }
    auto gpu = gl::evaluateFieldOnGpu(points, pairs);
    ASSERT_TRUE(gpu) << gpu.error().message;
    EXPECT_GT(maxDistance(*gpu, fast), kMaxErrorVsFloatPath);
}

// The picture: the example (512x600, a caricature of lines, points and triangles) drawn with the field in the
// vertex shader against the field on the CPU, on the same lattice. The positions differ by float rounding
// (< 1e-3 px above), which moves an edge's coverage of a pixel centre only where it passes within that distance,
// so nearly all pixels are identical: 45 dB (RGBA8: a few pixels one or two steps of 1/255 apart) is the bar.
constexpr double kMinPsnrShaderVsCpu = 45.0;

TEST(GlFieldShader, ExampleInShaderModeMatchesCpuMode)
{
    SIMPLICIA_REQUIRE_GL();
    auto example = test::caricatureExample();
    ASSERT_TRUE(example) << example.error().message;
    GlRenderer& r = *test::sharedGl().renderer;
    const GlOptions saved = r.options();
    for (const bool exact : {true, false}) {
        GlOptions o;
        if (exact) {
            o.mipmaps = false;
            o.msaaSamples = 0;
        }
        o.fieldEval = FieldEval::Cpu;
        r.setOptions(o);
        FrameStats cpuStats, shaderStats;
        auto cpu = r.render(example->project, example->images, 0.0, &cpuStats);
        ASSERT_TRUE(cpu) << cpu.error().message;
        EXPECT_EQ(r.fieldEvalUsed(), FieldEval::Cpu);
        o.fieldEval = FieldEval::Shader;
        r.setOptions(o);
        auto shader = r.render(example->project, example->images, 0.0, &shaderStats);
        ASSERT_TRUE(shader) << shader.error().message;
        EXPECT_EQ(r.fieldEvalUsed(), FieldEval::Shader);
        EXPECT_EQ(shaderStats.triangles, cpuStats.triangles) << "the same lattice in both modes";
        EXPECT_EQ(shaderStats.folded, 0) << "Shader mode does not count folds (documented)";
        const double p = test::psnr(*shader, *cpu);
        const test::Comparison c = test::compareImages(*shader, *cpu);
        std::printf("[ psnr     ] example, field in shader vs on CPU (%s): %.2f dB, %s\n",
                    exact ? "mipmaps and MSAA off" : "defaults", p, c.summary().c_str());
        RecordProperty(exact ? "psnr_shader_vs_cpu_exact_db" : "psnr_shader_vs_cpu_defaults_db", std::to_string(p));
        EXPECT_GE(p, kMinPsnrShaderVsCpu) << (exact ? "exact" : "default") << " options";
        if (p < kMinPsnrShaderVsCpu) {
            test::writeOutput(*shader, exact ? "field_shader.exact" : "field_shader.defaults");
            test::writeOutput(*cpu, exact ? "field_cpu.exact" : "field_cpu.defaults");
        }
    }
    r.setOptions(saved);
}

// Auto tries Cpu for two frames, then Shader for two, then keeps the faster; every frame is the same picture.
TEST(GlFieldShader, AutoTriesBothAndKeepsOne)
{
    SIMPLICIA_REQUIRE_GL();
    auto example = test::caricatureExample();
    ASSERT_TRUE(example) << example.error().message;
    GlRenderer& r = *test::sharedGl().renderer;
    const GlOptions saved = r.options();
    GlOptions o;
    o.fieldEval = FieldEval::Cpu;
    r.setOptions(o);
    auto reference = r.render(example->project, example->images, 0.0);
    ASSERT_TRUE(reference) << reference.error().message;
    o.fieldEval = FieldEval::Auto;
    r.setOptions(o);
    const FieldEval expected[] = {FieldEval::Cpu, FieldEval::Cpu, FieldEval::Shader, FieldEval::Shader};
    for (FieldEval e : expected) {
        auto img = r.render(example->project, example->images, 0.0);
        ASSERT_TRUE(img) << img.error().message;
        EXPECT_EQ(r.fieldEvalUsed(), e);
        EXPECT_GE(test::psnr(*img, *reference), kMinPsnrShaderVsCpu);
    }
    auto chosen = r.render(example->project, example->images, 0.0);
    ASSERT_TRUE(chosen) << chosen.error().message;
    const FieldEval kept = r.fieldEvalUsed();
    std::printf("[ field    ] Auto kept %s on this machine\n", kept == FieldEval::Cpu ? "Cpu" : "Shader");
    for (int i = 0; i < 2; ++i) {
        auto img = r.render(example->project, example->images, 0.0);
        ASSERT_TRUE(img) << img.error().message;
        EXPECT_EQ(r.fieldEvalUsed(), kept) << "Auto keeps its choice";
    }
    r.setOptions(saved);
}

} // namespace
} // namespace simplicia
