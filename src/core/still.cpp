#include "core/still.h"

#include "core/field_cache.h"
#include "core/parallel.h"

#include <algorithm>
#include <glm/common.hpp>

namespace simplicia {

namespace {

// How far (canvas px) a merged block's triangles may carry a lattice vertex from where the field moved it.
constexpr double kStillTolerance = 0.1;

// The field at the listed vertices, written into `moved`: evaluateFieldFast over both cores, each worker gathering
// and scattering its own chunks (no copy of the whole list's positions is made).
void evaluateAt(std::span<const std::uint32_t> vertices, std::span<const Vec2> placed,
                const std::vector<SimplexPair>& pairs, std::span<Vec2> moved)
{
    constexpr std::size_t kChunk = 16384; // gathered at a time (256 KiB of positions)
    parallelFor(
        vertices.size(),
        [&](std::size_t begin, std::size_t end) {
            std::vector<Vec2> in, out;
            for (std::size_t b = begin; b < end; b += kChunk) {
                const std::size_t n = std::min(kChunk, end - b);
                in.resize(n);
                out.resize(n);
                for (std::size_t k = 0; k < n; ++k) {
                    in[k] = placed[vertices[b + k]];
                }
                evaluateFieldFast(in, pairs, out);
                for (std::size_t k = 0; k < n; ++k) {
                    moved[vertices[b + k]] = out[k];
                }
            }
        },
        4096);
}

// The affine map of the rest triangle (p0, p1, p2) onto (q0, q1, q2), applied to rest points.
struct Affine {
    Vec2 o, dx, dy; // q = o + dx * x + dy * y
    Affine(Vec2 p0, Vec2 p1, Vec2 p2, Vec2 q0, Vec2 q1, Vec2 q2)
    {
        const Vec2 e1 = p1 - p0, e2 = p2 - p0;
        const double det = e1.x * e2.y - e1.y * e2.x;
        const double inv = det != 0.0 ? 1.0 / det : 0.0;
        // (x, y) -> barycentric (s, t) along e1, e2: s = ((x - p0) x e2) / det, t = (e1 x (x - p0)) / det.
        const Vec2 f1 = q1 - q0, f2 = q2 - q0;
        dx = (f1 * e2.y - f2 * e1.y) * inv;
        dy = (f2 * e1.x - f1 * e2.x) * inv;
        o = q0 - dx * p0.x - dy * p0.y;
    }
    Vec2 operator()(Vec2 p) const { return o + dx * p.x + dy * p.y; }
};

// The grid over a rectilinear lattice: aligned blocks of 2^k x 2^k cells (k <= kTop), tried from the largest down.
// A block is kept whole when its own two triangles (split along the cells' diagonal) carry the lattice vertices of a
// 5 x 5 pattern over it (every vertex, for blocks of up to 4 x 4 cells) to within `tol` of where the field moves
// them, its texture coordinates are affine over it (it straddles no image edge, where they are clamped) and no
// source vertex or edge midpoint lies within its own size of it (so that a small feature is not missed between the
// samples: such blocks are split down to 4 x 4 cells). The field is evaluated only at the vertices the tests and the
// triangles need, level by level in parallel batches. A block with smaller neighbours is fanned from its centre
// vertex through every vertex on its sides that a neighbour uses, so the grid keeps no T-junction; blocks are
// listed in the order of their first cell (row by row), as a uniform lattice lists its cells. Vertices no triangle
// uses keep their placed position.
void mergeLattice(ForwardGrid& g, std::span<const Vec2> placed, std::vector<std::uint8_t>& known,
                  const std::vector<SimplexPair>& pairs, int imageW, int imageH, double tol)
{
    constexpr int kTop = 4;
    const int cols = g.cols, rows = g.rows;
    const std::size_t stride = static_cast<std::size_t>(cols) + 1;
    const auto vertex = [&](int i, int j) {
        return static_cast<std::uint32_t>(static_cast<std::size_t>(j) * stride + static_cast<std::size_t>(i));
    };
    // Evaluates the field at the listed vertices not known yet.
    std::vector<std::uint32_t> want, todo;
    const auto evaluate = [&] {
        todo.clear();
        for (const std::uint32_t v : want) {
            if (!known[v]) {
                known[v] = 1;
                todo.push_back(v);
            }
        }
        evaluateAt(todo, placed, pairs, g.moved);
        want.clear();
    };
    // Source vertices and edge midpoints on the canvas, with the distance over which their kernel's weight changes
    // (exp: mu; hermite: mu / 2; beier-neely: a / b, the log-weight's slope at the simplex): a block within its own
    // size of one is split when its pattern's samples are more than half that distance apart, so that the tests see
    // any bend the feature makes.
    struct Mark {
        Vec2 at;
        double scale;
    };
    std::vector<Mark> marks;
    for (const SimplexPair& pr : pairs) {
        const WeightKernel& w = pr.weight;
        const double scale = w.kind == KernelKind::Exp       ? w.mu
                             : w.kind == KernelKind::Hermite ? 0.5 * w.mu
                                                             : w.a / std::max(w.b, 1e-9);
        const int n = vertexCount(pr.source.kind);
        for (int k = 0; k < n; ++k) {
            marks.push_back({pr.source.v[k], scale});
            if (n > 1) {
                marks.push_back({(pr.source.v[k] + pr.source.v[(k + 1) % n]) * 0.5, scale});
            }
        }
    }
    struct Block {
        int i, j, k;
    };
    std::vector<std::int8_t> leaf(static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows), -1);
    std::vector<Block> candidates, next;
    for (int j = 0; j < rows; j += 1 << kTop) {
        for (int i = 0; i < cols; i += 1 << kTop) {
            candidates.push_back({i, j, kTop});
        }
    }
    std::vector<std::uint8_t> testable;
    for (int k = kTop; k >= 1; --k) {
        const int n = 1 << k;
        const int step = std::max(1, n / 4);
        // Which blocks are tested (in parallel: the marks are tested against every block), then the pattern vertices
        // they need.
        testable.assign(candidates.size(), 0);
        parallelFor(
            candidates.size(),
            [&](std::size_t begin, std::size_t end) {
                for (std::size_t b = begin; b < end; ++b) {
                    const Block& blk = candidates[b];
                    if (blk.i + n > cols || blk.j + n > rows) {
                        continue; // past the lattice's last line: only smaller blocks fit
                    }
                    const Vec2 r0 = g.rest[vertex(blk.i, blk.j)], r1 = g.rest[vertex(blk.i + n, blk.j + n)];
                    const auto straddles = [](double lo, double hi, double edge) { return lo < edge && edge < hi; };
                    if (straddles(r0.x, r1.x, 0.0) || straddles(r0.x, r1.x, imageW) || straddles(r0.y, r1.y, 0.0) ||
                        straddles(r0.y, r1.y, imageH)) {
                        continue;
                    }
                    if (k > 2) {
                        Vec2 lo = placed[vertex(blk.i, blk.j)], hi = lo;
                        for (const Vec2 c : {placed[vertex(blk.i + n, blk.j)], placed[vertex(blk.i + n, blk.j + n)],
                                             placed[vertex(blk.i, blk.j + n)]}) {
                            lo = glm::min(lo, c);
                            hi = glm::max(hi, c);
                        }
                        const Vec2 size = hi - lo;
                        const double sampleGap = std::max(size.x, size.y) * step / n; // canvas px between samples
                        lo -= size;
                        hi += size;
                        const bool near = std::any_of(marks.begin(), marks.end(), [&](const Mark& m) {
                            return sampleGap > 0.5 * m.scale && m.at.x >= lo.x && m.at.x <= hi.x && m.at.y >= lo.y &&
                                   m.at.y <= hi.y;
                        });
                        if (near) {
                            continue;
                        }
                    }
                    testable[b] = 1;
                }
            },
            64);
        for (std::size_t b = 0; b < candidates.size(); ++b) {
            if (testable[b] != 0) {
                const Block& blk = candidates[b];
                for (int y = blk.j; y <= blk.j + n; y += step) {
                    for (int x = blk.i; x <= blk.i + n; x += step) {
                        want.push_back(vertex(x, y));
                    }
                }
            }
        }
        evaluate();
        next.clear();
        // Which tested blocks the field keeps whole (in parallel; `testable` then says whether each block is whole),
        // then the leaves and the next level's candidates.
        const double tol2 = tol * tol;
        parallelFor(
            candidates.size(),
            [&](std::size_t begin, std::size_t end) {
                for (std::size_t b = begin; b < end; ++b) {
                    if (testable[b] == 0) {
                        continue;
                    }
                    const Block& blk = candidates[b];
                    const std::uint32_t tl = vertex(blk.i, blk.j), tr = vertex(blk.i + n, blk.j),
                                        br = vertex(blk.i + n, blk.j + n), bl = vertex(blk.i, blk.j + n);
                    const Vec2 r0 = g.rest[tl], r1 = g.rest[br];
                    const Affine upper(g.rest[tl], g.rest[tr], g.rest[br], g.moved[tl], g.moved[tr], g.moved[br]);
                    const Affine lower(g.rest[tl], g.rest[br], g.rest[bl], g.moved[tl], g.moved[br], g.moved[bl]);
                    bool whole = true;
                    for (int y = blk.j; y <= blk.j + n && whole; y += step) {
                        for (int x = blk.i; x <= blk.i + n; x += step) {
                            const std::uint32_t v = vertex(x, y);
                            const Vec2 p = g.rest[v];
                            const bool up = (p.x - r0.x) * (r1.y - r0.y) - (p.y - r0.y) * (r1.x - r0.x) >= 0.0;
                            const Vec2 d = (up ? upper : lower)(p)-g.moved[v];
                            if (!(d.x * d.x + d.y * d.y <= tol2)) {
                                whole = false;
                                break;
                            }
                        }
                    }
                    testable[b] = whole ? 1 : 0;
                }
            },
            64);
        for (std::size_t b = 0; b < candidates.size(); ++b) {
            const Block& blk = candidates[b];
            const bool whole = testable[b] != 0;
            if (whole) {
                leaf[static_cast<std::size_t>(blk.j) * static_cast<std::size_t>(cols) +
                     static_cast<std::size_t>(blk.i)] = static_cast<std::int8_t>(k);
                continue;
            }
            const int h = n / 2;
            for (const Block c : {Block{blk.i, blk.j, k - 1}, Block{blk.i + h, blk.j, k - 1},
                                  Block{blk.i, blk.j + h, k - 1}, Block{blk.i + h, blk.j + h, k - 1}}) {
                if (c.i < cols && c.j < rows) {
                    next.push_back(c);
                }
            }
        }
        std::swap(candidates, next);
    }
    for (const Block& c : candidates) { // single cells
        leaf[static_cast<std::size_t>(c.j) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c.i)] = 0;
        for (const std::uint32_t v :
             {vertex(c.i, c.j), vertex(c.i + 1, c.j), vertex(c.i + 1, c.j + 1), vertex(c.i, c.j + 1)}) {
            want.push_back(v);
        }
    }
    evaluate();
    // The vertices some leaf has as a corner: a larger leaf passes through those on its sides.
    std::vector<std::uint8_t> corner(g.rest.size(), 0);
    for (int j = 0; j < rows; ++j) {
        for (int i = 0; i < cols; ++i) {
            const int k =
                leaf[static_cast<std::size_t>(j) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(i)];
            if (k < 0) {
                continue;
            }
            const int n = 1 << k;
            corner[vertex(i, j)] = corner[vertex(i + n, j)] = corner[vertex(i + n, j + n)] = corner[vertex(i, j + n)] =
                1;
        }
    }
    std::vector<std::uint32_t> indices;
    indices.reserve(static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows) * 2); // a third of uniform's
    std::vector<std::uint32_t> ring;
    for (int j = 0; j < rows; ++j) {
        for (int i = 0; i < cols; ++i) {
            const int k =
                leaf[static_cast<std::size_t>(j) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(i)];
            if (k < 0) {
                continue;
            }
            const int n = 1 << k;
            const std::uint32_t tl = vertex(i, j), tr = vertex(i + n, j), br = vertex(i + n, j + n),
                                bl = vertex(i, j + n);
            // The ring of used vertices, clockwise on screen from the top left (the cells' own winding).
            ring.clear();
            for (int x = i; x < i + n; ++x) {
                if (corner[vertex(x, j)]) {
                    ring.push_back(vertex(x, j));
                }
            }
            for (int y = j; y < j + n; ++y) {
                if (corner[vertex(i + n, y)]) {
                    ring.push_back(vertex(i + n, y));
                }
            }
            for (int x = i + n; x > i; --x) {
                if (corner[vertex(x, j + n)]) {
                    ring.push_back(vertex(x, j + n));
                }
            }
            for (int y = j + n; y > j; --y) {
                if (corner[vertex(i, y)]) {
                    ring.push_back(vertex(i, y));
                }
            }
            if (ring.size() == 4) { // no neighbour's vertex on its sides: the block's own two triangles
                indices.insert(indices.end(), {tl, tr, br, tl, br, bl});
                continue;
            }
            const std::uint32_t centre = vertex(i + n / 2, j + n / 2); // on the block's pattern: known
            for (std::size_t r = 0; r < ring.size(); ++r) {
                indices.insert(indices.end(), {centre, ring[r], ring[(r + 1) % ring.size()]});
            }
        }
    }
    g.indices = std::move(indices);
    for (std::size_t v = 0; v < g.moved.size(); ++v) {
        if (!known[v]) {
            g.moved[v] = placed[v];
        }
    }
}

} // namespace

