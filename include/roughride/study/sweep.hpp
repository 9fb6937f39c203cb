// Sweeps (`roughride sweep`): the impact report run over a list of cases —
// speeds, parameter variations, load cases, road classes, seeds — with each
// case's headline figures and their relative change against the nominal
// (first) case.
//
// A case is one plain impact run: the model loaded with the case's parameter
// overrides, its road built, assess_impact() on the whole road. The nominal
// case therefore gives exactly the figures of `roughride impact` with the
// same options, and a case "k ×1.5" those of `impact --set k=1.5·k`.
//
// Models and roads are loaded serially first (the parsers, yaml-cpp and
// muparser, are not shared across threads); only assess_impact(), which
// reads its const Model and RoadProfile and keeps all its state on its own
// stack, runs on the worker threads. Results go to the case's own slot, so
// they do not depend on the thread count or on the order cases finish.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "roughride/model/model.hpp"
#include "roughride/road/profile.hpp"
#include "roughride/solve/simulate.hpp"
#include "roughride/study/impact.hpp"

namespace roughride {

// One parameter change of a case: set NAME to `amount`, or scale its
// nominal value (after the sweep's base --set overrides) by `amount`.
struct ParameterChange {
  enum class Kind { value, factor };
  std::string name;
  Kind kind = Kind::value;
  double amount = 0;
};

struct SweepCase {
  std::string name;                      // unique within the sweep ("nominal", "k_z-50%", "loaded", …)
  std::vector<ParameterChange> changes;  // on top of the base overrides
  double speed = 0;                      // m/s
  std::string road;                      // ROAD: profile file or generator spec
  std::uint64_t seed = 1;                // generator seed
  std::string origin;                    // the option that made the case, named in error messages
};

// Builds the road of a case (called serially, once per distinct road and
// seed; the CLI passes its load_road_for).
using SweepRoadLoader = std::function<RoadProfile(const Model& model, const std::string& road, std::uint64_t seed)>;

struct SweepOptions {
  std::string model;                // built-in name or model file
  ParameterOverrides base;          // applied to every case (--set)
  SimulationOptions simulation;     // speed is the case's
  ImpactOptions impact;             // segment_length is forced to 0 (headline totals only); progress unused
  SweepRoadLoader load_road;        // required
  int jobs = 0;                     // worker threads; 0 = std::thread::hardware_concurrency()
  // Called after each case with the number done and the total, from the
  // worker that finished it (so possibly from several threads).
  std::function<void(std::size_t done, std::size_t total)> progress;
};

// One headline figure of a case.
struct SweepFigure {
  std::string key;  // "aw_z", "av_health", … (see headline_figures)
  double value = 0;
};

struct SweepResult {
  SweepCase spec;
  ParameterOverrides parameters;  // the case's changes as absolute values, in their order
  ParameterOverrides nominal_parameters;  // the nominal model's values of the parameters the case changes
  ImpactReport report;            // the whole-road impact report (segment length 0)
  std::vector<SweepFigure> figures;
  // Per figure, (value − nominal) / nominal; nullopt where the nominal value
  // is 0 or the nominal case lacks the figure.
  std::vector<std::optional<double>> change;
};

// The headline figures of an impact report, in this order: a_w per seat
// axis present ("aw_x", "aw_y", "aw_z", "aw_roll", "aw_pitch"; m/s², rad/s²),
// "av_health" (√((1.4·a_wx)² + (1.4·a_wy)² + a_wz²)), "a8_av" (av_health·√(T/8 h)),
// "a8" (EU highest-axis A(8)), "vdv" (seat z), "dlc" (worst tyre),
// "lift_off_share", "min_tire_load_N", "road_damage_factor", "energy_per_km_J",
// when cruising "fuel_l_per_100km" and "fuel_roughness_l_per_100km" (the
// fuel on the profile, and its excess over the profile smoothed over 30 m),
// "iri_<track>" (m/km) per road track.
std::vector<SweepFigure> headline_figures(const ImpactReport& report);

// (value − nominal) / nominal per figure of `figures`, matched by key.
std::vector<std::optional<double>> relative_changes(const std::vector<SweepFigure>& figures,
                                                    const std::vector<SweepFigure>& nominal);

// The absolute overrides of a case's changes, factors taken of the nominal
// model's resolved parameters. Throws InputError naming `change_origin`
// for a parameter the model does not have.
ParameterOverrides resolve_changes(const Model& nominal, const std::vector<ParameterChange>& changes,
                                   const std::string& change_origin);

// Runs the cases; the first is the nominal. Throws InputError for bad cases
// (unknown parameter, duplicate name, no road loader), and rethrows the first
// failure of a case (in case order, not finishing order), its message
// prefixed with the case name.
std::vector<SweepResult> run_sweep(const std::vector<SweepCase>& cases, const SweepOptions& options);

// ---- Building the case list (the CLI's syntax; parsed here so it is tested
// without a process) --------------------------------------------------------

// A change level: "+50%", "-25%", "50%" (= +50 %) and "*1.5" are factors of
// the nominal value; a plain number is an absolute value. Throws InputError
// naming `option`.
ParameterChange parse_change_level(const std::string& name, const std::string& level, const std::string& option);

// "--vary P[,P2…]=L1[,L2…]": one case per parameter and level (parameter
// outermost), each named "P" + level ("k_z-50%", "k_z*1.5", "k_z=2000").
struct SweepVary {
  std::vector<std::string> parameters;
  std::vector<std::string> levels;
};
SweepVary parse_vary(const std::string& text);

// "--case NAME:P=L[,P2=L2…]": one case with all the changes.
struct SweepNamedCase {
  std::string name;
  std::vector<ParameterChange> changes;
};
SweepNamedCase parse_named_case(const std::string& text);

// One-at-a-time design around the nominal (first) case: each extra speed,
// each parameter level, each named case, each road class and each extra seed
// changes one thing of the nominal and nothing else. Values equal to the
// nominal's (a speed, class or seed repeated) make no case of their own.
struct SweepPlan {
  double speed = 0;                       // m/s, nominal
  std::vector<double> speeds;             // m/s, extra speeds
  std::string road;                       // nominal ROAD
  std::vector<std::string> road_classes;  // ISO 8608 classes "A"…"H": roads iso8608:<class>
  std::uint64_t seed = 1;                 // nominal seed
  std::vector<std::uint64_t> seeds;       // extra seeds
  std::vector<SweepVary> vary;
  std::vector<SweepNamedCase> cases;
};
std::vector<SweepCase> build_sweep_cases(const SweepPlan& plan);

}  // namespace roughride
