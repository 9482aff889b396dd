#pragma once
// Evaluating tracks at a time t (project-format.md, "How a track arrives at a key").
#include "core/project.h"

#include <vector>

namespace simplicia {

/// The feature's source on `imageId` carried onto the canvas by that image's placement; empty if none.
std::vector<Vec2> sourceOnCanvas(const Project& project, const Feature& feature, const std::string& imageId);

/// The canvas vertices a key stands for (`points`, or `from` an image's source carried onto the canvas).
std::vector<Vec2> keyGeometry(const Project& project, const Feature& feature, const GeometryKey& key);

/// The feature's target vertices at t. An anchor (no keys) holds its source on the first listed image that has one.
/// Before the first key and after the last the track holds.
std::vector<Vec2> evaluateTarget(const Project& project, const Feature& feature, double t);

/// The interpolation weight profile of one segment: normalised time s in [0, 1] -> eased s.
double easeProfile(Interp interp, double s);

/// Generic value track: keys (times, values of equal length, interp of the segment arriving at each key).
/// `smooth` is non-uniform Catmull–Rom with tangents m_i = (p_{i+1} - p_{i-1}) / (t_{i+1} - t_{i-1}),
/// one-sided at the ends.
std::vector<double> interpolateValues(const std::vector<double>& times, const std::vector<std::vector<double>>& values,
                                      const std::vector<Interp>& interps, double t);

} // namespace simplicia
