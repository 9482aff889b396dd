#include "core/track.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace simplicia {

std::vector<Vec2> sourceOnCanvas(const Project& project, const Feature& feature, const std::string& imageId, double t)
{
    const ProjectImage* img = project.image(imageId);
    if (!img) {
        return {};
    }
    std::vector<Vec2> out = feature.sourceAt(imageId, t);
    const Placement placement = img->placement.value_or(Placement{});
    for (Vec2& p : out) {
        p = placement.apply(p);
    }
    return out;
}

std::vector<Vec2> keyGeometry(const Project& project, const Feature& feature, const GeometryKey& key, double t)
{
    if (!key.from.empty()) {
        return sourceOnCanvas(project, feature, key.from, t);
    }
    return key.points;
}

double easeProfile(Interp interp, double s)
{
    switch (interp) {
    case Interp::Linear:
    case Interp::Smooth:
        return s;
    case Interp::Ease:
        return s * s * (3.0 - 2.0 * s);
    case Interp::Hold:
        return s >= 1.0 ? 1.0 : 0.0;
    }
    return s;
}

std::vector<double> interpolateValues(const std::vector<double>& times, const std::vector<std::vector<double>>& values,
                                      const std::vector<Interp>& interps, double t)
{
    const std::size_t n = times.size();
    if (n == 0) {
        return {};
    }
    if (n == 1 || t <= times.front()) {
        return values.front();
    }
    if (t >= times.back()) {
        return values.back();
    }
    // Segment i-1 -> i with times[i-1] <= t < times[i].
    const std::size_t i = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
    const double t0 = times[i - 1];
    const double t1 = times[i];
    const double h = t1 - t0;
    const double s = (t - t0) / h;
    const Interp interp = interps[i];
    const std::vector<double>& p0 = values[i - 1];
    const std::vector<double>& p1 = values[i];
    std::vector<double> out(p0.size());
    if (interp != Interp::Smooth) {
        const double e = easeProfile(interp, s);
        for (std::size_t c = 0; c < out.size(); ++c) {
            out[c] = p0[c] + (p1[c] - p0[c]) * e;
        }
        return out;
    }
    // Cubic Hermite with non-uniform Catmull–Rom tangents (per unit time), one-sided at the ends.
    auto tangent = [&](std::size_t k, std::size_t c) {
        if (k == 0) {
            return (values[1][c] - values[0][c]) / (times[1] - times[0]);
        }
        if (k == n - 1) {
            return (values[n - 1][c] - values[n - 2][c]) / (times[n - 1] - times[n - 2]);
        }
        return (values[k + 1][c] - values[k - 1][c]) / (times[k + 1] - times[k - 1]);
    };
    const double s2 = s * s;
    const double s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1;
    const double h10 = s3 - 2 * s2 + s;
    const double h01 = -2 * s3 + 3 * s2;
    const double h11 = s3 - s2;
    for (std::size_t c = 0; c < out.size(); ++c) {
        out[c] = h00 * p0[c] + h10 * h * tangent(i - 1, c) + h01 * p1[c] + h11 * h * tangent(i, c);
    }
    return out;
}

double rigidTurn(double from, double to, int spin)
{
    constexpr double kTwoPi = 2.0 * std::numbers::pi;
    double d = std::remainder(to - from, kTwoPi); // [-pi, pi]
    // Exactly half a turn (up to the rounding of atan2) goes the positive way.
    if (d < -std::numbers::pi + 1e-12) {
        d += kTwoPi;
    }
    return d + kTwoPi * static_cast<double>(spin);
}

