// Runs that start down the road (SimulationOptions::start_distance): the
// pieces a long road is cut into for parallel runs. A run started at s, in
// static equilibrium on the road there, forgets its start: after a lead-in
// of many decay times of the slowest mode its samples equal those of the
// run from the profile's start, for the exact solver and for dopri5; its
// first sample stands on the road under each tyre (the statics solver's
// loads sum to the weight); other longitudinal modes are refused.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>

#include "roughride/error.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/solve/simulate.hpp"

using namespace roughride;

namespace {
struct Trace {
  std::vector<double> t, x;
  std::vector<std::vector<double>> v;
  SimulationSummary summary;
};

Trace run(const Model& m, const RoadProfile& road, SolverKind solver, double start) {
  SimulationOptions o;
  o.solver = solver;
  o.speed = 20;
  o.rate = 400;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.start_distance = start;
  Trace r;
  r.summary = simulate(m, &road, o, [&](double t, double x, std::span<const double> v) {
    r.t.push_back(t);
    r.x.push_back(x);
    r.v.emplace_back(v.begin(), v.end());
  });
  return r;
}
}  // namespace

TEST(StartDistance, APieceAfterItsLeadInEqualsTheRunFromTheStart) {
  const Model m = load_model("truck-trailer-9dof");
  GenerateOptions g;
  g.length = 700;
  g.seed = 12;
  const RoadProfile road = generate_profile(parse_psd_spec("iso8608:C"), g);
  // 5 000 samples in at 20 m/s and 400 Hz: 250 m. The truck's slowest
  // mode (the seat, 1.07 Hz at ζ = 0.21) decays at 1.4 /s: 20 s is e^-28.
  const std::size_t k0 = 5000, lead = 8000;
  const double start = 20.0 * double(k0) / 400.0;
  for (SolverKind solver : {SolverKind::exact, SolverKind::dopri5}) {
    const Trace whole = run(m, road, solver, 0), piece = run(m, road, solver, start);
    ASSERT_EQ(piece.t.size() + k0, whole.t.size());
    EXPECT_NEAR(piece.x.front(), road.x0 + start, 1e-9);
    EXPECT_NEAR(piece.x.back(), whole.x.back(), 1e-9);
    double worst = 0;
    for (std::size_t c = 0; c < whole.v.front().size(); ++c) {
      double rms = 0, diff = 0, early = 0;
      for (std::size_t j = 0; j < piece.t.size(); ++j) {
        const double a = whole.v[k0 + j][c], b = piece.v[j][c];
        rms += a * a;
        if (j >= lead) diff = std::max(diff, std::abs(a - b));
        if (j < 200) early = std::max(early, std::abs(a - b));
      }
      rms = std::sqrt(rms / double(piece.t.size()));
      worst = std::max(worst, diff / rms);
      // The start is a transient: the piece differs at first (the test can
      // tell the runs apart).
      if (c == 0) {
        EXPECT_GT(early / rms, 1e-3);
      }
    }
    EXPECT_LT(worst, solver == SolverKind::exact ? 1e-9 : 1e-7) << solver_name(solver);
    RecordProperty(solver_name(solver), fmt::format("{:.3g}", worst));
    // Static equilibrium on the road under the tyres at the start.
    double loads = 0;
    for (double f : piece.summary.initial_static.tire_load) loads += f;
    EXPECT_NEAR(loads, m.total_mass * 9.81, 1e-6 * loads);
  }
}

TEST(StartDistance, OnlyAtConstantSpeedAndOnTheRoad) {
  const Model m = load_model("quarter-car");
  GenerateOptions g;
  g.length = 100;
  const RoadProfile road = generate_profile(parse_psd_spec("iso8608:B"), g);
  SimulationOptions o;
  o.speed = 10;
  o.start_distance = -1;
  EXPECT_THROW(simulate(m, &road, o), InputError);
  o.start_distance = 50;
  o.longitudinal = LongitudinalMode::cruise;
  EXPECT_THROW(simulate(m, &road, o), InputError);
  o.longitudinal = LongitudinalMode::constant;
  o.start_distance = 100;  // at the end: nothing left to run
  EXPECT_THROW(simulate(m, &road, o), InputError);
}
