#include "core/forward_grid.h"

#include "core/lattice_detail.h"

#include <algorithm>
#include <atomic>
#include <cmath>

namespace simplicia {

// Offsets of margin lattice lines beyond an image edge, reaching at least `extent`: `spacing` apart for the first
// cells, then growing by 1.5x, so a large margin costs few vertices. The lattice is a tensor product of its
// lines, so non-uniform spacing leaves no T-junctions.
std::vector<double> marginOffsets(double extent, double spacing)
{
    std::vector<double> out;
    double pos = 0.0;
    double step = spacing;
    while (pos < extent) {
        pos += step;
        out.push_back(pos);
        if (out.size() >= 4) {
            step *= 1.5;
        }
    }
    return out;
}

std::uint64_t nextGeneration()
{
    static std::atomic<std::uint64_t> counter{0};
    return ++counter;
}

namespace {

// Lattice lines along one axis: the image edges 0 and `size` lie on lines (so no cell straddles the clamp
// boundary), `spacing` apart inside, and margin lines beyond each edge out to the given extents.
std::vector<double> latticeLines(int size, double spacing, double marginBefore, double marginAfter)
{
    std::vector<double> lines;
    const std::vector<double> before = marginOffsets(marginBefore, spacing);
    for (auto it = before.rbegin(); it != before.rend(); ++it) {
        lines.push_back(-*it);
    }
    const int inner = std::max(1, static_cast<int>(std::ceil(size / spacing - 1e-9)));
    for (int i = 0; i < inner; ++i) {
        lines.push_back(spacing * i);
    }
    lines.push_back(size);
    for (double offset : marginOffsets(marginAfter, spacing)) {
        lines.push_back(size + offset);
    }
    return lines;
}

} // namespace

ForwardGrid makeRectilinearLattice(const std::vector<double>& xs, const std::vector<double>& ys, int imageW, int imageH,
                                   LatticeCells cells)
{
    ForwardGrid g;
    g.generation = nextGeneration();
    g.cols = static_cast<int>(xs.size()) - 1;
    g.rows = static_cast<int>(ys.size()) - 1;
    const std::size_t nv = xs.size() * ys.size();
    g.rest.reserve(nv);
    g.uv.reserve(nv);
    for (double y : ys) {
        for (double x : xs) {
            g.rest.emplace_back(x, y);
            g.uv.emplace_back(std::clamp(x, 0.0, static_cast<double>(imageW)),
                              std::clamp(y, 0.0, static_cast<double>(imageH)));
        }
    }
    const std::uint32_t stride = static_cast<std::uint32_t>(g.cols + 1);
    const std::uint32_t cellRows = cells == LatticeCells::Triangles ? static_cast<std::uint32_t>(g.rows) : 0;
    g.indices.reserve(static_cast<std::size_t>(g.cols) * cellRows * 6);
    for (std::uint32_t j = 0; j < cellRows; ++j) {
        for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(g.cols); ++i) {
            const std::uint32_t a = j * stride + i;
            const std::uint32_t b = a + 1;
            const std::uint32_t c = a + stride + 1;
            const std::uint32_t d = a + stride;
            g.indices.insert(g.indices.end(), {a, b, c, a, c, d});
        }
    }
    const std::uint32_t lastRow = static_cast<std::uint32_t>(g.rows) * stride;
    for (std::uint32_t i = 0; i < stride; ++i) {
        g.boundary.push_back(i);
        g.boundary.push_back(lastRow + i);
    }
    for (std::uint32_t j = 1; j < static_cast<std::uint32_t>(g.rows); ++j) {
        g.boundary.push_back(j * stride);
        g.boundary.push_back(j * stride + stride - 1);
    }
    return g;
}

