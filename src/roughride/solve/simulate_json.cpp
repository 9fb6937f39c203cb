#include "roughride/solve/simulate_json.hpp"

#include <fmt/format.h>

#include <cmath>

#include "roughride/error.hpp"

namespace roughride {

nlohmann::json simulation_summary_json(const Model& model, const SimulationOptions& opt, const SimulationSummary& s,
                                       double compute_s) {
  nlohmann::json channels = nlohmann::json::object();
  for (std::size_t k = 0; k < s.channels.size(); ++k) {
    const Statistics& st = s.channel_stats[k];
    const std::string& name = model.channels[std::size_t(s.channels[k])].name;
    for (double v : {st.mean, st.rms, st.std, st.min, st.max})
      if (!std::isfinite(v))
        throw NumericalError(fmt::format("channel '{}' at {:g} km/h is not finite: the response diverged", name,
                                         opt.speed * 3.6));
    channels[name] = {{"mean", st.mean}, {"rms", st.rms}, {"std", st.std}, {"min", st.min}, {"max", st.max},
                      {"unit", model.channels[std::size_t(s.channels[k])].unit}};
  }
  nlohmann::json tires = nlohmann::json::object();
  for (std::size_t i = 0; i < model.tires.size(); ++i)
    tires[model.tire_names[i]] = {{"static_load", s.tires[i].static_load}, {"min_load", s.tires[i].min_load},
                                  {"lift_off_share", s.tires[i].lift_off_share},
                                  {"lift_off_events", s.tires[i].lift_off_events}};
  nlohmann::json json = {{"model", model.name}, {"speed_kmh", opt.speed * 3.6}, {"duration_s", s.duration},
                         {"samples", s.samples}, {"channels", channels}, {"tires", tires},
                         {"solver", s.solver}, {"steps", s.steps},
                         {"rejected_steps", s.rejected_steps}, {"rhs_evaluations", s.rhs_evaluations},
                         {"compute_time_s", compute_s}};
  if (s.solver.rfind("exact", 0) == 0) {
    json["exact_share"] = s.exact_share;
    json["exact_handovers"] = s.exact_handovers;
  }
  const LongitudinalSummary& l = s.longitudinal;
  if (opt.longitudinal != LongitudinalMode::constant) {
    nlohmann::json causes = nlohmann::json::object();
    for (const auto& [cause, value] : l.causes) causes[cause] = value;
    json["longitudinal"] = {{"mode", longitudinal_name(l.mode)}, {"v_initial_kmh", l.v_initial * 3.6},
                            {"v_final_kmh", l.v_final * 3.6}, {"distance_m", l.distance}, {"e_kg", l.e_kg},
                            {"energy_j_per_kg", causes}, {"residual_j_per_kg", l.residual},
                            {"effective_mass_kg", l.effective_mass}, {"stopped", l.stopped},
                            {"wind_kmh", opt.wind * 3.6}};
    if (opt.longitudinal == LongitudinalMode::cruise)
      json["longitudinal"]["cruise"] = {{"drive_energy_j", l.drive_energy}, {"drive_power_mean_w", l.drive_power_mean},
                                        {"drive_force_mean_n", l.drive_force_mean},
                                        {"speed_deviation_max_kmh", l.speed_deviation_max * 3.6},
                                        {"bsfc_g_per_kwh", opt.bsfc}, {"fuel_l_per_100km", l.fuel_l_per_100km}};
    if (opt.longitudinal == LongitudinalMode::drive)
      json["longitudinal"]["drive"] = {
          {"source", opt.drive.source}, {"quantity", drive_quantity_name(opt.drive.quantity)},
          {"abscissa", opt.drive.abscissa == DriveHistory::Abscissa::time ? "t" : "x"},
          {"drive_energy_j", l.drive_energy}, {"traction_energy_j", l.traction_energy},
          {"drive_power_mean_w", l.drive_power_mean}, {"drive_force_mean_n", l.drive_force_mean},
          {"bsfc_g_per_kwh", opt.bsfc}, {"fuel_l_per_100km", l.fuel_l_per_100km}};
  }
  return json;
}

}  // namespace roughride
