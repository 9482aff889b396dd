#pragma once
// One frame of a project: evaluate tracks at t, warp each image to the shared targets, blend (ARCHITECTURE.md §4).
#include "core/expected.h"
#include "core/forward_grid.h"
#include "core/image.h"
#include "core/project.h"
#include "core/translation_field.h"

#include <vector>

namespace simplicia {

/// The decoded images of a project, in project order, and the canvas they are drawn on.
struct ProjectImages {
    std::vector<Image> images;
    Canvas canvas;
};

/// Decodes every image (checking each against kMaxPixels first) and resolves the canvas.
Expected<ProjectImages> loadProjectImages(const Project& project);
/// The canvas without decoding pixels (reads image headers only when the project has no `canvas`).
Expected<Canvas> resolveCanvas(const Project& project);

/// What one image contributes to a frame: its pairs in canvas space and its blend weight.
struct ImageLayer {
    int imageIndex = 0;
    double weight = 0.0;           ///< normalised blend weight at t, > 0
    std::vector<SimplexPair> pairs; ///< sources carried onto the canvas by the placement, targets at t
};

/// Tracks at t -> the layers with non-zero weight (ARCHITECTURE.md §2).
std::vector<ImageLayer> frameLayers(const Project& project, double t);

/// The normalised blend weights of all images at t (project-format.md `blend`).
std::vector<double> blendWeights(const Project& project, double t);

struct FrameStats {
    std::int64_t triangles = 0;
    std::int64_t folded = 0;
};

/// The CPU renderer (the reference twin of the GL one, and the fallback). Output: premultiplied RGBA, canvas size,
/// composited over the background.
Image renderFrameCpu(const Project& project, const ProjectImages& images, double t, FrameStats* stats = nullptr);

} // namespace simplicia
