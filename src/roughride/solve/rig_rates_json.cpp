#include "roughride/solve/rig_rates_json.hpp"

#include <cmath>

#include "roughride/model/kinematics.hpp"

namespace roughride {

nlohmann::json rig_rates_json(const Model& model, const RigRates& rates) {
  const SuspensionKinematics geometry = suspension_kinematics(model, rates.sprung_body);
  const auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json corners = nlohmann::json::array();
  for (std::size_t t = 0; t < rates.corners.size(); ++t) {
    const RigCornerRates& c = rates.corners[t];
    const CornerKinematics& g = geometry.corners[t];
    corners.push_back({{"tire", c.tire},
                       {"pad_travel_m", c.pad_travel},
                       {"load_change_n", c.load_change},
                       {"wheel_travel_m", c.wheel_travel},
                       {"suspension_travel_m", c.suspension_travel},
                       {"ride_rate_n_per_m", number(c.ride_rate)},
                       {"wheel_rate_n_per_m", number(c.wheel_rate)},
                       {"geometric_wheel_rate_n_per_m", g.moves ? nlohmann::json(g.wheel_rate) : nlohmann::json(nullptr)}});
  }
  return {{"sprung_body", rates.sprung_body}, {"corners", corners}};
}

}  // namespace roughride
