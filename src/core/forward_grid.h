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
    int cols = 0;
    int rows = 0;
    std::vector<Vec2> rest;  ///< rest positions in the image's pixels (may lie outside the image in the margin)
    std::vector<Vec2> uv;    ///< texture coordinates in the image's pixels, clamped to [0, w] x [0, h]
    std::vector<Vec2> moved; ///< canvas positions after placement and field
    std::vector<std::uint32_t> indices; ///< 3 per triangle, in draw order

    std::size_t vertexCount() const { return rest.size(); }
    std::size_t triangleCount() const { return indices.size() / 3; }
};

struct GridOptions {
    double spacing = 4.0;          ///< vertex spacing in image pixels
    Border border = Border::Clamp; ///< clamp: extend past the image so the moved margin covers the canvas
};

/// Builds the grid for one image of size (imageW, imageH) placed on a canvas of (canvasW, canvasH), and moves it
/// through `placement` and then `field` (which works in canvas space). With Border::Clamp the rest grid covers
/// the image plus a margin, grown until the moved grid's boundary lies outside the canvas (at most 4 doublings);
/// with Border::Transparent it covers the image exactly.
ForwardGrid buildForwardGrid(int imageW, int imageH, int canvasW, int canvasH, const Placement& placement,
                             const TranslationField& field, const GridOptions& options);

/// The rest lattice alone (rest, uv, indices; `moved` empty). marginLevel k multiplies the clamp margin by 2^k.
ForwardGrid makeGridLattice(int imageW, int imageH, int canvasW, int canvasH, const Placement& placement,
                            const GridOptions& options, int marginLevel);
inline constexpr int kMaxMarginLevel = 4;

/// True when every boundary vertex of the moved grid lies outside the open canvas rectangle, so the moved
/// margin covers the canvas (used with Border::Clamp).
bool gridCoversCanvas(const ForwardGrid& grid, int canvasW, int canvasH);

/// Re-evaluates `moved` for a new field over the same rest lattice.
void moveGrid(ForwardGrid& grid, const Placement& placement, const TranslationField& field);

/// Number of triangles whose moved orientation is opposite to (or collapsed from) their rest orientation.
std::int64_t countFoldedTriangles(const ForwardGrid& grid);

} // namespace simplicia