bool polarDecompose(double m00, double m01, double m10, double m11, PolarParts& out)
{
    const double det = m00 * m11 - m01 * m10;
    if (!(det > 0.0) || !std::isfinite(det)) {
        return false;
    }
    // For det > 0 the rotation of M = R S is the angle of (m00 + m11, m10 - m01).
    double angle = std::atan2(m10 - m01, m00 + m11);
    if (angle <= -std::numbers::pi) {
        angle = std::numbers::pi;
    }
    const double c = std::cos(angle);
    const double sn = std::sin(angle);
    out.angle = angle;
    out.s00 = c * m00 + sn * m10;
    out.s01 = 0.5 * ((c * m01 + sn * m11) + (-sn * m00 + c * m10));
    out.s11 = -sn * m01 + c * m11;
    return true;
}

namespace {

Vec2 centroid(const std::vector<Vec2>& v)
{
    Vec2 c(0.0);
    for (const Vec2& p : v) {
        c += p;
    }
    return c / static_cast<double>(v.size());
}

// The keys a rigid segment (prev = i - 1 -> i) needs: its two ends, and for `smooth` their neighbours, so that the
// Catmull–Rom tangents at both ends are those of the whole track (interpolateValues' scheme).
struct LocalKeys {
    std::vector<double> times;
    std::vector<std::vector<double>> values;
    std::vector<Interp> interps;
};

int spinOf(const GeometryKey& key)
{
    return key.motion == Motion::Rigid ? key.spin : 0;
}

// Line parameters: midpoint, log length and the unwrapped angle, chained from key i - 1's own direction.
std::vector<Vec2> rigidLine(const std::vector<double>& times, const std::vector<std::vector<Vec2>>& geom,
                            const std::vector<GeometryKey>& keys, std::size_t i, double t, double* turn = nullptr)
{
    const std::size_t n = times.size();
    const bool smooth = keys[i].interp == Interp::Smooth;
    const std::size_t lo = (smooth && i >= 2) ? i - 2 : i - 1;
    const std::size_t hi = (smooth && i + 1 < n) ? i + 1 : i;
    auto angleOf = [&](std::size_t k) {
        const Vec2 d = geom[k][1] - geom[k][0];
        return std::atan2(d.y, d.x);
    };
    std::vector<double> theta(n, 0.0);
    theta[i - 1] = angleOf(i - 1);
    theta[i] = theta[i - 1] + rigidTurn(angleOf(i - 1), angleOf(i), spinOf(keys[i]));
    if (hi > i) {
        theta[hi] = theta[i] + rigidTurn(angleOf(i), angleOf(hi), spinOf(keys[hi]));
    }
    if (lo < i - 1) {
        theta[lo] = theta[i - 1] - rigidTurn(angleOf(lo), angleOf(i - 1), spinOf(keys[i - 1]));
    }
    LocalKeys local;
    for (std::size_t k = lo; k <= hi; ++k) {
        const Vec2 mid = 0.5 * (geom[k][0] + geom[k][1]);
        const double len = std::max(glm::length(geom[k][1] - geom[k][0]), kMinLineLength);
        local.times.push_back(times[k]);
        local.values.push_back({mid.x, mid.y, std::log(len), theta[k]});
        local.interps.push_back(keys[k].interp);
    }
    const std::vector<double> p = interpolateValues(local.times, local.values, local.interps, t);
    if (turn) {
        *turn = p[3] - theta[i - 1];
    }
    const Vec2 mid(p[0], p[1]);
    const Vec2 half = 0.5 * std::exp(p[2]) * Vec2(std::cos(p[3]), std::sin(p[3]));
    return {mid - half, mid + half};
}

// Triangle parameters relative to key i - 1 (the base): the affine map from the base to key k, M = R(theta) S by
// polar decomposition, with theta unwrapped along the keys; the centroid moves on its own. Empty when the segment
// itself is a reflection or degenerate (the caller falls back to vertex motion); a neighbour that is one is left
// out, which makes the tangent there one-sided.
std::optional<std::vector<Vec2>> rigidTriangle(const std::vector<double>& times,
                                               const std::vector<std::vector<Vec2>>& geom,
                                               const std::vector<GeometryKey>& keys, std::size_t i, double t,
                                               double* turn = nullptr)
{
    const std::size_t n = times.size();
    const std::vector<Vec2>& base = geom[i - 1];
    const Vec2 e1 = base[1] - base[0];
    const Vec2 e2 = base[2] - base[0];
    const double det = e1.x * e2.y - e2.x * e1.y;
    if (!(std::abs(det) > kMinTriangleArea)) {
        return std::nullopt;
    }
    // inverse of the base edge matrix [e1 e2]
    const double i00 = e2.y / det, i01 = -e2.x / det, i10 = -e1.y / det, i11 = e1.x / det;
    auto polarOf = [&](std::size_t k, PolarParts& out) {
        const Vec2 f1 = geom[k][1] - geom[k][0];
        const Vec2 f2 = geom[k][2] - geom[k][0];
        const double m00 = f1.x * i00 + f2.x * i10;
        const double m01 = f1.x * i01 + f2.x * i11;
        const double m10 = f1.y * i00 + f2.y * i10;
        const double m11 = f1.y * i01 + f2.y * i11;
        return polarDecompose(m00, m01, m10, m11, out);
    };
    PolarParts atEnd;
    if (!polarOf(i, atEnd)) {
        return std::nullopt;
    }
    const bool smooth = keys[i].interp == Interp::Smooth;
    LocalKeys local;
    auto push = [&](std::size_t k, const PolarParts& pp, double theta) {
        const Vec2 c = centroid(geom[k]);
        local.times.push_back(times[k]);
        local.values.push_back({c.x, c.y, theta, pp.s00, pp.s01, pp.s11});
        local.interps.push_back(keys[k].interp);
    };
    PolarParts before;
    if (smooth && i >= 2 && polarOf(i - 2, before)) {
        push(i - 2, before, -rigidTurn(before.angle, 0.0, spinOf(keys[i - 1])));
    }
    push(i - 1, PolarParts{}, 0.0);
    const double thetaEnd = rigidTurn(0.0, atEnd.angle, spinOf(keys[i]));
    push(i, atEnd, thetaEnd);
    PolarParts after;
    if (smooth && i + 1 < n && polarOf(i + 1, after)) {
        push(i + 1, after, thetaEnd + rigidTurn(thetaEnd, after.angle, spinOf(keys[i + 1])));
    }
    const std::vector<double> p = interpolateValues(local.times, local.values, local.interps, t);
    if (turn) {
        *turn = p[2];
    }
    const Vec2 c(p[0], p[1]);
    const double cs = std::cos(p[2]);
    const double sn = std::sin(p[2]);
    const Vec2 baseCentre = centroid(base);
    std::vector<Vec2> out(3);
    for (std::size_t k = 0; k < 3; ++k) {
        const Vec2 r = base[k] - baseCentre;
        const Vec2 st(p[3] * r.x + p[4] * r.y, p[4] * r.x + p[5] * r.y);
        out[k] = c + Vec2(cs * st.x - sn * st.y, sn * st.x + cs * st.y);
    }
    return out;
}

// The principal rotation from geometry a to geometry b (two lines, or two triangles by the polar decomposition of
// the linear map between their edges), in (-pi, pi]; 0 where it is undefined (a degenerate or mirrored pair).
double relativeAngle(SimplexKind kind, const std::vector<Vec2>& a, const std::vector<Vec2>& b)
{
    if (kind == SimplexKind::Line) {
        const Vec2 da = a[1] - a[0];
        const Vec2 db = b[1] - b[0];
        return rigidTurn(std::atan2(da.y, da.x), std::atan2(db.y, db.x), 0);
    }
    const Vec2 e1 = a[1] - a[0], e2 = a[2] - a[0];
    const Vec2 f1 = b[1] - b[0], f2 = b[2] - b[0];
    const double det = e1.x * e2.y - e2.x * e1.y;
    if (!(std::abs(det) > 0.0)) {
        return 0.0;
    }
    const double i00 = e2.y / det, i01 = -e2.x / det, i10 = -e1.y / det, i11 = e1.x / det;
    PolarParts pp;
    if (!polarDecompose(f1.x * i00 + f2.x * i10, f1.x * i01 + f2.x * i11, f1.y * i00 + f2.y * i10,
                        f1.y * i01 + f2.y * i11, pp)) {
        return 0.0;
    }
    return pp.angle;
}

/// targetTurn of a plain track (compactTargets): the turn to the first key, the segments passed whole (summed once),
/// and the part of the segment holding t -- the loop below, for keys that are never rigid.
double plainTurn(const Feature& feature, const std::vector<Vec2>& source, double t)
{
    const PointKeys& keys = feature.plainTarget;
    double whole = relativeAngle(feature.kind, source, keys.pointsCopy(0));
    const std::size_t past = keys.after(t); // keys [0, past) are at or before t
    if (past == 0) {
        return whole;
    }
    whole += feature.plainTurns[past - 1];
    if (past < keys.size() && t > keys.time(past - 1)) {
        whole += relativeAngle(feature.kind, keys.pointsCopy(past - 1), keys.at(t));
    }
    return whole;
}

} // namespace

