// `roughride calibrate STUDY.yaml`: fits model parameters to measurements
// with NLopt (study/calibrate.hpp, docs/calibrate.md) and writes the model
// file with the fitted values; progress on stderr, the report on stdout.
#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "roughride/error.hpp"
#include "progress.hpp"
#include "roughride/io/atomic_file.hpp"
#include "roughride/study/calibrate.hpp"

namespace roughride::cli {
namespace {

struct CalibrateArgs {
  std::string study, output, algorithm;
  int max_evaluations = 0, jobs = 0;
  bool json = false, quiet = false, evaluate_only = false, allow_outside_paths = false;
};

std::string default_output(const std::string& study) {
  const std::filesystem::path p(study);
  return (p.parent_path() / (p.stem().string() + ".fitted.yaml")).string();
}

nlohmann::json terms_json(const CalibrationStudy& s, const CalibrationEvaluation& initial,
                          const CalibrationEvaluation* fitted) {
  nlohmann::json terms = nlohmann::json::array();
  for (std::size_t i = 0; i < s.terms.size(); ++i) {
    const CalibrationTerm& t = s.terms[i];
    nlohmann::json j = {{"kind", calibration_term_name(t.kind)}, {"label", t.label}, {"weight", t.weight},
                        {"initial", initial.terms[i].value}};
    if (fitted) j["fitted"] = fitted->terms[i].value;
    const auto detail = [&](const CalibrationTermValue& v) -> nlohmann::json {
      switch (t.kind) {
        case CalibrationTermKind::acceleration_r2: return {{"r2", v.simulated}};
        case CalibrationTermKind::natural_frequency: return {{"simulated_hz", v.simulated}, {"measured_hz", v.measured}};
        case CalibrationTermKind::e_kg: return {{"simulated_j_per_kg", v.simulated}, {"measured_j_per_kg", v.measured}};
        case CalibrationTermKind::wheel_loads: return {{"abs_error_n", v.simulated}, {"measured_total_n", v.measured}};
      }
      return nullptr;
    };
    j["initial_detail"] = detail(initial.terms[i]);
    if (fitted) j["fitted_detail"] = detail(fitted->terms[i]);
    terms.push_back(j);
  }
  return terms;
}

std::string term_detail_text(const CalibrationTerm& t, const CalibrationTermValue& v) {
  switch (t.kind) {
    case CalibrationTermKind::acceleration_r2: return fmt::format("R² {:.4f}", v.simulated);
    case CalibrationTermKind::natural_frequency:
      return fmt::format("{:.3f} Hz (measured {:.3f})", v.simulated, v.measured);
    case CalibrationTermKind::e_kg: return fmt::format("{:.2f} J/kg (measured {:.2f})", v.simulated, v.measured);
    case CalibrationTermKind::wheel_loads:
      return fmt::format("Σ|error| {:.0f} N of {:.0f} N", v.simulated, v.measured);
  }
  return "";
}

void run_calibrate(const CalibrateArgs& a) {
  CalibrationStudy study = read_calibration_study(a.study, a.allow_outside_paths);
  if (!a.algorithm.empty()) study.algorithm = parse_calibration_algorithm(a.algorithm);
  if (a.max_evaluations > 0) study.max_evaluations = a.max_evaluations;
  if (a.jobs < 0) throw InputError("", 0, "--jobs", "the number of jobs must be at least 1 (0: all hardware threads)");
  study.jobs = a.jobs;
  const std::string output = !a.output.empty() ? a.output : !study.output.empty() ? study.output : default_output(a.study);

  const std::vector<RoadProfile> roads = load_calibration_roads(study, [](const Model& model, const CalibrationRun& run) {
    RoadCliOptions o;
    o.road = run.road;
    o.length = run.length;
    o.dx = run.dx;
    o.seed = run.seed;
    o.add = run.add;
    return load_road_and_warn(model, o);
  });

  if (a.evaluate_only) {
    std::vector<double> initial;
    for (const auto& p : study.parameters) initial.push_back(p.initial);
    const CalibrationEvaluation e = evaluate_calibration(study, initial, roads);
    if (a.json) {
      print_json({{"study", a.study}, {"objective", e.objective}, {"terms", terms_json(study, e, nullptr)}});
      return;
    }
    std::cout << fmt::format("objective at the initial values: {:.6g}\n", e.objective);
    for (std::size_t i = 0; i < study.terms.size(); ++i)
      std::cout << fmt::format("  {:<44} weight {:<6g} term {:<10.4g} {}\n", study.terms[i].label,
                               study.terms[i].weight, e.terms[i].value, term_detail_text(study.terms[i], e.terms[i]));
    return;
  }

  // On a terminal a bar (evaluations against the budget); in a log one line
  // per evaluation with its values.
  ProgressBar bar("roughride calibrate", a.quiet);
  const bool terminal = ::isatty(STDERR_FILENO) == 1;
  const int budget = study.max_evaluations * (is_global(study.algorithm) && study.polish ? 2 : 1) + 1;
  const auto progress = [&](const CalibrationProgress& p) {
    if (a.quiet) return;
    if (terminal) {
      bar.update(double(p.evaluation) / budget, fmt::format("{} evaluations, best {:.6g}", p.evaluation, p.best));
      return;
    }
    std::string values;
    for (std::size_t i = 0; i < study.parameters.size(); ++i)
      values += fmt::format(" {}={:.6g}", study.parameters[i].name, (*p.values)[i]);
    if (!p.failure.empty())
      std::cerr << fmt::format("calibrate [{}] {:>4}: failed ({}){}\n", p.stage, p.evaluation, p.failure, values);
    else
      std::cerr << fmt::format("calibrate [{}] {:>4}: {:.6g} (best {:.6g}){}\n", p.stage, p.evaluation, p.objective,
                               p.best, values);
  };
  const CalibrationResult r = calibrate(study, roads, progress);
  bar.finish();

  AtomicOutputFile out(output);
  out.stream() << calibrated_model_text(study, r);
  out.commit();

  if (a.json) {
    nlohmann::json params = nlohmann::json::array();
    for (std::size_t i = 0; i < study.parameters.size(); ++i) {
      const auto& p = study.parameters[i];
      const double span = p.upper - p.lower;
      params.push_back({{"name", p.name},
                        {"initial", r.initial[i]},
                        {"fitted", r.fitted[i]},
                        {"min", p.lower},
                        {"max", p.upper},
                        {"at_bound", std::min(r.fitted[i] - p.lower, p.upper - r.fitted[i]) <= 1e-3 * span}});
    }
    nlohmann::json stages = nlohmann::json::array();
    for (const auto& [alg, reason] : r.stages) stages.push_back({{"algorithm", alg}, {"result", reason}});
    print_json({{"study", a.study},
                {"model", study.model},
                {"output", output},
                {"stages", stages},
                {"evaluations", r.evaluations},
                {"failed_evaluations", r.failed_evaluations},
                {"objective", {{"initial", r.at_initial.objective}, {"fitted", r.at_fitted.objective}}},
                {"parameters", params},
                {"terms", terms_json(study, r.at_initial, &r.at_fitted)}});
  } else {
    std::cout << fmt::format("calibration of {} ({} evaluations", study.model, r.evaluations);
    for (const auto& [alg, reason] : r.stages) std::cout << fmt::format("; {}: {}", alg, reason);
    std::cout << fmt::format(")\nobjective {:.6g} -> {:.6g}\n", r.at_initial.objective, r.at_fitted.objective);
    std::cout << fmt::format("{:<24} {:>14} {:>14} {:>14} {:>14}\n", "parameter", "initial", "fitted", "min", "max");
    for (std::size_t i = 0; i < study.parameters.size(); ++i)
      std::cout << fmt::format("{:<24} {:>14.6g} {:>14.6g} {:>14.6g} {:>14.6g}\n", study.parameters[i].name,
                               r.initial[i], r.fitted[i], study.parameters[i].lower, study.parameters[i].upper);
    std::cout << "terms (value before weight; 0 is a perfect fit):\n";
    for (std::size_t i = 0; i < study.terms.size(); ++i)
      std::cout << fmt::format("  {:<44} {:>10.4g} -> {:<10.4g} {}\n", study.terms[i].label,
                               r.at_initial.terms[i].value, r.at_fitted.terms[i].value,
                               term_detail_text(study.terms[i], r.at_fitted.terms[i]));
  }
  std::cerr << fmt::format("roughride: wrote {}\n", output);
}

}  // namespace

void register_calibrate_verb(CLI::App& app) {
  auto a = std::make_shared<CalibrateArgs>();
  auto* cmd = app.add_subcommand(
      "calibrate",
      "Fit model parameters (any --set-able one, within bounds) to measurements with NLopt, minimising a weighted "
      "sum of terms: acceleration_r2 (1 - R^2 of a channel against position per sensor), natural_frequency "
      "(relative error of the first spectral peak), e_kg (relative squared error of a coastdown's kinetic energy "
      "lost per kg), wheel_loads (sum of absolute static wheel-load errors over their total). STUDY: a YAML file "
      "naming the model, the parameters with bounds, the runs (road, speed, constant or coastdown) and the terms "
      "with their measured files and weights; see docs/calibrate.md. Algorithms: bobyqa, neldermead, sbplx, "
      "cobyla (local), crs2, isres, direct (global; then polished by bobyqa). Progress on stderr; writes the model "
      "file with the fitted values (-o, else the study's `output`, else STUDY.fitted.yaml).");
  cmd->add_option("STUDY", a->study, "Calibration study (YAML)")->required();
  cmd->add_option("-o,--output", a->output, "Fitted model file to write");
  cmd->add_option("--algorithm", a->algorithm, "Override the study's algorithm");
  cmd->add_option("--max-evaluations", a->max_evaluations, "Override the study's evaluation budget (per stage)");
  cmd->add_option("--jobs", a->jobs,
                  "Threads for each evaluation's runs, which are independent (a coastdown's sections, a ride's "
                  "speeds): 1 runs them in turn; default the machine's. The fit is the same for any value. A point "
                  "the optimiser asks for again is not evaluated again");
  cmd->add_flag("--evaluate-only", a->evaluate_only,
                "Only evaluate the objective at the initial values (check a study; writes nothing)");
  cmd->add_flag("--quiet", a->quiet, "No progress lines on stderr");
  cmd->add_flag("--allow-outside-paths", a->allow_outside_paths,
                "Let the study name files outside its own folder (absolute paths, ../, links leading out); by "
                "default they are refused, as a study may come from someone else");
  cmd->add_flag("--json", a->json, "Print one JSON object on stdout");
  cmd->callback([a] { run_calibrate(*a); });
}

}  // namespace roughride::cli
