// The exact solver (solve/exact.hpp): a linear model stepped by the matrix
// exponential between road knots equals dopri5 at tight tolerance, on a
// random road and on a sine road's closed form; a bump that lifts a wheel
// hands over to dopri5 at the lift-off and still equals dopri5's run; a
// nonlinear model is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "roughride/error.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/solve/simulate.hpp"
#include "roughride/solve/forces.hpp"
#include "roughride/solve/run.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {
struct RunOutput {
  std::vector<double> t;
  std::vector<std::vector<double>> v;
  SimulationSummary summary;
};

RunOutput run(const Model& m, const RoadProfile* road, SolverKind solver, double speed, double rtol = 1e-10) {
  SimulationOptions o;
  o.solver = solver;
  o.speed = speed;
  o.rate = 500;
  o.rtol = rtol;
  o.atol = 1e-12;
  RunOutput r;
  r.summary = simulate(m, road, o, [&](double t, double, std::span<const double> v) {
    r.t.push_back(t);
    r.v.emplace_back(v.begin(), v.end());
  });
  return r;
}

// Largest difference per channel relative to the channel's r.m.s.
double worst_relative_difference(const RunOutput& a, const RunOutput& b) {
  EXPECT_EQ(a.t.size(), b.t.size());
  double worst = 0;
  for (std::size_t c = 0; c < a.v.front().size(); ++c) {
    double rms = 0, diff = 0;
    for (std::size_t i = 0; i < a.t.size(); ++i) {
      rms += a.v[i][c] * a.v[i][c];
      diff = std::max(diff, std::abs(a.v[i][c] - b.v[i][c]));
    }
    rms = std::sqrt(rms / double(a.t.size()));
    if (rms > 0) worst = std::max(worst, diff / rms);
  }
  return worst;
}
}  // namespace

TEST(ExactStepping, TruckOnARandomRoadEqualsDopri5) {
  const Model m = load_model("truck-trailer-9dof");
  GenerateOptions g;
  g.length = 300;
  g.seed = 4;
  const RoadProfile road = generate_profile(parse_psd_spec("iso8608:C"), g);
  const RunOutput exact = run(m, &road, SolverKind::exact, 90 / 3.6);
  const RunOutput reference = run(m, &road, SolverKind::dopri5, 90 / 3.6);
  EXPECT_EQ(exact.summary.solver, "exact");
  EXPECT_LT(worst_relative_difference(exact, reference), 1e-5);
}

// At walking pace the knots are 18 ms apart (5 cm at 10 km/h): the outputs
// between them, quintic Hermite on the exact ends' state, rate and
// acceleration, still equal dopri5: 3e-6 of the r.m.s. (the cubic on state
// and rate was 3e-4 off).
TEST(ExactStepping, SlowRunsBetweenDistantKnotsEqualDopri5) {
  const Model m = load_model("truck-trailer-9dof");
  GenerateOptions g;
  g.length = 60;
  g.seed = 9;
  g.dx = 0.05;
  const RoadProfile road = generate_profile(parse_psd_spec("iso8608:C"), g);
  const RunOutput exact = run(m, &road, SolverKind::exact, 10 / 3.6);
  const RunOutput reference = run(m, &road, SolverKind::dopri5, 10 / 3.6, 1e-11);
  EXPECT_LT(worst_relative_difference(exact, reference), 1e-5);
}

// Channels from the linear rows (a sink of values only) against the full
// force evaluation at every sample (a detailed sink), on the same exact
// steps: equal to rounding, every channel kind of the truck (accelerations,
// travels, tyre deflections and total tyre forces) and the lift-off count.
TEST(ExactStepping, LinearOutputRowsEqualTheFullEvaluation) {
  const Model m = load_model("truck-trailer-9dof");
  GenerateOptions g;
  g.length = 200;
  g.seed = 6;
  const RoadProfile road = generate_profile(parse_psd_spec("iso8608:D"), g);
  const RunOutput rows = run(m, &road, SolverKind::exact, 80 / 3.6);
  RunOutput full;
  SimulationOptions o;
  o.solver = SolverKind::exact;
  o.speed = 80 / 3.6;
  o.rate = 500;
  full.summary = simulate_detailed(m, &road, o, [&](double t, double, std::span<const double> v, const Workspace&) {
    full.t.push_back(t);
    full.v.emplace_back(v.begin(), v.end());
  });
  EXPECT_EQ(rows.summary.solver, "exact");
  EXPECT_LT(worst_relative_difference(rows, full), 1e-9);
  for (std::size_t i = 0; i < m.tires.size(); ++i) {
    EXPECT_NEAR(rows.summary.tires[i].min_load, full.summary.tires[i].min_load, 1e-6 * m.static_state.tire_load[long(i)]);
    EXPECT_EQ(rows.summary.tires[i].lift_off_events, full.summary.tires[i].lift_off_events);
  }
}