StillGrid buildStillGrid(const Project& project, const ProjectImages& images, const ImageLayer& layer)
{
    const auto index = static_cast<std::size_t>(layer.imageIndex);
    const Image& image = images.images[index];
    const Placement placement = project.images[index].placement.value_or(Placement{});
    const GridOptions options{project.defaults.gridSpacing, project.defaults.border, GridKind::Uniform, 0.25};
    const Similarity toCanvas = placement.forward();
    StillGrid s;
    std::vector<std::uint8_t> known;
    for (int level = 0;; ++level) {
        s.grid = makeGridLattice(image.width, image.height, images.canvas.width, images.canvas.height, placement,
                                 options, level, LatticeCells::None); // mergeLattice lists the triangles
        s.placed.resize(s.grid.rest.size());
        for (std::size_t i = 0; i < s.placed.size(); ++i) {
            s.placed[i] = toCanvas.apply(s.grid.rest[i]);
        }
        s.grid.moved.assign(s.placed.size(), Vec2(0.0));
        known.assign(s.placed.size(), 0);
        if (options.border == Border::Transparent || level >= kMaxMarginLevel) {
            break;
        }
        // The boundary alone decides whether the margin covers the canvas.
        evaluateAt(s.grid.boundary, s.placed, layer.pairs, s.grid.moved);
        for (const std::uint32_t v : s.grid.boundary) {
            known[v] = 1;
        }
        if (gridCoversCanvas(s.grid, images.canvas.width, images.canvas.height)) {
            break;
        }
    }
    mergeLattice(s.grid, s.placed, known, layer.pairs, image.width, image.height, kStillTolerance);
    return s;
}

} // namespace simplicia