void compactTargets(Project& project)
{
    for (Feature& f : project.features) {
        const auto verts = static_cast<std::size_t>(vertexCount(f.kind));
        const bool plain =
            !f.target.empty() && std::all_of(f.target.begin(), f.target.end(), [&](const GeometryKey& k) {
                return k.from.empty() && k.interp == Interp::Linear && k.motion == Motion::Vertex && k.spin == 0 &&
                       k.points.size() == verts;
            });
        if (!plain) {
            continue;
        }
        f.plainTarget.clear();
        f.plainTarget.reserve(f.target.size(), verts);
        f.plainTurns.assign(f.target.size(), 0.0);
        for (std::size_t k = 0; k < f.target.size(); ++k) {
            f.plainTarget.push(f.target[k].t, f.target[k].points);
            if (k > 0 && f.kind != SimplexKind::Point) {
                f.plainTurns[k] =
                    f.plainTurns[k - 1] + relativeAngle(f.kind, f.target[k - 1].points, f.target[k].points);
            }
        }
        f.target = std::vector<GeometryKey>(); // its memory too (`= {}` would keep the capacity)
    }
}

double targetTurn(const Project& project, const Feature& feature, const std::vector<Vec2>& source, double t)
{
    const std::size_t verts = static_cast<std::size_t>(vertexCount(feature.kind));
    if (feature.kind == SimplexKind::Point || source.size() != verts || isAnchor(feature)) {
        return 0.0;
    }
    if (!feature.plainTarget.empty()) {
        return plainTurn(feature, source, t);
    }
    const std::size_t n = feature.target.size();
    std::vector<double> times(n);
    for (std::size_t k = 0; k < n; ++k) {
        times[k] = feature.target[k].t;
    }
    // The turn sums the segments up to t: the keys after the one past t (a smooth segment's tangent) do not count.
    const auto past = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
    const std::size_t used = std::min(n, past + 2);
    std::vector<std::vector<Vec2>> geom(n);
    for (std::size_t k = 0; k < used; ++k) {
        geom[k] = keyGeometry(project, feature, feature.target[k], t);
        if (geom[k].size() != verts) {
            return relativeAngle(feature.kind, source, evaluateTarget(project, feature, t));
        }
    }
    const std::vector<GeometryKey>& keys = feature.target;
    auto direction = [&](std::size_t k) {
        const Vec2 d = geom[k][1] - geom[k][0];
        return std::atan2(d.y, d.x);
    };
    double whole = relativeAngle(feature.kind, source, geom[0]);
    for (std::size_t i = 1; i < n && t > times[i - 1]; ++i) {
        const bool rigid = keys[i].motion == Motion::Rigid;
        if (t >= times[i]) {
            if (rigid && feature.kind == SimplexKind::Line) {
                whole += rigidTurn(direction(i - 1), direction(i), spinOf(keys[i]));
            } else if (rigid) {
                const double principal = relativeAngle(feature.kind, geom[i - 1], geom[i]);
                whole += rigidTurn(0.0, principal, spinOf(keys[i]));
            } else {
                whole += relativeAngle(feature.kind, geom[i - 1], geom[i]);
            }
            continue;
        }
        // t lies inside segment i: the part of its turn travelled so far.
        double part = 0.0;
        if (rigid && feature.kind == SimplexKind::Line) {
            rigidLine(times, geom, keys, i, t, &part);
        } else if (!(rigid && rigidTriangle(times, geom, keys, i, t, &part))) {
            part = relativeAngle(feature.kind, geom[i - 1], evaluateTarget(project, feature, t));
        }
        whole += part;
        break;
    }
    return whole;
}

