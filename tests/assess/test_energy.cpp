#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "roughride/assess/energy.hpp"
#include "roughride/error.hpp"
#include "roughride/solve/forces.hpp"
#include "roughride/solve/simulate.hpp"
#include "test_util.hpp"

using namespace roughride;

TEST(Energy, LinearDamperMeanPowerIsHalfCOmegaASquared) {
  // Displacement A·sin ωt, rate v = ωA·cos ωt, F = c·v: mean power ½·c·(ωA)².
  const double c = 5000, A = 0.02, f = 1.7, w = 2 * M_PI * f;
  const int per = 500, periods = 8;
  const double dt = 1.0 / (f * per);
  std::vector<double> v(std::size_t(per) * periods + 1), F(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] = w * A * std::cos(w * dt * double(i));
    F[i] = c * v[i];
  }
  const auto r = dissipation(F, v, dt, 25.0);
  const double p = 0.5 * c * (w * A) * (w * A);
  EXPECT_NEAR(r.mean_power_W, p, 1e-9 * p);  // trapezoid is exact for whole periods
  EXPECT_NEAR(r.energy_J, p * periods / f, 1e-9 * p);
  EXPECT_NEAR(r.duration_s, periods / f, 1e-12);
  EXPECT_NEAR(r.peak_power_W, c * (w * A) * (w * A), 1e-9);
  EXPECT_NEAR(r.distance_km, 25.0 * periods / f / 1000, 1e-12);
  EXPECT_NEAR(r.energy_per_km_J, r.energy_J / r.distance_km, 1e-9);
  // Same from the rate alone.
  const auto q = linear_damper_dissipation(v, c, dt, 25.0);
  EXPECT_NEAR(q.energy_J, r.energy_J, 1e-9 * r.energy_J);
  EXPECT_NEAR(q.energy_per_km_J, r.energy_per_km_J, 1e-6);
}

TEST(Energy, TrapezoidMatchesAnalyticIntegralAndConvergesSecondOrder) {
  // v = V·sin(ωt) over a non-whole number of periods:
  // ∫0^T c·v² dt = c·V²·(T/2 − sin(2ωT)/(4ω)).
  const double c = 1200, V = 0.3, w = 2 * M_PI * 2.3, T = 3.37;
  const double exact = c * V * V * (T / 2 - std::sin(2 * w * T) / (4 * w));
  double prev_err = 0;
  for (int n : {2000, 4000}) {
    const double dt = T / n;
    std::vector<double> v(n + 1);
    for (int i = 0; i <= n; ++i) v[i] = V * std::sin(w * dt * i);
    const auto r = linear_damper_dissipation(v, c, dt);
    const double err = r.energy_J - exact;
    EXPECT_NEAR(r.energy_J, exact, 1e-5 * exact);
    EXPECT_DOUBLE_EQ(r.energy_per_km_J, 0.0);  // no speed given
    if (prev_err != 0) {
      EXPECT_NEAR(prev_err / err, 4.0, 0.05);
    }
    prev_err = err;
  }
}

namespace {
// A friction element (the engine's law, not a hand-made sign(v)) between
// ground and a 20 kg body that a stiff tyre drives sinusoidally over a sine
// road of amplitude `amp` (m) and wavelength 10 m, at `speed` (m/s): 1 Hz.
constexpr double F0 = 50, amp = 0.01, speed = 10;  // N, m, m/s
Model driven_friction() {
  return test::model_from_yaml(R"(
name: driven-friction
bodies:
  body: {mass: 20, position: [0, 0, 0.5], dofs: [z]}
points:
  p: {body: body, position: [0, 0, 0.5]}
elements:
  friction: {type: friction, from: p, to: ground, axis: z, force: 50, velocity_band: 1.0e-3}
tires:
  tyre: {point: p, stiffness: 1.0e7, damping: 20000}
channels:
  F: {quantity: force, element: friction}
  v: {quantity: deflection_rate, element: friction}
  z: {quantity: displacement, body: body, dof: z}
)");
}
RoadProfile driven_friction_road() {
  return test::make_road(60, 0.01, [](double s) { return amp * std::sin(2 * M_PI * s / 10.0); });
}
}  // namespace

