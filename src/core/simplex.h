#pragma once
// Simplices, distances to them and the per-pair maps of ARCHITECTURE.md §1.
// Coordinates are continuous pixel units: origin top-left, x right, y down, pixel centres at +0.5.
#include <glm/vec2.hpp>

#include <array>
#include <string_view>

namespace simplicia {

using Vec2 = glm::dvec2;

enum class SimplexKind { Point = 1, Line = 2, Triangle = 3 };

constexpr int vertexCount(SimplexKind kind)
{
    return static_cast<int>(kind);
}
std::string_view simplexKindName(SimplexKind kind);
bool parseSimplexKind(std::string_view name, SimplexKind& out);

/// Minimum size of a source simplex: shorter lines and smaller triangles are degenerate.
inline constexpr double kMinLineLength = 1e-6;   // px
inline constexpr double kMinTriangleArea = 1e-6; // px^2

/// A point (v[0]), a segment (v[0], v[1]) or a triangle (v[0], v[1], v[2]); unused vertices are ignored.
struct Simplex {
    SimplexKind kind = SimplexKind::Point;
    std::array<Vec2, 3> v{};

    bool operator==(const Simplex&) const = default;
};

/// perp(a, b) = (-b, a): a quarter turn, clockwise on screen since y points down.
inline Vec2 perp(Vec2 a)
{
    return {-a.y, a.x};
}
inline double cross(Vec2 a, Vec2 b)
{
    return a.x * b.y - a.y * b.x;
}

/// Twice the signed area (positive when v0, v1, v2 run counter-clockwise in x-right/y-up terms).
double signedArea2(Vec2 a, Vec2 b, Vec2 c);

/// The length L used by the beier-neely weight: a line's length, a triangle's longest edge, 1 for a point.
double simplexLength(const Simplex& s);

/// Empty when the simplex is a usable source; otherwise what is wrong ("line shorter than 1e-6 px").
std::string_view validateSource(const Simplex& s);

/// Euclidean distance from x to the closed point / segment / triangle (0 inside a triangle).
double distanceToPoint(Vec2 p, Vec2 x);
double distanceToSegment(Vec2 p, Vec2 q, Vec2 x);
double distanceToTriangle(Vec2 a, Vec2 b, Vec2 c, Vec2 x);
double distanceToSimplex(const Simplex& s, Vec2 x);

/// x'_k(x) for one pair, evaluated directly from the two simplices (the reference form; TranslationField caches).
///   point:    x + (p1 - p0)
///   line:     Beier–Neely: u = (x-P)·(Q-P)/|Q-P|^2, v = (x-P)·perp(Q-P)/|Q-P|,
///             x' = P' + u (Q'-P') + v perp(Q'-P')/|Q'-P'|   (a degenerate target keeps the source's direction)
///   triangle: the affine map carrying the source triangle onto the target one.
Vec2 mapPair(const Simplex& source, const Simplex& target, Vec2 x);

} // namespace simplicia
