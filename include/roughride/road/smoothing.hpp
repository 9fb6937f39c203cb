// The smoothed profile that roughness costs are measured against (the fuel
// of `impact`, the unevenness share of a coastdown's E_kg): each track
// averaged over a centred window (30 m by default; near the ends it narrows
// on both sides, staying centred, so a straight grade is kept exactly).
// It keeps the grades and the long waves a truck's speed follows and
// removes the 1.3–30 m band the IRI measures.
#pragma once

#include "roughride/road/profile.hpp"

namespace roughride {

constexpr double kRoughnessSmoothingWindow = 30.0;  // m

RoadProfile smoothed_profile(const RoadProfile& road, double window = kRoughnessSmoothingWindow);

}  // namespace roughride
