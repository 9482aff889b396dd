// The one-off still (core/still.h): the same picture as the cached path a clip or the editor draws.
#include "core/frame.h"
#include "core/project_io.h"
#include "core/still.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <utility>
#include <string>
#include <vector>

using namespace simplicia;

TEST(Still, EqualsTheCachedPathsPicture)
{
    // Every single-image caricature example, at t = 0 and at its end (the animated one grows its caricature).
    for (const char* name : {"hopper_caricature", "hopper_exaggerated", "hopper_proportions", "hopper_animated"}) {
        auto loaded = loadProject(std::string(SIMPLICIA_SOURCE_DIR) + "/examples/" + name + ".simplicia.json");
        ASSERT_TRUE(loaded) << loaded.error().message;
        auto images = loadProjectImages(loaded->project);
        ASSERT_TRUE(images) << images.error().message;
        // In the forward mapping, which the one-off still is for (the examples are in the flow mapping).
        Project p = loaded->project;
        p.defaults.mapping = Mapping::Forward;
        for (const double t : p.duration > 0.0 ? std::vector<double>{0.0, p.duration} : std::vector<double>{0.0}) {
            FrameStats stillStats, cachedStats;
            const Image still = renderFrameCpu(p, *images, t, RasterOptions{}, &stillStats);
            WarpCache cache; // what the editor and a clip draw: the adaptive lattice and the field cache
            const Image cached = renderFrameCpu(p, *images, t, RasterOptions{}, &cachedStats, &cache);
            const double psnr = test::psnr(still, cached);
            std::printf("[ still    ] %-18s t=%g: one-off still %lld triangles, cached %lld; %.2f dB\n", name, t,
                        static_cast<long long>(stillStats.triangles), static_cast<long long>(cachedStats.triangles),
                        psnr);
            EXPECT_GE(psnr, 50.0) << name << " at t=" << t;
        }
    }
}

// The merged lattice still tiles the lattice's rectangle exactly, with one winding and no T-junction: every edge
// is shared by two triangles but those on the lattice's outline, so no pixel falls through a crack.
TEST(Still, MergedGridTilesTheLatticeWithoutCracks)
{
    auto loaded = loadProject(std::string(SIMPLICIA_SOURCE_DIR) + "/examples/hopper_caricature.simplicia.json");
    ASSERT_TRUE(loaded) << loaded.error().message;
    auto images = loadProjectImages(loaded->project);
    ASSERT_TRUE(images) << images.error().message;
    Project p = loaded->project;
    p.defaults.mapping = Mapping::Forward;
    for (const Border border : {Border::Clamp, Border::Transparent}) {
        p.defaults.border = border;
        const StillGrid s = buildStillGrid(p, *images, frameLayers(p, 0.0)[0]);
        const ForwardGrid& g = s.grid;
        const std::size_t uniformTriangles = static_cast<std::size_t>(g.cols) * static_cast<std::size_t>(g.rows) * 2;
        EXPECT_LT(g.triangleCount() * 2, uniformTriangles) << "merged blocks where the warp is nearly affine";
        double area = 0.0;
        std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
        for (std::size_t t = 0; t < g.triangleCount(); ++t) {
            const std::uint32_t v[3] = {g.indices[3 * t], g.indices[3 * t + 1], g.indices[3 * t + 2]};
            const double a = signedArea2(g.rest[v[0]], g.rest[v[1]], g.rest[v[2]]);
            ASSERT_GT(a, 0.0) << "triangle " << t << " is not wound as the lattice's cells";
            area += a / 2.0;
            for (int k = 0; k < 3; ++k) {
                ++edges[std::minmax(v[k], v[(k + 1) % 3])];
            }
        }
        const Vec2 lo = g.rest.front(), hi = g.rest.back();
        EXPECT_NEAR(area, (hi.x - lo.x) * (hi.y - lo.y), 1e-6 * (hi.x - lo.x) * (hi.y - lo.y)); // tolerance: rounding
        const auto onOutline = [&](std::uint32_t a, std::uint32_t b) {
            const Vec2 pa = g.rest[a], pb = g.rest[b];
            return (pa.x == pb.x && (pa.x == lo.x || pa.x == hi.x)) || (pa.y == pb.y && (pa.y == lo.y || pa.y == hi.y));
        };
        for (const auto& [e, count] : edges) {
            ASSERT_EQ(count, onOutline(e.first, e.second) ? 1 : 2) << "edge " << e.first << "-" << e.second;
        }
    }
}

// Sharp features in a smooth warp (points with exp mu = 5 px, about the grid spacing, pushed 5 px, strewn over the
// face, beside a broad line): the merged grid must not step over them between its pattern's samples. (Features much
// sharper than the grid spacing are beyond the uniform lattice the still starts from, where the adaptive lattice
// refines to a quarter of the spacing: at mu = 3 px the two pictures are 44.9 dB apart.)
TEST(Still, KeepsSharpFeaturesTheMergedBlocksWouldStepOver)
{
    auto loaded = loadProject(std::string(SIMPLICIA_SOURCE_DIR) + "/examples/hopper_caricature.simplicia.json");
    ASSERT_TRUE(loaded) << loaded.error().message;
    auto images = loadProjectImages(loaded->project);
    ASSERT_TRUE(images) << images.error().message;
    Project p = loaded->project;
    p.defaults.mapping = Mapping::Forward;
    p.features.clear();
    for (int k = 0; k < 12; ++k) {
        Feature dot;
        dot.id = "dot" + std::to_string(k);
        dot.kind = SimplexKind::Point;
        const Vec2 at(150.3 + 23.7 * k, 120.9 + 31.3 * k);
        dot.source = {{p.images[0].id, {at}}};
        dot.target = {GeometryKey{}};
        dot.target[0].points = {at + Vec2(4.0, -3.0)};
        dot.weight = WeightKernel{KernelKind::Exp, 5.0};
        p.features.push_back(dot);
    }
    Feature line;
    line.id = "line";
    line.kind = SimplexKind::Line;
    line.source = {{p.images[0].id, {Vec2(100, 450), Vec2(400, 470)}}};
    line.target = {GeometryKey{}};
    line.target[0].points = {Vec2(110, 440), Vec2(390, 480)};
    line.weight = WeightKernel{KernelKind::Exp, 120.0};
    p.features.push_back(line);
    const Image still = renderFrameCpu(p, *images, 0.0);
    WarpCache cache;
    const Image cached = renderFrameCpu(p, *images, 0.0, RasterOptions{}, nullptr, &cache);
    const double psnr = test::psnr(still, cached);
    std::printf("[ still    ] 5 px points beside a broad line: %.2f dB from the cached path\n", psnr);
    EXPECT_GE(psnr, 50.0);
    // The dots move the picture: the still shows it.
    Project plain = p;
    plain.features.clear();
    const Image unwarped = renderFrameCpu(plain, *images, 0.0);
    EXPECT_LT(test::psnr(still, unwarped), 60.0);
}