TEST(ExactStepping, QuarterCarOnASineRoadMatchesTheClosedForm) {
  // The steady state of the 2-DOF quarter car at 4 Hz (test_impact.cpp's
  // closed form): body acceleration amplitude ω²·|Zs|.
  const double ms = 250, mu = 35, ks = 16000, cs = 1000, kt = 160000, amp = 0.005, f = 4.0, wavelength = 5.0;
  const double w = 2 * M_PI * f;
  const Model m = load_model("quarter-car");
  const RoadProfile road = test::make_road(300.0, 0.05, [&](double x) { return amp * std::sin(2 * M_PI * x / wavelength); });
  const std::complex<double> jw(0, w);
  const auto a11 = -ms * w * w + jw * cs + ks, a12 = -(jw * cs + ks), a22 = -mu * w * w + jw * cs + ks + kt;
  const double body_amp = w * w * std::abs(-a12 * kt * amp / (a11 * a22 - a12 * a12));
  const RunOutput exact = run(m, &road, SolverKind::exact, f * wavelength);
  const int c = m.find_channel("body.az");
  double peak = 0;
  for (std::size_t i = exact.t.size() / 2; i < exact.t.size(); ++i) peak = std::max(peak, std::abs(exact.v[i][std::size_t(c)]));
  // The road is sampled every 5 cm (64 points a wavelength): its linear
  // interpolation loses (π/64)²/6 ≈ 4e-4 of the sine's amplitude.
  EXPECT_NEAR(peak, body_amp, 2e-3 * body_amp);
}

TEST(ExactStepping, LiftOffHandsOverToDopri5AndEqualsIt) {
  const Model m = load_model("quarter-car");
  const RoadProfile road = test::make_road(120.0, 0.02, [](double x) {
    return x > 50 && x < 50.4 ? 0.12 * std::sin(M_PI * (x - 50) / 0.4) : 0.0;  // a sharp 12 cm bump
  });
  const RunOutput exact = run(m, &road, SolverKind::exact, 60 / 3.6);
  const RunOutput reference = run(m, &road, SolverKind::dopri5, 60 / 3.6);
  ASSERT_GT(reference.summary.tires[0].lift_off_events, 0);
  EXPECT_EQ(exact.summary.solver, "exact+dopri5");
  EXPECT_GT(exact.summary.exact_until, 50 / (60 / 3.6) - 0.1);  // exact up to the bump
  // Back to exact stepping after the wheel has settled: most of the run is exact.
  EXPECT_GE(exact.summary.exact_handovers, 1);
  EXPECT_GT(exact.summary.exact_share, 0.9);
  EXPECT_LT(worst_relative_difference(exact, reference), 1e-4);
  EXPECT_EQ(exact.summary.tires[0].lift_off_events, reference.summary.tires[0].lift_off_events);
}

TEST(ExactStepping, NonlinearModelsAndForwardRunsAreRefused) {
  const Model tatra = load_model("tatra-815");  // dry friction
  const RoadProfile road = test::make_road(50.0, 0.05, [](double) { return 0.0; });
  EXPECT_THROW(run(tatra, &road, SolverKind::exact, 10), InputError);
  SimulationOptions o;
  o.solver = SolverKind::exact;
  o.speed = 10;
  o.longitudinal = LongitudinalMode::coastdown;
  EXPECT_THROW(simulate(load_model("quarter-car"), &road, o), InputError);
}

// A road with several lift-offs far apart: each is handed to dopri5 and back,
// and the whole run equals dopri5's; "auto" picks exact for this linear model.
TEST(ExactStepping, ReturnsAfterEachTouchdownAndAutoPicksIt) {
  const Model m = load_model("quarter-car");
  const RoadProfile road = test::make_road(200.0, 0.02, [](double x) {
    for (double at : {40.0, 90.0, 140.0})
      if (x > at && x < at + 0.4) return 0.12 * std::sin(M_PI * (x - at) / 0.4);
    return 0.0;
  });
  const RunOutput exact = run(m, &road, SolverKind::exact, 60 / 3.6);
  const RunOutput automatic = run(m, &road, SolverKind::automatic, 60 / 3.6);
  const RunOutput reference = run(m, &road, SolverKind::dopri5, 60 / 3.6);
  ASSERT_GE(reference.summary.tires[0].lift_off_events, 3);
  EXPECT_EQ(exact.summary.exact_handovers, 3);
  EXPECT_GT(exact.summary.exact_share, 0.9);
  EXPECT_LT(worst_relative_difference(exact, reference), 1e-4);
  EXPECT_EQ(exact.summary.tires[0].lift_off_events, reference.summary.tires[0].lift_off_events);
  EXPECT_EQ(automatic.summary.solver, "exact+dopri5");
  EXPECT_EQ(worst_relative_difference(automatic, exact), 0.0);
  // A model with friction: auto runs dopri5.
  const Model tatra = load_model("tatra-815");
  const RoadProfile flat = test::make_road(30.0, 0.05, [](double) { return 0.0; });
  EXPECT_EQ(run(tatra, &flat, SolverKind::automatic, 10).summary.solver, "dopri5");
}

