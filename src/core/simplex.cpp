#include "core/simplex.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace simplicia {

std::string_view simplexKindName(SimplexKind kind)
{
    switch (kind) {
    case SimplexKind::Point:
        return "point";
    case SimplexKind::Line:
        return "line";
    case SimplexKind::Triangle:
        return "triangle";
    }
    return "?";
}

bool parseSimplexKind(std::string_view name, SimplexKind& out)
{
    if (name == "point") {
        out = SimplexKind::Point;
    } else if (name == "line") {
        out = SimplexKind::Line;
    } else if (name == "triangle") {
        out = SimplexKind::Triangle;
    } else {
        return false;
    }
    return true;
}

double signedArea2(Vec2 a, Vec2 b, Vec2 c)
{
    return cross(b - a, c - a);
}

double simplexLength(const Simplex& s)
{
    switch (s.kind) {
    case SimplexKind::Point:
        return 1.0;
    case SimplexKind::Line:
        return glm::length(s.v[1] - s.v[0]);
    case SimplexKind::Triangle:
        return std::max({glm::length(s.v[1] - s.v[0]), glm::length(s.v[2] - s.v[1]), glm::length(s.v[0] - s.v[2])});
    }
    return 1.0;
}

std::string_view validateSource(const Simplex& s)
{
    for (int i = 0; i < vertexCount(s.kind); ++i) {
        if (!std::isfinite(s.v[i].x) || !std::isfinite(s.v[i].y)) {
            return "a coordinate is not a finite number";
        }
    }
    if (s.kind == SimplexKind::Line && !(glm::length(s.v[1] - s.v[0]) >= kMinLineLength)) {
        return "degenerate line: its ends are closer than 1e-6 px";
    }
    if (s.kind == SimplexKind::Triangle && !(0.5 * std::abs(signedArea2(s.v[0], s.v[1], s.v[2])) >= kMinTriangleArea)) {
        return "degenerate triangle: its area is under 1e-6 px^2";
    }
    return {};
}

double distanceToPoint(Vec2 p, Vec2 x)
{
    return glm::length(x - p);
}

double distanceToSegment(Vec2 p, Vec2 q, Vec2 x)
{
    const Vec2 d = q - p;
    const double len2 = glm::dot(d, d);
    if (len2 <= 0.0) {
        return glm::length(x - p);
    }
    const double u = glm::dot(x - p, d) / len2;
    if (u <= 0.0) {
        return glm::length(x - p);
    }
    if (u >= 1.0) {
        return glm::length(x - q);
    }
    return std::abs(cross(d, x - p)) / std::sqrt(len2);
}

double distanceToTriangle(Vec2 a, Vec2 b, Vec2 c, Vec2 x)
{
    const double area = signedArea2(a, b, c);
    const double e0 = signedArea2(a, b, x);
    const double e1 = signedArea2(b, c, x);
    const double e2 = signedArea2(c, a, x);
    const bool inside = area > 0.0 ? (e0 >= 0.0 && e1 >= 0.0 && e2 >= 0.0) : (e0 <= 0.0 && e1 <= 0.0 && e2 <= 0.0);
    if (inside) {
        return 0.0;
    }
    return std::min({distanceToSegment(a, b, x), distanceToSegment(b, c, x), distanceToSegment(c, a, x)});
}

double distanceToSimplex(const Simplex& s, Vec2 x)
{
    switch (s.kind) {
    case SimplexKind::Point:
        return distanceToPoint(s.v[0], x);
    case SimplexKind::Line:
        return distanceToSegment(s.v[0], s.v[1], x);
    case SimplexKind::Triangle:
        return distanceToTriangle(s.v[0], s.v[1], s.v[2], x);
    }
    return 0.0;
}

Vec2 mapPair(const Simplex& source, const Simplex& target, Vec2 x)
{
    switch (source.kind) {
    case SimplexKind::Point:
        return x + (target.v[0] - source.v[0]);
    case SimplexKind::Line: {
        const Vec2 p = source.v[0];
        const Vec2 d = source.v[1] - source.v[0];
        const double len = glm::length(d);
        const double u = glm::dot(x - p, d) / (len * len);
        const double v = glm::dot(x - p, perp(d)) / len;
        const Vec2 dt = target.v[1] - target.v[0];
        const double lenT = glm::length(dt);
        const Vec2 across = lenT >= kMinLineLength ? perp(dt) / lenT : perp(d) / len;
        return target.v[0] + u * dt + v * across;
    }
    case SimplexKind::Triangle: {
        // Affine coordinates (x, y) of the point in the frame p00; p01-p00, p02-p00 (the paper's local coordinates).
        const Vec2 e1 = source.v[1] - source.v[0];
        const Vec2 e2 = source.v[2] - source.v[0];
        const Vec2 r = x - source.v[0];
        const double det = cross(e1, e2);
        const double lx = cross(r, e2) / det;
        const double ly = cross(e1, r) / det;
        return target.v[0] + lx * (target.v[1] - target.v[0]) + ly * (target.v[2] - target.v[0]);
    }
    }
    return x;
}

} // namespace simplicia
