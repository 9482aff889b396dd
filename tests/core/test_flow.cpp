// The flow mapping (core/flow.h): matrix logarithms, exactness for single pairs, scaling and squaring against RK4,
// no folds, the inverse flow, whole turns, mirrored pairs.
#include "core/flow.h"
#include "core/frame.h"
#include "core/image_io.h"
#include "core/project_io.h"
#include "core/raster.h"
#include "core/track.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <numbers>

using namespace simplicia;

namespace {

constexpr double kPi = std::numbers::pi;

SimplexPair pair(SimplexKind kind, std::vector<Vec2> src, std::vector<Vec2> dst,
                 WeightKernel w = defaultProjectKernel())
{
    SimplexPair p;
    p.source.kind = kind;
    p.target.kind = kind;
    for (std::size_t i = 0; i < src.size(); ++i) {
        p.source.v[i] = src[i];
        p.target.v[i] = dst[i];
    }
    p.weight = w;
    return p;
}

double maxDiff(const Affine2& a, const Affine2& b)
{
    double d = glm::length(a.t - b.t);
    for (int c = 0; c < 2; ++c) {
        for (int r = 0; r < 2; ++r) {
            d = std::max(d, std::abs(a.A[c][r] - b.A[c][r]));
        }
    }
    return d;
}

// A uniform lattice over a w x h image with its clamp margin, on a canvas of the same size.
ForwardGrid lattice(int w, int h, double spacing = 4.0)
{
    GridOptions o;
    o.spacing = spacing;
    return makeGridLattice(w, h, w, h, Placement{}, o, 0);
}

} // namespace

TEST(FlowLog, PairAffineIsThePairsMap)
{
    const SimplexPair line = pair(SimplexKind::Line, {Vec2(10, 20), Vec2(50, 35)}, {Vec2(12, 18), Vec2(40, 60)});
    const SimplexPair tri =
        pair(SimplexKind::Triangle, {Vec2(0, 0), Vec2(30, 2), Vec2(5, 25)}, {Vec2(3, 1), Vec2(40, 10), Vec2(2, 30)});
    for (const SimplexPair& p : {line, tri}) {
        const Affine2 m = pairAffine(p);
        for (Vec2 x : {Vec2(0, 0), Vec2(17, -40), Vec2(300, 120)}) {
            EXPECT_LT(glm::length(m.apply(x) - mapPair(p.source, p.target, x)), 1e-9); // px
        }
    }
}

TEST(FlowLog, ExpOfLogIsTheMap)
{
    // A shear, a stretch with rotation, a near-identity, a half turn with scale, and a strong squeeze.
    const std::vector<Affine2> maps = {
        {glm::dmat2(1.0, 0.0, 0.8, 1.0), Vec2(5, -3)},          {glm::dmat2(1.3, 0.6, -0.9, 0.7), Vec2(-20, 40)},
        {glm::dmat2(1.0 + 1e-9, 0.0, 0.0, 1.0), Vec2(1e-3, 0)}, {glm::dmat2(-2.0, 0.0, 0.0, -2.0), Vec2(7, 7)},
        {glm::dmat2(0.05, 0.0, 0.0, 3.0), Vec2(0, 0)},
    };
    for (const Affine2& m : maps) {
        const auto log = logAffine(m);
        ASSERT_TRUE(log);
        EXPECT_LT(maxDiff(expAffine(*log), m), 1e-9);
    }
}

TEST(FlowLog, MirrorsAndNegativeEigenvaluesHaveNoRealLogarithm)
{
    EXPECT_FALSE(logAffine({glm::dmat2(-1.0, 0.0, 0.0, 1.0), Vec2(0)}));  // mirror, det < 0
    EXPECT_FALSE(logAffine({glm::dmat2(0.0), Vec2(0)}));                  // collapsed
    EXPECT_FALSE(logAffine({glm::dmat2(-1.0, 0.0, 0.0, -3.0), Vec2(0)})); // two distinct negative eigenvalues
}