ImageBox canvasPreimage(int canvasW, int canvasH, const Placement& placement)
{
    const Similarity toImage = placement.inverse();
    ImageBox box;
    bool first = true;
    for (Vec2 c : {Vec2(0, 0), Vec2(canvasW, 0), Vec2(0, canvasH), Vec2(canvasW, canvasH)}) {
        const Vec2 p = toImage.apply(c);
        box.minX = first ? p.x : std::min(box.minX, p.x);
        box.minY = first ? p.y : std::min(box.minY, p.y);
        box.maxX = first ? p.x : std::max(box.maxX, p.x);
        box.maxY = first ? p.y : std::max(box.maxY, p.y);
        first = false;
    }
    return box;
}

LatticeReach clampedReach(int imageW, int imageH, int canvasW, int canvasH, const Placement& placement, double spacing,
                          int marginLevel)
{
    const ImageBox seen = canvasPreimage(canvasW, canvasH, placement);
    const double minX = std::min(0.0, seen.minX), minY = std::min(0.0, seen.minY);
    const double maxX = std::max(double(imageW), seen.maxX), maxY = std::max(double(imageH), seen.maxY);
    const double margin = std::max(16.0 * spacing, 0.25 * std::max(imageW, imageH)) * std::ldexp(1.0, marginLevel);
    return {margin - minX, margin + maxX - imageW, margin - minY, margin + maxY - imageH};
}

void moveGrid(ForwardGrid& grid, const Placement& placement, const TranslationField& field)
{
    grid.moved.resize(grid.rest.size());
    const Similarity toCanvas = placement.forward();
    for (std::size_t i = 0; i < grid.rest.size(); ++i) {
        grid.moved[i] = toCanvas.apply(grid.rest[i]);
    }
    field.evaluate(grid.moved, grid.moved);
}

bool gridCoversCanvas(const ForwardGrid& g, int canvasW, int canvasH)
{
    auto inside = [&](Vec2 p) { return p.x > 0.0 && p.x < canvasW && p.y > 0.0 && p.y < canvasH; };
    for (std::uint32_t i : g.boundary) {
        if (inside(g.moved[i])) {
            return false;
        }
    }
    return true;
}

ForwardGrid makeGridLattice(int imageW, int imageH, int canvasW, int canvasH, const Placement& placement,
                            const GridOptions& options, int marginLevel, LatticeCells cells)
{
    const double s = std::max(options.spacing, 0.25);
    if (options.border == Border::Transparent) {
        return makeRectilinearLattice(latticeLines(imageW, s, 0, 0), latticeLines(imageH, s, 0, 0), imageW, imageH,
                                      cells);
    }
    const LatticeReach r = clampedReach(imageW, imageH, canvasW, canvasH, placement, s, marginLevel);
    return makeRectilinearLattice(latticeLines(imageW, s, r.left, r.right), latticeLines(imageH, s, r.top, r.bottom),
                                  imageW, imageH, cells);
}

ForwardGrid buildForwardGrid(int imageW, int imageH, int canvasW, int canvasH, const Placement& placement,
                             const TranslationField& field, const GridOptions& options)
{
    ForwardGrid g;
    for (int level = 0; level <= kMaxMarginLevel; ++level) {
        g = makeGridLattice(imageW, imageH, canvasW, canvasH, placement, options, level);
        moveGrid(g, placement, field);
        if (options.border == Border::Transparent || gridCoversCanvas(g, canvasW, canvasH)) {
            break;
        }
    }
    return g;
}

bool isFolded(const ForwardGrid& grid, std::size_t first)
{
    const auto a = grid.indices[first], b = grid.indices[first + 1], c = grid.indices[first + 2];
    const double restArea = signedArea2(grid.rest[a], grid.rest[b], grid.rest[c]);
    const double movedArea = signedArea2(grid.moved[a], grid.moved[b], grid.moved[c]);
    return restArea * movedArea <= 0.0;
}

std::int64_t countFoldedTriangles(const ForwardGrid& grid)
{
    std::int64_t folded = 0;
    for (std::size_t t = 0; t + 2 < grid.indices.size(); t += 3) {
        folded += isFolded(grid, t) ? 1 : 0;
    }
    return folded;
}

} // namespace simplicia
