#pragma once
// Evaluating tracks at a time t (project-format.md, "How a track arrives at a key").
#include "core/project.h"

#include <vector>

namespace simplicia {

/// The feature's source on `imageId` at time t (Feature::sourceAt: t matters only for a source keyed over time)
/// carried onto the canvas by that image's placement; empty if none.
std::vector<Vec2> sourceOnCanvas(const Project& project, const Feature& feature, const std::string& imageId,
                                 double t = 0.0);

/// The canvas vertices a key stands for at time t (`points`, or `from` an image's source at t carried onto the
/// canvas: a key `from` a video image follows the footage).
std::vector<Vec2> keyGeometry(const Project& project, const Feature& feature, const GeometryKey& key, double t = 0.0);

/// The feature's target vertices at t. An anchor (no keys) holds its source on the first listed image that has one.
/// Before the first key and after the last the track holds. A segment whose key says `motion: rigid` (lines and
/// triangles) travels as a similarity about its centroid plus the remaining shape change (see rigidLine,
/// rigidTriangle); a rigid triangle segment between opposite orientations falls back to vertex motion.
std::vector<Vec2> evaluateTarget(const Project& project, const Feature& feature, double t);

/// The rotation of the feature's target at t from `source` (its canvas vertices on one image), in radians, whole turns
/// included: the principal rotation from the source to the first key, then each segment's turn as the track travels
/// it (a rigid segment's spin included), up to t. Lines by their direction; triangles by the rotation of the polar
/// decomposition of the map between their edges. 0 for points and anchors.
double targetTurn(const Project& project, const Feature& feature, const std::vector<Vec2>& source, double t);

/// Whether the feature has no target track (it holds its source).
inline bool isAnchor(const Feature& f)
{
    return f.target.empty() && f.plainTarget.empty();
}

/// Holds each target track of plain keys flat (Feature::plainTarget): 8 + 16 n bytes a key instead of about 130,
/// and its turns summed once instead of on every frame. For rendering a clip keyed on every frame; the picture is
/// the same (evaluateTarget exactly, targetTurn to the rounding of a sum in another order).
void compactTargets(Project& project);

/// The interpolation weight profile of one segment: normalised time s in [0, 1] -> eased s.
double easeProfile(Interp interp, double s);

/// Generic value track: keys (times, values of equal length, interp of the segment arriving at each key).
/// `smooth` is non-uniform Catmull–Rom with tangents m_i = (p_{i+1} - p_{i-1}) / (t_{i+1} - t_{i-1}),
/// one-sided at the ends.
std::vector<double> interpolateValues(const std::vector<double>& times, const std::vector<std::vector<double>>& values,
                                      const std::vector<Interp>& interps, double t);

/// The turn of a rigid segment, in radians, from direction angle `from` to `to` (y-down coordinates, so positive is
/// clockwise on screen): the shortest way, in (-pi, pi] (exactly half a turn goes +pi), plus 2 pi * spin.
double rigidTurn(double from, double to, int spin);

/// Polar decomposition of a 2x2 linear map with positive determinant, M = R(angle) * S: `angle` in (-pi, pi]
/// (y-down, clockwise on screen), S symmetric positive definite (s00, s01 = s10, s11). False when det M <= 0.
struct PolarParts {
    double angle = 0.0;
    double s00 = 1.0;
    double s01 = 0.0;
    double s11 = 1.0;
};
bool polarDecompose(double m00, double m01, double m10, double m11, PolarParts& out);

} // namespace simplicia
