// Calibration (study/calibrate.hpp): parameters recovered from synthetic
// measurements made by the simulator with known values, plus noise, within
// what the measurement identifies; the frequency term against the quarter
// car's closed-form body frequency; the wheel-load objective against the
// published lateral CG offset of the tractor-semitrailer.
#include <gtest/gtest.h>

#include <set>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <unistd.h>

#include "roughride/road/generate.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/study/calibrate.hpp"

using namespace roughride;

namespace {

RoadProfile class_c_road(double length) {
  GenerateOptions g;
  g.length = length;
  g.dx = 0.05;
  g.seed = 3;
  return generate_profile(parse_psd_spec("iso8608:C"), g);
}

// The quarter car's body acceleration against position at 60 km/h.
MeasuredSignal quarter_car_measurement(const RoadProfile& road, double ks, double cs, double noise_share,
                                       double* signal_variance = nullptr) {
  const Model m = load_model("quarter-car", {{"ks", ks}, {"cs", cs}});
  SimulationOptions o;
  o.speed = 60 / 3.6;
  o.rate = 200;
  o.channels = {m.find_channel("body.az")};
  MeasuredSignal s;
  simulate(m, &road, o, [&](double, double x, std::span<const double> v) {
    s.x.push_back(x);
    s.value.push_back(v[0]);
  });
  double mean = 0, var = 0;
  for (double v : s.value) mean += v;
  mean /= double(s.value.size());
  for (double v : s.value) var += (v - mean) * (v - mean);
  var /= double(s.value.size());
  if (signal_variance) *signal_variance = var;
  // Gaussian noise by Box–Muller on the raw engine (portable, fixed seed).
  std::mt19937_64 rng(42);
  const auto uniform = [&] { return (double(rng() >> 11) + 0.5) * 0x1.0p-53; };
  const double sigma = noise_share * std::sqrt(var);
  for (double& v : s.value) v += sigma * std::sqrt(-2 * std::log(uniform())) * std::cos(2 * M_PI * uniform());
  s.runs = 1;
  return s;
}

CalibrationStudy quarter_car_study() {
  CalibrationStudy s;
  s.file = "test";
  s.model = "quarter-car";
  s.parameters = {{"ks", 8000, 40000, 16000, ""}, {"cs", 300, 4000, 1000, ""}};
  CalibrationRun run;
  run.name = "rough";
  run.speed = 60 / 3.6;
  run.rate = 200;
  s.runs = {run};
  return s;
}

}  // namespace

TEST(Calibrate, QuarterCarSuspensionRecoveredFromNoisyBodyAcceleration) {
  const RoadProfile road = class_c_road(250);
  double var = 0;
  CalibrationStudy s = quarter_car_study();
  CalibrationTerm t;
  t.kind = CalibrationTermKind::acceleration_r2;
  t.run = 0;
  t.channel = "body.az";
  t.skip = 10;
  t.measured = quarter_car_measurement(road, 21000, 1400, 0.1, &var);
  s.terms = {t};
  const CalibrationResult r = calibrate(s, {road});
  EXPECT_NEAR(r.fitted[0] / 21000, 1.0, 0.02);
  EXPECT_NEAR(r.fitted[1] / 1400, 1.0, 0.05);
  // With the model right, what is left is the noise: 1 − R² = σ²/Var(ζ),
  // σ² = 0.01·var and Var(ζ) = 1.01·var (to the sample's fluctuation).
  EXPECT_NEAR(r.at_fitted.objective, 0.01 / 1.01, 0.002);
  EXPECT_GT(r.at_initial.objective, 5 * r.at_fitted.objective);
  EXPECT_EQ(r.failed_evaluations, 0);
}

TEST(Calibrate, GlobalSearchThenPolishFindsTheSameSuspension) {
  const RoadProfile road = class_c_road(150);
  CalibrationStudy s = quarter_car_study();
  s.algorithm = CalibrationAlgorithm::crs2;
  s.max_evaluations = 120;
  CalibrationTerm t;
  t.kind = CalibrationTermKind::acceleration_r2;
  t.run = 0;
  t.channel = "body.az";
  t.skip = 10;
  t.measured = quarter_car_measurement(road, 26000, 2200, 0.0);
  s.terms = {t};
  const CalibrationResult r = calibrate(s, {road});
  ASSERT_EQ(r.stages.size(), 2u);
  EXPECT_EQ(r.stages[1].first, "bobyqa");
  EXPECT_NEAR(r.fitted[0] / 26000, 1.0, 0.005);
  EXPECT_NEAR(r.fitted[1] / 2200, 1.0, 0.01);
}

TEST(Calibrate, FrequencyTermMatchesTheClosedFormBodyFrequency) {
  // Lightly damped (ζ ≈ 0.05), the body's peak in the acceleration PSD lies
  // at the undamped body frequency f = √(k_eff/m_s)/2π with k_eff the
  // suspension and tyre springs in series, to within about 2 %.
  const RoadProfile road = class_c_road(1200);
  CalibrationStudy s = quarter_car_study();
  s.fixed = {{"cs", 250}};
  s.parameters = {{"ks", 8000, 40000, 12000, ""}};
  CalibrationTerm t;
  t.kind = CalibrationTermKind::natural_frequency;
  t.run = 0;
  t.channel = "body.az";
  t.band_lo = 0.5;
  t.band_hi = 4;
  t.measured_value = 1.5;  // Hz
  t.segment_s = 20;
  s.terms = {t};
  const CalibrationResult r = calibrate(s, {road});
  const double kt = 160000, ms = 250;
  const double k_eff = r.fitted[0] * kt / (r.fitted[0] + kt);
  EXPECT_NEAR(std::sqrt(k_eff / ms) / (2 * M_PI), 1.5, 0.03);
  EXPECT_LT(r.at_fitted.terms[0].value, 0.005);
}

