// What a road's unevenness costs a forward run (coastdown, cruise, drive):
// the same run on the profile smoothed over 30 m (road/smoothing.hpp: the
// grades and long waves kept) subtracted from the run on the profile.
#pragma once

#include "roughride/model/model.hpp"
#include "roughride/road/profile.hpp"
#include "roughride/solve/simulate.hpp"

namespace roughride {

struct UnevennessCost {
  LongitudinalSummary smooth;  // the run on the smoothed profile
  double e_kg = 0;             // J/kg: e_kg on the profile − on the smoothed one
  double share = 0;            // e_kg / the run's e_kg (0 when that is 0)
  double drive_energy = 0;     // J: the drive's work on the profile − on the smoothed one (cruise, drive)
};

// on_road: the summary of the same run on `road`. Throws InputError for a
// constant-speed run (it has no energy account).
UnevennessCost unevenness_cost(const Model& model, const RoadProfile& road, const SimulationOptions& options,
                               const LongitudinalSummary& on_road);

}  // namespace roughride
