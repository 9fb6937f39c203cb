// Dry friction in simulation, against the physics of Coulomb friction:
// hysteresis loop area 4·f·A per cycle, linear free decay by 4f/k per cycle
// ending inside the dead band |x| ≤ f/k, dissipated energy f·∫|v|dt, and the
// energy balance; the stick–slip (Dahl) law is stiff while stuck.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "roughride/error.hpp"
#include "roughride/solve/simulate.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {

// A mass on a spring to ground with a friction element beside it; no damper.
std::string oscillator(const std::string& friction) {
  return R"(
name: friction-oscillator
parameters: {m: 100, k: 10000, f: 20}
bodies:
  mass: {mass: m, position: [0, 0, 1], dofs: [z]}
points:
  p: {body: mass, position: [0, 0, 1]}
elements:
  spring: {type: spring, from: p, to: ground, axis: z, stiffness: k}
  friction: {type: friction, from: p, to: ground, axis: z, force: f, )" + friction + R"(}
channels:
  x: {quantity: displacement, body: mass, dof: z}
  v: {quantity: velocity, body: mass, dof: z}
  F: {quantity: force, element: friction}
)";
}

struct Record {
  std::vector<double> t, x, v, force;
};

Record run(const Model& m, double x0, double duration, SolverKind solver = SolverKind::dopri5) {
  SimulationOptions opt;
  opt.solver = solver;
  opt.speed = 1;
  opt.duration = duration;
  opt.rate = 4000;
  opt.rtol = 1e-6;
  opt.atol = 1e-9;
  opt.initial_offset = Eigen::VectorXd::Constant(1, x0);
  Record r;
  simulate(m, nullptr, opt, [&](double t, double, std::span<const double> v) {
    r.t.push_back(t), r.x.push_back(v[0]), r.v.push_back(v[1]), r.force.push_back(v[2]);
  });
  return r;
}

// Extremes of x between velocity sign changes (the turning points).
std::vector<double> turning_points(const Record& r) {
  std::vector<double> peaks;
  for (std::size_t i = 1; i < r.v.size(); ++i)
    if (r.v[i - 1] * r.v[i] < 0 && std::abs(r.x[i]) > 0) peaks.push_back(r.x[i]);
  return peaks;
}

}  // namespace

TEST(CoulombFriction, FreeDecayIsLinearBy4fOverKPerCycleAndStopsInTheDeadBand) {
  const Model m = test::model_from_yaml(oscillator("velocity_band: 1e-5"));
  const double k = 1e4, f = 20, x0 = 0.05;
  const Record r = run(m, x0, 6.0);
  const std::vector<double> peaks = turning_points(r);
  // x0 = 0.05 and 2f/k = 0.004 per half cycle: 12 turning points before the dead band.
  ASSERT_GE(peaks.size(), 10u);
  for (std::size_t i = 0; i + 2 < peaks.size() && std::abs(peaks[i + 2]) > 2 * f / k; ++i) {
    // Amplitude about the friction-shifted centre falls by 4f/k per full cycle.
    const double per_cycle = std::abs(peaks[i]) - std::abs(peaks[i + 2]);
    EXPECT_NEAR(per_cycle, 4 * f / k, 0.02 * 4 * f / k) << "cycle starting at turning point " << i;
  }
  // The first turning point is the analytic one: −(x0 − 2f/k).
  EXPECT_NEAR(peaks[0], -(x0 - 2 * f / k), 1e-4);
  // It stops inside the dead band |x| ≤ f/k (the spring force cannot beat friction).
  const double x_end = r.x.back();
  EXPECT_LE(std::abs(x_end), f / k * 1.001);
  EXPECT_LT(std::abs(r.v.back()), 1e-4);
  // A spring with no damper and a conservative 'friction' would still be ringing.
  double late_max = 0;
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] > 5) late_max = std::max(late_max, std::abs(r.x[i]));
  EXPECT_LE(late_max, f / k * 1.001);
}