TEST(Calibrate, CoastdownEnergyRecoversDragAndRollingCoefficient) {
  // Two coastdowns on a smooth level road, at 100 and 40 km/h: drag grows
  // with v², rolling resistance does not, so the two E_kg fix both.
  const auto dir = std::filesystem::path(testing::TempDir()) / ("roughride-calibrate-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string model = (dir / "cart.yaml").string();
  std::ofstream(model) << R"(
name: cart
parameters: {CdA: 0.7, crr: 0.012}
bodies:
  body: {mass: 1200, position: [0, 0, 0.5], dofs: [z]}
points:
  p: {body: body, position: [0, 0, 0.5]}
tires:
  t: {point: p, stiffness: 8.0e5, damping: 3000}
road_load: {CdA: CdA, crr: crr}
channels:
  body.az: {quantity: acceleration, body: body, dof: z}
)";
  RoadProfile flat;
  flat.dx = 0.1;
  flat.tracks = {std::vector<double>(4001, 0.0)};
  flat.track_names = {"z"};

  CalibrationStudy s;
  s.file = "test";
  s.model = model;
  s.parameters = {{"CdA", 0.1, 2.0, 0.4, ""}, {"crr", 0.002, 0.03, 0.006, ""}};
  s.x_tolerance = 1e-7;
  s.f_tolerance = 0;
  for (double kmh : {100.0, 40.0}) {
    CalibrationRun run;
    run.name = std::to_string(int(kmh));
    run.speed = kmh / 3.6;
    run.longitudinal = LongitudinalMode::coastdown;
    run.distance = 300;
    s.runs.push_back(run);
  }
  const std::vector<RoadProfile> roads{flat, flat};
  // The measurements: the same coastdowns with the true values.
  for (int r = 0; r < 2; ++r) {
    CalibrationTerm t;
    t.kind = CalibrationTermKind::e_kg;
    t.run = r;
    t.measured_value = 1;  // placeholder: the true run's E_kg below
    s.terms.push_back(t);
  }
  const CalibrationEvaluation truth = evaluate_calibration(s, {0.7, 0.012}, roads);
  for (int r = 0; r < 2; ++r) s.terms[std::size_t(r)].measured_value = truth.terms[std::size_t(r)].simulated;
  EXPECT_GT(truth.terms[0].simulated, 2 * truth.terms[1].simulated);  // drag counts at 100 km/h

  // Every point evaluated once: the progress reports each evaluation, and no two share their values.
  std::set<std::vector<double>> points;
  int reported = 0;
  const CalibrationResult fit = calibrate(s, roads, [&](const CalibrationProgress& p) {
    ++reported;
    points.insert(*p.values);
  });
  EXPECT_NEAR(fit.fitted[0] / 0.7, 1.0, 1e-3);
  EXPECT_NEAR(fit.fitted[1] / 0.012, 1.0, 1e-3);
  EXPECT_EQ(reported, fit.evaluations);
  EXPECT_EQ(points.size(), std::size_t(fit.evaluations));
  // The two coastdowns run in parallel or in turn: the same objective, bit for bit.
  CalibrationStudy serial = s;
  serial.jobs = 1;
  CalibrationStudy parallel = s;
  parallel.jobs = 2;
  EXPECT_EQ(evaluate_calibration(serial, {0.5, 0.01}, roads).objective,
            evaluate_calibration(parallel, {0.5, 0.01}, roads).objective);
}

TEST(Calibrate, WheelLoadsGiveThePublishedLateralOffset) {
  // The tractor-semitrailer study: left / right wheel loads (kg) with
  // 1 400 kg more on the right, published as a 32 mm lateral CG offset.
  CalibrationStudy s;
  s.file = "test";
  s.model = "tractor-semitrailer";
  s.parameters = {{"y_cg", -0.1, 0.1, 0.0, ""}};
  CalibrationTerm t;
  t.kind = CalibrationTermKind::wheel_loads;
  const std::pair<const char*, double> kg[] = {{"a1l", 2450}, {"a1r", 2600}, {"a2l", 3800}, {"a2r", 4050},
                                               {"a3l", 3750}, {"a3r", 4100}, {"a4l", 3550}, {"a4r", 3900},
                                               {"a5l", 3500}, {"a5r", 3850}, {"a6l", 3650}, {"a6r", 3600}};
  const Model m = load_model("tractor-semitrailer");
  for (const auto& [wheel, load] : kg) {
    std::vector<std::string> tires;
    for (const auto& name : m.tire_names)
      if (name.rfind(wheel, 0) == 0) tires.push_back(name);
    ASSERT_FALSE(tires.empty()) << wheel;
    t.wheel_loads.emplace_back(tires, load * m.gravity);
  }
  s.terms = {t};
  const CalibrationResult r = calibrate(s, {RoadProfile{}});
  EXPECT_NEAR(r.fitted[0], -0.032, 0.006);  // negative y: to the right
  EXPECT_LT(r.at_fitted.objective, r.at_initial.objective);
}
