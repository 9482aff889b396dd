// Benchmarks of the core: the field (vertices per second) and still renders of a 1024x1024 image with 10 lines.
// Run: ./build/bench/simplicia_bench_core   (figures and machine in bench/README.md)
#include "core/forward_grid.h"
#include "core/frame.h"
#include "core/raster.h"
#include "core/still.h"
#include "core/texture.h"
#include "core/translation_field.h"

#include "bench_main.h"

#include <benchmark/benchmark.h>

#include <random>

using namespace simplicia;

namespace {

std::vector<SimplexPair> randomPairs(SimplexKind kind, int count, double size, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.1 * size, 0.9 * size);
    std::uniform_real_distribution<double> jitter(-8, 8);
    std::vector<SimplexPair> pairs;
    while (static_cast<int>(pairs.size()) < count) {
        SimplexPair p;
        p.source.kind = p.target.kind = kind;
        const Vec2 c(u(rng), u(rng));
        for (int v = 0; v < vertexCount(kind); ++v) {
            p.source.v[v] = c + Vec2(jitter(rng) * 4, jitter(rng) * 4);
            p.target.v[v] = p.source.v[v] + Vec2(jitter(rng), jitter(rng));
        }
        p.weight = defaultKernel(KernelKind::BeierNeely);
        if (validateSource(p.source).empty()) {
            pairs.push_back(p);
        }
    }
    return pairs;
}

// Ramps and a checker, in 8-bit steps as a decoded PNG or JPEG holds them.
Image gradientImage(int w, int h)
{
    Image img(w, h);
    const auto q = [](double v) { return static_cast<float>(std::lround(v * 255.0)) / 255.0f; };
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            img.set(x, y,
                    glm::vec4(q(static_cast<double>(x) / w), q(static_cast<double>(y) / h),
                              ((x / 16 + y / 16) % 2) ? 1.0f : q(0.2), 1.0f));
        }
    }
    return img;
}

void BM_Field(benchmark::State& state)
{
    const auto kind = static_cast<SimplexKind>(state.range(0));
    const int features = static_cast<int>(state.range(1));
    const TranslationField field(randomPairs(kind, features, 1024, 1));
    std::vector<Vec2> pts;
    for (int y = 0; y <= 256; ++y) {
        for (int x = 0; x <= 256; ++x) {
            pts.emplace_back(x * 4.0, y * 4.0);
        }
    }
    std::vector<Vec2> out(pts.size());
    for (auto _ : state) {
        field.evaluate(pts, out);
        benchmark::DoNotOptimize(out.data());
    }
    state.counters["vertices/s"] =
        benchmark::Counter(static_cast<double>(pts.size()) * static_cast<double>(state.iterations()),
                           benchmark::Counter::kIsRate);
    state.SetLabel(std::string(simplexKindName(kind)) + " x" + std::to_string(features));
}
BENCHMARK(BM_Field)->ArgsProduct({{1, 2, 3}, {1, 10, 100}})->Unit(benchmark::kMillisecond)->UseRealTime();

Project stillProject(Mapping mapping)
{
    Project p;
    p.canvas = Canvas{1024, 1024, {0, 0, 0, 1}};
    ProjectImage img;
    img.id = "a";
    img.path = "unused";
    p.images = {img};
    p.defaults.mapping = mapping;
    p.defaults.weight = defaultKernel(KernelKind::BeierNeely);
    for (const SimplexPair& pr : randomPairs(SimplexKind::Line, 10, 1024, 2)) {
        Feature f;
        // Appended rather than "l" + to_string(...): GCC 12 warns (-Wrestrict) on that concatenation, falsely.
        f.id = std::string("l").append(std::to_string(p.features.size()));
        f.kind = SimplexKind::Line;
        f.source = {{"a", {pr.source.v[0], pr.source.v[1]}}};
        GeometryKey k;
        k.points = {pr.target.v[0], pr.target.v[1]};
        f.target = {k};
        p.features.push_back(f);
    }
    return p;
}

