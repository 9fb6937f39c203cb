// How the solvers meet the piecewise-linear road: dopri5 ends its steps on
// road knots (no rejections from the input's slope jumps, no feature stepped
// over), and on a stiff model the implicit solver takes fewer steps than the
// explicit one and agrees with it. Step counts are deterministic properties
// of the algorithms, not timings.
#include <gtest/gtest.h>

#include "roughride/road/generate.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/solve/simulate.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {

RoadProfile class_c(double length) {
  GenerateOptions g;
  g.length = length;
  g.dx = 0.05;
  g.seed = 3;
  return generate_profile(parse_psd_spec("iso8608:C"), g);
}

double rms_of(const Model& m, const RoadProfile& road, SolverKind solver, const char* channel,
              SimulationSummary* summary) {
  SimulationOptions opt;
  opt.speed = 25;
  opt.solver = solver;
  opt.channels = {m.find_channel(channel)};
  *summary = simulate(m, &road, opt);
  return summary->channel_stats[0].rms;
}

}  // namespace

TEST(Solvers, Dopri5StepsEndOnRoadKnotsAndAreNeverRejectedForThem) {
  // The 9-DOF truck has damped tyres: its tyre forces jump at every knot.
  const Model m = load_model("truck-trailer-9dof");
  const RoadProfile road = class_c(300);
  SimulationSummary d, r;
  const double a = rms_of(m, road, SolverKind::dopri5, "seat.az", &d);
  const double b = rms_of(m, road, SolverKind::rk4, "seat.az", &r);
  EXPECT_EQ(d.rejected_steps, 0u);
  // One step per knot interval (6 000 intervals over 300 m) is the least it
  // can take; it takes no more than that here (smooth between knots).
  EXPECT_GE(d.steps, 6000u);
  EXPECT_LE(d.steps, 6100u);
  EXPECT_NEAR(a, b, 1e-3 * b);  // and agrees with fixed-step RK4 at two steps per knot
}

TEST(Solvers, ImplicitSolverWinsOnTheStiffMountAndAgreesWithDopri5) {
  const Model m = load_model("quarter-car-stiff-mount");
  const RoadProfile road = class_c(200);
  SimulationSummary d, i;
  const double a = rms_of(m, road, SolverKind::dopri5, "body.az", &d);
  const double b = rms_of(m, road, SolverKind::implicit, "body.az", &i);
  // dopri5 is held to the mount's 1.6 kHz mode by stability (and has steps
  // rejected for it); BDF is held only by accuracy on the rough road.
  EXPECT_GT(d.rejected_steps, 1000u);
  EXPECT_LT(i.steps, d.steps);
  EXPECT_LT(i.rhs_evaluations, d.rhs_evaluations / 4);
  EXPECT_NEAR(a, b, 2e-3 * a);
}
