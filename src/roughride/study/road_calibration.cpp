#include "roughride/study/road_calibration.hpp"

#include <fmt/format.h>
#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "road_inference_detail.hpp"
#include "roughride/error.hpp"
#include "roughride/io/tokenizer.hpp"
#include "roughride/solve/road_estimator.hpp"

namespace roughride {
using detail::median;

namespace {

double max_tire_offset(const Model& model) {
  double d = 0;
  for (const Tire& t : model.tires) d = std::max(d, t.offset);
  return d;
}

// The reference stretch as a calibrate study: one run over the known road
// at the record's speed there, one 1 − R² term per channel on position.
RoadCalibrationResult by_reference(const DriveRecord& record, const RoadCalibrationOptions& o, const Model& initial) {
  const RoadProfile& ref = o.reference;
  if (ref.tracks.empty() || ref.samples() < 2)
    throw InputError(ref.source, 0, "--reference", "the reference profile holds no road");
  const double lead = max_tire_offset(initial) + 20.0;  // the rear axles on the road, the start's transient gone
  const double from = std::max(record.position.front(), ref.x0);
  const double to = std::min(record.position.back(), ref.x0 + ref.length());
  if (!(to - from > lead + 30.0))
    throw InputError(ref.source, 0, "--reference",
                     fmt::format("the record ({:.1f}–{:.1f} m) and the reference ({:.1f}–{:.1f} m) share {:.1f} m: "
                                 "the calibration needs {:.0f} m (the vehicle's length, a lead-in, 30 m compared)",
                                 record.position.front(), record.position.back(), ref.x0, ref.x0 + ref.length(),
                                 std::max(0.0, to - from), lead + 30.0));
  std::vector<std::size_t> rows;
  std::vector<double> speeds, steps;
  for (std::size_t i = 0; i < record.position.size(); ++i)
    if (record.position[i] >= from && record.position[i] <= to) {
      rows.push_back(i);
      speeds.push_back(record.speed[i]);
      if (i > 0) steps.push_back(record.t[i] - record.t[i - 1]);
    }
  CalibrationStudy s;
  s.file = record.source;
  s.model = o.model;
  s.fixed = o.fixed;
  s.parameters = o.parameters;
  s.max_evaluations = o.max_evaluations;
  CalibrationRun run;
  run.name = "reference";
  run.speed = median(speeds);
  run.distance = to - ref.x0;
  run.rate = steps.empty() ? 100.0 : 1.0 / median(steps);
  run.where = ref.source;
  s.runs.push_back(run);
  for (std::size_t c = 0; c < record.channels.size(); ++c) {
    CalibrationTerm t;
    t.kind = CalibrationTermKind::acceleration_r2;
    t.label = "reference " + record.channel_names[c];
    t.run = 0;
    t.channel = record.channel_names[c];
    t.skip = std::max(0.0, from - ref.x0) + lead;
    t.where = record.source;
    // The sensor's offset (the bias the estimator carries as a state) is
    // not the model's to explain: the record's mean over the stretch is
    // taken out, the engine's channels being motions about the static state.
    double mean = 0;
    for (std::size_t i : rows) mean += record.channels[c][i];
    mean /= double(rows.size());
    for (std::size_t i : rows) {
      t.measured.x.push_back(record.position[i] - ref.x0);
      t.measured.value.push_back(record.channels[c][i] - mean);
    }
    t.measured.runs = 1;
    s.terms.push_back(std::move(t));
  }
  const std::vector<RoadProfile> roads{ref};
  const CalibrationResult r = calibrate(s, roads);
  RoadCalibrationResult out;
  out.parameters = o.parameters;
  out.fitted = r.fitted;
  out.objective_before = r.at_initial.objective;
  out.objective_after = r.at_fitted.objective;
  out.evaluations = r.evaluations;
  out.objective = fmt::format("Σ over {} channel(s) of 1 − R² between the record and the model re-simulated over "
                              "the reference ({:.0f}–{:.0f} m)",
                              record.channels.size(), from, to);
  return out;
}

// Front–rear consistency: every axle of a track reads one road, delayed by
// its wheelbase (the estimator's delay line), so the filter predicts what
// the rear axles' sensors will read from the road the front ones revealed;
// its innovations there are the axles' disagreement, each weighed by its
// predicted variance. The parameters (with the prior's level and the
// noise) that maximise the record's likelihood make the axles agree best:
// the prediction-error method, which needs no reference road.
RoadCalibrationResult by_consistency(const DriveRecord& record, const RoadInferenceOptions& inference,
                                     const RoadCalibrationOptions& o, const Model& initial) {
  std::vector<double> offsets;
  for (const Tire& t : initial.tires)
    if (std::none_of(offsets.begin(), offsets.end(), [&](double x) { return std::abs(x - t.offset) < 0.01; }))
      offsets.push_back(t.offset);
  if (offsets.size() < 2)
    throw InputError(o.model, 0, "--consistency",
                     fmt::format("the model '{}' has one axle: front–rear consistency needs two or more on a track "
                                 "(use --reference)",
                                 initial.name));
  const detail::InferenceSetup setup = detail::prepare_inference(initial, record, inference);
  const double dx = setup.grid.dx;
  const std::size_t points =
      o.stretch > 0 ? std::min(setup.grid.points, std::size_t(o.stretch / dx) + 1) : setup.grid.points;
  detail::ModelFamily family;
  for (const CalibrationParameter& p : o.parameters) {
    family.lower.push_back(p.lower);
    family.upper.push_back(p.upper);
    family.initial.push_back(p.initial);
  }
  family.build = [&](const std::vector<double>& theta) {
    ParameterOverrides set = o.fixed;
    for (std::size_t i = 0; i < theta.size(); ++i) set.emplace_back(o.parameters[i].name, theta[i]);
    return load_model(o.model, set);
  };
  // The level and the noise start from the record's spectrum (not from the
  // initial model's likelihood fit, which would count the model's error as
  // noise); a σ the user gave is held: the model's error is what the
  // parameters are to remove.
  RoadEstimatorOptions probe = setup.estimator;
  probe.prior_gd = setup.spectral_gd;
  probe.noise_sd = setup.spectral_noise_sd;
  const detail::LikelihoodFit ml = detail::fit_by_likelihood(initial, probe, setup.grid, setup.result.prior_estimated,
                                                             setup.noise_given, &family, points, /*hold_given=*/true);
  RoadCalibrationResult out;
  out.parameters = o.parameters;
  out.fitted = ml.theta;
  const double innovations = double(points) * double(record.channels.size());
  out.objective_before = -ml.log_likelihood_before / innovations;
  out.objective_after = -ml.log_likelihood / innovations;
  if (!(out.objective_after <= out.objective_before)) {  // never hand back worse than the start
    out.fitted = family.initial;
    out.objective_after = out.objective_before;
  }
  out.evaluations = ml.evaluations;
  out.objective = fmt::format("the record's negative log-likelihood per sample under the road estimator (its "
                              "innovations: the rear axles' readings against the road the front ones revealed), on "
                              "the first {:.0f} m",
                              double(points - 1) * dx);
  return out;
}

}  // namespace

ParameterOverrides RoadCalibrationResult::overrides(const ParameterOverrides& fixed) const {
  ParameterOverrides o = fixed;
  for (std::size_t i = 0; i < parameters.size() && i < fitted.size(); ++i)
    o.emplace_back(parameters[i].name, fitted[i]);
  return o;
}

nlohmann::json road_calibration_json(const RoadCalibrationResult& r) {
  nlohmann::json fitted = nlohmann::json::object(), params = nlohmann::json::object();
  for (std::size_t i = 0; i < r.parameters.size() && i < r.fitted.size(); ++i) {
    const CalibrationParameter& p = r.parameters[i];
    fitted[p.name] = r.fitted[i];
    params[p.name] = {{"before", p.initial}, {"after", r.fitted[i]}, {"lo", p.lower}, {"hi", p.upper}};
  }
  return {{"calibrated", fitted},
          {"calibration",
           {{"objective", r.objective},
            {"objective_before", r.objective_before},
            {"objective_after", r.objective_after},
            {"evaluations", r.evaluations},
            {"parameters", params}}}};
}

std::vector<CalibrationParameter> parse_calibration_ranges(const std::string& text, const Model& model) {
  std::vector<CalibrationParameter> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    start = end + 1;
    if (item.empty()) {
      if (end >= text.size()) break;
      continue;
    }
    const std::size_t eq = item.find('='), colon = item.find(':', eq == std::string::npos ? 0 : eq);
    if (eq == std::string::npos || colon == std::string::npos)
      throw InputError("", 0, "--calibrate", fmt::format("'{}': expected NAME=LO:HI", item));
    CalibrationParameter p;
    p.name = item.substr(0, eq);
    p.where = "--calibrate";
    const auto number = [&](const std::string& s) {
      double v = 0;
      if (!text::parse_double(s, v) || !std::isfinite(v))
        throw InputError("", 0, "--calibrate", fmt::format("'{}': '{}' is not a number", item, s));
      return v;
    };
    p.lower = number(item.substr(eq + 1, colon - eq - 1));
    p.upper = number(item.substr(colon + 1));
    const auto it = std::find_if(model.parameters.begin(), model.parameters.end(),
                                 [&](const auto& mp) { return mp.first == p.name; });
    if (it == model.parameters.end())
      throw InputError("", 0, "--calibrate", fmt::format("the model '{}' has no parameter '{}'", model.name, p.name));
    if (!(p.lower < p.upper))
      throw InputError("", 0, "--calibrate", fmt::format("'{}': the lower bound must be below the upper", item));
    p.initial = it->second;
    if (!(p.initial >= p.lower && p.initial <= p.upper))
      throw InputError("", 0, "--calibrate",
                       fmt::format("'{}': the model's value {:g} lies outside the range", item, p.initial));
    if (std::any_of(out.begin(), out.end(), [&](const CalibrationParameter& q) { return q.name == p.name; }))
      throw InputError("", 0, "--calibrate", fmt::format("'{}' is named twice", p.name));
    out.push_back(p);
  }
  if (out.empty()) throw InputError("", 0, "--calibrate", "no parameter to calibrate");
  return out;
}

RoadCalibrationResult calibrate_for_road(const DriveRecord& record, const RoadInferenceOptions& inference,
                                         const RoadCalibrationOptions& options) {
  if (options.parameters.empty()) throw InputError("", 0, "--calibrate", "no parameter to calibrate");
  const Model initial = load_model(options.model, options.fixed);
  RoadCalibrationOptions o = options;
  for (CalibrationParameter& p : o.parameters) {
    const auto it = std::find_if(initial.parameters.begin(), initial.parameters.end(),
                                 [&](const auto& mp) { return mp.first == p.name; });
    if (it == initial.parameters.end())
      throw InputError("", 0, "--calibrate", fmt::format("the model '{}' has no parameter '{}'", initial.name, p.name));
    p.initial = std::clamp(it->second, p.lower, p.upper);
  }
  return o.mode == RoadCalibrationMode::reference ? by_reference(record, o, initial)
                                                  : by_consistency(record, inference, o, initial);
}

}  // namespace roughride
