#pragma once
// The one-off still's grid (docs/performance.md, "A single still"): what renderFrameCpu without a WarpCache, and the
// GL renderer's render() of a single frame, draw a forward-mapped layer on.
#include "core/forward_grid.h"
#include "core/frame.h"

#include <vector>

namespace simplicia {

/// A grid built for one frame and dropped after it.
struct StillGrid {
    ForwardGrid grid;         ///< rest, uv, indices, and `moved` through the field
    std::vector<Vec2> placed; ///< the rest positions carried onto the canvas by the placement (the field's input)
};

/// The grid of `layer` for a single still, over the uniform lattice of the project's grid spacing (makeGridLattice;
/// with `border: clamp` its margin grows, as WarpCache's does, until the moved boundary lies outside the canvas): its
/// cells merged, from blocks of 16 x 16 cells down, into aligned blocks whose two triangles carry a 5 x 5 pattern of
/// lattice vertices over them (every vertex, up to 4 x 4 cells) within 0.1 px of the field, that straddle no image
/// edge and that lie no nearer a source vertex or edge midpoint than their own size where the pattern's samples are
/// more than half the feature's kernel scale apart (exp: mu, hermite: mu / 2, beier-neely: a / b; so that no bend a
/// sharp feature makes falls between samples); blocks are fanned through their
/// smaller neighbours' corners, so there are no T-junctions. The field is evaluated directly (evaluateFieldFast, the
/// vectorised float path, within 0.01 px of the exact field as the cache's is, split over the cores) and only where
/// those tests and the triangles need it. No field cache: a clip's first frame pays for one so that later frames are a
/// weighted sum; a still would only pay. tests/core/test_still.cpp compares the pictures with the cached path's and
/// checks the tiling. Forward mapping only; vertices no triangle uses keep their placed position in `moved`.
StillGrid buildStillGrid(const Project& project, const ProjectImages& images, const ImageLayer& layer);

} // namespace simplicia