namespace {

// The keys a track's value at t depends on: the segment holding t and one key on either side (Catmull-Rom's
// tangents), or the end key that holds. A window keeps a track of one key per video frame cheap to evaluate.
std::pair<std::size_t, std::size_t> keyWindow(const std::vector<GeometryKey>& keys, double t)
{
    const std::size_t n = keys.size();
    if (n <= 4) {
        return {0, n};
    }
    if (t <= keys.front().t) {
        return {0, 1};
    }
    if (t >= keys.back().t) {
        return {n - 1, n};
    }
    const auto next =
        std::upper_bound(keys.begin(), keys.end(), t, [](double value, const GeometryKey& k) { return value < k.t; });
    const auto i = static_cast<std::size_t>(next - keys.begin()); // 1 <= i <= n - 1
    return {i >= 2 ? i - 2 : 0, std::min(n, i + 2)};
}

} // namespace

std::vector<Vec2> evaluateTarget(const Project& project, const Feature& feature, double t)
{
    if (!feature.plainTarget.empty()) {
        return feature.plainTarget.at(t); // linear between keys and held outside, as below for plain keys
    }
    if (feature.target.empty()) {
        for (const ProjectImage& img : project.images) {
            if (feature.sourceOn(img.id)) {
                return sourceOnCanvas(project, feature, img.id, t);
            }
        }
        return {};
    }
    const auto [lo, hi] = keyWindow(feature.target, t);
    const std::vector<GeometryKey> window(feature.target.begin() + static_cast<std::ptrdiff_t>(lo),
                                          feature.target.begin() + static_cast<std::ptrdiff_t>(hi));
    const std::size_t n = window.size();
    std::vector<double> times(n);
    std::vector<std::vector<Vec2>> geom(n);
    std::vector<std::vector<double>> values(n);
    std::vector<Interp> interps(n);
    for (std::size_t k = 0; k < n; ++k) {
        const GeometryKey& key = window[k];
        times[k] = key.t;
        interps[k] = key.interp;
        geom[k] = keyGeometry(project, feature, key, t);
        for (const Vec2& p : geom[k]) {
            values[k].push_back(p.x);
            values[k].push_back(p.y);
        }
    }
    const std::size_t verts = static_cast<std::size_t>(vertexCount(feature.kind));
    if (n >= 2 && t > times.front() && t < times.back() && feature.kind != SimplexKind::Point) {
        const std::size_t i = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
        const bool complete = std::all_of(geom.begin(), geom.end(), [&](const auto& g) { return g.size() == verts; });
        if (window[i].motion == Motion::Rigid && complete) {
            if (feature.kind == SimplexKind::Line) {
                return rigidLine(times, geom, window, i, t);
            }
            if (auto tri = rigidTriangle(times, geom, window, i, t)) {
                return *tri;
            }
        }
    }
    const std::vector<double> flat = interpolateValues(times, values, interps, t);
    std::vector<Vec2> out(flat.size() / 2);
    for (std::size_t v = 0; v < out.size(); ++v) {
        out[v] = Vec2(flat[2 * v], flat[2 * v + 1]);
    }
    return out;
}

} // namespace simplicia
