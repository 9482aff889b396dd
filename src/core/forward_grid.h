#pragma once
// The forward-mapped grid of ARCHITECTURE.md §1: a regular grid over an image (plus a margin), whose vertices
// are moved by the field while their texture coordinates stay at rest.
#include "core/project.h"
#include "core/translation_field.h"

#include <cstdint>
#include <vector>

namespace simplicia {

/// A (cols+1) x (rows+1) lattice of vertices. Vertex (i, j) is at index j * (cols+1) + i.
/// Each cell is two triangles; triangles are listed row by row, left to right (the rest order that
/// fold-overs are drawn in).
struct ForwardGrid {
    int cols = 0;                 ///< uniform lattice: cells across; adaptive: number of leaf cells
    int rows = 0;                 ///< uniform lattice: cells down; adaptive: 0
    std::uint64_t generation = 0; ///< a new value for every lattice built, so renderers know when to re-upload
    std::vector<Vec2> rest;       ///< rest positions in the image's pixels (may lie outside the image in the margin)
    std::vector<Vec2> uv;         ///< texture coordinates in the image's pixels, clamped to [0, w] x [0, h]
    std::vector<Vec2> moved;      ///< canvas positions after placement and field
    std::vector<std::uint32_t> indices;  ///< 3 per triangle, in draw order
    std::vector<std::uint32_t> boundary; ///< the vertices on the lattice's outer boundary

    std::size_t vertexCount() const { return rest.size(); }
    std::size_t triangleCount() const { return indices.size() / 3; }
};

enum class GridKind { Uniform, Adaptive };

struct GridOptions {
    double spacing = 4.0;          ///< vertex spacing in image pixels (adaptive: the finest cells' usual size)
    Border border = Border::Clamp; ///< clamp: extend past the image so the moved margin covers the canvas
    GridKind kind = GridKind::Uniform;
    double tolerance = 0.25; ///< adaptive: bound on |interpolated moved position - field| in canvas px
};

/// An error-bounded adaptive lattice: cells of up to 16 x spacing, split in four while the piecewise-linear
/// interpolation of any of `fields` over the cell's two triangles misses the field by more than
/// tolerance / 2 on a 5x5 sample pattern, down to spacing / 4; cells within their own size of a source vertex
/// or edge midpoint are split down to 4 x spacing, so that no feature falls between samples. Cells
/// with finer neighbours are fanned from their centre through every vertex on their sides, so there are no
/// T-junctions. Leaves are ordered by rest position (y, then x), as folds are drawn. The fields work in canvas
/// space; rest points are carried there by `placement`.
ForwardGrid makeAdaptiveLattice(int imageW, int imageH, int canvasW, int canvasH, const Placement& placement,
                                const GridOptions& options, int marginLevel,
                                const std::vector<const TranslationField*>& fields);

/// Builds the grid for one image of size (imageW, imageH) placed on a canvas of (canvasW, canvasH), and moves it
/// through `placement` and then `field` (which works in canvas space). With Border::Clamp the rest grid covers
/// the image plus a margin, grown until the moved grid's boundary lies outside the canvas (at most 4 doublings);
/// with Border::Transparent it covers the image exactly.
ForwardGrid buildForwardGrid(int imageW, int imageH, int canvasW, int canvasH, const Placement& placement,
                             const TranslationField& field, const GridOptions& options);

/// Whether a lattice lists its cells' triangles: the one-off still's grid (still.h) makes its own and skips them.
enum class LatticeCells { Triangles, None };

/// The rest lattice alone (rest, uv, indices; `moved` empty). marginLevel k multiplies the clamp margin by 2^k.
/// With LatticeCells::None `indices` stays empty (the boundary is listed).
ForwardGrid makeGridLattice(int imageW, int imageH, int canvasW, int canvasH, const Placement& placement,
                            const GridOptions& options, int marginLevel, LatticeCells cells = LatticeCells::Triangles);
inline constexpr int kMaxMarginLevel = 4;

/// The box of image points the canvas shows under `placement` (the preimages of its four corners), image pixels.
struct ImageBox {
    double minX = 0.0, minY = 0.0, maxX = 0.0, maxY = 0.0;
};
ImageBox canvasPreimage(int canvasW, int canvasH, const Placement& placement);

/// The tensor product of the lines xs and ys (strictly increasing, image pixels): vertex (i, j) at j * xs.size() + i,
/// uv clamped to the image, cells split along their (i,j)-(i+1,j+1) diagonal, listed row by row (`moved` empty).
ForwardGrid makeRectilinearLattice(const std::vector<double>& xs, const std::vector<double>& ys, int imageW, int imageH,
                                   LatticeCells cells = LatticeCells::Triangles);

/// True when every boundary vertex of the moved grid lies outside the open canvas rectangle, so the moved
/// margin covers the canvas (used with Border::Clamp).
bool gridCoversCanvas(const ForwardGrid& grid, int canvasW, int canvasH);

/// Re-evaluates `moved` for a new field over the same rest lattice.
void moveGrid(ForwardGrid& grid, const Placement& placement, const TranslationField& field);

/// True when the triangle at indices[first..first+2] is folded: its moved orientation is opposite to (or collapsed
/// from) its rest orientation.
bool isFolded(const ForwardGrid& grid, std::size_t first);
/// Number of folded triangles (isFolded).
std::int64_t countFoldedTriangles(const ForwardGrid& grid);

} // namespace simplicia
