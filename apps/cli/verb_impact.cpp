// impact: the main job — what this road does to this vehicle, per segment.
#include <cmath>
#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <optional>
#include <memory>

#include "cli_common.hpp"
#include "progress.hpp"
#include "python_module.hpp"
#include "roughride/study/impact.hpp"
#include "roughride/study/impact_json.hpp"
#include "roughride/assess/weighting.hpp"
#include "roughride/error.hpp"
#include "roughride/road/load.hpp"

namespace roughride::cli {
namespace {

struct ImpactArgs {
  std::string model, speed, html;
  ImpactRequest request;  // the library's options and their defaults
  ShockCliOptions shocks;
  std::vector<std::string> sets;
  RoadCliOptions road;
  bool json = false, quiet = false, distributions = false;
};

// "IRI" on a one-track road, "IRI left"/"IRI right" on two.
std::string iri_label(const std::vector<std::string>& tracks, std::size_t i) {
  return tracks.size() == 1 ? "IRI" : "IRI " + tracks[i];
}

std::string eu_word(const ImpactFigures& f) {
  return f.eu_limit_exceeded ? "LIMIT" : f.eu_action_exceeded ? "action" : "ok";
}

}  // namespace

void register_impact_verb(CLI::App& app) {
  auto a = std::make_shared<ImpactArgs>();
  auto* cmd = app.add_subcommand(
      "impact",
      "The road-impact report: simulate a vehicle over a road, then per segment and in total the road's IRI, the seat "
      "vibration (ISO 2631-1 a_w, VDV, A(8), EU 2002/44/EC verdict, comfort), the dynamic load coefficient and "
      "lift-off (safety), the fourth-power road-damage factor and the energy dissipated per km");
  cmd->add_option("MODEL", a->model, "Built-in model name or model file")->required();
  cmd->add_option("--set", a->sets, "Override a model parameter: NAME=VALUE (repeatable)");
  add_road_options(cmd, a->road);
  cmd->add_option("--speed", a->speed, "Forward speed: km/h (80, 80kmh) or m/s (22m/s)")->required();
  cmd->add_option("--segment", a->request.report.segment_length,
                  "Segment length, m (0: the whole road as one segment; at most 10 million segments)")
      ->capture_default_str();
  cmd->add_option("--exposure", a->request.exposure, "Daily exposure for A(8): 8h, 4.5h, 90min, 3600s")->capture_default_str();
  cmd->add_option("--rate", a->request.rate, "Simulation output rate, Hz (≥ 250 for ISO 2631 weighting)")->capture_default_str();
  cmd->add_option("--solver", a->request.solver, "auto (exact where it applies, else dopri5), dopri5, rk4, implicit or exact; see simulate --help")->capture_default_str();
  add_report_longitudinal_options(cmd, a->request.forward);
  cmd->add_option("--damage-exponent", a->request.report.damage_exponent, "Exponent of the road-damage power law")->capture_default_str();
  cmd->add_option("--sn-exponent", a->request.report.sn_exponent,
                  "Fatigue of every tyre load and element force (rainflow, Miner): Basquin S-N exponent m "
                  "(3: welded steel details)")
      ->capture_default_str();
  cmd->add_option("--seat-z", a->request.report.seat_z, "Seat vertical acceleration channel (default: the first vertical acceleration named seat…, else the first one)");
  cmd->add_option("--seat-x", a->request.report.seat_x, "Seat fore-aft acceleration channel (default: seat.ax if the model has it)");
  cmd->add_option("--seat-y", a->request.report.seat_y, "Seat lateral acceleration channel (default: seat.ay if the model has it)");
  cmd->add_option("--seat-roll", a->request.report.seat_roll,
                  "Seat roll angular acceleration channel, rad/s² (default: seat.aroll if the model has it)");
  cmd->add_option("--seat-pitch", a->request.report.seat_pitch,
                  "Seat pitch angular acceleration channel, rad/s² (default: seat.apitch if the model has it)");
  cmd->add_option("--jobs", a->request.report.jobs,
                  "Threads: 1 runs on one; otherwise (default: the machine's) a long road's pieces run in parallel, "
                  "or the assessments consume the simulation's samples on a second thread. The figures are the same "
                  "for any value");
  cmd->add_option("--piece", a->request.report.piece_length,
                  "Roads of two pieces or more run in pieces of at least this length, m, in parallel, each from a "
                  "lead-in in which the start is forgotten to 1e-12 (docs/impacts.md); 0: one run")
      ->capture_default_str();
  add_shock_options(cmd, a->shocks);
  cmd->add_flag("--quiet", a->quiet, "No progress messages on stderr");
  cmd->add_flag("--json", a->json, "Print one JSON object");
  cmd->add_flag("--distributions", a->distributions,
                "With --json: add the distributions the HTML report draws (the seat's PSDs and one-third octaves "
                "per axis, the tyre-load histograms, the road's PSD, an excerpt of the worst segment)");
  cmd->add_option("--html", a->html,
                  "Also write a self-contained HTML report (tables, figures as inline SVG, the inputs, the verdicts "
                  "explained); drawn by the Python package (docs/figures.md)");
  cmd->callback([a] {
    const Model model = load_model(a->model, parse_set_options(a->sets));
    const RoadProfile road = load_road_and_warn(model, a->road);
    ImpactRequest request = a->request;
    request.report.distributions = a->distributions || !a->html.empty();
    request.report.features = a->road.add;
    request.report.shocks = a->shocks.on;
    request.report.shock_life = a->shocks.life;
    SimulationOptions sim;
    ImpactOptions opt;
    impact_run_options(request, parse_speed(a->speed), a->road.length, road, sim, opt);
    std::optional<ProgressBar> bar;  // long roads only: a short run is over before a bar would help
    if (road.length() > 5000) {
      bar.emplace("roughride impact", a->quiet);
      opt.progress = [&bar](double share) { bar->update(share); };
    }
    const ImpactReport r = assess_impact(model, road, sim, opt);
    if (bar) bar->finish();

    nlohmann::json report = impact_report_json(r, opt.segment_length, opt.exposure_s, opt.sn_exponent);
    if (!a->html.empty())
      write_html_report("impact", report,
                        {{"verb", "impact"}, {"model", a->model}, {"model_source", model.source}, {"set", a->sets},
                         {"road", road_inputs_json(a->road)}, {"speed", a->speed}, {"segment_m", opt.segment_length},
                         {"exposure", request.exposure}, {"solver", request.solver}, {"rate_hz", request.rate},
                         {"longitudinal", request.forward.longitudinal}, {"damage_exponent", opt.damage_exponent},
                         {"bsfc_g_per_kwh", request.forward.bsfc},
                         {"sn_exponent", opt.sn_exponent}},
                        a->html);
    if (a->json) {
      if (!a->distributions) report.erase("distributions");
      print_json(report);
      return;
    }
    std::cout << fmt::format("Road impact: {} at {:.0f} km/h over {} ({:.0f} m), exposure {:.1f} h, seat {}\n\n", r.model,
                             r.speed * 3.6, r.road, r.total.end_m - r.total.start_m, opt.exposure_s / 3600,
                             r.seat_channel);
    std::string iri_head;
    for (std::size_t i = 0; i < r.tracks.size(); ++i) iri_head += fmt::format(" {:>9}", iri_label(r.tracks, i));
    // Columns as wide as their longest entry: comfort labels run to 40
    // characters, lead-in segments start below 0.
    const auto label = [](const ImpactFigures& f) { return fmt::format("{:.0f} to {:.0f}", f.start_m, f.end_m); };
    std::size_t seg_w = std::string("segment m").size(), comfort_w = std::string("comfort").size();
    for (const auto* f : {&r.total}) comfort_w = std::max(comfort_w, f->comfort.size());
    for (const auto& f : r.segments) {
      seg_w = std::max(seg_w, label(f).size());
      comfort_w = std::max(comfort_w, f.comfort.size());
    }
    std::cout << fmt::format("{:>{}}{} {:>7} {:>7} {:>7} {:>6}  {:<{}} {:>6} {:>7} {:>7} {:>8}\n", "segment m", seg_w,
                             iri_head, "a_w", "VDV", "A(8)", "EU", "comfort", comfort_w, "DLC", "lift %", "damage",
                             "kJ/km");
    auto row = [&](const ImpactFigures& f, const std::string& text) {
      std::string iri_cols;
      for (double v : f.iri) iri_cols += fmt::format(" {:>9.2f}", v);
      std::cout << fmt::format("{:>{}}{} {:>7.3f} {:>7.2f} {:>7.3f} {:>6}  {:<{}} {:>6.3f} {:>7.2f} {:>7.3f} {:>8.1f}\n",
                               text, seg_w, iri_cols, f.aw, f.vdv, f.a8, eu_word(f), f.comfort, comfort_w, f.dlc,
                               100 * f.lift_off_share, f.road_damage_factor, f.energy_per_km / 1000);
    };
    for (const auto& f : r.segments) row(f, label(f));
    row(r.total, "total");
    if (r.total.fuel_l_per_100km >= 0) {
      std::cout << fmt::format("\n{:>{}} {:>10} {:>10} {:>10}\n", "segment m", seg_w, "fuel", "smoothed", "roughness");
      for (const auto& f : r.segments)
        std::cout << fmt::format("{:>{}} {:>10.2f} {:>10.2f} {:>10.3f}\n", label(f), seg_w, f.fuel_l_per_100km,
                                 f.fuel_smooth_l_per_100km, f.fuel_roughness_l_per_100km);
      std::cout << fmt::format("{:>{}} {:>10.2f} {:>10.2f} {:>10.3f}\n", "total", seg_w, r.total.fuel_l_per_100km,
                               r.total.fuel_smooth_l_per_100km, r.total.fuel_roughness_l_per_100km);
      std::cout << "fuel in L/100 km cruising at " << request.forward.bsfc
                << " g/kWh; smoothed: the profile averaged over 30 m (grades kept); roughness: the difference.\n";
    }
    // Wear indicators: the dissipated energy by where the heat goes.
    std::cout << fmt::format("\n{:>{}} {:>10} {:>10} {:>10}\n", "segment m", seg_w, "dampers", "tyres", "friction");
    const auto wear_row = [&](const ImpactFigures& f, const std::string& name) {
      std::cout << fmt::format("{:>{}} {:>10.1f} {:>10.1f} {:>10.1f}\n", name, seg_w, f.dampers_per_km / 1e3,
                               f.tires_per_km / 1e3, f.friction_per_km / 1e3);
    };
    for (const auto& f : r.segments) wear_row(f, label(f));
    wear_row(r.total, "total");
    std::cout << "wear: the energy dissipated, kJ/km, in dampers, in tyres (damping, sidewalls) and in dry friction.\n";
    std::cout << "\nIRI in m/km; a_w (Wk) in m/s²; VDV in m/s^1.75 over the segment; A(8) in m/s² for the exposure, EU "
                 "2002/44/EC action 0.5 / limit 1.15;\nDLC = σ(tyre load)/static load of the worst tyre; lift % = share "
                 "of time a tyre is off the road; damage = E[(P/P_static)^"
              << opt.damage_exponent << "] of the worst tyre; energy dissipated in dampers and tyres.\n";
    if (r.total.seat_axes.size() > 1) {
      // The per-axis seat figures of the whole run (off-road studies
      // publish these: the forestry-skidder study).
      std::size_t ch_w = std::string("channel").size();
      for (const auto& s : r.total.seat_axes) ch_w = std::max(ch_w, s.channel.size());
      std::cout << fmt::format("\nSeat per axis over the run (ISO 2631-1):\n{:<6} {:<{}} {:>9} {:>9} {:>9} {:>9}\n",
                               "axis", "channel", ch_w, "weighting", "r.m.s.", "a_w", "VDV");
      for (const auto& s : r.total.seat_axes)
        std::cout << fmt::format("{:<6} {:<{}} {:>9} {:>9.3f} {:>9.3f} {:>9.3f}\n", s.axis, s.channel, ch_w,
                                 weighting_name(s.weighting), s.rms, s.aw, s.vdv);
      std::cout << fmt::format("a_v (health, √((1.4·a_wx)² + (1.4·a_wy)² + a_wz²)) = {:.3f} m/s², A(8) = a_v·√(T/8 h) "
                               "= {:.3f} m/s²; EU highest-axis A(8) = {:.3f} m/s²\n(x, y, z in m/s², roll and pitch "
                               "in rad/s²)\n",
                               r.total.av_health, r.total.a8_av, r.total.a8);
    }
    if (r.total.shocks) print_shocks(r.total.shocks->iso2018, r.total.shocks->iso2004);
    if (!r.features.empty()) {
      std::cout << "\nRoad features (from the front tyre reaching each until the last tyre has left it, plus 1 s):\n";
      for (const ImpactFeature& f : r.features) {
        const FeaturePeaks& p = f.peaks;
        if (p.samples == 0) {
          std::cout << fmt::format("  {}: not reached by the run\n", p.window.spec);
          continue;
        }
        std::cout << fmt::format("  {}: {:.2f} to {:.2f} m, {:.3f} to {:.3f} s; seat {} {:+.3g} to {:+.3g} m/s², tyre "
                                 "load {:.0f} N ({}) to {:.0f} N ({})\n",
                                 p.window.spec, p.window.from_m, p.window.to_m, p.t_from, p.t_to, r.seat_channel,
                                 f.seat_az_min, f.seat_az_max, f.tire_load_min, f.tire_min, f.tire_load_max, f.tire_max);
      }
    }
    std::size_t name_w = std::string("tyre/element").size();
    for (const auto& f : r.fatigue) name_w = std::max(name_w, f.name.size());
    std::cout << fmt::format("\nFatigue over the run (rainflow ASTM E1049, Miner, S-N exponent m = {:g}; equivalent "
                             "range at 1 cycle/s):\n",
                             opt.sn_exponent);
    std::cout << fmt::format("{:<{}} {:>8} {:>10} {:>14} {:>12}\n", "tyre/element", name_w, "kind", "cycles",
                             "max range N", "eq. range N");
    for (const auto& f : r.fatigue)
      std::cout << fmt::format("{:<{}} {:>8} {:>10.1f} {:>14.5g} {:>12.5g}\n", f.name, name_w, f.kind, f.result.cycles,
                               f.result.max_range, f.result.equivalent_range);
  });
}

}  // namespace roughride::cli
