// Whole-body vibration results as JSON: one writer for the CLI's
// `vibration --json` and the Python binding's `iso2631()`.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

#include "roughride/assess/vibration.hpp"

namespace roughride {

// One axis: weighting, a_w, VDV, MTVV, crest factor and the flags of ISO
// 2631-1 §6.3.
nlohmann::json axis_vibration_json(const AxisVibration& a);
// The whole evaluation of `samples` samples at `rate_hz`, weighted by
// `method` ("fft" or "iir"), running r.m.s. over `tau_s`: axes, a_v, A(8),
// the EU directive's values and verdicts, comfort, health guidance, MSDV.
nlohmann::json whole_body_vibration_json(const WholeBodyVibration& r, std::size_t samples, double rate_hz,
                                         const std::string& method, double tau_s);

}  // namespace roughride
