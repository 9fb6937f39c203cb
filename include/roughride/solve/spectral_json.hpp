// The frequency-domain result as JSON: one writer for the CLI's
// `spectral --json` and the Python binding's `spectral()`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "roughride/model/model.hpp"
#include "roughride/solve/spectral.hpp"

namespace roughride {

// One run (one speed): per channel r.m.s., unit, one-third octaves and a_w;
// the ISO 2631 (1978) comparison; per tyre the dynamic load and lift-off
// probability; what the linearisation left out. `road_psd` is the spec the
// run was made with; for two tracks the coherence spec and track width (m).
nlohmann::json spectral_result_json(const Model& model, const SpectralResult& r, const std::string& road_psd,
                                    const std::string& coherence, double track_width, bool two_tracks);

}  // namespace roughride
