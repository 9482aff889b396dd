#pragma once
// The timeline's curve view (panel_timeline.cpp): the warp and the dissolve over time, side by side, since they
// are independent tracks. No GL, no ImGui.
#include "core/project.h"

#include <string>
#include <vector>

namespace simplicia::ui {

struct TimelineCurves {
    std::vector<double> times; ///< the sample times, 0 .. duration
    /// How far the warp has gone at each time, in [0, 1]: the RMS distance of the features' target vertices from
    /// where they start (their targets at t = 0), divided by the largest such distance over the clip (all 0 when
    /// the targets never move).
    std::vector<double> warp;
    double warpMaxPixels = 0.0;             ///< that largest RMS distance, in canvas pixels
    std::vector<std::vector<double>> blend; ///< per image, its normalised blend weight at each time
    std::vector<double> warpKeys;           ///< the key times of the features the curve covers
    std::vector<double> blendKeys;          ///< the blend track's key times
};

/// The curves of `features` (feature ids; empty: every feature with a target track) at `samples` (>= 2) evenly
/// spaced times from 0 to the duration.
TimelineCurves timelineCurves(const Project& project, const std::vector<std::string>& features, int samples);

} // namespace simplicia::ui
