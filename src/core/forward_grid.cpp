#include "core/forward_grid.h"

#include "core/field_cache.h"
#include "core/parallel.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>

namespace simplicia {

namespace {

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

std::uint64_t nextGeneration()
{
    static std::atomic<std::uint64_t> counter{0};
    return ++counter;
}

} // namespace

ForwardGrid makeRectilinearLattice(const std::vector<double>& xs, const std::vector<double>& ys, int imageW, int imageH)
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
            g.uv.emplace_back(std::clamp(x, 0.0, static_cast<double>(imageW)), std::clamp(y, 0.0, static_cast<double>(imageH)));
        }
    }
    const std::uint32_t stride = static_cast<std::uint32_t>(g.cols + 1);
    g.indices.reserve(static_cast<std::size_t>(g.cols) * g.rows * 6);
    for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(g.rows); ++j) {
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

namespace {

ForwardGrid makeLattice(const std::vector<double>& xs, const std::vector<double>& ys, int imageW, int imageH)
{
    return makeRectilinearLattice(xs, ys, imageW, imageH);
}

/// How far a clamped rest lattice reaches beyond each edge of the image, in image pixels: past the canvas's
/// preimage under the placement (the rest grid must at least cover what the canvas sees of the image), by the
/// margin of `marginLevel` (the margin doubles per level).
struct LatticeReach {
    double left = 0.0, right = 0.0, top = 0.0, bottom = 0.0;
};

LatticeReach clampedReach(int imageW, int imageH, int canvasW, int canvasH, const Placement& placement, double spacing,
                          int marginLevel)
{
    const ImageBox seen = canvasPreimage(canvasW, canvasH, placement);
    const double minX = std::min(0.0, seen.minX), minY = std::min(0.0, seen.minY);
    const double maxX = std::max(double(imageW), seen.maxX), maxY = std::max(double(imageH), seen.maxY);
    const double margin = std::max(16.0 * spacing, 0.25 * std::max(imageW, imageH)) * std::ldexp(1.0, marginLevel);
    return {margin - minX, margin + maxX - imageW, margin - minY, margin + maxY - imageH};
}

} // namespace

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
                            const GridOptions& options, int marginLevel)
{
    const double s = std::max(options.spacing, 0.25);
    if (options.border == Border::Transparent) {
        return makeLattice(latticeLines(imageW, s, 0, 0), latticeLines(imageH, s, 0, 0), imageW, imageH);
    }
    const LatticeReach r = clampedReach(imageW, imageH, canvasW, canvasH, placement, s, marginLevel);
    return makeLattice(latticeLines(imageW, s, r.left, r.right), latticeLines(imageH, s, r.top, r.bottom), imageW,
                       imageH);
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

namespace simplicia {

namespace {

struct Cell {
    double x0, y0, x1, y1;
};

// Root lines along one axis for the adaptive lattice: the image edges, every `coarse` inside, and the uniform
// lattice's margin lines thinned to gaps of at least `coarse`.
std::vector<double> adaptiveRootLines(int size, double spacing, double coarse, double marginBefore, double marginAfter)
{
    auto thin = [&](const std::vector<double>& offsets) {
        std::vector<double> kept;
        double last = 0.0;
        for (std::size_t i = 0; i < offsets.size(); ++i) {
            if (offsets[i] - last >= coarse * 0.999 || i + 1 == offsets.size()) {
                kept.push_back(offsets[i]);
                last = offsets[i];
            }
        }
        return kept;
    };
    std::vector<double> lines;
    const std::vector<double> before = thin(marginOffsets(marginBefore, spacing));
    for (auto it = before.rbegin(); it != before.rend(); ++it) {
        lines.push_back(-*it);
    }
    const int inner = std::max(1, static_cast<int>(std::ceil(size / coarse - 1e-9)));
    for (int i = 0; i < inner; ++i) {
        lines.push_back(coarse * i);
    }
    lines.push_back(size);
    for (double offset : thin(marginOffsets(marginAfter, spacing))) {
        lines.push_back(size + offset);
    }
    return lines;
}

double distanceToRect(const Cell& c, Vec2 p)
{
    const double dx = std::max({c.x0 - p.x, 0.0, p.x - c.x1});
    const double dy = std::max({c.y0 - p.y, 0.0, p.y - c.y1});
    return std::sqrt(dx * dx + dy * dy);
}

} // namespace

ForwardGrid makeAdaptiveLattice(int imageW, int imageH, int canvasW, int canvasH, const Placement& placement,
                                const GridOptions& options, int marginLevel,
                                const std::vector<const TranslationField*>& fields)
{
    const double s = std::max(options.spacing, 0.25);
    const double coarse = 16.0 * s;
    const double finest = s / 4.0;
    const double nearSize = 4.0 * s; // cells touching a source simplex are split at least down to this
    const double refineTol = 0.5 * options.tolerance;
    std::vector<double> xs, ys;
    if (options.border == Border::Transparent) {
        xs = adaptiveRootLines(imageW, s, coarse, 0, 0);
        ys = adaptiveRootLines(imageH, s, coarse, 0, 0);
    } else {
        const LatticeReach r = clampedReach(imageW, imageH, canvasW, canvasH, placement, s, marginLevel);
        xs = adaptiveRootLines(imageW, s, coarse, r.left, r.right);
        ys = adaptiveRootLines(imageH, s, coarse, r.top, r.bottom);
    }
    // Source vertices in the image's pixels, to keep cells near features fine.
    const Similarity toImage = placement.inverse();
    std::vector<Vec2> featurePoints;
    if (!fields.empty()) {
        for (const SimplexPair& p : fields.front()->pairs()) {
            for (int v = 0; v < vertexCount(p.source.kind); ++v) {
                featurePoints.push_back(toImage.apply(p.source.v[v]));
            }
            if (p.source.kind != SimplexKind::Point) { // segment midpoints too, for long lines and triangles
                for (int v = 0; v < vertexCount(p.source.kind); ++v) {
                    const int w = (v + 1) % vertexCount(p.source.kind);
                    featurePoints.push_back(toImage.apply(0.5 * (p.source.v[v] + p.source.v[w])));
                }
            }
        }
    }
    const Similarity toCanvas = placement.forward();

    std::vector<Cell> pending, leaves;
    for (std::size_t j = 0; j + 1 < ys.size(); ++j) {
        for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
            pending.push_back({xs[i], ys[j], xs[i + 1], ys[j + 1]});
        }
    }
    constexpr int kS = 5;           // samples per side, corners included
    constexpr int kN = kS * kS;     // samples per cell
    const std::size_t nFields = fields.size();
    // A child's samples at even (a, b) are its parent's at (2 qx + a / 2, 2 qy + b / 2): 9 of its 25, taken from
    // the parent's values (kept while the level's values fit in kKeepBytes) instead of evaluated again.
    constexpr std::size_t kKeepBytes = 64u << 20;
    std::vector<std::int32_t> parentOf(pending.size(), -1); // parent and quadrant (below), or -1: none kept
    std::vector<Vec2> parentValues, values; // per (cell, field): 25 field values
    std::vector<std::int32_t> slot;          // per (cell, sample): index into `samples`, or -1 (from the parent)
    std::vector<Vec2> samples, mapped;
    while (!pending.empty()) {
        samples.clear();
        slot.assign(pending.size() * kN, -1);
        for (std::size_t ci = 0; ci < pending.size(); ++ci) {
            const Cell& c = pending[ci];
            for (int b = 0; b < kS; ++b) {
                for (int a = 0; a < kS; ++a) {
                    if (parentOf[ci] >= 0 && a % 2 == 0 && b % 2 == 0) {
                        continue;
                    }
                    const double u = a / double(kS - 1), v = b / double(kS - 1);
                    slot[ci * kN + static_cast<std::size_t>(b * kS + a)] = static_cast<std::int32_t>(samples.size());
                    samples.push_back(toCanvas.apply(Vec2(c.x0 + u * (c.x1 - c.x0), c.y0 + v * (c.y1 - c.y0))));
                }
            }
        }
        const bool keep = pending.size() * nFields * kN * sizeof(Vec2) <= kKeepBytes;
        values.resize(keep ? pending.size() * nFields * kN : 0);
        std::vector<double> error(pending.size(), 0.0);
        mapped.resize(samples.size());
        for (std::size_t fi = 0; fi < nFields; ++fi) {
            const TranslationField* field = fields[fi];
            // The vectorised float evaluator: within 0.01 px of the field, far below the refinement threshold.
            parallelFor(
                samples.size(),
                [&](std::size_t begin, std::size_t end) {
                    evaluateFieldFast(std::span<const Vec2>(samples).subspan(begin, end - begin), field->pairs(),
                                      std::span<Vec2>(mapped).subspan(begin, end - begin));
                },
                1024);
            for (std::size_t ci = 0; ci < pending.size(); ++ci) {
                // parentOf packs the parent's index and the cell's quadrant (qx, qy) in it as 4 p + 2 qy + qx.
                const std::int32_t packed = parentOf[ci];
                const Vec2* parent =
                    packed >= 0 ? &parentValues[(static_cast<std::size_t>(packed >> 2) * nFields + fi) * kN] : nullptr;
                const int qx = packed & 1, qy = (packed >> 1) & 1;
                Vec2 f[kN];
                for (int k = 0; k < kN; ++k) {
                    const std::int32_t at = slot[ci * kN + static_cast<std::size_t>(k)];
                    const int a = k % kS, b = k / kS;
                    f[k] = at >= 0 ? mapped[static_cast<std::size_t>(at)] : parent[(2 * qy + b / 2) * kS + 2 * qx + a / 2];
                }
                if (keep) {
                    std::copy(f, f + kN, values.begin() + static_cast<std::ptrdiff_t>((ci * nFields + fi) * kN));
                }
                const Vec2 f00 = f[0], f10 = f[kS - 1], f01 = f[(kS - 1) * kS], f11 = f[kS * kS - 1];
                double worst = 0.0;
                for (int b = 0; b < kS; ++b) {
                    for (int a = 0; a < kS; ++a) {
                        const double u = a / double(kS - 1), v = b / double(kS - 1);
                        // The cell's two triangles: (00, 10, 11) where u >= v, (00, 11, 01) where v > u.
                        const Vec2 lin = u >= v ? f00 + u * (f10 - f00) + v * (f11 - f10) : f00 + v * (f01 - f00) + u * (f11 - f01);
                        worst = std::max(worst, glm::length(f[b * kS + a] - lin));
                    }
                }
                error[ci] = std::max(error[ci], worst);
            }
        }
        std::vector<Cell> next;
        std::vector<std::int32_t> nextParent;
        for (std::size_t ci = 0; ci < pending.size(); ++ci) {
            const Cell& c = pending[ci];
            const double size = std::max(c.x1 - c.x0, c.y1 - c.y0);
            bool split = error[ci] > refineTol && size > finest * 1.999;
            if (!split && size > nearSize * 1.001) {
                for (Vec2 p : featurePoints) {
                    if (distanceToRect(c, p) < size) {
                        split = true;
                        break;
                    }
                }
            }
            if (split) {
                const double mx = 0.5 * (c.x0 + c.x1), my = 0.5 * (c.y0 + c.y1);
                next.push_back({c.x0, c.y0, mx, my});
                next.push_back({mx, c.y0, c.x1, my});
                next.push_back({c.x0, my, mx, c.y1});
                next.push_back({mx, my, c.x1, c.y1});
                for (std::int32_t q = 0; q < 4; ++q) {
                    nextParent.push_back(keep ? static_cast<std::int32_t>(4 * ci) + q : -1);
                }
            } else {
                leaves.push_back(c);
            }
        }
        pending.swap(next);
        parentOf.swap(nextParent);
        parentValues.swap(values);
    }
    std::sort(leaves.begin(), leaves.end(), [](const Cell& a, const Cell& b) {
        return a.y0 != b.y0 ? a.y0 < b.y0 : a.x0 < b.x0;
    });

    ForwardGrid g;
    g.generation = nextGeneration();
    g.cols = static_cast<int>(leaves.size());
    g.rows = 0;
    // Every leaf corner once. Vertices are numbered in order of first appearance (leaf order; corners top left,
    // top right, bottom left, bottom right) and found along horizontal sides through byRow (sorted by y, then x)
    // and along vertical sides through byCol (x, then y). Sorted vectors: two trees of 100k nodes each cost
    // about an eighth of a 1024^2 still's time (perf).
    struct Corner {
        double major, minor;
        std::uint32_t index;
    };
    const auto byKey = [](const Corner& a, const Corner& b) {
        return a.major != b.major ? a.major < b.major : a.minor != b.minor ? a.minor < b.minor : a.index < b.index;
    };
    std::vector<Corner> byRow;
    byRow.reserve(leaves.size() * 4);
    for (const Cell& c : leaves) {
        const auto next = static_cast<std::uint32_t>(byRow.size());
        byRow.push_back({c.y0, c.x0, next});
        byRow.push_back({c.y0, c.x1, next + 1});
        byRow.push_back({c.y1, c.x0, next + 2});
        byRow.push_back({c.y1, c.x1, next + 3});
    }
    std::sort(byRow.begin(), byRow.end(), byKey);
    byRow.erase(std::unique(byRow.begin(), byRow.end(),
                            [](const Corner& a, const Corner& b) { return a.major == b.major && a.minor == b.minor; }),
                byRow.end()); // keeps each point's first appearance
    {
        std::vector<std::uint32_t> order(byRow.size());
        for (std::uint32_t i = 0; i < order.size(); ++i) {
            order[i] = i;
        }
        std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return byRow[a].index < byRow[b].index; });
        g.rest.resize(order.size());
        g.uv.resize(order.size());
        for (std::uint32_t k = 0; k < order.size(); ++k) {
            Corner& corner = byRow[order[k]];
            corner.index = k;
            const double x = corner.minor, y = corner.major;
            g.rest[k] = Vec2(x, y);
            g.uv[k] = Vec2(std::clamp(x, 0.0, static_cast<double>(imageW)), std::clamp(y, 0.0, static_cast<double>(imageH)));
        }
    }
    std::vector<Corner> byCol(byRow.size());
    for (std::size_t i = 0; i < byRow.size(); ++i) {
        byCol[i] = {byRow[i].minor, byRow[i].major, byRow[i].index};
    }
    std::sort(byCol.begin(), byCol.end(), byKey);
    // The first corner at or after (major, minor).
    const auto from = [](const std::vector<Corner>& v, double major, double minor) {
        return std::lower_bound(v.begin(), v.end(), Corner{major, minor, 0}, [](const Corner& a, const Corner& b) {
            return a.major != b.major ? a.major < b.major : a.minor < b.minor;
        });
    };
    std::vector<std::uint32_t> ring, side;
    for (const Cell& c : leaves) {
        ring.clear();
        // Around the cell: top left->right, right top->bottom, bottom right->left, left bottom->top, each side
        // with every lattice vertex on it (the corners of finer neighbours), so shared edges match exactly.
        for (auto it = from(byRow, c.y0, c.x0); it != byRow.end() && it->major == c.y0 && it->minor < c.x1; ++it) {
            ring.push_back(it->index);
        }
        for (auto it = from(byCol, c.x1, c.y0); it != byCol.end() && it->major == c.x1 && it->minor < c.y1; ++it) {
            ring.push_back(it->index);
        }
        side.clear();
        for (auto it = from(byRow, c.y1, c.x0); it != byRow.end() && it->major == c.y1 && it->minor <= c.x1; ++it) {
            if (it->minor > c.x0) {
                side.push_back(it->index);
            }
        }
        ring.insert(ring.end(), side.rbegin(), side.rend());
        side.clear();
        for (auto it = from(byCol, c.x0, c.y0); it != byCol.end() && it->major == c.x0 && it->minor <= c.y1; ++it) {
            if (it->minor > c.y0) {
                side.push_back(it->index);
            }
        }
        ring.insert(ring.end(), side.rbegin(), side.rend());
        if (ring.size() == 4) {
            const std::uint32_t a = ring[0], b = ring[1], cc = ring[2], d = ring[3];
            g.indices.insert(g.indices.end(), {a, b, cc, a, cc, d});
            continue;
        }
        const std::uint32_t m = static_cast<std::uint32_t>(g.rest.size());
        const double mx = 0.5 * (c.x0 + c.x1), my = 0.5 * (c.y0 + c.y1);
        g.rest.emplace_back(mx, my);
        g.uv.emplace_back(std::clamp(mx, 0.0, static_cast<double>(imageW)), std::clamp(my, 0.0, static_cast<double>(imageH)));
        for (std::size_t i = 0; i < ring.size(); ++i) {
            g.indices.insert(g.indices.end(), {ring[i], ring[(i + 1) % ring.size()], m});
        }
    }
    const double minX = xs.front(), maxX = xs.back(), minY = ys.front(), maxY = ys.back();
    for (std::uint32_t i = 0; i < g.rest.size(); ++i) {
        const Vec2 p = g.rest[i];
        if (p.x == minX || p.x == maxX || p.y == minY || p.y == maxY) {
            g.boundary.push_back(i);
        }
    }
    return g;
}

} // namespace simplicia