TEST(CoulombFriction, DissipatesFTimesTheSlidingDistanceAndTheBalanceCloses) {
  const Model m = test::model_from_yaml(oscillator("velocity_band: 1e-5"));
  const double k = 1e4, f = 20, x0 = 0.05;
  const Record r = run(m, x0, 6.0);
  double sliding = 0, work = 0;
  for (std::size_t i = 1; i < r.t.size(); ++i) {
    const double dt = r.t[i] - r.t[i - 1];
    sliding += 0.5 * (std::abs(r.v[i]) + std::abs(r.v[i - 1])) * dt;
    work += 0.5 * (r.force[i] * r.v[i] + r.force[i - 1] * r.v[i - 1]) * dt;
  }
  // The spring's energy lost equals f·∫|v|dt (the mass ends at rest).
  const double lost = 0.5 * k * (x0 * x0 - r.x.back() * r.x.back());
  EXPECT_NEAR(f * sliding, lost, 0.005 * lost);
  EXPECT_NEAR(work, lost, 0.005 * lost);

  SimulationOptions opt;
  opt.speed = 1, opt.duration = 6.0, opt.rate = 4000, opt.rtol = 1e-6, opt.atol = 1e-9;
  opt.initial_offset = Eigen::VectorXd::Constant(1, x0);
  const test::EnergyAccount a = test::energy_account(m, nullptr, opt);
  EXPECT_NEAR(a.dissipated, lost, 0.005 * lost);
  EXPECT_LT(std::abs(a.residual()), 0.002 * a.scale());
}

namespace {

// A 20 kg body held on a stiff, well-damped tyre follows a sine road (its
// weight, 196 N, beats the 50 N of friction on the way down); the friction
// element between the body and the ground is driven sinusoidally.
std::string driven(const std::string& friction) {
  return R"(
name: driven-friction
parameters: {f: 50}
bodies:
  body: {mass: 20, position: [0, 0, 0.5], dofs: [z]}
points:
  p: {body: body, position: [0, 0, 0.5]}
elements:
  friction: {type: friction, from: p, to: ground, axis: z, force: f, )" + friction + R"(}
tires:
  tyre: {point: p, stiffness: 1.0e7, damping: 20000}
channels:
  d: {quantity: deflection, element: friction}
  v: {quantity: deflection_rate, element: friction}
  F: {quantity: force, element: friction}
)";
}

// ∮F·dd over whole cycles 2..4 and the half peak-to-peak deflection there.
void hysteresis(const Model& m, double* area_per_cycle, double* amplitude) {
  const double amp = 0.01, wavelength = 10, speed = 10;  // 1 Hz
  const RoadProfile road = test::make_road(60, 0.01, [&](double s) { return amp * std::sin(2 * M_PI * s / wavelength); });
  SimulationOptions opt;
  opt.speed = speed, opt.rate = 5000, opt.rtol = 1e-7, opt.atol = 1e-10, opt.duration = 5.0;
  double area = 0, d_min = 1e9, d_max = -1e9, t_prev = 0, p_prev = 0;
  simulate(m, &road, opt, [&](double t, double, std::span<const double> v) {
    const double p = v[2] * v[1];
    if (t > 2.0 && t <= 5.0) {
      area += 0.5 * (p + p_prev) * (t - t_prev);
      d_min = std::min(d_min, v[0]), d_max = std::max(d_max, v[0]);
    }
    t_prev = t, p_prev = p;
  });
  *area_per_cycle = area / 3.0;
  *amplitude = 0.5 * (d_max - d_min);
}

}  // namespace

TEST(CoulombFriction, HysteresisLoopAreaIsFourFA) {
  double area = 0, amp = 0;
  hysteresis(test::model_from_yaml(driven("velocity_band: 1e-3")), &area, &amp);
  EXPECT_NEAR(amp, 0.01, 2e-4);  // the body follows the road
  EXPECT_NEAR(area, 4 * 50 * amp, 0.005 * 4 * 50 * amp);
}

TEST(StickSlipFriction, HysteresisLoopAreaIsFourFAForAmplitudesFarBeyondPresliding) {
  double area = 0, amp = 0;
  // Presliding deflection f/σ0 = 50 µm against a 10 mm amplitude: the loop
  // loses about 2·f·(f/σ0)·ln-like corners per cycle, well under 2 %.
  hysteresis(test::model_from_yaml(driven("law: stick_slip, presliding_stiffness: 1.0e6")), &area, &amp);
  EXPECT_NEAR(area, 4 * 50 * amp, 0.02 * 4 * 50 * amp);
  EXPECT_LT(area, 4 * 50 * amp);  // the bristles' rounding of the corners only removes area
}

