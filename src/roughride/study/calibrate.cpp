// The calibration objective and its minimisation (include/roughride/study/
// calibrate.hpp). Orchestration only: the model is loaded with the trial
// values, each run the terms read is simulated once, and the terms are the
// library's comparisons of signals (signal/compare.hpp), the same code
// `roughride compare` uses on any pair of recordings. The optimiser is
// NLopt's (C API), on coordinates scaled to [0, 1] over each parameter's
// bounds so that one tolerance and one initial step fit every parameter.
#include <nlopt.h>

#include <algorithm>
#include <map>
#include <cmath>
#include <exception>
#include <fmt/format.h>
#include <limits>
#include <memory>

#include "roughride/error.hpp"
#include "roughride/parallel.hpp"
#include "roughride/model/description.hpp"
#include "roughride/signal/compare.hpp"
#include "roughride/signal/filter.hpp"
#include "roughride/signal/resample.hpp"
#include "roughride/signal/spectrum.hpp"
#include "roughride/study/calibrate.hpp"

namespace roughride {

namespace {

// A run's output: the front tyre's position and the channels its terms read.
struct RunRecord {
  std::vector<int> channels;                 // model channel indices, in record order
  std::vector<double> x;                     // m, per output sample
  std::vector<std::vector<double>> values;   // per recorded channel
  LongitudinalSummary longitudinal;
  bool needed = false;