TEST(FlowLog, ASimilarityKeepsItsWholeTurns)
{
    // A quarter turn about (10, 20) asked as 1 1/4 turns: the rotation part of the log is 2.5 pi.
    const double a = 0.5 * kPi;
    const glm::dmat2 R(std::cos(a), std::sin(a), -std::sin(a), std::cos(a));
    const Vec2 c(10, 20);
    const Affine2 m{R, c - R * c};
    const auto log = logAffine(m, 2.5 * kPi);
    ASSERT_TRUE(log);
    EXPECT_NEAR(log->A[0][1], 2.5 * kPi, 1e-12);
    EXPECT_NEAR(log->A[0][0], 0.0, 1e-12);
    EXPECT_LT(maxDiff(expAffine(*log), m), 1e-9);
    // The velocity vanishes at the centre of the rotation.
    EXPECT_LT(glm::length(log->apply(c)), 1e-9);
    // A whole turn with a translation cannot be a rotation's flow: the principal (pure translation) is kept.
    const auto whole = logAffine({glm::dmat2(1.0), Vec2(3, 0)}, 2.0 * kPi);
    ASSERT_TRUE(whole);
    EXPECT_LT(maxDiff(*whole, {glm::dmat2(0.0), Vec2(3, 0)}), 1e-12);
}

// Single pairs in flow equal their exact maps: the blend of one pair is its own velocity, whose flow is the map.
TEST(Flow, SinglePairsEqualTheirExactMaps)
{
    const std::vector<SimplexPair> pairs = {
        pair(SimplexKind::Point, {Vec2(40, 50)}, {Vec2(52, 43)}),
        pair(SimplexKind::Line, {Vec2(30, 30), Vec2(90, 40)}, {Vec2(35, 25), Vec2(80, 60)}),
        pair(SimplexKind::Triangle, {Vec2(30, 30), Vec2(90, 35), Vec2(40, 90)},
             {Vec2(28, 32), Vec2(95, 50), Vec2(60, 95)}),
    };
    for (const SimplexPair& p : pairs) {
        ForwardGrid g = lattice(128, 128);
        moveGridByFlow(g, Placement{}, {p});
        const Affine2 m = pairAffine(p);
        double worst = 0.0;
        for (std::size_t i = 0; i < g.rest.size(); ++i) {
            const Vec2 x = g.rest[i];
            if (x.x >= 0 && x.x <= 128 && x.y >= 0 && x.y <= 128) {
                worst = std::max(worst, glm::length(g.moved[i] - m.apply(x)));
            }
        }
        EXPECT_LT(worst, 0.01) << "kind " << static_cast<int>(p.source.kind); // px
        EXPECT_EQ(countFoldedTriangles(g), 0);
    }
}

// To first order in the deformation, flow is the forward blend: the velocity of small displacements.
TEST(Flow, VelocityIsTheForwardBlendToFirstOrder)
{
    const double eps = 1e-4;
    const std::vector<SimplexPair> pairs = {
        pair(SimplexKind::Line, {Vec2(30, 30), Vec2(90, 40)}, {Vec2(30 + 3 * eps, 30), Vec2(90, 40 + 5 * eps)}),
        pair(SimplexKind::Triangle, {Vec2(30, 60), Vec2(90, 65), Vec2(40, 110)},
             {Vec2(30, 60 - 4 * eps), Vec2(90 + 2 * eps, 65), Vec2(40, 110 + 6 * eps)}),
        pair(SimplexKind::Point, {Vec2(100, 100)}, {Vec2(100 - 7 * eps, 100)}),
    };
    const TranslationField forward(pairs);
    const VelocityField v(pairs);
    for (Vec2 x : {Vec2(10, 10), Vec2(60, 50), Vec2(120, 90), Vec2(-50, 200)}) {
        const Vec2 d = forward.translation(x);
        // |v - d| is second order: under 1 % of |d| here.
        EXPECT_LT(glm::length(v(x) - d), 0.01 * glm::length(d) + 1e-12);
    }
}

