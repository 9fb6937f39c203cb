// Calibrating the vehicle for the road from the ride: the estimate is only
// as good as the model, so some of its parameters are fitted to the record
// itself before the road is inferred. Two ways:
//
//   reference    the drive passes over a stretch whose profile is known: the
//                model re-simulated there (the time-domain engine) is fitted
//                to the record by the calibrate machinery (NLopt, the
//                objective Σ over channels of 1 − R²);
//   consistency  no reference: every axle of a track reads one road delayed
//                by its wheelbase (the estimator's delay line), so the filter
//                predicts the rear axles' readings from the road the front
//                ones revealed; the parameters (with the prior's level and
//                any estimated noise) that maximise the record's likelihood
//                make the axles agree best (the prediction-error form of
//                the front–rear consistency of Zhao, Nagayama & Xue's
//                follow-up). The objective reported is the negative
//                log-likelihood per sample.
//
// Units: SI (the record as DriveRecord holds it; positions in m).
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "roughride/road/profile.hpp"
#include "roughride/study/calibrate.hpp"
#include "roughride/study/road_inference.hpp"

namespace roughride {

enum class RoadCalibrationMode { reference, consistency };

struct RoadCalibrationOptions {
  std::string model;                             // built-in name or model file
  ParameterOverrides fixed;                      // values set under the fitted ones (the CLI's --set)
  std::vector<CalibrationParameter> parameters;  // searched within their bounds, from the model's values
  RoadCalibrationMode mode = RoadCalibrationMode::reference;
  // reference: the known road, its x in the record's position frame (the
  // record's `x`, or the distance from its first row).
  RoadProfile reference;
  int max_evaluations = 80;
  // consistency: metres of record (from its start) the objective reads; 0: all.
  double stretch = 800;
};

struct RoadCalibrationResult {
  std::vector<CalibrationParameter> parameters;  // with `initial` the model's value
  std::vector<double> fitted;
  double objective_before = 0, objective_after = 0;
  std::string objective;                         // what was minimised, in words
  int evaluations = 0;
  // The fixed values and the fitted ones: what load_model takes.
  ParameterOverrides overrides(const ParameterOverrides& fixed) const;
};

// "P=LO:HI[,P=LO:HI…]" (the --calibrate list), each name a parameter of
// `model`, LO < HI and the model's value inside. InputError, field
// "--calibrate", naming the entry.
std::vector<CalibrationParameter> parse_calibration_ranges(const std::string& text, const Model& model);

// Fits the parameters; the record is the one infer_road reads (channels in
// SI), `inference` its options (grid, noise, prior).
RoadCalibrationResult calibrate_for_road(const DriveRecord& record, const RoadInferenceOptions& inference,
                                         const RoadCalibrationOptions& options);

// {"calibrated": {name: value}, "calibration": {"objective", "objective_before",
// "objective_after", "evaluations", "parameters": {name: {"before", "after", "lo", "hi"}}}}
nlohmann::json road_calibration_json(const RoadCalibrationResult& result);

}  // namespace roughride
