#include "core/forward_grid.h"

#include "core/field_cache.h"
#include "core/lattice_detail.h"
#include "core/parallel.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

// The error-bounded adaptive lattice (docs/math.md): root cells refined as a quadtree where the two triangles of a
// cell miss the field, then numbered (every leaf corner once) and triangulated without T-junctions.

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

constexpr int kS = 5;       // samples per side of a cell, corners included
constexpr int kN = kS * kS; // samples per cell
// A child's samples at even (a, b) are its parent's at (2 qx + a / 2, 2 qy + b / 2): 9 of its 25, taken from the
// parent's values (kept while the level's values fit in kKeepBytes) instead of evaluated again.
constexpr std::size_t kKeepBytes = 64u << 20;

// When a cell splits: its triangles miss by more than `tolerance` and it is larger than `finest`, or it is larger
// than `nearSize` and lies within its own size of a feature point.
struct SplitLimits {
    double tolerance = 0.0;
    double finest = 0.0;
    double nearSize = 0.0;
};

// One level of the quadtree: its cells, and per cell its parent and quadrant packed as 4 p + 2 qy + qx (-1: the
// parent's values were not kept), with the parent level's field values per (cell, field, sample).
struct Level {
    std::vector<Cell> cells;
    std::vector<std::int32_t> parentOf;
    std::vector<Vec2> parentValues;
};

// Source vertices and segment midpoints in the image's pixels, to keep cells near features fine.
std::vector<Vec2> featureProbes(const std::vector<const TranslationField*>& fields, const Placement& placement)
{
    const Similarity toImage = placement.inverse();
    std::vector<Vec2> points;
    if (fields.empty()) {
        return points;
    }
    for (const SimplexPair& p : fields.front()->pairs()) {
        for (int v = 0; v < vertexCount(p.source.kind); ++v) {
            points.push_back(toImage.apply(p.source.v[v]));
        }
        if (p.source.kind != SimplexKind::Point) { // segment midpoints too, for long lines and triangles
            for (int v = 0; v < vertexCount(p.source.kind); ++v) {
                const int w = (v + 1) % vertexCount(p.source.kind);
                points.push_back(toImage.apply(0.5 * (p.source.v[v] + p.source.v[w])));
            }
        }
    }
    return points;
}

// The canvas positions of the samples the level's cells need evaluated (not those taken from a parent), and per
// (cell, sample) its index into `samples` or -1.
void placeSamples(const Level& level, const Similarity& toCanvas, std::vector<Vec2>& samples,
                  std::vector<std::int32_t>& slot)
{
    samples.clear();
    slot.assign(level.cells.size() * kN, -1);
    for (std::size_t ci = 0; ci < level.cells.size(); ++ci) {
        const Cell& c = level.cells[ci];
        for (int b = 0; b < kS; ++b) {
            for (int a = 0; a < kS; ++a) {
                if (level.parentOf[ci] >= 0 && a % 2 == 0 && b % 2 == 0) {
                    continue;
                }
                const double u = a / double(kS - 1), v = b / double(kS - 1);
                slot[ci * kN + static_cast<std::size_t>(b * kS + a)] = static_cast<std::int32_t>(samples.size());
                samples.push_back(toCanvas.apply(Vec2(c.x0 + u * (c.x1 - c.x0), c.y0 + v * (c.y1 - c.y0))));
            }
        }
    }
}

// Each cell's worst miss over its 25 samples between the fields and the cell's two triangles; with `keep`, the
// values per (cell, field, sample) go to `values` for the next level.
std::vector<double> cellErrors(const Level& level, const std::vector<const TranslationField*>& fields,
                               const std::vector<Vec2>& samples, const std::vector<std::int32_t>& slot, bool keep,
                               std::vector<Vec2>& values, std::vector<Vec2>& mapped)
{
    const std::size_t nFields = fields.size();
    values.resize(keep ? level.cells.size() * nFields * kN : 0);
    std::vector<double> error(level.cells.size(), 0.0);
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
        for (std::size_t ci = 0; ci < level.cells.size(); ++ci) {
            // parentOf packs the parent's index and the cell's quadrant (qx, qy) in it as 4 p + 2 qy + qx.
            const std::int32_t packed = level.parentOf[ci];
            const Vec2* parent = packed >= 0
                                     ? &level.parentValues[(static_cast<std::size_t>(packed >> 2) * nFields + fi) * kN]
                                     : nullptr;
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
                    const Vec2 lin =
                        u >= v ? f00 + u * (f10 - f00) + v * (f11 - f10) : f00 + v * (f01 - f00) + u * (f11 - f01);
                    worst = std::max(worst, glm::length(f[b * kS + a] - lin));
                }
            }
            error[ci] = std::max(error[ci], worst);
        }
    }
    return error;
}

