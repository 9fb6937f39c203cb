// The impact report as JSON (the documented keys): one writer for the
// CLI's `impact --json` and the Python binding's `impact()`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "roughride/study/impact.hpp"

namespace roughride {

// One segment's (or the total's) figures; tracks: the road's track names.
nlohmann::json impact_figures_json(const ImpactFigures& f, const std::vector<std::string>& tracks);
// The whole report: model, road, speed, the segment length (m) and exposure
// (s) it was made with, segments, total, per-tyre figures and fatigue (with
// the S-N exponent used).
nlohmann::json impact_report_json(const ImpactReport& r, double segment_m, double exposure_s, double sn_exponent);

}  // namespace roughride
