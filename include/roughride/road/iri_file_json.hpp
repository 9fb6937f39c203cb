// The IRI report of a file as JSON: one writer for the CLI's `road iri
// --json` and the Python binding's `iri_file()`.
#pragma once

#include <nlohmann/json.hpp>

#include "roughride/road/iri_file.hpp"

namespace roughride {

// source, samples, x0_m, dx_m, length_m, tracks {name: {iri}} (m/km), mri
// and hri for a pair, and segments [{start_m, end_m, iri {name: m/km}, hri}].
nlohmann::json iri_report_json(const IriReport& report);

}  // namespace roughride
