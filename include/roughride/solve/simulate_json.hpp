// A run's summary as JSON (`simulate --json`): one writer for
// the CLI and the Python binding.
#pragma once

#include <nlohmann/json.hpp>

#include "roughride/model/model.hpp"
#include "roughride/solve/simulate.hpp"

namespace roughride {

// compute_s: the wall time the run took (s). Throws NumericalError when a
// channel's statistics are not finite.
nlohmann::json simulation_summary_json(const Model& model, const SimulationOptions& opt, const SimulationSummary& s,
                                       double compute_s);

}  // namespace roughride