// The level's cells that split, as the next level; the others go to `leaves`.
Level splitCells(const Level& level, const std::vector<double>& error, bool keep, const SplitLimits& limits,
                 const std::vector<Vec2>& featurePoints, std::vector<Cell>& leaves)
{
    Level next;
    for (std::size_t ci = 0; ci < level.cells.size(); ++ci) {
        const Cell& c = level.cells[ci];
        const double size = std::max(c.x1 - c.x0, c.y1 - c.y0);
        bool split = error[ci] > limits.tolerance && size > limits.finest * 1.999;
        if (!split && size > limits.nearSize * 1.001) {
            for (Vec2 p : featurePoints) {
                if (distanceToRect(c, p) < size) {
                    split = true;
                    break;
                }
            }
        }
        if (split) {
            const double mx = 0.5 * (c.x0 + c.x1), my = 0.5 * (c.y0 + c.y1);
            next.cells.push_back({c.x0, c.y0, mx, my});
            next.cells.push_back({mx, c.y0, c.x1, my});
            next.cells.push_back({c.x0, my, mx, c.y1});
            next.cells.push_back({mx, my, c.x1, c.y1});
            for (std::int32_t q = 0; q < 4; ++q) {
                next.parentOf.push_back(keep ? static_cast<std::int32_t>(4 * ci) + q : -1);
            }
        } else {
            leaves.push_back(c);
        }
    }
    return next;
}

// The quadtree's leaves from the root cells, level by level.
std::vector<Cell> refineCells(std::vector<Cell> roots, const std::vector<const TranslationField*>& fields,
                              const Similarity& toCanvas, const SplitLimits& limits,
                              const std::vector<Vec2>& featurePoints)
{
    Level level;
    level.parentOf.assign(roots.size(), -1);
    level.cells = std::move(roots);
    std::vector<Cell> leaves;
    std::vector<Vec2> values, samples, mapped;
    std::vector<std::int32_t> slot;
    while (!level.cells.empty()) {
        placeSamples(level, toCanvas, samples, slot);
        const bool keep = level.cells.size() * fields.size() * kN * sizeof(Vec2) <= kKeepBytes;
        const std::vector<double> error = cellErrors(level, fields, samples, slot, keep, values, mapped);
        Level next = splitCells(level, error, keep, limits, featurePoints, leaves);
        next.parentValues.swap(values);
        values.swap(level.parentValues);
        level = std::move(next);
    }
    return leaves;
}

// A leaf corner, keyed (major, minor): (y, x) along rows, (x, y) along columns.
struct Corner {
    double major, minor;
    std::uint32_t index;
};

bool cornerBefore(const Corner& a, const Corner& b)
{
    return a.major != b.major ? a.major < b.major : a.minor != b.minor ? a.minor < b.minor : a.index < b.index;
}