// The cached frame (WarpCache, the float field cache) against the direct evaluation and the double reference.
TEST(Flow, WarpCacheMatchesTheReferenceFlow)
{
    Project p;
    p.canvas = Canvas{96, 96, {0, 0, 0, 1}};
    ProjectImage img;
    img.id = "a";
    img.path = "unused";
    p.images = {img};
    p.defaults.mapping = Mapping::Flow;
    auto add = [&](const std::string& id, SimplexKind kind, std::vector<Vec2> src, std::vector<Vec2> dst) {
        Feature f;
        f.id = id;
        f.kind = kind;
        f.source = {{"a", src}};
        GeometryKey k;
        k.points = dst;
        f.target = {k};
        p.features.push_back(f);
    };
    add("nose", SimplexKind::Triangle, {Vec2(40, 40), Vec2(56, 40), Vec2(48, 60)},
        {Vec2(34, 38), Vec2(62, 38), Vec2(48, 72)});
    add("mouth", SimplexKind::Line, {Vec2(36, 70), Vec2(60, 70)}, {Vec2(30, 74), Vec2(66, 70)});
    add("chin", SimplexKind::Point, {Vec2(48, 88)}, {Vec2(48, 93)});
    ProjectImages images;
    images.canvas = *p.canvas;
    images.images = {Image(96, 96, glm::vec4(1.0f))};
    // One cache, first asked for the forward grid, then for the flow (the editor switching its mapping): the flow
    // must get its own lattice.
    WarpCache cache;
    Project forward = p;
    forward.defaults.mapping = Mapping::Forward;
    const std::size_t forwardTriangles = cache.grid(forward, images, frameLayers(forward, 0.0).front()).triangleCount();
    const ImageLayer layer = frameLayers(p, 0.0).front();
    const ForwardGrid& g = cache.grid(p, images, layer);
    WarpCache fresh;
    EXPECT_EQ(g.triangleCount(), fresh.grid(p, images, layer).triangleCount());
    EXPECT_NE(g.triangleCount(), forwardTriangles);
    const VelocityField v(layer.pairs);
    double worst = 0.0;
    for (std::size_t i = 0; i < g.rest.size(); ++i) {
        const Vec2 x = g.rest[i];
        if (x.x >= 0 && x.x <= 96 && x.y >= 0 && x.y <= 96) {
            worst = std::max(worst, glm::length(g.moved[i] - integrateFlowRk4(v, x, 64)));
        }
    }
    EXPECT_LT(worst, 0.25); // px, the flow's accuracy bound
    EXPECT_EQ(countFoldedTriangles(g), 0);
}

// Flow then the inverse flow exp(-v) returns the image, away from the border.
TEST(Flow, InverseFlowUndoesTheFlow)
{
    // The 512x600 portrait, smoothed by a [1 2 1] / 4 filter in x and y: what is measured is the geometry; two
    // bilinear resamplings of the JPEG's finest detail alone cost about 1 dB of the bar.
    auto img = readImage(std::string(SIMPLICIA_SOURCE_DIR) + "/examples/faces/grace_hopper.jpg");
    ASSERT_TRUE(img) << img.error().message;
    const int w = img->width, h = img->height;
    for (int pass = 0; pass < 2; ++pass) {
        const Image src = *img;
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                const glm::ivec2 d = pass == 0 ? glm::ivec2(1, 0) : glm::ivec2(0, 1);
                const glm::vec4 a = src.at(std::max(0, x - d.x), std::max(0, y - d.y));
                const glm::vec4 b = src.at(std::min(w - 1, x + d.x), std::min(h - 1, y + d.y));
                img->set(x, y, 0.25f * a + 0.5f * src.at(x, y) + 0.25f * b);
            }
        }
    }
    const std::vector<SimplexPair> pairs = {
        pair(SimplexKind::Triangle, {Vec2(210, 200), Vec2(320, 200), Vec2(265, 290)},
             {Vec2(200, 190), Vec2(335, 195), Vec2(265, 320)}),
        pair(SimplexKind::Line, {Vec2(225, 300), Vec2(305, 300)}, {Vec2(215, 312), Vec2(318, 298)}),
        // the border held still, as face projects hold it
        pair(SimplexKind::Line, {Vec2(10, 12), Vec2(502, 12)}, {Vec2(10, 12), Vec2(502, 12)}),
        pair(SimplexKind::Line, {Vec2(502, 12), Vec2(502, 588)}, {Vec2(502, 12), Vec2(502, 588)}),
        pair(SimplexKind::Line, {Vec2(502, 588), Vec2(10, 588)}, {Vec2(502, 588), Vec2(10, 588)}),
        pair(SimplexKind::Line, {Vec2(10, 588), Vec2(10, 12)}, {Vec2(10, 588), Vec2(10, 12)}),
    };
    ForwardGrid g = lattice(w, h, 2.0);
    std::vector<double> ax, ay;
    latticeAxes(g, ax, ay);
    const FlowTerms terms = flowTerms(pairs);
    std::vector<Vec2> velocity(g.rest.size());
    evaluateFieldFast(g.rest, terms.pairs, terms.frames, velocity);
    for (std::size_t i = 0; i < velocity.size(); ++i) {
        velocity[i] -= g.rest[i];
    }
    g.moved.resize(g.rest.size());
    flowOnLattice(ax, ay, Placement{}, g.rest, velocity, g.moved);
    Image warped(w, h, glm::vec4(0.0f));
    rasterizeGrid(g, *img, warped);
    for (Vec2& v : velocity) {
        v = -v;
    }
    flowOnLattice(ax, ay, Placement{}, g.rest, velocity, g.moved);
    Image back(w, h, glm::vec4(0.0f));
    rasterizeGrid(g, warped, back);
    // Compare inside a 12 px inset (the border's clamped samples differ).
    Image a(w - 24, h - 24), b(w - 24, h - 24);
    for (int y = 0; y < h - 24; ++y) {
        for (int x = 0; x < w - 24; ++x) {
            a.set(x, y, img->at(x + 12, y + 12));
            b.set(x, y, back.at(x + 12, y + 12));
        }
    }
    Image c(w - 24, h - 24);
    for (int y = 0; y < h - 24; ++y) {
        for (int x = 0; x < w - 24; ++x) {
            c.set(x, y, warped.at(x + 12, y + 12));
        }
    }
    const double db = test::psnr(a, b);
    RecordProperty("psnr_db", std::to_string(db));
    EXPECT_GE(db, 35.0);
    EXPECT_LT(test::psnr(a, c), 25.0); // the flow itself did change the picture
}

