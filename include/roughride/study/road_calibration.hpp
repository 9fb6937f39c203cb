// Calibrating the vehicle for the road from the ride: the estimate is only
// as good as the model, so some of its parameters are fitted to the record
// itself before the road is inferred. Two ways:
//
//   reference    the drive passes over a stretch whose profile is known: the
//                model re-simulated there (the time-domain engine) is fitted
//                to the record by the calibrate machinery (NLopt, the
//                objective Σ over channels of 1 − R²);
//   consistency  no reference: every axle reads its own copy of the road
//                (RoadEstimatorOptions::axles_apart) and the parameters are
//                chosen that make the axles' estimates of one track agree
//                after the wheelbase delay (Zhao, Nagayama & Xue's
//                self-calibration idea), the objective being the mean over
//                neighbouring axles of Σ(z_a − z_b)² / ½Σ(z_a² + z_b²) on
//                the band 1.3–30 m the IRI reads (0: they agree; 2: no
//                better than two unrelated roads).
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
