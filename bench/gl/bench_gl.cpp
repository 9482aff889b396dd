// Frames per second of the GL renderer on the headless context (llvmpipe on a machine without a GPU), for 720p and
// 1080p canvases at grid spacing 4 and 8 px, with the field (CPU), upload, draw and readback reported apart, and
// the CPU twin at the same sizes for comparison.
// Run: ./build/bench/gl/simplicia_bench_gl   (figures and machine in bench/README.md)
#include "core/frame.h"
#include "core/project_io.h"
#include "render/gl_renderer.h"

#include "../bench_main.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <random>
#include <string>

using namespace simplicia;

namespace {

Image gradientImage(int w, int h)
{
    Image img(w, h);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            img.set(x, y,
                    glm::vec4(static_cast<float>(x) / static_cast<float>(w),
                              static_cast<float>(y) / static_cast<float>(h), ((x / 16 + y / 16) % 2) ? 1.0f : 0.2f,
                              1.0f));
        }
    }
    return img;
}

Feature feature(const std::string& id, SimplexKind kind, std::vector<Vec2> src, std::vector<Vec2> dst = {})
{
    Feature f;
    f.id = id;
    f.kind = kind;
    f.source = {{"a", std::move(src)}};
    if (!dst.empty()) {
        GeometryKey k;
        k.points = std::move(dst);
        f.target = {k};
    }
    return f;
}

// A caricature-like still: one canvas-sized image, a face's worth of features (proportional to the canvas, like
// examples/hopper_caricature) and four anchors; the rest grid covers the image at `spacing` px plus the margin.
struct Workload {
    Project project;
    ProjectImages images;
};

// A w x h canvas with one image "a" (its pixels are the caller's) and no features yet.
Workload emptyWorkload(int w, int h, double spacing)
{
    Workload wl;
    wl.project.canvas = Canvas{w, h, {0, 0, 0, 1}};
    ProjectImage img;
    img.id = "a";
    img.path = "synthetic";
    wl.project.images = {img};
    wl.project.defaults.gridSpacing = spacing;
    return wl;
}

Workload workload(int w, int h, double spacing)
{
    Workload wl = emptyWorkload(w, h, spacing);
    WeightKernel k;
    k.kind = KernelKind::Exp;
    k.mu = 0.09 * h;
    wl.project.defaults.weight = k;
    auto at = [&](double x, double y) { return Vec2(x * w, y * h); };
    wl.project.features = {
        feature("nose", SimplexKind::Line, {at(0.50, 0.35), at(0.50, 0.44)}, {at(0.50, 0.34), at(0.52, 0.49)}),
        feature("mouth", SimplexKind::Line, {at(0.44, 0.48), at(0.58, 0.48)}, {at(0.41, 0.50), at(0.61, 0.49)}),
        feature("brow-l", SimplexKind::Line, {at(0.36, 0.30), at(0.47, 0.29)}, {at(0.34, 0.27), at(0.48, 0.28)}),
        feature("brow-r", SimplexKind::Line, {at(0.54, 0.29), at(0.66, 0.30)}, {at(0.53, 0.28), at(0.68, 0.27)}),
        feature("chin", SimplexKind::Triangle, {at(0.44, 0.52), at(0.58, 0.52), at(0.51, 0.58)},
                {at(0.43, 0.54), at(0.59, 0.54), at(0.54, 0.64)}),
        feature("eye-l", SimplexKind::Point, {at(0.42, 0.34)}, {at(0.41, 0.33)}),
        feature("eye-r", SimplexKind::Point, {at(0.59, 0.34)}, {at(0.60, 0.33)}),
        feature("anchor-l", SimplexKind::Point, {at(0.05, 0.5)}),
        feature("anchor-r", SimplexKind::Point, {at(0.95, 0.5)}),
        feature("anchor-t", SimplexKind::Point, {at(0.5, 0.0)}),
        feature("anchor-b", SimplexKind::Line, {at(0.1, 0.95), at(0.9, 0.95)}),
    };
    wl.images.images = {gradientImage(w, h)};
    wl.images.canvas = *wl.project.canvas;
    return wl;
}

