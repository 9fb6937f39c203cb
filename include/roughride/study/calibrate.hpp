// Calibration of a model against measurements (`roughride calibrate`): the
// model's parameters, each within bounds, fitted by NLopt to minimise a
// weighted sum of the terms a ride study uses (the tractor-semitrailer study):
//
//   acceleration_r2    1 − R² of a channel against position, R² = 1 −
//                      Σ(ζ−η)²/Σ(ζ−ζ̄)² with ζ measured, η simulated, over
//                      the measured positions past a lead-in;
//   natural_frequency  |f_sim − f_meas| / f_meas of the first spectral peak
//                      of a channel within a band (the same Welch estimator
//                      and parabolic peak on both signals; the measured one
//                      may be given in Hz instead);
//   e_kg               ((E_sim − E_meas) / E_meas)² of a coastdown's kinetic
//                      energy lost per kg (the squared error of E_kg, made
//                      relative so that weights compare like with like);
//   wheel_loads        Σ|W_sim − W_meas| / ΣW_meas over weighed wheels (the
//                      weight-distribution objective: a sum of absolute
//                      wheel-load errors), from the model's static equilibrium.
//
// The study (a YAML file, docs/calibrate.md) is parsed into plain data
// (CalibrationStudy), with the measurements already read and put on
// position; evaluate_calibration() is the objective at one set of parameter
// values (load the model with them, run each simulation the terms need
// once, judge); calibrate() drives NLopt over it. The judging itself is the
// library's pure comparisons (signal/compare.hpp), the same code that judges
// any pair of signals.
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

