#include "core/point_keys.h"

#include <algorithm>
#include <cassert>

namespace simplicia {

std::vector<Vec2> PointKeys::pointsCopy(std::size_t k) const
{
    const std::span<const Vec2> p = points(k);
    return {p.begin(), p.end()};
}

void PointKeys::reserve(std::size_t keys, std::size_t pointsPerKey)
{
    m_times.reserve(keys);
    m_points.reserve(keys * pointsPerKey);
}

void PointKeys::push(double t, std::span<const Vec2> points)
{
    insert(size(), t, points);
}

void PointKeys::insert(std::size_t at, double t, std::span<const Vec2> points)
{
    if (empty()) {
        m_perKey = points.size();
    }
    assert(points.size() == m_perKey && at <= size());
    m_times.insert(m_times.begin() + static_cast<std::ptrdiff_t>(at), t);
    m_points.insert(m_points.begin() + static_cast<std::ptrdiff_t>(at * m_perKey), points.begin(), points.end());
}

void PointKeys::clear()
{
    m_perKey = 0;
    m_times.clear();
    m_points.clear();
}

std::size_t PointKeys::after(double t) const
{
    return static_cast<std::size_t>(std::upper_bound(m_times.begin(), m_times.end(), t) - m_times.begin());
}

std::vector<Vec2> PointKeys::at(double t) const
{
    if (empty()) {
        return {};
    }
    if (t <= m_times.front()) {
        return pointsCopy(0);
    }
    if (t >= m_times.back()) {
        return pointsCopy(size() - 1);
    }
    // Keys are strictly increasing, so the key after t has one before it.
    const std::size_t b = after(t);
    const std::size_t a = b - 1;
    const double s = (t - m_times[a]) / (m_times[b] - m_times[a]);
    const std::span<const Vec2> pa = points(a);
    const std::span<const Vec2> pb = points(b);
    std::vector<Vec2> out(m_perKey);
    for (std::size_t i = 0; i < m_perKey; ++i) {
        out[i] = pa[i] + s * (pb[i] - pa[i]);
    }
    return out;
}

} // namespace simplicia