GlRenderer* renderer(benchmark::State& state)
{
    static auto created = GlRenderer::createHeadless();
    if (!created) {
        state.SkipWithError(("no GL context: " + created.error().message).c_str());
        return nullptr;
    }
    return created->get();
}

// range(0): canvas height (720 or 1080; width 16:9), range(1): grid spacing, range(2): 1 = defaults (mipmaps, 4x
// MSAA), 0 = both off, range(3): 1 = read back (export), 0 = draw only (the editor).
void BM_GlFrame(benchmark::State& state)
{
    GlRenderer* r = renderer(state);
    if (r == nullptr) {
        return;
    }
    const int h = static_cast<int>(state.range(0));
    const int w = h * 16 / 9;
    const double spacing = static_cast<double>(state.range(1));
    const bool defaults = state.range(2) != 0;
    const bool readback = state.range(3) != 0;
    GlOptions options;
    if (!defaults) {
        options.mipmaps = false;
        options.msaaSamples = 0;
    }
    r->setOptions(options);
    const Workload wl = workload(w, h, spacing);
    FrameStats stats;
    (void)r->render(wl.project, wl.images, 0.0, &stats); // first frame: texture upload and FBO setup, not timed
    GlTimings sum;
    for (auto _ : state) {
        if (readback) {
            auto img = r->render(wl.project, wl.images, 0.0, &stats);
            benchmark::DoNotOptimize(img);
        } else {
            (void)r->draw(wl.project, wl.images, 0.0, &stats);
        }
        const GlTimings& t = r->lastTimings();
        sum.grid += t.grid;
        sum.upload += t.upload;
        sum.draw += t.draw;
        sum.readback += readback ? t.readback : 0.0;
    }
    const auto n = static_cast<double>(state.iterations());
    state.counters["fps"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
    state.counters["field_ms"] = sum.grid / n;
    state.counters["upload_ms"] = sum.upload / n;
    state.counters["draw_ms"] = sum.draw / n;
    state.counters["readback_ms"] = sum.readback / n;
    state.counters["triangles"] = static_cast<double>(stats.triangles);
    state.SetLabel(std::to_string(w) + "x" + std::to_string(h) + " spacing " + std::to_string(state.range(1)) +
                   (defaults ? " mip+msaa4" : " plain") + (readback ? " +readback" : " draw-only"));
}
BENCHMARK(BM_GlFrame)
    ->ArgsProduct({{720, 1080}, {4, 8}, {1, 0}, {1}})
    ->Args({1080, 4, 1, 0})
    ->Args({1080, 8, 1, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

// The CPU twin on the same workloads.
void BM_CpuFrame(benchmark::State& state)
{
    const int h = static_cast<int>(state.range(0));
    const int w = h * 16 / 9;
    const Workload wl = workload(w, h, static_cast<double>(state.range(1)));
    FrameStats stats;
    for (auto _ : state) {
        Image img = renderFrameCpu(wl.project, wl.images, 0.0, &stats);
        benchmark::DoNotOptimize(img.rgba.data());
    }
    state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["triangles"] = static_cast<double>(stats.triangles);
    state.SetLabel(std::to_string(w) + "x" + std::to_string(h) + " spacing " + std::to_string(state.range(1)));
}
BENCHMARK(BM_CpuFrame)->ArgsProduct({{720, 1080}, {4, 8}})->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

// Field on the CPU (WarpCache) vs in the vertex shader (grid_field.vert), one frame, defaults (mip + 4x MSAA),
// draw only. range(0): 0 = Cpu, 1 = Shader. range(1), the workload:
//   0: 1024^2 image and canvas, 50 mixed features (points, lines, triangles; exp, mu = 64 px), the frame repeated
//      (Cpu: one cached weighted sum per vertex per frame);
//   1: the same, but every frame moves the sources by 1/1000 px, so the lattice and the CPU field cache are
//      rebuilt each frame: the cost of a one-off still or of dragging a source;
//   2: examples/hopper_animated.simplicia.json played through its frames.
Workload fiftyFeatures(double shift)
{
    constexpr int size = 1024;
    Workload wl = emptyWorkload(size, size, 4.0);
    wl.project.defaults.weight = WeightKernel{KernelKind::Exp, size / 16.0};
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(0.1 * size, 0.9 * size);
    std::uniform_real_distribution<double> j(-1, 1);
    const double s = size / 40.0;
    while (wl.project.features.size() < 50) {
        const auto kind = static_cast<SimplexKind>(1 + wl.project.features.size() % 3);
        const Vec2 c(u(rng), u(rng));
        std::vector<Vec2> src, dst;
        for (int v = 0; v < vertexCount(kind); ++v) {
            src.push_back(c + s * Vec2(j(rng), j(rng)) + Vec2(shift, 0.0));
            dst.push_back(src.back() + 0.3 * s * Vec2(j(rng), j(rng)));
        }
        Simplex probe;
        probe.kind = kind;
        std::copy(src.begin(), src.end(), probe.v.begin());
        if (validateSource(probe).empty()) {
            wl.project.features.push_back(feature("f" + std::to_string(wl.project.features.size()), kind, src, dst));
        }
    }
    wl.images.images = {gradientImage(size, size)};
    wl.images.canvas = *wl.project.canvas;
    return wl;
}

void BM_GlFieldEval(benchmark::State& state)
{
    GlRenderer* r = renderer(state);
    if (r == nullptr) {
        return;
    }
    const bool shader = state.range(0) != 0;
    const int workloadKind = static_cast<int>(state.range(1));
    GlOptions options;
    options.fieldEval = shader ? FieldEval::Shader : FieldEval::Cpu;
    r->setOptions(options);
    std::vector<Workload> workloads;
    if (workloadKind == 2) {
        auto loaded = loadProject(std::string(SIMPLICIA_SOURCE_DIR) + "/examples/hopper_animated.simplicia.json");
        auto images = loaded ? loadProjectImages(loaded->project) : Expected<ProjectImages>(fail("no project"));
        if (!loaded || !images) {
            state.SkipWithError("examples/hopper_animated.simplicia.json does not load");
            return;
        }
        // The shader evaluates the forward field (the flow's squaring runs on the CPU): compare in forward mapping,
        // as the figures in bench/README.md were taken.
        loaded->project.defaults.mapping = Mapping::Forward;
        workloads.push_back(Workload{loaded->project, *images});
    } else {
        workloads.push_back(fiftyFeatures(0.0));
        if (workloadKind == 1) {
            workloads.push_back(fiftyFeatures(1e-3));
        }
    }
    const std::int64_t frames = workloadKind == 2 ? workloads[0].project.frameCount() : 1;
    (void)r->draw(workloads[0].project, workloads[0].images, 0.0); // textures, targets, shader JIT: not timed
    GlTimings sum;
    std::int64_t k = 0;
    FrameStats stats;
    for (auto _ : state) {
        const Workload& wl = workloads[static_cast<std::size_t>(k) % workloads.size()];
        const double t = workloadKind == 2 ? wl.project.frameTime(k % frames) : 0.0;
        (void)r->draw(wl.project, wl.images, t, &stats);
        const GlTimings& g = r->lastTimings();
        sum.grid += g.grid;
        sum.upload += g.upload;
        sum.draw += g.draw;
        ++k;
    }
    const auto n = static_cast<double>(state.iterations());
    state.counters["fps"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
    state.counters["field_ms"] = sum.grid / n;
    state.counters["upload_ms"] = sum.upload / n;
    state.counters["draw_ms"] = sum.draw / n;
    state.counters["triangles"] = static_cast<double>(stats.triangles);
    static const char* const names[] = {"1024^2/50 features, repeated", "1024^2/50 features, sources change",
                                        "hopper_animated, played"};
    state.SetLabel(std::string(shader ? "Shader: " : "Cpu: ") + names[workloadKind]);
}
BENCHMARK(BM_GlFieldEval)->ArgsProduct({{0, 1}, {0, 1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

} // namespace

SIMPLICIA_BENCHMARK_MAIN()
