#pragma once
// Where a frame's warp carries single canvas points: the editor starts a new pair's target there, so that adding a
// pair changes the picture as little as a pair can (its target is where the picture already shows its source).
#include "core/project.h"

#include <cstddef>
#include <span>
#include <vector>

namespace simplicia {

/// The canvas positions the warp of image `imageIndex` at time t gives the canvas points `points` (image pixels
/// carried onto the canvas by the image's placement): the forward field of the image's pairs at t (frame.h's
/// imagePairs). Mapping::Inverse draws with the inverse of that field, which agrees with it at the pairs and
/// approximately in between, so the forward field serves both. Mapping::Flow: the flow of the pairs' velocities at
/// those points (RK4, 64 steps; the lattice the renderer draws is within 0.25 px of it). An image without pairs maps
/// every point to itself.
std::vector<Vec2> warpPoints(const Project& project, std::size_t imageIndex, double t, std::span<const Vec2> points);

} // namespace simplicia