  std::span<const double> channel(int model_channel) const {
    const auto it = std::find(channels.begin(), channels.end(), model_channel);
    return values[std::size_t(it - channels.begin())];
  }
};

ParameterOverrides overrides_for(const CalibrationStudy& s, const std::vector<double>& values) {
  ParameterOverrides o = s.fixed;
  for (std::size_t i = 0; i < s.parameters.size(); ++i) o.emplace_back(s.parameters[i].name, values[i]);
  return o;
}

std::vector<RunRecord> plan_runs(const CalibrationStudy& s, const Model& model) {
  std::vector<RunRecord> runs(s.runs.size());
  for (const CalibrationTerm& t : s.terms) {
    if (t.run < 0) continue;
    RunRecord& r = runs[std::size_t(t.run)];
    r.needed = true;
    if (!t.channel.empty()) {
      const int c = model.find_channel(t.channel);
      if (std::find(r.channels.begin(), r.channels.end(), c) == r.channels.end()) r.channels.push_back(c);
    }
  }
  return runs;
}

void simulate_run(const Model& model, const RoadProfile& road, const CalibrationStudy& s, std::size_t index,
                  RunRecord& rec) {
  const CalibrationRun& run = s.runs[index];
  SimulationOptions o = s.simulation;
  o.speed = run.speed;
  o.longitudinal = run.longitudinal;
  o.wind = run.wind;
  o.distance = run.distance;
  o.rate = run.rate;
  o.channels = rec.channels;
  if (o.channels.empty()) o.channels = {0};  // an e_kg run reads no channel, but a run reports one
  rec.values.assign(rec.channels.size(), {});
  const SimulationSummary summary = simulate(model, &road, o, [&](double, double x, std::span<const double> v) {
    rec.x.push_back(x);
    for (std::size_t c = 0; c < rec.channels.size(); ++c) rec.values[c].push_back(v[c]);
  });
  rec.longitudinal = summary.longitudinal;
}

// 1 − R² of the measured signal against the simulated one, interpolated on
// the measured positions inside the run past its lead-in.
CalibrationTermValue r2_term(const CalibrationTerm& t, const RunRecord& rec, int channel) {
  const std::span<const double> sim = rec.channel(channel);
  const double from = rec.x.front() + t.skip, to = rec.x.back();
  std::vector<double> x, zeta;
  for (std::size_t i = 0; i < t.measured.x.size(); ++i)
    if (t.measured.x[i] >= from && t.measured.x[i] <= to) {
      x.push_back(t.measured.x[i]);
      zeta.push_back(t.measured.value[i]);
    }
  if (x.size() < 16)
    throw InputError(t.where, 0, "measured",
                     fmt::format("{}: the measurement covers {} samples of the run's {:.1f}–{:.1f} m (past skip); "
                                 "at least 16 are needed",
                                 t.label, x.size(), from, to));
  std::vector<double> eta = interpolate_linear(rec.x, sim, x);
  if (t.lowpass_wavenumber > 0) {
    // Filtered as the measurement was: on its uniform grid. The lead-in
    // (skip) keeps the filter's start-up out of the comparison.
    std::vector<double> xs;
    for (double xm : t.measured.x)
      if (xm >= rec.x.front() && xm <= to) xs.push_back(xm);
    const double dx = (t.measured.x.back() - t.measured.x.front()) / double(t.measured.x.size() - 1);
    const std::vector<double> whole = lowpass_wavenumber(interpolate_linear(rec.x, sim, xs), dx, t.lowpass_wavenumber);
    const std::size_t offset = xs.size() - x.size();  // xs ⊇ x, same tail
    eta.assign(whole.begin() + std::ptrdiff_t(offset), whole.end());
  }
  const SignalComparison c = compare_pointwise(zeta, eta);
  return {1.0 - c.r2, c.r2, 0.0};
}

// The first natural frequency a signal shows: its Welch PSD's peak in the
// band (compare_spectra's segments), by the continuous centroid estimator
// so that the objective has no jumps for the optimiser to stall on.
double peak_frequency(std::span<const double> x, double fs, const CalibrationTerm& t) {
  CompareOptions opt;
  opt.band_lo_hz = t.band_lo;
  opt.band_hi_hz = t.band_hi;
  opt.segment_s = t.segment_s;
  if (x.size() < 16) return std::numeric_limits<double>::quiet_NaN();
  const Spectrum p = welch_psd(x, fs, comparison_segment(x.size(), fs, opt));
  return spectral_peak_centroid(p.frequency, p.value, t.band_lo, std::min(t.band_hi, 0.5 * fs));
}

// |f_sim − f_meas| / f_meas of the first spectral peak in the band.
CalibrationTermValue frequency_term(const CalibrationTerm& t, const RunRecord& rec, int channel,
                                    const CalibrationRun& run) {
  const double f_sim = peak_frequency(rec.channel(channel), run.rate, t);
  double f_meas = t.measured_value;
  if (!(f_meas > 0)) {
    if (!t.measured.time_runs.empty()) {
      f_meas = 0;
      for (std::size_t k = 0; k < t.measured.time_runs.size(); ++k)
        f_meas += peak_frequency(t.measured.time_runs[k], t.measured.time_rates[k], t);
      f_meas /= double(t.measured.time_runs.size());
    } else {
      // On position at constant speed: n cycles/m are n·v Hz.
      const double dx = (t.measured.x.back() - t.measured.x.front()) / double(t.measured.x.size() - 1);
      f_meas = peak_frequency(t.measured.value, run.speed / dx, t);
    }
  }
  if (!std::isfinite(f_meas) || !(f_meas > 0))
    throw InputError(t.where, 0, "band", fmt::format("{}: the measured signal has no spectral peak in {:g}–{:g} Hz",
                                                       t.label, t.band_lo, t.band_hi));
  if (!std::isfinite(f_sim))
    throw NumericalError(fmt::format("{}: the simulated signal has no spectral peak in {:g}–{:g} Hz", t.label,
                                     t.band_lo, t.band_hi));
  return {std::abs(f_sim - f_meas) / f_meas, f_sim, f_meas};
}

CalibrationTermValue wheel_load_term(const CalibrationTerm& t, const Model& model) {
  double error = 0, total = 0;
  for (const auto& [tires, measured] : t.wheel_loads) {
    double load = 0;
    for (const std::string& name : tires) load += model.static_state.tire_load[model.find_tire(name)];
    error += std::abs(load - measured);
    total += measured;
  }
  return {total > 0 ? error / total : error, error, total};
}

}  // namespace

std::vector<RoadProfile> load_calibration_roads(const CalibrationStudy& s, const CalibrationRoadLoader& load_road) {
  std::vector<double> initial;
  for (const CalibrationParameter& p : s.parameters) initial.push_back(p.initial);
  const Model model = load_model(s.model, overrides_for(s, initial));
  const std::vector<RunRecord> plan = plan_runs(s, model);
  std::vector<RoadProfile> roads(s.runs.size());
  for (std::size_t r = 0; r < s.runs.size(); ++r)
    if (plan[r].needed) roads[r] = load_road(model, s.runs[r]);
  return roads;
}

CalibrationEvaluation evaluate_calibration(const CalibrationStudy& s, const std::vector<double>& values,
                                           const std::vector<RoadProfile>& roads) {
  const Model model = load_model(s.model, overrides_for(s, values));
  std::vector<RunRecord> runs = plan_runs(s, model);
  // The runs are independent (each its own record; the model and roads are
  // read only): in parallel, each failure rethrown in run order.
  std::vector<std::size_t> needed;
  for (std::size_t r = 0; r < runs.size(); ++r)
    if (runs[r].needed) needed.push_back(r);
  const auto errors = detail::parallel_for(needed.size(), detail::worker_count(needed.size(), s.jobs), [&](std::size_t k) {
    const std::size_t r = needed[k];
    simulate_run(model, roads.at(r), s, r, runs[r]);
  });
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);

