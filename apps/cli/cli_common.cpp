#include "cli_common.hpp"

#include <fmt/format.h>

#include <cmath>
#include <iostream>

#include "roughride/error.hpp"

namespace roughride::cli {

void add_report_longitudinal_options(CLI::App* cmd, ReportLongitudinalOptions& o) {
  cmd->add_option("--longitudinal", o.longitudinal,
                  "constant (the speed held) or cruise (a PI controller holds it against the road load: adds the fuel "
                  "per segment, on the profile and on the profile smoothed over 30 m, and their difference)")
      ->capture_default_str();
  cmd->add_option("--bsfc", o.bsfc, "Cruise: the engine's brake-specific fuel consumption, g/kWh")->capture_default_str();
}

void print_json(const nlohmann::json& j) { print_json(j, std::cout); }
void print_json(const nlohmann::json& j, std::ostream& out) { out << j.dump(2) << std::endl; }

void add_shock_options(CLI::App* cmd, ShockCliOptions& o) {
  cmd->add_flag("--shocks", o.on,
                "Also judge repeated shocks per ISO 2631-5: the 2018 method (vertical spinal dose D_z, S_d, the risk "
                "factor R and the probability of injury, male and female) and the withdrawn 2004 method (S_ed and R, "
                "labelled legacy); needs at least 256 samples/s");
  cmd->add_option("--start-age", o.life.start_age_years, "ISO 2631-5: age at the start of the exposure, years")
      ->capture_default_str();
  cmd->add_option("--exposure-years", o.life.exposure_years, "ISO 2631-5: years of exposure")->capture_default_str();
  cmd->add_option("--days-per-year", o.life.days_per_year, "ISO 2631-5: exposure days per year")->capture_default_str();
}

ShockExposure shock_exposure(const ShockCliOptions& o, double daily_exposure_s) {
  ShockExposure e = o.life;
  e.daily_exposure_s = daily_exposure_s;
  validate_shock_exposure(e);
  return e;
}

void print_shocks(const ShockDose2018& d, const ShockDose2004& l) {
  std::cout << fmt::format(
      "\nShocks, ISO 2631-5:2018 (vertical; {} positive peaks of the spinal response, largest {:.2f} m/s2):\n"
      "  D_z {:.3f} m/s2 over the record, daily D_zd {:.3f} m/s2\n",
      d.peaks, d.largest_peak, d.dose, d.daily_dose);
  for (const auto& [who, r] : {std::pair{"male (82 kg)", &d.male}, std::pair{"female (64 kg)", &d.female}})
    std::cout << fmt::format("  {:<15} S_d {:.3f} MPa   R {:.2f}   probability of injury {:.1f} % ({})\n", who,
                             r->stress_mpa, r->risk_factor, 100 * r->probability, r->band);
  for (const auto& w : d.warnings) std::cout << "  note: " << w << "\n";
  std::cout << "Shocks, ISO 2631-5:2004 (withdrawn; legacy):\n";
  const char* names[3] = {"x", "y", "z"};
  for (std::size_t k = 0; k < 3; ++k)
    if (l.axes[k])
      std::cout << fmt::format("  D_{} {:.3f} m/s2, daily {:.3f} m/s2 ({} peaks)\n", names[k], l.dose[k],
                               l.daily_dose[k], l.peaks[k]);
  std::cout << fmt::format("  S_ed {:.3f} MPa ({} probability of an adverse health effect), R {:.2f} ({})\n", l.sed_mpa,
                           l.sed_band, l.risk_factor, l.risk_band);
  for (const auto& w : l.warnings) std::cout << "  note: " << w << "\n";
}

}  // namespace roughride::cli

namespace roughride::cli {

nlohmann::json road_inputs_json(const RoadCliOptions& o) {
  nlohmann::json j = {{"road", o.road}, {"seed", o.seed}, {"dx_m", o.dx}};
  if (o.length > 0) j["length_m"] = o.length;
  if (o.tracks > 0) j["tracks"] = o.tracks;
  if (!o.coherence.empty()) j["coherence"] = o.coherence;
  if (o.track_width > 0) j["track_width_m"] = o.track_width;
  if (!o.units.empty()) j["units"] = o.units;
  if (!o.add.empty()) j["add"] = o.add;
  return j;
}

void add_road_options(CLI::App* cmd, RoadCliOptions& o, bool required) {
  auto* opt = cmd->add_option("--road", o.road,
                              "Road: a profile file (.csv, .erd, .crg, plain text) or a generator spec such as "
                              "iso8608:C (see `roughride road generate --help`)");
  if (required) opt->required();
  cmd->add_option("--length", o.length,
                  "Length of a generated road, m (default 1000); with a profile file, the distance to travel");
  cmd->add_option("--dx", o.dx, "Sample interval of a generated road, m")->capture_default_str();
  cmd->add_option("--seed", o.seed, "Random seed of a generated road")->capture_default_str();
  cmd->add_option("--tracks", o.tracks,
                  "Tracks of a generated road (1 or 2; default: 2 when the model's tyres use the left and right "
                  "tracks, else 1)");
  cmd->add_option("--coherence", o.coherence,
                  "Two-track coherence of a generated road: none|full|piecewise:n1=N|parametric:class=C (default: "
                  "parametric:class=C when two tracks are made for a two-track model, none with --tracks 2)");
  cmd->add_flag("--same-track", o.same_track,
                "Let a two-track model's left and right tyres both read a one-track profile file (refused "
                "otherwise)");
  cmd->add_option("--track-width", o.track_width,
                  "Distance between the two wheel tracks of a generated road, m (default 1.8; for a model with "
                  "`surface` tyres, its own track width), and where a two-track file's tracks lie for those tyres");
  cmd->add_option("--units", o.units, "Elevation units of a profile file without unit information: m|mm");
  cmd->add_flag("--strict", o.strict, "Refuse irregularly spaced profiles instead of resampling them");
  cmd->add_option("--add", o.add, "Add a feature to the road, e.g. bump:at=50,height=0.08,length=3.7 (repeatable)");
}

}  // namespace roughride::cli

namespace roughride::cli {

RoadProfile load_road_and_warn(const Model& model, const RoadCliOptions& options) {
  std::vector<std::string> warnings;
  RoadProfile road = roughride::load_road_for(model, options, &warnings);
  for (const auto& w : warnings) std::cerr << "roughride: warning: " << w << "\n";
  return road;
}

}  // namespace roughride::cli
