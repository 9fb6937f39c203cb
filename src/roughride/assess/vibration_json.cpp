#include "roughride/assess/vibration_json.hpp"

#include "roughride/assess/weighting.hpp"

namespace roughride {

nlohmann::json axis_vibration_json(const AxisVibration& a) {
  return {{"weighting", std::string(weighting_name(a.weighting))},
          {"aw", a.aw},
          {"vdv", a.vdv},
          {"mtvv", a.mtvv},
          {"mtvv_exponential", a.mtvv_exponential},
          {"crest_factor", a.crest_factor},
          {"peak", a.peak},
          {"mtvv_ratio", a.mtvv_ratio},
          {"vdv_ratio", a.vdv_ratio},
          {"mtvv_flag", a.mtvv_flag},
          {"vdv_flag", a.vdv_flag},
          {"crest_flag", a.crest_flag},
          {"additional_method_needed", a.mtvv_flag || a.vdv_flag}};
}

nlohmann::json whole_body_vibration_json(const WholeBodyVibration& r, std::size_t samples, double rate_hz,
                                         const std::string& method, double tau_s) {
  using nlohmann::json;
  json axes = json::object();
  for (const auto& a : r.axes) axes[a.axis] = axis_vibration_json(a);
  const auto& eu = r.eu;
  return {{"samples", samples},
          {"rate_hz", rate_hz},
          {"duration_s", r.duration_s},
          {"exposure_s", r.exposure_s},
          {"weighting_method", method},
          {"tau_s", tau_s},
          {"axes", axes},
          {"av_health", r.av_health},
          {"av_comfort", r.av_comfort},
          {"a8", r.a8},
          {"a8_form", a8_form_name(r.a8_form)},
          {"a8_highest_axis", r.a8_highest_axis},
          {"a8_vibration_total_value", r.a8_vibration_total_value},
          {"eu_directive",
           {{"a8", eu.a8},
            {"a8_form", a8_form_name(r.a8_form)},
            {"dominant_axis", eu.dominant_axis},
            {"action_value", EuDirectiveCheck::kActionA8},
            {"limit_value", EuDirectiveCheck::kLimitA8},
            {"action_exceeded", eu.action_exceeded},
            {"limit_exceeded", eu.limit_exceeded},
            {"vdv", eu.vdv},
            {"vdv_action_value", EuDirectiveCheck::kActionVdv},
            {"vdv_limit_value", EuDirectiveCheck::kLimitVdv},
            {"vdv_action_exceeded", eu.vdv_action_exceeded},
            {"vdv_limit_exceeded", eu.vdv_limit_exceeded}}},
          {"comfort", r.comfort},
          {"comfort_reactions", r.comfort_reactions},
          {"health_guidance", {{"aw", r.health_aw}, {"zone", r.health_zone}, {"zone_limits", {0.45, 0.9}}}},
          {"msdv_z", r.msdv_z ? json(*r.msdv_z) : json(nullptr)},
          {"warnings", r.warnings}};
}

}  // namespace roughride
