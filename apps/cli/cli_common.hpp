// Shared pieces of the roughride command line: verb registration, the
// flags every verb shares (mapped onto the library's option structs) and
// JSON printing.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "roughride/assess/shocks.hpp"
#include "roughride/io/option_values.hpp"
#include "roughride/study/run_inputs.hpp"
#include "roughride/solve/simulate.hpp"
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace roughride::cli {

// Each verb group lives in its own verb_*.cpp and registers its subcommands.
void register_model_verbs(CLI::App& app);     // models, model show, model check, modes
void register_simulate_verb(CLI::App& app);   // simulate
void register_road_verbs(CLI::App& app);      // road generate | analyze | filter
void register_spectral_verbs(CLI::App& app);  // spectral, frf
void register_signal_verbs(CLI::App& app);    // signal, vibration, compare
void register_impact_verb(CLI::App& app);     // impact

// The option values (speeds, durations, ranges, lists, --set, counts) are
// the library's: io/option_values.hpp.

// --longitudinal and --bsfc of the report verbs (impact, sweep), onto the
// library's ReportLongitudinalOptions (study/run_inputs.hpp).
void add_report_longitudinal_options(CLI::App* cmd, ReportLongitudinalOptions& o);

// Prints exactly one JSON object on stdout.
void print_json(const nlohmann::json& j);
void print_json(const nlohmann::json& j, std::ostream& out);

// --shocks and the working life of ISO 2631-5 (vibration, impact): the
// flags map onto the library's ShockExposure (validated there).
struct ShockCliOptions {
  bool on = false;
  ShockExposure life;  // its defaults are the library's; daily_exposure_s from --exposure
};
void add_shock_options(CLI::App* cmd, ShockCliOptions& o);
ShockExposure shock_exposure(const ShockCliOptions& o, double daily_exposure_s);
// The text report of both editions.
void print_shocks(const ShockDose2018& d2018, const ShockDose2004& d2004);

}  // namespace roughride::cli

#include "roughride/model/model.hpp"
#include "roughride/road/load.hpp"

namespace roughride::cli {

// The options every verb that takes a ROAD shares: the library's RoadRequest.
using RoadCliOptions = RoadRequest;

// The road options as a report's inputs (what to type to get the same road).
nlohmann::json road_inputs_json(const RoadCliOptions& o);
void add_road_options(CLI::App* cmd, RoadCliOptions& o, bool required = true);

// The library's load_road_for, its warnings printed on stderr.
RoadProfile load_road_and_warn(const Model& model, const RoadCliOptions& options);

}  // namespace roughride::cli
