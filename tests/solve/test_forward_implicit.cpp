// The implicit solver (CVODE BDF) on runs whose speed is a state: against
// the coastdown's closed form on a flat smooth road and against dopri5 on a
// rough one, within the tolerance asked of both.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "roughride/model/model.hpp"
#include "roughride/road/load.hpp"
#include "roughride/solve/simulate.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {
// A two-axle body (bounce, pitch) of 10 t on damped point tyres.
const char* kTwoAxle = R"(
name: two-axle
bodies:
  body: {mass: 10000, inertia: {pitch: 30000}, position: [0, 0, 1.0], dofs: [z, pitch]}
points:
  front: {body: body, position: [2, 0, 1.0]}
  rear: {body: body, position: [-2, 0, 1.0]}
tires:
  front: {point: front, stiffness: 1.0e6, damping: 8000}
  rear: {point: rear, stiffness: 1.0e6, damping: 8000}
road_load: {CdA: 6.5, rho_air: 1.2, crr: 0.008, driveline_drag: 300}
channels:
  az: {quantity: acceleration, body: body, dof: z}
)";

LongitudinalSummary coast(const Model& m, const RoadProfile& road, double v0, SolverKind solver, double rtol) {
  SimulationOptions opt;
  opt.longitudinal = LongitudinalMode::coastdown;
  opt.solver = solver;
  opt.speed = v0;
  opt.rate = 100;
  opt.rtol = rtol;
  opt.atol = 1e-9;
  return simulate(m, &road, opt).longitudinal;
}
}  // namespace

TEST(ForwardImplicit, CoastdownOnAFlatRoadFollowsTheClosedForm) {
  // M·v·dv/ds = −(a + b·v²): v(s)² = (v0² + a/b)·exp(−2b·s/M) − a/b.
  const Model m = test::model_from_yaml(kTwoAxle);
  const RoadProfile flat = test::make_road(500, 0.1, [](double) { return 0.0; });
  const double v0 = 25, mass = 10000;
  const double a = 0.008 * mass * 9.81 + 300, b = 0.5 * 1.2 * 6.5;
  const LongitudinalSummary l = coast(m, flat, v0, SolverKind::implicit, 1e-7);
  const double v = std::sqrt((v0 * v0 + a / b) * std::exp(-2 * b * 500 / mass) - a / b);
  EXPECT_NEAR(l.distance, 500, 1e-6);
  EXPECT_NEAR(l.v_final, v, 1e-5 * v);
  EXPECT_NEAR(l.e_kg, 0.5 * (v0 * v0 - v * v), 1e-5 * l.e_kg);
  EXPECT_LT(std::abs(l.residual), 1e-5 * l.e_kg);
}

TEST(ForwardImplicit, CoastdownOnARoughRoadMatchesDopri5) {
  // The truck on class C: the two solvers' speed and energy split agree
  // within the tolerance asked (rtol 1e-6 on v − v0 and the works).
  const Model m = load_model("truck-trailer-9dof");
  RoadLoadOptions lo;
  lo.length = 200;
  lo.seed = 3;
  const RoadProfile road = load_road("iso8608:C", lo);
  const LongitudinalSummary d = coast(m, road, 60 / 3.6, SolverKind::dopri5, 1e-6);
  const LongitudinalSummary c = coast(m, road, 60 / 3.6, SolverKind::implicit, 1e-6);
  EXPECT_NEAR(c.v_final, d.v_final, 1e-5 * d.v_final);
  EXPECT_NEAR(c.e_kg, d.e_kg, 1e-3 * d.e_kg);
  for (std::size_t i = 0; i < d.causes.size(); ++i)
    EXPECT_NEAR(c.causes[i].second, d.causes[i].second, 1e-3 * d.e_kg) << d.causes[i].first;
  EXPECT_LT(std::abs(c.residual), 1e-3 * c.e_kg);
}
