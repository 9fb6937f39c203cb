// Rig runs (solve/rig.hpp): a vehicle standing on actuators
// that follow prescribed displacement histories. A quarter car on a sine
// is its frequency response (closed form); a four-post heave step ends in
// the static state lifted by the step; a slow ramp under one wheel ends in
// the statics solver's equilibrium on those actuator heights; bad rig
// files name the file and the tyre or column.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>

#include "roughride/error.hpp"
#include "roughride/model/statics.hpp"
#include "roughride/solve/forces.hpp"
#include "roughride/solve/rig.hpp"
#include "roughride/solve/simulate.hpp"
#include "solve/rig_test_util.hpp"

using namespace roughride;

namespace {

struct Trace {
  std::vector<double> t;
  std::vector<std::vector<double>> v;
  SimulationSummary summary;
};

Trace run_rig(const Model& m, const RoadProfile& inputs, SolverKind solver, double duration = 0) {
  SimulationOptions o;
  o.rig = true;
  o.solver = solver;
  o.rate = 1000;
  o.rtol = 1e-9;
  o.atol = 1e-12;
  o.duration = duration;
  Trace r;
  r.summary = simulate(m, &inputs, o, [&](double t, double x, std::span<const double> v) {
    EXPECT_EQ(x, 0.0);  // a standing vehicle
    r.t.push_back(t);
    r.v.emplace_back(v.begin(), v.end());
  });
  return r;
}

std::string temp_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::path(testing::TempDir()) / (std::to_string(::getpid()) + "_rig_" + name);
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace

// The quarter car's base moved as amp·sin(ωt): the body's steady-state
// acceleration amplitude is ω²·|Zs| with Zs from the 2-DOF equations
// (the quarter car's parameters), at 4 Hz and near the wheel hop at 10 Hz, by
// exact stepping and by dopri5.
TEST(Rig, QuarterCarOnASineIsItsFrequencyResponse) {
  const double ms = 250, mu = 35, ks = 16000, cs = 1000, kt = 160000, amp = 0.005;
  const Model m = load_model("quarter-car");
  const int body = m.find_channel("body.az");
  for (const double f : {4.0, 10.0}) {
    const double w = 2 * M_PI * f;
    const std::complex<double> jw(0, w);
    const auto a11 = -ms * w * w + jw * cs + ks, a12 = -(jw * cs + ks), a22 = -mu * w * w + jw * cs + ks + kt;
    const double expected = w * w * std::abs(-a12 * kt * amp / (a11 * a22 - a12 * a12));
    const RoadProfile inputs = load_rig_inputs(fmt::format("sine:f={},amplitude={},duration=12", f, amp), m, 2000);
    for (const SolverKind solver : {SolverKind::automatic, SolverKind::dopri5}) {
      const Trace r = run_rig(m, inputs, solver);
      ASSERT_EQ(r.t.size(), 12001u);
      if (solver == SolverKind::automatic) {
        EXPECT_EQ(r.summary.solver, "exact");
      }
      double peak = 0;
      for (std::size_t i = r.t.size() / 2; i < r.t.size(); ++i) peak = std::max(peak, std::abs(r.v[i][std::size_t(body)]));
      // The sine sampled at 2 kHz and held linear between samples loses
      // (πf/2000)²/6 of its amplitude; the output sampled at 1 kHz misses
      // the peak by up to 1 − cos(πf/1000).
      EXPECT_NEAR(peak, expected, 2.5e-3 * expected) << f << " Hz";
    }
  }
}

// Four posts lifted by h at once: once the bounce has died out, the vehicle
// stands h higher (a rigid translation keeps every spring's deflection), as
// the statics solver puts it on four posts at h, with the static tyre
// loads; a slow ramp under one wheel (the quasi-static load case) ends
// where the statics solver puts the vehicle on those actuator heights.
TEST(Rig, FourPostHeaveStepAndOneWheelRampEndInTheirStaticStates) {
  const Model m = load_model("mini-baja");
  const auto final_state = [&](const std::string& spec, double rate, Eigen::VectorXd& loads) {
    const RoadProfile inputs = load_rig_inputs(spec, m, rate);
    SimulationOptions o;
    o.rig = true;
    o.rate = rate;
    Eigen::VectorXd z;
    const SimulationSummary s =
        simulate_detailed(m, &inputs, o, [&](double, double x, std::span<const double>, const Workspace& ws) {
          EXPECT_EQ(x, 0.0);
          z = ws.state.head(m.dof());
          loads = ws.tire_load;
        });
    EXPECT_NE(s.solver.find("exact"), std::string::npos);
    return z;
  };
  const long nt = long(m.tires.size());
  Eigen::VectorXd loads;
  const Eigen::VectorXd lifted = final_state("step:height=0.01,at=0.2,duration=8", 500, loads);
  const StaticState on_posts = solve_static(m, Eigen::VectorXd::Constant(nt, 0.01));
  EXPECT_LT((lifted - on_posts.z).cwiseAbs().maxCoeff(), 1e-6) << lifted.transpose() << "\n" << on_posts.z.transpose();
  EXPECT_LT((loads - m.static_state.tire_load).cwiseAbs().maxCoeff(), 1e-3);

  // 1 cm under the front-left wheel over 20 s, held for 5 s more.
  const Eigen::VectorXd ramped = final_state("ramp:height=0.01,time=20,duration=25,tyres=tire_fl", 100, loads);
  Eigen::VectorXd heights = Eigen::VectorXd::Zero(nt);
  heights[0] = 0.01;
  const StaticState expected = solve_static(m, heights);
  EXPECT_LT((ramped - expected.z).cwiseAbs().maxCoeff(), 1e-5) << ramped.transpose() << "\n" << expected.z.transpose();
  EXPECT_LT((loads - expected.tire_load).cwiseAbs().maxCoeff(), 1e-2 * expected.tire_load.maxCoeff());
  // Raising one corner loads it and its diagonal opposite, unloads the others.
  EXPECT_GT(expected.tire_load[0], m.static_state.tire_load[0]);
  EXPECT_LT(expected.tire_load[1], m.static_state.tire_load[1]);
}

TEST(Rig, FilesAndSpecsAreChecked) {
  const Model m = load_model("quarter-car");
  // A CSV: t evenly spaced, one column per tyre.
  const std::string good = temp_file("good.csv", "t,tire\n0,0\n0.01,0.001\n0.02,0.002\n0.03,0.001\n");
  const RoadProfile p = load_rig_inputs(good, m);
  EXPECT_DOUBLE_EQ(p.dx, 0.01);
  ASSERT_EQ(p.track_names, std::vector<std::string>{"tire"});
  SimulationOptions o;
  o.rig = true;
  EXPECT_NEAR(simulate(m, &p, o).duration, 0.03, 1e-12);
  const auto message = [&](const std::string& spec) { return test::rig_run_error(m, spec); };
  EXPECT_NE(message(temp_file("other.csv", "t,wheel\n0,0\n0.01,0\n")).find("no column for tyre 'tire'"),
            std::string::npos);
  EXPECT_NE(message(temp_file("extra.csv", "t,tire,spare\n0,0,0\n0.01,0,0\n")).find("column 'spare' names no tyre"),
            std::string::npos);
  EXPECT_NE(message(temp_file("notime.csv", "x,tire\n0,0\n0.01,0\n")).find("time column"), std::string::npos);
  EXPECT_NE(message("sine:f=2").find("amplitude= is required"), std::string::npos);
  EXPECT_NE(message("sine:f=2,amplitude=0.01,tyres=front").find("no tyre 'front'"), std::string::npos);
  EXPECT_NE(message("wobble:f=2").find("unknown rig input"), std::string::npos);
  // A footprint tyre has no plate model.
  const Model skidder = load_model("skidder");
  const RoadProfile flat = load_rig_inputs("step:height=0", skidder);
  SimulationOptions opt;
  opt.rig = true;
  EXPECT_THROW(simulate(skidder, &flat, opt), InputError);
  // A speed on a rig is refused.
  opt.speed = 10;
  EXPECT_THROW(simulate(m, &p, opt), InputError);
}
