#include "roughride/study/unevenness.hpp"

#include "roughride/error.hpp"
#include "roughride/road/smoothing.hpp"

namespace roughride {

UnevennessCost unevenness_cost(const Model& model, const RoadProfile& road, const SimulationOptions& options,
                               const LongitudinalSummary& on_road) {
  if (options.longitudinal == LongitudinalMode::constant)
    throw InputError("", 0, "--unevenness", "the unevenness's cost needs a forward run (coastdown, cruise or drive)");
  UnevennessCost c;
  SimulationOptions o = options;
  o.channels = {0};  // the account only: one channel, no sink
  const RoadProfile smooth = smoothed_profile(road);
  c.smooth = simulate(model, &smooth, o).longitudinal;
  c.e_kg = on_road.e_kg - c.smooth.e_kg;
  c.share = on_road.e_kg != 0 ? c.e_kg / on_road.e_kg : 0.0;
  c.drive_energy = on_road.drive_energy - c.smooth.drive_energy;
  return c;
}

}  // namespace roughride
