#pragma once
// Internal to simplicia_core: what the uniform lattice (forward_grid.cpp) and the adaptive one
// (adaptive_lattice.cpp) share.
#include "core/project.h"

#include <cstdint>
#include <vector>

namespace simplicia {

/// Offsets of margin lattice lines beyond an image edge, reaching at least `extent`: `spacing` apart for the first
/// cells, then growing by 1.5x, so a large margin costs few vertices. The lattice is a tensor product of its
/// lines, so non-uniform spacing leaves no T-junctions.
std::vector<double> marginOffsets(double extent, double spacing);

/// A fresh ForwardGrid::generation, unique in the process.
std::uint64_t nextGeneration();

/// How far a clamped rest lattice reaches beyond each edge of the image, in image pixels: past the canvas's
/// preimage under the placement (the rest grid must at least cover what the canvas sees of the image), by the
/// margin of `marginLevel` (the margin doubles per level).
struct LatticeReach {
    double left = 0.0, right = 0.0, top = 0.0, bottom = 0.0;
};

LatticeReach clampedReach(int imageW, int imageH, int canvasW, int canvasH, const Placement& placement, double spacing,
                          int marginLevel);

} // namespace simplicia