// Long runs: past 4 096 s the clock's rounding (1e-12 s) once let the steps
// trail the road's knots until a tyre sat a hair short of one — where the
// step-end rule and the road-sampling rule disagreed, so a step crossed a
// knot on the old slope (1e-2 of the r.m.s. off, for the rest of the run).
// The truck over 100 km at 80 km/h (4 500 s) from the start against the
// same run started at 89 km (whose clock is small), after a 30 s lead-in:
// the same knots and steps, so they agree to rounding.
TEST(ExactStepping, LongRunsStayOnTheKnots) {
  const Model m = load_model("truck-trailer-9dof");
  GenerateOptions g;
  g.length = 100000;
  g.seed = 1;
  g.dx = 0.05;
  const RoadProfile road = generate_profile(parse_psd_spec("iso8608:C"), g);
  SimulationOptions o;
  o.speed = 80 / 3.6;
  o.rate = 100;
  o.solver = SolverKind::exact;
  o.channels = {0, 1};
  std::vector<std::vector<double>> whole, late;
  simulate(m, &road, o, [&](double, double, std::span<const double> v) { whole.emplace_back(v.begin(), v.end()); });
  const std::size_t k0 = 400500;  // 4 005 s, 89 km
  o.start_distance = o.speed * double(k0) / o.rate;
  simulate(m, &road, o, [&](double, double, std::span<const double> v) { late.emplace_back(v.begin(), v.end()); });
  ASSERT_EQ(late.size() + k0, whole.size());
  for (std::size_t c = 0; c < o.channels.size(); ++c) {
    double rms = 0, worst = 0;
    for (std::size_t j = 3000; j < late.size(); ++j) {  // after 30 s
      rms += late[j][c] * late[j][c];
      worst = std::max(worst, std::abs(whole[k0 + j][c] - late[j][c]));
    }
    rms = std::sqrt(rms / double(late.size() - 3000));
    EXPECT_LT(worst, 1e-8 * rms) << m.channels[o.channels[c]].name;
  }
}

// The two knot rules agree: where a step from distance s ends (the next
// knot) is where the road sampled at s says its interval ends, for tyres
// just short of a knot by about the rule's 1e-6 of an interval, far down a
// long road.
TEST(ExactStepping, StepEndsAndRoadSamplesAgreeOnTheNextKnot) {
  const Model m = test::model_from_yaml(R"(
name: one wheel
bodies:
  body: {mass: 100, position: [0, 0, 0.5], dofs: [z]}
points:
  wheel: {body: body, position: [0, 0, 0.5]}
tires:
  tire: {point: wheel, stiffness: 1e5}
)");
  const double dx = 0.05;
  RoadProfile road = test::make_road(200000, dx, [](double x) { return 0.01 * std::sin(x) + 1e-4 * x; });
  for (std::size_t i = 0; i < road.tracks[0].size(); ++i)
    road.tracks[0][i] += (i % 2 ? 1e-3 : -1e-3);  // a different slope on every interval
  const RoadContact contact = make_road_contact(m, &road);
  Workspace ws(m);
  int disagreements = 0, checked = 0;
  for (std::size_t k : {1000u, 1820667u, 3999999u})
    for (int j = -400; j <= 400; ++j) {
      const double s = double(k) * dx - dx * 1e-6 * (1 + j * 1e-4);
      const double knot = detail::next_road_knot(m, contact, 1.0, 0.0, s) + s;  // at speed 1: t = distance
      ws.knot_side = +1;
      sample_road(m, contact, 1.0, s, ws);
      const std::size_t end = std::size_t(std::llround(knot / dx));
      const double slope = (road.tracks[0][end] - road.tracks[0][end - 1]) / dx;
      ++checked;
      if (std::abs(ws.road_slope[0] - slope) > 1e-9) ++disagreements;
    }
  EXPECT_EQ(disagreements, 0) << "of " << checked;
}