namespace roughride {

// One fitted parameter: a model-file parameter (any name `--set` takes),
// searched within [lower, upper]; `initial` defaults to the model's value.
struct CalibrationParameter {
  std::string name;
  double lower = 0, upper = 0, initial = 0;
  std::string where;  // "file:line" of its study entry, for messages
};

// One simulation the terms read: the model over a road at a speed, at
// constant speed or coasting down.
struct CalibrationRun {
  std::string name;
  std::string road;          // ROAD (profile file or generator spec), resolved against the study's folder
  double length = 0;         // m, for generator specs (0: the generator's default)
  double dx = 0.05;          // m, for generator specs
  std::uint64_t seed = 1;    // for generator specs
  std::vector<std::string> add;  // road features (`--add`: ramp, step, bump, …)
  double speed = 0;          // m/s: the constant speed, or the coastdown's initial speed
  LongitudinalMode longitudinal = LongitudinalMode::constant;
  double wind = 0;           // m/s, head wind (coastdown)
  double distance = 0;       // m to travel; 0: the road's length
  double rate = 200;         // Hz, output samples the terms read
  std::string where;
};

enum class CalibrationTermKind { acceleration_r2, natural_frequency, e_kg, wheel_loads };
const char* calibration_term_name(CalibrationTermKind kind);

// A measured signal, several runs averaged: against position (m) for R²,
// and each run's own time series (s) for the spectral peak.
struct MeasuredSignal {
  std::vector<double> x, value;               // uniform in x: the runs' mean
  std::vector<std::vector<double>> time_runs; // per run with a time base, its samples
  std::vector<double> time_rates;             // Hz, per time run
  std::size_t runs = 0;
};

struct CalibrationTerm {
  CalibrationTermKind kind = CalibrationTermKind::acceleration_r2;
  std::string label;        // "acceleration_r2 rough seat.az", for reports
  double weight = 1;
  int run = -1;             // index into CalibrationStudy::runs (none for wheel_loads)
  std::string channel;      // model channel (r2, frequency)
  MeasuredSignal measured;  // r2, frequency (from files)
  double skip = 0;          // r2: metres of the run ignored before comparing (lead-in)
  double lowpass_wavenumber = 0;  // r2: cycles/m, both signals low-passed on position (the study: 2); 0: none
  double band_lo = 0.5, band_hi = 30;  // frequency: Hz
  double segment_s = 0;     // frequency: Welch segment, s (0: compare_spectra's automatic choice)
  double measured_value = 0;  // frequency: Hz (when given, not from files); e_kg: J/kg
  // wheel_loads: each weighed wheel as the tyres it sums (a dual pair) and
  // its load in N.
  std::vector<std::pair<std::vector<std::string>, double>> wheel_loads;
  std::string where;
};

enum class CalibrationAlgorithm { bobyqa, neldermead, sbplx, cobyla, crs2, isres, direct };
// Throws InputError (field "algorithm") for an unknown name.
CalibrationAlgorithm parse_calibration_algorithm(const std::string& name);
const char* calibration_algorithm_name(CalibrationAlgorithm a);
bool is_global(CalibrationAlgorithm a);

struct CalibrationStudy {
  std::string file;                   // the study file
  std::string model;                  // built-in name or model file (resolved against the study's folder)
  ParameterOverrides fixed;           // `set:` values applied under the fitted ones
  std::vector<CalibrationParameter> parameters;
  std::vector<CalibrationRun> runs;
  std::vector<CalibrationTerm> terms;
  CalibrationAlgorithm algorithm = CalibrationAlgorithm::bobyqa;
  bool polish = true;                 // a global search is followed by BOBYQA from its best point
  int max_evaluations = 200;          // per algorithm
  double x_tolerance = 1e-4;          // relative to each parameter's range
  double f_tolerance = 1e-8;          // relative change of the objective
  std::uint64_t seed = 1;             // NLopt's random seed (global algorithms)
  std::string output;                 // fitted model file ("" : chosen by the CLI)
  SimulationOptions simulation;       // solver and tolerances of every run
  // Threads for one evaluation's runs, which are independent (the sections
  // of a coastdown, the speeds of a ride): 1 runs them in turn, 0 on as
  // many threads as the machine has. The objective is the same for any value.
  int jobs = 0;
};

// Reads a study file; measured files are read and put on position here.
// Throws InputError naming the study (or measured) file, line and field.
// The files a study names (model, roads, measurements, timing tables, the
// fitted model it writes) lie in the study's folder: an absolute path or
// one leading out of it is refused unless allow_outside_paths (a study is
// often received from someone else, and run where it can reach much).
CalibrationStudy read_calibration_study(const std::string& path, bool allow_outside_paths = false);
CalibrationStudy parse_calibration_study(const std::string& yaml_text, const std::string& file,
                                         bool allow_outside_paths = false);

// Builds a run's road for a model (the CLI passes its model-aware loader).
using CalibrationRoadLoader = std::function<RoadProfile(const Model& model, const CalibrationRun& run)>;
// The roads of the runs that terms read (the others left empty), built once
// for the model at the initial values: a fitted parameter does not move the
// road (a generated road's track width is the initial model's).
std::vector<RoadProfile> load_calibration_roads(const CalibrationStudy& study, const CalibrationRoadLoader& load_road);

struct CalibrationTermValue {
  double value = 0;        // the term before its weight (0 is a perfect fit)
  double simulated = 0;    // r2: R²; frequency: Hz; e_kg: J/kg; wheel_loads: N total |error|
  double measured = 0;     // frequency: Hz; e_kg: J/kg; wheel_loads: N total
};

struct CalibrationEvaluation {
  double objective = 0;                     // Σ weight·value
  std::vector<CalibrationTermValue> terms;  // per study term
};

// The objective at `values` (one per study parameter, in order). Throws
// NumericalError when a run diverges, InputError for a bad parameter set.
CalibrationEvaluation evaluate_calibration(const CalibrationStudy& study, const std::vector<double>& values,
                                           const std::vector<RoadProfile>& roads);

struct CalibrationProgress {
  int evaluation = 0;            // 1-based, over all stages
  std::string stage;             // algorithm name
  double objective = 0;          // this evaluation's (NaN when it failed)
  double best = 0;
  const std::vector<double>* values = nullptr;
  std::string failure;           // why the evaluation failed (a diverging run), else empty
};

struct CalibrationResult {
  std::vector<double> initial, fitted;
  CalibrationEvaluation at_initial, at_fitted;
  int evaluations = 0, failed_evaluations = 0;
  std::vector<std::pair<std::string, std::string>> stages;  // algorithm, NLopt's stopping reason
};

// Minimises the study's objective. Parameters are searched in coordinates
// scaled to [0, 1] over their bounds. An evaluation whose run fails
// numerically scores ten times the worst successful one (reported through
// `progress`); when the initial point fails, NumericalError.
CalibrationResult calibrate(const CalibrationStudy& study, const std::vector<RoadProfile>& roads,
                            const std::function<void(const CalibrationProgress&)>& progress = {});

// The model file with the fitted values written over its parameters' (and
// the study's fixed `set` values), headed by a comment saying where they
// came from: the file `calibrate` writes.
std::string calibrated_model_text(const CalibrationStudy& study, const CalibrationResult& result);

}  // namespace roughride
