// Calibrating the vehicle for the road from the ride, closed loop: the
// record made by the model with one parameter off its nominal value, the
// calibration started from the nominal value must find the true one.
#include <gtest/gtest.h>

#include <iostream>

#include "road_inference_util.hpp"
#include "roughride/error.hpp"
#include "roughride/study/road_calibration.hpp"

namespace roughride {
namespace {

using testing_util::drive;

TEST(RoadCalibration, ReferenceStretchRecoversTheSuspensionStiffness) {
  // The quarter car's ks is 16 kN/m; the vehicle driven has 20 kN/m. The
  // first 300 m of the 500 m drive are over a known profile.
  const Model truth = load_model("quarter-car", {{"ks", 20000.0}});
  const auto d = drive(truth, "iso8608:C", 500, 72, {"body.az"}, 100, 0.03, 0.2, 31);
  RoadCalibrationOptions o;
  o.model = "quarter-car";
  o.parameters = parse_calibration_ranges("ks=8000:40000", load_model("quarter-car"));
  o.reference = d.road;
  o.reference.tracks[0].resize(std::size_t(300.0 / d.road.dx) + 1);
  const RoadCalibrationResult r = calibrate_for_road(d.record, RoadInferenceOptions{}, o);
  std::cerr << "reference: ks " << r.fitted[0] << " (true 20000), objective " << r.objective_before << " → "
            << r.objective_after << " in " << r.evaluations << " evaluations\n";
  // Body acceleration at 0.03 m/s² against a signal of ≈ 1 m/s² r.m.s.: the
  // fit's R² is near 1 − 0.03²/1, and 1 % in ks moves the body mode's
  // frequency by 0.5 %, which the 250 m compared resolves well; 3 % leaves
  // room for the noise.
  EXPECT_NEAR(r.fitted[0], 20000.0, 600.0);
  EXPECT_LT(r.objective_after, r.objective_before);
}

TEST(RoadCalibration, FrontRearConsistencyRecoversTheSuspensionStiffness) {
  // No reference: the four axles read one road, delayed by their
  // wheelbases; the stiffness is the one under which each axle's suspension
  // travel is best predicted from the road the axles ahead revealed (the
  // likelihood of the record). With the tractor's and the trailer's front
  // axles alone (two channels) the stiffness trades with the road's level
  // and the fit runs to the bound: every axle needs a sensor here.
  const ParameterOverrides nominal{{"c_tire", 0.0}};
  const Model truth = load_model("truck-trailer-9dof", {{"c_tire", 0.0}, {"k_susp", 110000.0}});
  const std::vector<std::string> ch{"susp1.travel", "susp2.travel", "susp3.travel", "susp4.travel"};
  const auto d = drive(truth, "iso8608:C", 550, 72, ch, 100, 0.0005, 0.0, 37);
  RoadInferenceOptions io;
  for (const auto& c : ch) io.noise.emplace_back(c, 0.0005);
  RoadCalibrationOptions o;
  o.model = "truck-trailer-9dof";
  o.fixed = nominal;
  o.mode = RoadCalibrationMode::consistency;
  o.stretch = 500;
  o.parameters = parse_calibration_ranges("k_susp=40000:200000", load_model("truck-trailer-9dof", nominal));
  const RoadCalibrationResult r = calibrate_for_road(d.record, io, o);
  std::cerr << "consistency: k_susp " << r.fitted[0] << " (true 110000), objective " << r.objective_before << " → "
            << r.objective_after << " in " << r.evaluations << " evaluations\n";
  // Measured: 0.2 %; the likelihood of 500 m pins a stiffness that moves
  // every mode to a few per cent, and 5 % leaves room for the noise.
  EXPECT_NEAR(r.fitted[0], 110000.0, 0.05 * 110000.0);
  EXPECT_LT(r.objective_after, r.objective_before);
}

TEST(RoadCalibration, RangesAreChecked) {
  const Model m = load_model("quarter-car");
  EXPECT_EQ(parse_calibration_ranges("ks=1e4:3e4,cs=500:2000", m).size(), 2u);
  for (const char* bad : {"ks", "ks=1:", "ks=3e4:1e4", "nope=1:2", "ks=1:2", "ks=1e4:3e4,ks=1e4:3e4", ""}) {
    try {
      parse_calibration_ranges(bad, m);
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "--calibrate") << bad;
    }
  }
}

}  // namespace
}  // namespace roughride
