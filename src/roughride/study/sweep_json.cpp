#include "roughride/study/sweep_json.hpp"

#include <string>

#include "roughride/assess/weighting.hpp"

namespace roughride {

nlohmann::json sweep_results_json(const std::vector<SweepResult>& results) {
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& r : results) {
    nlohmann::json params = nlohmann::json::object(), figures = nlohmann::json::object(),
                   change = nlohmann::json::object();
    for (const auto& [name, value] : r.parameters) params[name] = value;
    nlohmann::json nominal_params = nlohmann::json::object();
    for (const auto& [name, value] : r.nominal_parameters) nominal_params[name] = value;
    for (std::size_t i = 0; i < r.figures.size(); ++i) {
      figures[r.figures[i].key] = r.figures[i].value;
      change[r.figures[i].key] = r.change[i] ? nlohmann::json(*r.change[i]) : nlohmann::json(nullptr);
    }
    nlohmann::json axes = nlohmann::json::object();
    for (const auto& a : r.report.total.seat_axes)
      axes[a.axis] = {{"channel", a.channel}, {"weighting", std::string(weighting_name(a.weighting))},
                      {"rms", a.rms}, {"aw", a.aw}, {"vdv", a.vdv}};
    arr.push_back({{"case", r.spec.name}, {"speed_kmh", r.spec.speed * 3.6}, {"road", r.spec.road},
                   {"seed", r.spec.seed}, {"parameters", params}, {"nominal_parameters", nominal_params},
                   {"seat_axes", axes},
                   {"worst_tire", r.report.total.worst_tire}, {"figures", figures}, {"change", change}});
  }
  return arr;
}

nlohmann::json sweep_json(const std::vector<SweepResult>& results, double exposure_s) {
  if (results.empty()) return {{"results", nlohmann::json::array()}, {"exposure_s", exposure_s}};
  return {{"model", results.front().report.model}, {"nominal", results.front().spec.name},
          {"exposure_s", exposure_s}, {"results", sweep_results_json(results)}};
}

}  // namespace roughride