  CalibrationEvaluation e;
  for (const CalibrationTerm& t : s.terms) {
    CalibrationTermValue v;
    switch (t.kind) {
      case CalibrationTermKind::acceleration_r2:
        v = r2_term(t, runs[std::size_t(t.run)], model.find_channel(t.channel));
        break;
      case CalibrationTermKind::natural_frequency:
        v = frequency_term(t, runs[std::size_t(t.run)], model.find_channel(t.channel), s.runs[std::size_t(t.run)]);
        break;
      case CalibrationTermKind::e_kg: {
        const double sim = runs[std::size_t(t.run)].longitudinal.e_kg;
        const double rel = (sim - t.measured_value) / t.measured_value;
        v = {rel * rel, sim, t.measured_value};
        break;
      }
      case CalibrationTermKind::wheel_loads: v = wheel_load_term(t, model); break;
    }
    if (!std::isfinite(v.value)) throw NumericalError(fmt::format("{}: the term is not finite", t.label));
    e.objective += t.weight * v.value;
    e.terms.push_back(v);
  }
  return e;
}

namespace {

nlopt_algorithm nlopt_code(CalibrationAlgorithm a, std::size_t n) {
  switch (a) {
    // Powell's BOBYQA needs two or more variables; with one, NLopt's
    // subplex (a Nelder–Mead on subspaces) takes its place.
    case CalibrationAlgorithm::bobyqa: return n >= 2 ? NLOPT_LN_BOBYQA : NLOPT_LN_SBPLX;
    case CalibrationAlgorithm::neldermead: return NLOPT_LN_NELDERMEAD;
    case CalibrationAlgorithm::sbplx: return NLOPT_LN_SBPLX;
    case CalibrationAlgorithm::cobyla: return NLOPT_LN_COBYLA;
    case CalibrationAlgorithm::crs2: return NLOPT_GN_CRS2_LM;
    case CalibrationAlgorithm::isres: return NLOPT_GN_ISRES;
    case CalibrationAlgorithm::direct: return NLOPT_GN_DIRECT_L;
  }
  return NLOPT_LN_BOBYQA;
}

struct Search {
  const CalibrationStudy& study;
  const std::vector<RoadProfile>& roads;
  const std::function<void(const CalibrationProgress&)>& progress;
  nlopt_opt opt = nullptr;
  std::string stage;
  int evaluations = 0, failed = 0;
  double best = std::numeric_limits<double>::infinity(), worst = 0;
  std::vector<double> best_values;
  CalibrationEvaluation best_evaluation;
  std::exception_ptr error;
  bool strict = false;  // a numerical failure is thrown, not scored (the initial point)

  std::vector<double> values_of(const double* u) const {
    std::vector<double> v(study.parameters.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      const CalibrationParameter& p = study.parameters[i];
      v[i] = p.lower + std::clamp(u[i], 0.0, 1.0) * (p.upper - p.lower);
    }
    return v;
  }

  // Every point evaluated and its objective: a point the optimiser asks for
  // again (a polish starting from the best point, a simplex that shrinks
  // back onto a vertex) costs nothing and is not counted.
  std::map<std::vector<double>, double> seen;

