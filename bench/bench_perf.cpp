// Performance cases of the field cache against their baselines, measured in one run.
// Run: ./build/bench/simplicia_bench_perf   (figures in bench/README.md)
#include "core/field_cache.h"
#include "core/image_io.h"
#include "core/project_io.h"
#include "core/forward_grid.h"
#include "core/frame.h"
#include "core/raster.h"
#include "core/still.h"
#include "core/texture.h"

#include "bench_main.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <random>
#include <string_view>

using namespace simplicia;

namespace {

std::vector<SimplexPair> mixedPairs(int count, double size, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.1 * size, 0.9 * size);
    std::uniform_real_distribution<double> j(-1, 1);
    const double s = size / 40.0;
    std::vector<SimplexPair> pairs;
    while (static_cast<int>(pairs.size()) < count) {
        SimplexPair p;
        const auto kind = static_cast<SimplexKind>(1 + pairs.size() % 3);
        p.source.kind = p.target.kind = kind;
        const Vec2 c(u(rng), u(rng));
        for (int v = 0; v < vertexCount(kind); ++v) {
            p.source.v[v] = c + s * Vec2(j(rng), j(rng));
            p.target.v[v] = p.source.v[v] + 0.3 * s * Vec2(j(rng), j(rng));
        }
        p.weight = WeightKernel{KernelKind::Exp, size / 16.0};
        if (validateSource(p.source).empty()) {
            pairs.push_back(p);
        }
    }
    return pairs;
}

std::vector<Vec2> gridVertices(int size)
{
    const ForwardGrid g = makeGridLattice(size, size, size, size, Placement{}, GridOptions{4.0, Border::Clamp}, 0);
    return g.rest;
}

void setVertices(benchmark::State& state, std::size_t n)
{
    state.counters["vertices"] = static_cast<double>(n);
}

// First warp: direct per-vertex evaluation on one thread (baseline) vs building the cache (both cores) and
// evaluating it once.
void BM_FirstWarpDirectSingleThread(benchmark::State& state)
{
    const int size = static_cast<int>(state.range(0));
    const auto pairs = mixedPairs(static_cast<int>(state.range(1)), size, 1);
    const auto pts = gridVertices(size);
    const TranslationField field(pairs);
    std::vector<Vec2> out(pts.size());
    for (auto _ : state) {
        for (std::size_t i = 0; i < pts.size(); ++i) {
            out[i] = field(pts[i]);
        }
        benchmark::DoNotOptimize(out.data());
    }
    setVertices(state, pts.size());
}
BENCHMARK(BM_FirstWarpDirectSingleThread)->Args({2048, 100})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FirstWarpCached(benchmark::State& state)
{
    const int size = static_cast<int>(state.range(0));
    const auto pairs = mixedPairs(static_cast<int>(state.range(1)), size, 1);
    const auto pts = gridVertices(size);
    std::vector<Vec2> out(pts.size());
    std::size_t bytes = 0;
    for (auto _ : state) {
        const FieldCache cache(pts, pairs);
        cache.evaluate(pairs, out);
        bytes = cache.bytes();
        benchmark::DoNotOptimize(out.data());
    }
    setVertices(state, pts.size());
    state.counters["cache MB"] = static_cast<double>(bytes) / 1e6;
}
BENCHMARK(BM_FirstWarpCached)
    ->ArgsProduct({{512, 1024, 2048, 4096}, {100}})
    ->Args({2048, 1})
    ->Args({2048, 10})
    ->Args({2048, 500})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Animation frame: new targets, same sources. Direct evaluation (both cores) vs the cache.
void BM_FrameDirect(benchmark::State& state)
{
    const int size = static_cast<int>(state.range(0));
    const auto pairs = mixedPairs(static_cast<int>(state.range(1)), size, 1);
    const auto pts = gridVertices(size);
    std::vector<Vec2> out(pts.size());
    for (auto _ : state) {
        const TranslationField field(pairs);
        field.evaluate(pts, out);
        benchmark::DoNotOptimize(out.data());
    }
    setVertices(state, pts.size());
}
BENCHMARK(BM_FrameDirect)->Args({2048, 100})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FrameCached(benchmark::State& state)
{
    const int size = static_cast<int>(state.range(0));
    auto pairs = mixedPairs(static_cast<int>(state.range(1)), size, 1);
    const auto pts = gridVertices(size);
    const FieldCache cache(pts, pairs);
    std::vector<Vec2> out(pts.size());
    double shift = 0.0;
    for (auto _ : state) {
        shift += 0.5;
        pairs[0].target.v[0].x = pairs[0].source.v[0].x + shift;
        cache.evaluate(pairs, out);
        benchmark::DoNotOptimize(out.data());
    }
    setVertices(state, pts.size());
}
BENCHMARK(BM_FrameCached)
    ->ArgsProduct({{512, 1024, 2048, 4096}, {100}})
    ->Args({2048, 1})
    ->Args({2048, 10})
    ->Args({2048, 500})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Drag of one target: full re-evaluation from the cache vs the one-column update.
