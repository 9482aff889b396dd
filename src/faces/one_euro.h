#pragma once
// The One-Euro filter (Casiez, Roussel and Vogel, CHI 2012) for 2D points: a first-order low-pass whose cutoff
// rises with the point's speed, so that a still point is smoothed hard (no shimmer) and a moving one lightly (no
// lag). Used by the face tracker (docs/faces.md, "Tracking footage").
#include "core/simplex.h"

namespace simplicia::faces {

struct OneEuroParams {
    double minCutoff = 1.0; ///< Hz: the cutoff of a still point
    double beta = 0.0;      ///< cutoff gained per px/s of speed (Hz s / px)
    double dCutoff = 1.0;   ///< Hz: the cutoff of the speed estimate
};

class OneEuroFilter {
public:
    /// `rate` is the sampling rate in samples per second (> 0).
    OneEuroFilter(OneEuroParams params, double rate);

    /// The filtered point for the next sample; the first sample after construction or reset() passes through.
    Vec2 filter(Vec2 x);
    /// The same with the cutoff driven by `speed` (px/s) instead of the point's own speed estimate: points that move
    /// together (a face's parts) share the speed of their mean, which is far less noisy than each one's.
    Vec2 filter(Vec2 x, double speed);
    /// The point's speed estimate (px/s, low-passed at dCutoff) after the last sample.
    double speed() const;
    /// Forget the past: the next sample starts the filter afresh (a face found again somewhere else).
    void reset() { m_started = false; }
    bool started() const { return m_started; }

private:
    double alpha(double cutoff) const;

    OneEuroParams m_params;
    double m_rate;
    bool m_started = false;
    Vec2 m_x{0.0};  ///< last filtered point
    Vec2 m_dx{0.0}; ///< last filtered velocity, px/s
};

} // namespace simplicia::faces