  double evaluate(const double* u) {
    const std::vector<double> values = values_of(u);
    if (const auto it = seen.find(values); it != seen.end()) return it->second;
    ++evaluations;
    CalibrationProgress pr;
    pr.evaluation = evaluations;
    pr.stage = stage;
    pr.values = &values;
    double f = 0;
    try {
      CalibrationEvaluation e = evaluate_calibration(study, values, roads);
      f = e.objective;
      worst = std::max(worst, f);
      if (f < best) {
        best = f;
        best_values = values;
        best_evaluation = std::move(e);
      }
    } catch (const InputError& e) {
      // Bounds that reach an invalid model (a mass of zero): stop, saying where.
      std::string at;
      for (std::size_t i = 0; i < values.size(); ++i)
        at += fmt::format("{}{}={:g}", i ? ", " : "", study.parameters[i].name, values[i]);
      throw InputError(e.file(), e.line(), e.field(), e.detail() + " (at the trial values " + at + ")");
    } catch (const NumericalError& e) {
      if (strict) throw;
      // A trial the model cannot run (it diverges): scored worse than any
      // that runs, so the search turns away from it.
      ++failed;
      f = 10 * std::max(worst, 1e-3);
      pr.failure = e.what();
    }
    pr.objective = pr.failure.empty() ? f : std::numeric_limits<double>::quiet_NaN();
    pr.best = best;
    seen.emplace(values, f);
    if (progress) progress(pr);
    return f;
  }
};

double objective(unsigned n, const double* u, double* grad, void* data) {
  auto* s = static_cast<Search*>(data);
  if (grad)
    for (unsigned i = 0; i < n; ++i) grad[i] = 0;  // derivative-free algorithms only
  try {
    return s->evaluate(u);
  } catch (...) {
    s->error = std::current_exception();
    nlopt_force_stop(s->opt);
    return std::numeric_limits<double>::infinity();
  }
}

std::string run_stage(Search& search, CalibrationAlgorithm algorithm, std::vector<double>& u) {
  const std::size_t n = u.size();
  std::unique_ptr<std::remove_pointer_t<nlopt_opt>, decltype(&nlopt_destroy)> opt(
      nlopt_create(nlopt_code(algorithm, n), unsigned(n)), &nlopt_destroy);
  if (!opt) throw NumericalError("NLopt could not create the optimiser");
  search.opt = opt.get();
  search.stage = calibration_algorithm_name(algorithm);
  nlopt_set_lower_bounds1(opt.get(), 0.0);
  nlopt_set_upper_bounds1(opt.get(), 1.0);
  nlopt_set_min_objective(opt.get(), objective, &search);
  nlopt_set_maxeval(opt.get(), search.study.max_evaluations);
  nlopt_set_xtol_abs1(opt.get(), search.study.x_tolerance);
  if (search.study.f_tolerance > 0) nlopt_set_ftol_rel(opt.get(), search.study.f_tolerance);
  if (!is_global(algorithm)) nlopt_set_initial_step1(opt.get(), 0.1);
  nlopt_srand(static_cast<unsigned long>(search.study.seed));  // global algorithms' draws: repeatable
  double f = 0;
  const nlopt_result r = nlopt_optimize(opt.get(), u.data(), &f);
  search.opt = nullptr;
  if (search.error) std::rethrow_exception(search.error);
  if (r < 0 && r != NLOPT_ROUNDOFF_LIMITED)
    throw NumericalError(fmt::format("NLopt ({}) stopped: {}", search.stage, nlopt_result_to_string(r)));
  return nlopt_result_to_string(r);
}

}  // namespace

CalibrationResult calibrate(const CalibrationStudy& study, const std::vector<RoadProfile>& roads,
                            const std::function<void(const CalibrationProgress&)>& progress) {
  if (study.parameters.empty()) throw InputError(study.file, 0, "parameters", "no parameter to fit");
  Search search{study, roads, progress, nullptr, {}, 0, 0, std::numeric_limits<double>::infinity(), 0, {}, {}, {}, false, {}};
  std::vector<double> u;
  CalibrationResult result;
  for (const CalibrationParameter& p : study.parameters) {
    u.push_back((p.initial - p.lower) / (p.upper - p.lower));
    result.initial.push_back(p.initial);
  }
  // The initial point first, so that a model that cannot run at all says so.
  search.stage = "initial";
  search.strict = true;
  try {
    search.evaluate(u.data());
  } catch (const NumericalError& e) {
    throw NumericalError(std::string("the study's model does not run at its initial values: ") + e.what());
  }
  search.strict = false;
  result.at_initial = search.best_evaluation;

  result.stages.emplace_back(calibration_algorithm_name(study.algorithm), run_stage(search, study.algorithm, u));
  if (is_global(study.algorithm) && study.polish) {
    std::vector<double> from;
    for (std::size_t i = 0; i < study.parameters.size(); ++i) {
      const CalibrationParameter& p = study.parameters[i];
      from.push_back((search.best_values[i] - p.lower) / (p.upper - p.lower));
    }
    result.stages.emplace_back("bobyqa", run_stage(search, CalibrationAlgorithm::bobyqa, from));
  }
  result.fitted = search.best_values;
  result.at_fitted = search.best_evaluation;
  result.evaluations = search.evaluations;
  result.failed_evaluations = search.failed;
  return result;
}

std::string calibrated_model_text(const CalibrationStudy& study, const CalibrationResult& result) {
  ParameterOverrides o = study.fixed;
  for (std::size_t i = 0; i < study.parameters.size(); ++i) o.emplace_back(study.parameters[i].name, result.fitted[i]);
  const ModelDescription d = load_model_description(study.model, o);
  std::string head = fmt::format(
      "# Calibrated by `roughride calibrate {}`: objective {:.6g} -> {:.6g} in {} evaluations.\n", study.file,
      result.at_initial.objective, result.at_fitted.objective, result.evaluations);
  for (std::size_t i = 0; i < study.parameters.size(); ++i)
    head += fmt::format("#   {} = {} (initial {}, bounds [{}, {}])\n", study.parameters[i].name, result.fitted[i],
                        result.initial[i], study.parameters[i].lower, study.parameters[i].upper);
  return head + d.source_text;
}

}  // namespace roughride
