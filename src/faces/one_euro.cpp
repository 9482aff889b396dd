#include "faces/one_euro.h"

#include <cmath>
#include <numbers>

namespace simplicia::faces {

OneEuroFilter::OneEuroFilter(OneEuroParams params, double rate)
    : m_params(params)
    , m_rate(rate > 0.0 ? rate : 1.0)
{}

double OneEuroFilter::alpha(double cutoff) const
{
    // The smoothing factor of an exponential low-pass with time constant 1 / (2 pi cutoff) sampled every 1 / rate.
    const double tau = 1.0 / (2.0 * std::numbers::pi * cutoff);
    return 1.0 / (1.0 + tau * m_rate);
}

Vec2 OneEuroFilter::filter(Vec2 x)
{
    return filter(x, -1.0);
}

Vec2 OneEuroFilter::filter(Vec2 x, double speed)
{
    if (!m_started) {
        m_started = true;
        m_x = x;
        m_dx = Vec2(0.0);
        return x;
    }
    const Vec2 rawVelocity = (x - m_x) * m_rate;
    m_dx += alpha(m_params.dCutoff) * (rawVelocity - m_dx);
    if (speed < 0.0) {
        speed = this->speed();
    }
    const double cutoff = m_params.minCutoff + m_params.beta * speed;
    m_x += alpha(cutoff) * (x - m_x);
    return m_x;
}

double OneEuroFilter::speed() const
{
    return std::hypot(m_dx.x, m_dx.y);
}

} // namespace simplicia::faces