void BM_DragFullReevaluation(benchmark::State& state)
{
    auto pairs = mixedPairs(50, 1024, 2);
    const auto pts = gridVertices(1024);
    const FieldCache cache(pts, pairs);
    std::vector<Vec2> out(pts.size());
    for (auto _ : state) {
        pairs[5].target.v[0].x += 0.25;
        cache.evaluate(pairs, out);
        benchmark::DoNotOptimize(out.data());
    }
    setVertices(state, pts.size());
}
BENCHMARK(BM_DragFullReevaluation)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_DragOneTarget(benchmark::State& state)
{
    auto pairs = mixedPairs(50, 1024, 2);
    const auto pts = gridVertices(1024);
    const FieldCache cache(pts, pairs);
    std::vector<Vec2> out(pts.size());
    cache.evaluate(pairs, out);
    for (auto _ : state) {
        const SimplexPair before = pairs[5];
        pairs[5].target.v[0].x += 0.25;
        cache.updatePair(5, before, pairs[5], out);
        benchmark::DoNotOptimize(out.data());
    }
    setVertices(state, pts.size());
}
BENCHMARK(BM_DragOneTarget)->Unit(benchmark::kMillisecond)->UseRealTime();

// Drag of one source (the editor holds the lattice while a source handle moves): a fresh cache build for the
// new sources vs FieldCache::updateSources, which recomputes the dragged feature's column only (and any rows it
// dominated).
void BM_SourceDragFullBuild(benchmark::State& state)
{
    auto pairs = mixedPairs(50, 1024, 2);
    const auto pts = gridVertices(1024);
    std::vector<Vec2> out(pts.size());
    for (auto _ : state) {
        pairs[5].source.v[0].x += 0.25;
        const FieldCache cache(pts, pairs);
        cache.evaluate(pairs, out);
        benchmark::DoNotOptimize(out.data());
    }
    setVertices(state, pts.size());
}
BENCHMARK(BM_SourceDragFullBuild)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SourceDragUpdate(benchmark::State& state)
{
    auto pairs = mixedPairs(50, 1024, 2);
    const auto pts = gridVertices(1024);
    FieldCache cache(pts, pairs);
    std::vector<Vec2> out(pts.size());
    std::size_t rows = 0;
    for (auto _ : state) {
        pairs[5].source.v[0].x += 0.25;
        rows += cache.updateSources(pairs).rows;
        cache.evaluate(pairs, out); // the frame's positions, as the editor draws them
        benchmark::DoNotOptimize(out.data());
    }
    setVertices(state, pts.size());
    state.counters["rows_rebuilt"] = benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_SourceDragUpdate)->Unit(benchmark::kMillisecond)->UseRealTime();

// End to end in-process (image I/O excluded): a 2048^2 still with 100 features, forward vs inverse, and a
// 60-frame sequence with the WarpCache vs 60 fresh stills.
Project bigProject(Mapping mapping)
{
    Project p;
    p.canvas = Canvas{2048, 2048, {0, 0, 0, 1}};
    ProjectImage img;
    img.id = "a";
    img.path = "unused";
    p.images = {img};
    p.defaults.mapping = mapping;
    p.defaults.weight = WeightKernel{KernelKind::Exp, 128.0};
    p.duration = 2.0;
    for (const SimplexPair& pr : mixedPairs(100, 2048, 3)) {
        Feature f;
        f.id = "f" + std::to_string(p.features.size());
        f.kind = pr.source.kind;
        std::vector<Vec2> src, dst;
        for (int v = 0; v < vertexCount(f.kind); ++v) {
            src.push_back(pr.source.v[v]);
            dst.push_back(pr.target.v[v]);
        }
        f.source = {{"a", src}};
        GeometryKey k0;
        k0.t = 0;
        k0.from = "a";
        GeometryKey k1;
        k1.t = 2;
        k1.points = dst;
        f.target = {k0, k1};
        p.features.push_back(f);
    }
    return p;
}

// Noise in 8-bit steps, as a decoded PNG or JPEG holds it (the CPU renderer then keeps 8-bit texels).
Image noiseImage(int size)
{
    Image img(size, size);
    std::mt19937 rng(4);
    std::uniform_int_distribution<int> u(0, 255);
    for (float& v : img.rgba) {
        v = static_cast<float>(u(rng)) / 255.0f;
    }
    return img;
}

// Arg: 0 forward, 1 inverse, 2 flow.
Mapping benchMapping(std::int64_t arg)
{
    return arg == 0 ? Mapping::Forward : (arg == 1 ? Mapping::Inverse : Mapping::Flow);
}