// A line spun by 1 1/4 turns against still anchors twirls what is near it by more than a full turn.
TEST(Flow, SpunLineTwirlsPastAFullTurn)
{
    // examples/twirl.simplicia.json at a smaller size: a 120 px line on a 512 px canvas, exp mu = 80 px.
    const double size = 512.0;
    const double half = 60.0;
    Project p;
    const int n = static_cast<int>(size);
    p.canvas = Canvas{n, n, {0, 0, 0, 1}};
    ProjectImage img;
    img.id = "a";
    img.path = "unused";
    p.images = {img};
    p.defaults.mapping = Mapping::Flow;
    p.defaults.weight = WeightKernel{};
    p.defaults.weight.kind = KernelKind::Exp;
    p.defaults.weight.mu = 80.0;
    p.duration = 2.0;
    const Vec2 centre(size / 2, size / 2);
    Feature line;
    line.id = "spinner";
    line.kind = SimplexKind::Line;
    line.source = {{"a", {centre - Vec2(half, 0), centre + Vec2(half, 0)}}};
    GeometryKey k0;
    k0.t = 0.0;
    k0.points = {centre - Vec2(half, 0), centre + Vec2(half, 0)};
    GeometryKey k1 = k0;
    k1.t = 2.0;
    k1.points = {centre - Vec2(0, half), centre + Vec2(0, half)}; // a quarter turn, clockwise on screen
    k1.motion = Motion::Rigid;
    k1.spin = 1;
    line.target = {k0, k1};
    p.features.push_back(line);
    // Still anchors: the canvas's four edges, inset by 2 % (as the face projects' border anchors).
    const double in = 0.02 * size, out = size - in;
    const Vec2 corners[4] = {Vec2(in, in), Vec2(out, in), Vec2(out, out), Vec2(in, out)};
    for (int e = 0; e < 4; ++e) {
        Feature a;
        a.id = "anchor-" + std::to_string(e);
        a.kind = SimplexKind::Line;
        a.source = {{"a", {corners[e], corners[(e + 1) % 4]}}};
        p.features.push_back(a);
    }
    const std::vector<SimplexPair> pairs = imagePairs(p, 0, 2.0);
    EXPECT_NEAR(pairs[0].turn, 2.5 * kPi, 1e-9);
    EXPECT_NEAR(imagePairs(p, 0, 1.0)[0].turn, 1.25 * kPi, 1e-9);
    // Follow a point 10 px from the line's centre along the flow, adding up its turn about the centre.
    const VelocityField v(pairs);
    Vec2 x = centre + Vec2(10, 0);
    double turned = 0.0;
    const int steps = 2000;
    for (int i = 0; i < steps; ++i) {
        const Vec2 next = x + (1.0 / steps) * v(x + (0.5 / steps) * v(x)); // midpoint steps
        const Vec2 a = x - centre, b = next - centre;
        turned += std::atan2(cross(a, b), glm::dot(a, b));
        x = next;
    }
    EXPECT_GT(turned, 2.0 * kPi);
    // The lattice flow agrees with the RK4 flow there.
    ProjectImages images;
    images.canvas = *p.canvas;
    images.images = {Image(n, n, glm::vec4(1.0f))};
    WarpCache cache;
    const ImageLayer layer = frameLayers(p, 2.0).front();
    const ForwardGrid& g = cache.grid(p, images, layer);
    EXPECT_EQ(countFoldedTriangles(g), 0);
    // Every 29th vertex over the canvas (the lattice has ~200k), against RK4 with 128 steps.
    double worst = 0.0;
    for (std::size_t i = 0; i < g.rest.size(); i += 29) {
        const Vec2 r = g.rest[i];
        if (r.x >= 0 && r.x <= size && r.y >= 0 && r.y <= size) {
            worst = std::max(worst, glm::length(g.moved[i] - integrateFlowRk4(v, r, 128)));
        }
    }
    RecordProperty("worst_px", std::to_string(worst));
    EXPECT_LT(worst, 0.25);
}