TEST(Energy, FrictionElementInSimulationDissipatesF0TimesMeanSpeed) {
  // A friction element (the engine's law, not a hand-made sign(v)) between
  // ground and a 20 kg body that a stiff tyre drives sinusoidally over a sine
  // road, v ≈ V·sin: the assessment of its force and rate signals gives the
  // mean power F0·mean|v| = F0·2V/π of Coulomb friction.
  const Model m = driven_friction();
  const RoadProfile road = driven_friction_road();
  SimulationOptions opt;
  opt.speed = speed, opt.rate = 2000, opt.rtol = 1e-7, opt.atol = 1e-10, opt.duration = 5.0;
  std::vector<double> F, v;
  simulate(m, &road, opt, [&](double t, double, std::span<const double> y) {
    if (t >= 1.0 && t <= 5.0) F.push_back(y[0]), v.push_back(y[1]);  // four whole cycles after the start
  });
  double mean_abs_v = 0;
  for (double x : v) mean_abs_v += std::abs(x) / double(v.size());
  const auto r = dissipation(F, v, 1.0 / opt.rate, speed);
  EXPECT_NEAR(r.mean_power_W, F0 * mean_abs_v, 2e-3 * F0 * mean_abs_v);
  EXPECT_NEAR(r.mean_power_W, F0 * 2 * (2 * M_PI * amp) / M_PI, 0.01 * F0 * 2 * (2 * M_PI * amp) / M_PI);
}

TEST(Energy, SpringForceStoresButDoesNotDissipate) {
  // F = k·x, v = ẋ over whole periods: net work zero (the sign convention
  // makes only the damping part count).
  const double k = 1e5, A = 0.01, w = 2 * M_PI;
  const int per = 1000;
  const double dt = 1.0 / per;
  std::vector<double> v(per * 2 + 1), F(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    F[i] = k * A * std::sin(w * dt * double(i));
    v[i] = w * A * std::cos(w * dt * double(i));
  }
  const auto r = dissipation(F, v, dt);
  EXPECT_NEAR(r.energy_J, 0.0, 1e-9);
}

TEST(Energy, BadInputThrows) {
  const std::vector<double> a = {1, 2, 3}, b = {1, 2};
  EXPECT_THROW(dissipation(a, b, 1e-3), InputError);
  EXPECT_THROW(dissipation(a, a, 0.0), InputError);
  EXPECT_THROW(dissipation(a, a, 1e-3, -1.0), InputError);
  EXPECT_THROW(linear_damper_dissipation(std::vector<double>{1.0}, 1.0, 1e-3), InputError);
  EXPECT_THROW(linear_damper_dissipation(a, -1.0, 1e-3), InputError);
}

TEST(Energy, MergedPiecesGiveTheWholeTrapezoid) {
  // P(t) = t² sampled at dt over [0, 1], cut in three: the merged
  // trapezoid is the whole record's, whose error against 1/3 is dt²/6.
  const double dt = 1e-3;
  DissipationAccumulator whole(dt), merged(dt), p1(dt), p2(dt), p3(dt);
  for (int i = 0; i <= 1000; ++i) {
    const double p = (i * dt) * (i * dt);
    whole.add_power(p);
    (i < 300 ? p1 : i < 301 ? p2 : p3).add_power(p);
  }
  for (auto* p : {&p1, &p2, &p3}) merged.merge(*p);
  EXPECT_NEAR(merged.result().energy_J, whole.result().energy_J, 1e-15);
  EXPECT_NEAR(merged.result().energy_J, 1.0 / 3 + dt * dt / 6, 1e-12);
  EXPECT_THROW(merged.merge(DissipationAccumulator(2 * dt)), std::invalid_argument);
}

TEST(Energy, FrictionHeatIsBookedToFrictionAndNotToTheDampers) {
  // The driven-friction body of the test above: the friction element slides
  // the whole time (|v| far above its velocity band), so each cycle of
  // amplitude X turns 4·F0·X into heat, booked to friction; there is no
  // damper, so the dampers' share is exactly 0; the tyre's damping takes the
  // rest, and the three sum to the total.
  const Model m = driven_friction();
  const RoadProfile road = driven_friction_road();
  SimulationOptions opt;
  opt.speed = speed, opt.rate = 2000, opt.rtol = 1e-7, opt.atol = 1e-10, opt.duration = 5.0;
  const double dt = 1.0 / opt.rate;
  double friction = 0, dampers = 0, tires = 0, total = 0, z_min = 1e9, z_max = -1e9;
  simulate_detailed(m, &road, opt, [&](double t, double, std::span<const double> y, const Workspace& ws) {
    if (t < 1.0 || t >= 5.0) return;  // four whole cycles after the start
    const DissipationSplit s = dissipated_power_split(m, ws);
    friction += s.friction * dt, dampers += s.dampers * dt, tires += s.tires * dt;
    total += dissipated_power(m, ws) * dt;
    z_min = std::min(z_min, y[2]), z_max = std::max(z_max, y[2]);
  });
  const double x = 0.5 * (z_max - z_min);  // the body's amplitude (≈ the road's, on a stiff tyre)
  EXPECT_NEAR(x, amp, 0.02 * amp);
  EXPECT_NEAR(friction, 4 * 4 * F0 * x, 0.01 * 4 * 4 * F0 * x);
  EXPECT_EQ(dampers, 0.0);
  EXPECT_GT(tires, 0.0);
  EXPECT_NEAR(friction + dampers + tires, total, 1e-9 * total);
}
