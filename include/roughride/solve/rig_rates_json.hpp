// The quasi-static load case's rates as JSON (`simulate --rig ramp:… --json`,
// key `ramp_rates`): one writer for the CLI and the Python binding.
#pragma once

#include <nlohmann/json.hpp>

#include "roughride/model/model.hpp"
#include "roughride/solve/rig_rates.hpp"

namespace roughride {

// {"sprung_body", "corners": [{tire, pad_travel_m, load_change_n,
// wheel_travel_m, suspension_travel_m, ride_rate_n_per_m,
// wheel_rate_n_per_m, geometric_wheel_rate_n_per_m}]}: rates that do not
// apply are null; the geometric rate is model check's
// (model/kinematics.hpp), against the same sprung body.
nlohmann::json rig_rates_json(const Model& model, const RigRates& rates);

}  // namespace roughride