TEST(Flow, AMirroredTriangleDropsOutAndIsNamed)
{
    Project p;
    p.canvas = Canvas{64, 64, {0, 0, 0, 1}};
    ProjectImage img;
    img.id = "a";
    img.path = "unused";
    p.images = {img};
    p.defaults.mapping = Mapping::Flow;
    Feature keep;
    keep.id = "kept";
    keep.kind = SimplexKind::Point;
    keep.source = {{"a", {Vec2(10, 10)}}};
    GeometryKey k;
    k.points = {Vec2(12, 10)};
    keep.target = {k};
    Feature flip;
    flip.id = "flipped";
    flip.kind = SimplexKind::Triangle;
    flip.source = {{"a", {Vec2(30, 30), Vec2(50, 30), Vec2(40, 50)}}};
    k.points = {Vec2(30, 30), Vec2(50, 30), Vec2(40, 10)}; // the apex mirrored across the base
    flip.target = {k};
    p.features = {keep, flip};
    const FlowTerms terms = flowTerms(imagePairs(p, 0, 0.0));
    ASSERT_EQ(terms.dropped.size(), 1u);
    EXPECT_EQ(terms.dropped[0], 1u);
    EXPECT_EQ(flowDroppedFeatures(p, 0.0), std::vector<std::string>{"flipped"});
    // Without it the flow is the kept point's translation, and finite everywhere.
    ProjectImages images;
    images.canvas = *p.canvas;
    images.images = {Image(64, 64, glm::vec4(1.0f))};
    WarpCache cache;
    const ForwardGrid& g = cache.grid(p, images, frameLayers(p, 0.0).front());
    for (std::size_t i = 0; i < g.rest.size(); ++i) {
        ASSERT_TRUE(std::isfinite(g.moved[i].x) && std::isfinite(g.moved[i].y));
        EXPECT_LT(glm::length(g.moved[i] - (g.rest[i] + Vec2(2, 0))), 0.01);
    }
    p.defaults.mapping = Mapping::Forward;
    EXPECT_TRUE(flowDroppedFeatures(p, 0.0).empty());
}

TEST(Flow, MappingRoundTripsThroughJson)
{
    auto loaded = loadProject(std::string(SIMPLICIA_SOURCE_DIR) + "/examples/hopper_caricature.simplicia.json");
    ASSERT_TRUE(loaded) << loaded.error().message;
    Project p = loaded->project;
    p.defaults.mapping = Mapping::Flow;
    const std::string text = serializeProject(p);
    EXPECT_NE(text.find("\"mapping\": \"flow\""), std::string::npos);
    auto again = parseProject(text, "flow.json");
    ASSERT_TRUE(again) << again.error().message;
    EXPECT_TRUE(again->project == p);
}