void BM_Still2048(benchmark::State& state)
{
    reserveHugePageHeap(); // as `simplicia render` does before a still (first call only)
    const Project p = bigProject(benchMapping(state.range(0)));
    const ProjectImages images{{noiseImage(2048)}, *p.canvas, {}};
    FrameStats stats;
    for (auto _ : state) {
        Image out = renderFrameCpu(p, images, 1.0, &stats);
        benchmark::DoNotOptimize(out.rgba.data());
    }
    state.counters["triangles"] = static_cast<double>(stats.triangles);
    state.counters["folded"] = static_cast<double>(stats.folded);
    state.SetLabel(std::string(mappingName(p.defaults.mapping)));
}
BENCHMARK(BM_Still2048)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

// The forward still's parts: its grid (buildStillGrid: uniform lattice, direct field), the image's mip chain (level
// 0 in 8 bits; the others as the raster asks), and the rasteriser with its default filter and coverage.
void BM_Still2048Parts(benchmark::State& state)
{
    const Project p = bigProject(Mapping::Forward);
    const ProjectImages images{{noiseImage(2048)}, *p.canvas, {}};
    const std::vector<ImageLayer> layers = frameLayers(p, 1.0);
    if (state.range(0) == 0) {
        for (auto _ : state) {
            const StillGrid g = buildStillGrid(p, images, layers[0]);
            benchmark::DoNotOptimize(g.grid.moved.data());
        }
        state.SetLabel("still grid (uniform 4 px lattice, field evaluated directly)");
        return;
    }
    if (state.range(0) == 1) {
        for (auto _ : state) {
            const MipTexture mips(images.images[0]);
            benchmark::DoNotOptimize(&mips);
        }
        state.SetLabel("mip chain level 0 (8-bit texels)");
        return;
    }
    const StillGrid g = buildStillGrid(p, images, layers[0]);
    Image canvas = Image::uninitialized(2048, 2048);
    const MipTexture mips(images.images[0]);
    for (auto _ : state) {
        rasterizeGridFiltered(g.grid, mips, RasterOptions{}, canvas);
        benchmark::DoNotOptimize(canvas.rgba.data());
    }
    state.counters["triangles"] = static_cast<double>(g.grid.triangleCount());
    state.SetLabel("rasteriser (footprint filter, 4 coverage samples)");
}
BENCHMARK(BM_Still2048Parts)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Args: cached (0 fresh stills, 1 WarpCache), mapping (0 forward, 2 flow).
void BM_Sequence60(benchmark::State& state)
{
    const bool cached = state.range(0) == 1;
    const Project p = bigProject(benchMapping(state.range(1)));
    const ProjectImages images{{noiseImage(2048)}, *p.canvas, {}};
    for (auto _ : state) {
        WarpCache cache(GridKind::Adaptive, 0.25, true);
        TextureCache textures; // the image's mip chain, as the CPU renderer of `simplicia render` keeps it
        for (int k = 0; k < 60; ++k) {
            Image out = renderFrameCpu(p, images, k / 30.0, RasterOptions{}, nullptr, cached ? &cache : nullptr,
                                       cached ? &textures : nullptr);
            benchmark::DoNotOptimize(out.rgba.data());
        }
    }
    state.SetLabel(std::string(cached ? "60 frames, WarpCache, " : "60 fresh stills, ") +
                   std::string(mappingName(p.defaults.mapping)));
}
BENCHMARK(BM_Sequence60)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({1, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

// bench/still_bench.sh: BM_Still2048's still as files for `simplicia render` (the noise opaque, as a photo is):
// DIR/noise.png, DIR/forward.simplicia.json and DIR/inverse.simplicia.json. Returns the exit status.
int writeStill2048(const std::filesystem::path& dir)
{
    Image image = noiseImage(2048);
    for (std::size_t i = 3; i < image.rgba.size(); i += 4) {
        image.rgba[i] = 1.0f;
    }
    if (auto written = writeImage(dir / "noise.png", image); !written) {
        std::fprintf(stderr, "%s\n", written.error().message.c_str());
        return 2;
    }
    for (const Mapping m : {Mapping::Forward, Mapping::Inverse}) {
        Project p = bigProject(m);
        p.images[0].path = "noise.png";
        const std::string name = std::string(mappingName(m)) + ".simplicia.json";
        if (auto saved = saveProject(p, dir / name); !saved) {
            std::fprintf(stderr, "%s\n", saved.error().message.c_str());
            return 2;
        }
    }
    return 0;
}

} // namespace

int main(int argc, char** argv)
{
    if (argc == 3 && std::string_view(argv[1]) == "--write-still2048") {
        return writeStill2048(argv[2]);
    }
    return simplicia::bench::runBenchmarks(argc, argv);
}