TEST(StickSlipFriction, AStuckSuspensionIsStiffAndASlidingOneDecaysLinearly) {
  const Model m = test::model_from_yaml(oscillator("law: stick_slip, presliding_stiffness: 1.0e6"));
  // A spring load of 0.1 N (offset 10 µm), far below f = 20 N: the
  // suspension stays stuck, the bristles (deflecting 0.1 µm of their f/σ0 =
  // 20 µm) act as a spring σ0 in parallel, and the mass rings at
  // f_n = √((k + σ0)/m)/2π = 16.0 Hz about its stuck position instead of
  // 1.59 Hz about the static one. (Dahl's law stiffens a little with the
  // amplitude: 16.5 Hz at 100 µm.)
  const Record small = run(m, 1e-5, 0.5);
  double centre = 0;
  for (double x : small.x) centre += x / double(small.x.size());
  EXPECT_NEAR(centre, 1e-5, 2e-7);  // it does not slide back to the static position
  std::vector<double> crossings;
  for (std::size_t i = 1; i < small.x.size(); ++i)
    if (small.x[i - 1] > centre && small.x[i] <= centre) crossings.push_back(small.t[i]);
  ASSERT_GE(crossings.size(), 4u);
  const double period = (crossings.back() - crossings.front()) / double(crossings.size() - 1);
  EXPECT_NEAR(1 / period, std::sqrt((1e4 + 1e6) / 100) / (2 * M_PI), 0.01 * 16.0);

  // Large motion: it slides, and the decay per cycle approaches 4f/k (less
  // the presliding deflection, which stores rather than dissipates).
  const Record large = run(m, 0.05, 3.0);
  const std::vector<double> peaks = turning_points(large);
  ASSERT_GE(peaks.size(), 6u);
  const double per_cycle = std::abs(peaks[0]) - std::abs(peaks[2]);
  EXPECT_NEAR(per_cycle, 4 * 20 / 1e4, 0.05 * 4 * 20 / 1e4);
  EXPECT_LE(std::abs(large.x.back()), 20 / 1e4 * 1.05);
}

TEST(StickSlipFriction, EnergyBalanceClosesWithTheBristleEnergy) {
  const Model m = test::model_from_yaml(oscillator("law: stick_slip, presliding_stiffness: 1.0e6"));
  SimulationOptions opt;
  opt.speed = 1, opt.duration = 3.0, opt.rate = 4000, opt.rtol = 1e-7, opt.atol = 1e-10;
  opt.initial_offset = Eigen::VectorXd::Constant(1, 0.05);
  const test::EnergyAccount a = test::energy_account(m, nullptr, opt);
  EXPECT_GT(a.dissipated, 0.9 * 0.5 * 1e4 * 0.05 * 0.05);  // nearly all the spring energy
  EXPECT_LT(std::abs(a.residual()), 0.003 * a.scale());
}

TEST(Friction, ImplicitSolverAgreesWithDopri5) {
  const Model m = test::model_from_yaml(oscillator("velocity_band: 1e-4"));
  const Record a = run(m, 0.05, 2.0), b = run(m, 0.05, 2.0, SolverKind::implicit);
  double worst = 0;
  for (std::size_t i = 0; i < a.x.size(); ++i) worst = std::max(worst, std::abs(a.x[i] - b.x[i]));
  EXPECT_LT(worst, 2e-4);
}

TEST(Friction, OldDeflectionBandIsRefusedWithTheWayForward) {
  try {
    test::model_from_yaml(oscillator("band: 0.001"));
    FAIL() << "a deflection band was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("elements.friction.band"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("velocity_band"), std::string::npos) << e.what();
  }
  EXPECT_THROW(test::model_from_yaml(oscillator("law: stick_slip")), InputError);  // needs presliding_stiffness
  EXPECT_THROW(test::model_from_yaml(oscillator("law: viscous")), InputError);
}
