// The sweep results as JSON: one writer for the CLI's `sweep --json` and the
// Python binding's `sweep()`.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "roughride/study/sweep.hpp"

namespace roughride {

// One object per case: case, speed_kmh, road, seed, parameters (absolute
// values), seat_axes, worst_tire, figures and their change against the nominal.
nlohmann::json sweep_results_json(const std::vector<SweepResult>& results);
// The whole sweep: model, nominal case, exposure (s) and the results.
nlohmann::json sweep_json(const std::vector<SweepResult>& results, double exposure_s);

}  // namespace roughride
