#include "core/translation_field.h"

#include "core/parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace simplicia {

namespace {

bool degenerateTarget(const Simplex& t)
{
    if (t.kind == SimplexKind::Line) {
        return !(glm::length(t.v[1] - t.v[0]) >= kMinLineLength);
    }
    if (t.kind == SimplexKind::Triangle) {
        return !(0.5 * std::abs(signedArea2(t.v[0], t.v[1], t.v[2])) >= kMinTriangleArea);
    }
    return false;
}

} // namespace

TranslationField::TranslationField(std::vector<SimplexPair> pairs)
    : m_pairs(std::move(pairs))
{
    m_maps.reserve(m_pairs.size());
    for (const auto& p : m_pairs) {
        m_maps.push_back(makeMap(p));
    }
}

TranslationField TranslationField::inverseOf(const std::vector<SimplexPair>& pairs)
{
    std::vector<SimplexPair> swapped;
    swapped.reserve(pairs.size());
    for (const auto& p : pairs) {
        if (!degenerateTarget(p.target)) {
            swapped.push_back({p.target, p.source, p.weight});
        }
    }
    return TranslationField(std::move(swapped));
}

TranslationField::PairMap TranslationField::makeMap(const SimplexPair& pair)
{
    PairMap m{};
    m.kind = pair.source.kind;
    m.weight = pair.weight;
    m.length = simplexLength(pair.source);
    m.logConst = 0.0;
    m.wConst = 1.0;
    if (m.weight.kind == KernelKind::BeierNeely) {
        m.logConst = m.weight.b * (std::log(m.weight.l) + m.weight.p * std::log(m.length));
        m.wConst = m.weight.l * (m.weight.p == 0.0 ? 1.0 : std::pow(m.length, m.weight.p));
    }
    const Simplex& s = pair.source;
    const Simplex& t = pair.target;
    m.s0 = s.v[0];
    m.s1 = s.v[1];
    m.s2 = s.v[2];
    switch (m.kind) {
    case SimplexKind::Point:
        m.t0 = t.v[0] - s.v[0];
        break;
    case SimplexKind::Line: {
        const Vec2 d = s.v[1] - s.v[0];
        const double len = glm::length(d);
        m.du = d / (len * len);
        m.dv = perp(d) / len;
        const Vec2 dt = t.v[1] - t.v[0];
        const double lenT = glm::length(dt);
        m.t0 = t.v[0];
        m.t1 = dt;
        m.t2 = lenT >= kMinLineLength ? perp(dt) / lenT : perp(d) / len;
        break;
    }
    case SimplexKind::Triangle: {
        const Vec2 e1 = s.v[1] - s.v[0];
        const Vec2 e2 = s.v[2] - s.v[0];
        const double det = cross(e1, e2);
        // lx = cross(r, e2)/det = r · (e2.y, -e2.x)/det;  ly = cross(e1, r)/det = r · (-e1.y, e1.x)/det
        m.du = Vec2(e2.y, -e2.x) / det;
        m.dv = Vec2(-e1.y, e1.x) / det;
        m.t0 = t.v[0];
        m.t1 = t.v[1] - t.v[0];
        m.t2 = t.v[2] - t.v[0];
        break;
    }
    }
    return m;
}

double TranslationField::distance(const PairMap& m, Vec2 x)
{
    switch (m.kind) {
    case SimplexKind::Point:
        return glm::length(x - m.s0);
    case SimplexKind::Line:
        return distanceToSegment(m.s0, m.s1, x);
    case SimplexKind::Triangle:
        return distanceToTriangle(m.s0, m.s1, m.s2, x);
    }
    return 0.0;
}

Vec2 TranslationField::mapped(const PairMap& m, Vec2 x)
{
    if (m.kind == SimplexKind::Point) {
        return x + m.t0;
    }
    const Vec2 r = x - m.s0;
    return m.t0 + glm::dot(r, m.du) * m.t1 + glm::dot(r, m.dv) * m.t2;
}

Vec2 TranslationField::operator()(Vec2 x) const
{
    const std::size_t n = m_maps.size();
    if (n == 0) {
        return x;
    }
    if (n == 1) {
        return mapped(m_maps[0], x);
    }
    // Fast path: direct weights. Their weighted mean is exact as long as the sum is comfortably above the
    // underflow range and finite; otherwise redo it in log space.
    constexpr std::size_t kStack = 64;
    double distStack[kStack];
    Vec2 mapStack[kStack];
    std::vector<double> distHeap;
    std::vector<Vec2> mapHeap;
    double* dist = distStack;
    Vec2* maps = mapStack;
    if (n > kStack) {
        distHeap.resize(n);
        mapHeap.resize(n);
        dist = distHeap.data();
        maps = mapHeap.data();
    }
    Vec2 sum(0.0);
    double sumW = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        const PairMap& m = m_maps[k];
        double d;
        Vec2 y;
        if (m.kind == SimplexKind::Point) {
            d = glm::length(x - m.s0);
            y = x + m.t0;
        } else {
            // The local coordinates give the map and, for a line, the distance too: u is the parameter along
            // the segment and |v| the distance to its supporting line.
            const Vec2 r = x - m.s0;
            const double u = glm::dot(r, m.du);
            const double v = glm::dot(r, m.dv);
            y = m.t0 + u * m.t1 + v * m.t2;
            if (m.kind == SimplexKind::Line) {
                d = u <= 0.0 ? glm::length(r) : (u >= 1.0 ? glm::length(x - m.s1) : std::abs(v));
            } else {
                // u, v are the affine coordinates in the source triangle: inside when both >= 0 and u + v <= 1.
                d = (u >= 0.0 && v >= 0.0 && u + v <= 1.0) ? 0.0 : distanceToTriangle(m.s0, m.s1, m.s2, x);
            }
        }
        dist[k] = d;
        maps[k] = y;
        double w;
        switch (m.weight.kind) {
        case KernelKind::Exp:
            w = std::exp(-d / m.weight.mu);
            break;
        case KernelKind::BeierNeely: {
            const double base = m.wConst / (m.weight.a + d);
            w = m.weight.b == 2.0 ? base * base : std::pow(base, m.weight.b);
            break;
        }
        default:
            w = weight(m.weight, d, m.length);
            break;
        }
        sum += w * y;
        sumW += w;
    }
    if (sumW > 1e-200 && sumW < 1e200) {
        return sum / sumW;
    }
    double maxLog = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < n; ++k) {
        maxLog = std::max(maxLog, logWeight(m_maps[k].weight, dist[k], m_maps[k].length));
    }
    sum = Vec2(0.0);
    sumW = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        const double w = std::exp(logWeight(m_maps[k].weight, dist[k], m_maps[k].length) - maxLog);
        sum += w * maps[k];
        sumW += w;
    }
    return sum / sumW; // sumW >= 1: the largest term is exp(0)
}

void TranslationField::evaluate(std::span<const Vec2> in, std::span<Vec2> out) const
{
    parallelFor(
        in.size(),
        [&](std::size_t begin, std::size_t end) {
            for (std::size_t i = begin; i < end; ++i) {
                out[i] = (*this)(in[i]);
            }
        },
        4096);
}

} // namespace simplicia
