// Statistics and simulated-against-measured comparisons as JSON: one writer
// for the CLI (`signal … stats`, `compare --json`) and the Python binding
// (`stats()`, `compare()`).
#pragma once

#include <nlohmann/json.hpp>

#include "roughride/signal/compare.hpp"
#include "roughride/signal/statistics.hpp"

namespace roughride {

// count, mean, Ra, Rq, variance, std, r.m.s., skewness, kurtosis, min, max, range.
nlohmann::json statistics_json(const Statistics& s);
// One channel's comparison: samples, both statistics, r.m.s. differences,
// R², correlation, the PSD band levels and one-third octaves, the peak
// frequencies.
nlohmann::json signal_comparison_json(const SignalComparison& r);

}  // namespace roughride