// Every leaf corner once into g.rest and g.uv. Vertices are numbered in order of first appearance (leaf order;
// corners top left, top right, bottom left, bottom right) and found along horizontal sides through byRow (sorted by
// y, then x) and along vertical sides through byCol (x, then y). Sorted vectors: two trees of 100k nodes each cost
// about an eighth of a 1024^2 still's time (perf).
void numberCorners(const std::vector<Cell>& leaves, int imageW, int imageH, ForwardGrid& g, std::vector<Corner>& byRow,
                   std::vector<Corner>& byCol)
{
    byRow.reserve(leaves.size() * 4);
    for (const Cell& c : leaves) {
        const auto next = static_cast<std::uint32_t>(byRow.size());
        byRow.push_back({c.y0, c.x0, next});
        byRow.push_back({c.y0, c.x1, next + 1});
        byRow.push_back({c.y1, c.x0, next + 2});
        byRow.push_back({c.y1, c.x1, next + 3});
    }
    std::sort(byRow.begin(), byRow.end(), cornerBefore);
    byRow.erase(std::unique(byRow.begin(), byRow.end(),
                            [](const Corner& a, const Corner& b) { return a.major == b.major && a.minor == b.minor; }),
                byRow.end()); // keeps each point's first appearance
    {
        std::vector<std::uint32_t> order(byRow.size());
        for (std::uint32_t i = 0; i < order.size(); ++i) {
            order[i] = i;
        }
        std::sort(order.begin(), order.end(),
                  [&](std::uint32_t a, std::uint32_t b) { return byRow[a].index < byRow[b].index; });
        g.rest.resize(order.size());
        g.uv.resize(order.size());
        for (std::uint32_t k = 0; k < order.size(); ++k) {
            Corner& corner = byRow[order[k]];
            corner.index = k;
            const double x = corner.minor, y = corner.major;
            g.rest[k] = Vec2(x, y);
            g.uv[k] =
                Vec2(std::clamp(x, 0.0, static_cast<double>(imageW)), std::clamp(y, 0.0, static_cast<double>(imageH)));
        }
    }
    byCol.resize(byRow.size());
    for (std::size_t i = 0; i < byRow.size(); ++i) {
        byCol[i] = {byRow[i].minor, byRow[i].major, byRow[i].index};
    }
    std::sort(byCol.begin(), byCol.end(), cornerBefore);
}

// Two triangles for a leaf with four vertices on its sides; a fan from a new centre vertex through every vertex on
// its sides (the corners of finer neighbours) for the others, so shared edges match exactly.
void triangulateLeaves(const std::vector<Cell>& leaves, const std::vector<Corner>& byRow,
                       const std::vector<Corner>& byCol, int imageW, int imageH, ForwardGrid& g)
{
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
        g.uv.emplace_back(std::clamp(mx, 0.0, static_cast<double>(imageW)),
                          std::clamp(my, 0.0, static_cast<double>(imageH)));
        for (std::size_t i = 0; i < ring.size(); ++i) {
            g.indices.insert(g.indices.end(), {ring[i], ring[(i + 1) % ring.size()], m});
        }
    }
}

} // namespace

ForwardGrid makeAdaptiveLattice(int imageW, int imageH, int canvasW, int canvasH, const Placement& placement,
                                const GridOptions& options, int marginLevel,
                                const std::vector<const TranslationField*>& fields)
{
    const double s = std::max(options.spacing, 0.25);
    const double coarse = 16.0 * s;
    // Cells touching a source simplex are split at least down to nearSize.
    const SplitLimits limits{0.5 * options.tolerance, s / 4.0, 4.0 * s};
    std::vector<double> xs, ys;
    if (options.border == Border::Transparent) {
        xs = adaptiveRootLines(imageW, s, coarse, 0, 0);
        ys = adaptiveRootLines(imageH, s, coarse, 0, 0);
    } else {
        const LatticeReach r = clampedReach(imageW, imageH, canvasW, canvasH, placement, s, marginLevel);
        xs = adaptiveRootLines(imageW, s, coarse, r.left, r.right);
        ys = adaptiveRootLines(imageH, s, coarse, r.top, r.bottom);
    }
    std::vector<Cell> roots;
    for (std::size_t j = 0; j + 1 < ys.size(); ++j) {
        for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
            roots.push_back({xs[i], ys[j], xs[i + 1], ys[j + 1]});
        }
    }
    std::vector<Cell> leaves =
        refineCells(std::move(roots), fields, placement.forward(), limits, featureProbes(fields, placement));
    std::sort(leaves.begin(), leaves.end(),
              [](const Cell& a, const Cell& b) { return a.y0 != b.y0 ? a.y0 < b.y0 : a.x0 < b.x0; });

    ForwardGrid g;
    g.generation = nextGeneration();
    g.cols = static_cast<int>(leaves.size());
    g.rows = 0;
    std::vector<Corner> byRow, byCol;
    numberCorners(leaves, imageW, imageH, g, byRow, byCol);
    triangulateLeaves(leaves, byRow, byCol, imageW, imageH, g);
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
