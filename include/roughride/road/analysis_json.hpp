// The profile analysis as JSON: one writer for the CLI's `road analyze
// --json` and the Python binding's `analyze()`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "roughride/road/analysis.hpp"

namespace roughride {

// source, length, dx, x0, samples, whether detrended, per track IRI,
// statistics and ISO 8608 class, per segment IRI (and MRI, HRI for a pair),
// MRI and HRI of the whole.
nlohmann::json profile_analysis_json(const ProfileAnalysis& a, const std::string& source, bool detrended);

}  // namespace roughride