void BM_Still1024Lines10(benchmark::State& state)
{
    reserveHugePageHeap(); // as `simplicia render` does before a still (first call only)
    const Mapping mapping = state.range(0) == 0 ? Mapping::Forward : Mapping::Inverse;
    const Project p = stillProject(mapping);
    const ProjectImages images{{gradientImage(1024, 1024)}, *p.canvas, {}};
    for (auto _ : state) {
        Image out = renderFrameCpu(p, images, 0.0);
        benchmark::DoNotOptimize(out.rgba.data());
    }
    state.SetLabel(mapping == Mapping::Forward ? "forward grid 4 px (field + CPU raster)" : "inverse per-pixel (FBIM)");
}
BENCHMARK(BM_Still1024Lines10)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The forward still's parts: the moved grid alone (lattice + field, adaptive as by default or uniform), and the
// CPU rasteriser alone on that grid (into a canvas allocated once).
void BM_Still1024Parts(benchmark::State& state)
{
    const Project p = stillProject(Mapping::Forward);
    const ProjectImages images{{gradientImage(1024, 1024)}, *p.canvas, {}};
    const std::vector<ImageLayer> layers = frameLayers(p, 0.0);
    if (state.range(0) == 12) {
        for (auto _ : state) {
            const StillGrid g = buildStillGrid(p, images, layers[0]);
            benchmark::DoNotOptimize(g.grid.moved.data());
        }
        state.SetLabel("one-off still's grid (merged uniform lattice, field evaluated directly)");
        return;
    }
    if (state.range(0) == 13) {
        const StillGrid g = buildStillGrid(p, images, layers[0]);
        const MipTexture mips(images.images[0]);
        Image canvas = Image::uninitialized(1024, 1024);
        for (auto _ : state) {
            rasterizeGridFiltered(g.grid, mips, RasterOptions{}, canvas);
            benchmark::DoNotOptimize(canvas.rgba.data());
        }
        state.counters["triangles"] = static_cast<double>(g.grid.triangleCount());
        state.SetLabel("raster of the one-off still's grid (footprint filter, 4 samples)");
        return;
    }
    if (state.range(0) == 14) {
        for (auto _ : state) {
            const MipTexture mips(images.images[0]);
            benchmark::DoNotOptimize(&mips);
        }
        state.SetLabel("mip chain, level 0 (8-bit)");
        return;
    }
    const GridKind kind = state.range(0) == 1 ? GridKind::Uniform : GridKind::Adaptive;
    if (state.range(0) < 2) {
        for (auto _ : state) {
            WarpCache cache(kind);
            const ForwardGrid& grid = cache.grid(p, images, layers[0]);
            benchmark::DoNotOptimize(grid.moved.data());
        }
        state.SetLabel(kind == GridKind::Uniform ? "grid only, uniform 4 px" : "grid only, adaptive (default)");
        return;
    }
    const bool uniform = state.range(0) % 2 == 1;
    WarpCache cache(uniform ? GridKind::Uniform : GridKind::Adaptive);
    const ForwardGrid& grid = cache.grid(p, images, layers[0]);
    Image canvas(1024, 1024);
    const MipTexture mips(images.images[0]);
    const RasterOptions options = state.range(0) >= 10  ? RasterOptions{TextureFilter::Bilinear, 4}
                                  : state.range(0) >= 8 ? RasterOptions{TextureFilter::Footprint, 1}
                                  : state.range(0) >= 6 ? RasterOptions{TextureFilter::Bilinear, 1}
                                                        : RasterOptions{};
    for (auto _ : state) {
        if (state.range(0) < 4) {
            rasterizeGrid(grid, images.images[0], canvas);
        } else {
            rasterizeGridFiltered(grid, mips, options, canvas);
        }
        benchmark::DoNotOptimize(canvas.rgba.data());
    }
    state.counters["triangles"] = static_cast<double>(grid.triangleCount());
    double area = 0.0; // of the moved triangles, in canvas pixels (over the canvas and the margin)
    for (std::size_t t = 0; t < grid.triangleCount(); ++t) {
        area += std::abs(signedArea2(grid.moved[grid.indices[3 * t]], grid.moved[grid.indices[3 * t + 1]],
                                     grid.moved[grid.indices[3 * t + 2]])) /
                2.0;
    }
    state.counters["area Mpx"] = area * 1e-6;
    const char* what[] = {"",
                          "",
                          "rasterizeGrid (float texels, one tap), adaptive grid",
                          "rasterizeGrid, uniform 4 px grid",
                          "filtered (footprint + 4 samples, 8-bit texels), adaptive",
                          "filtered, uniform 4 px",
                          "filtered with one tap and 1 sample, adaptive",
                          "filtered with one tap and 1 sample, uniform",
                          "footprint, 1 sample, adaptive",
                          "footprint, 1 sample, uniform",
                          "one tap, 4 samples, adaptive",
                          "one tap, 4 samples, uniform"};
    state.SetLabel(what[state.range(0)]);
}
BENCHMARK(BM_Still1024Parts)->DenseRange(0, 14)->Unit(benchmark::kMillisecond)->UseRealTime();

} // namespace

SIMPLICIA_BENCHMARK_MAIN()
