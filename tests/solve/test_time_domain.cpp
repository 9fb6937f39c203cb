// Time-domain solvers against exact solutions: free decay, convergence
// order, lift-off, conservation of energy.
#include <gtest/gtest.h>

#include <cmath>

#include "roughride/error.hpp"
#include "roughride/solve/simulate.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {

// One mass on a spring-damper to ground, with displacement and velocity channels.
const char* kOscillator = R"(
name: oscillator
parameters: {m: 10, k: 3947.8417604357433, c: 12.566370614359172}   # f_n = 3.1623 Hz, zeta = 0.01
bodies:
  mass: {mass: m, position: [0, 0, 1], dofs: [z]}
points:
  p: {body: mass, position: [0, 0, 1]}
elements:
  s: {type: spring_damper, from: p, to: ground, axis: z, stiffness: k, damping: c}
channels:
  z: {quantity: displacement, body: mass, dof: z}
  v: {quantity: velocity, body: mass, dof: z}
  a: {quantity: acceleration, point: p, axis: z}
)";

struct Decay {
  double wn, zeta, x0;
  double x(double t) const {
    const double wd = wn * std::sqrt(1 - zeta * zeta);
    return std::exp(-zeta * wn * t) * x0 * (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t));
  }
};

// Max |error| of the displacement over [0, T] against the exact free decay.
double decay_error(const Model& m, SimulationOptions opt, double x0) {
  const double k = 3947.8417604357433, c = 12.566370614359172, mass = 10;
  const Decay exact{std::sqrt(k / mass), c / (2 * std::sqrt(k * mass)), x0};
  opt.initial_offset = Eigen::VectorXd::Constant(1, x0);
  double worst = 0;
  simulate(m, nullptr, opt, [&](double t, double, std::span<const double> v) {
    worst = std::max(worst, std::abs(v[0] - exact.x(t)));
  });
  return worst;
}

SimulationOptions base_options() {
  SimulationOptions opt;
  opt.speed = 1;
  opt.duration = 2.0;
  opt.rate = 100;
  return opt;
}

}  // namespace

TEST(FreeDecay, Dopri5MatchesExactSolution) {
  const Model m = test::model_from_yaml(kOscillator);
  SimulationOptions opt = base_options();
  opt.rtol = 1e-8;
  opt.atol = 1e-11;
  EXPECT_LT(decay_error(m, opt, 0.01), 1e-8);
  // With ode45's default tolerances the error stays at the tolerance level.
  // With ode45's default tolerances (rtol 1e-3) the error stays below 0.5 % of the amplitude.
  EXPECT_LT(decay_error(m, base_options(), 0.01), 5e-3 * 0.01);
}

TEST(FreeDecay, ImplicitAndRk4MatchExactSolution) {
  const Model m = test::model_from_yaml(kOscillator);
  SimulationOptions opt = base_options();
  opt.solver = SolverKind::implicit;
  opt.rtol = 1e-8;
  opt.atol = 1e-11;
  EXPECT_LT(decay_error(m, opt, 0.01), 1e-6);
  opt.solver = SolverKind::rk4;
  opt.step = 1e-3;
  EXPECT_LT(decay_error(m, opt, 0.01), 1e-8);
}

TEST(FreeDecay, AccelerationChannelIsMinusOmegaSquaredTimesDisplacement) {
  // Undamped: a = −(k/m)·x at every instant (checks the acceleration path).
  const Model m = test::model_from_yaml(kOscillator, {{"c", 0.0}});
  SimulationOptions opt = base_options();
  opt.initial_offset = Eigen::VectorXd::Constant(1, 0.02);
  double worst = 0;
  simulate(m, nullptr, opt, [&](double, double, std::span<const double> v) {
    worst = std::max(worst, std::abs(v[2] + 3947.8417604357433 / 10 * v[0]));
  });
  EXPECT_LT(worst, 1e-9);
}

TEST(ConvergenceOrder, Rk4IsFourthAndDopri5FifthOrder) {
  const Model m = test::model_from_yaml(kOscillator);
  auto max_error = [&](SolverKind solver, double h) {
    SimulationOptions opt = base_options();
    opt.solver = solver;
    opt.step = h;
    opt.fixed_step = true;
    opt.rate = 1.0 / h;  // outputs on step ends, where no interpolation error enters
    // Worst error over the run: the error at a single instant can pass
    // through zero as amplitude and phase errors trade places.
    return decay_error(m, opt, 0.01);
  };
  // Steps small enough for the asymptotic regime (ω·h from 0.2 down to 0.05).
  for (auto [solver, order] : {std::pair{SolverKind::rk4, 4.0}, std::pair{SolverKind::dopri5, 5.0}}) {
    const double e1 = max_error(solver, 0.01), e2 = max_error(solver, 0.005), e3 = max_error(solver, 0.0025);
    const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
    EXPECT_NEAR(p1, order, 0.3) << solver_name(solver);
    EXPECT_NEAR(p2, order, 0.3) << solver_name(solver);
  }
}

TEST(EnergyBalance, UndampedQuarterCarConservesEnergy) {
  // No damping anywhere, flat road, released from an offset: kinetic plus
  // elastic energy about static equilibrium (gravity cancels against the
  // static preload of linear springs) must stay constant. Stated bounds over
  // 10 s: relative drift < 5e-5 for dopri5 at rtol 1e-7, and < 2e-5 for rk4
  // at 1 ms (RK4 loses about (ω·h)^6/144 of the energy per step: 9e-10 for
  // the 11 Hz wheel mode, 9e-6 over 10 000 steps).
  const Model m = test::model_from_yaml(R"(
name: qc-energy
parameters: {ms: 250, mu: 35, ks: 16000, kt: 160000}
bodies:
  body:  {mass: ms, position: [0, 0, 0.6], dofs: [z]}
  wheel: {mass: mu, position: [0, 0, 0.3], dofs: [z]}
points:
  b: {body: body, position: [0, 0, 0.6]}
  w: {body: wheel, position: [0, 0, 0.3]}
elements:
  susp: {type: spring, from: b, to: w, axis: z, stiffness: ks}
tires:
  tire: {point: w, stiffness: kt}
channels:
  zs: {quantity: displacement, body: body, dof: z}
  zu: {quantity: displacement, body: wheel, dof: z}
  vs: {quantity: velocity, body: body, dof: z}
  vu: {quantity: velocity, body: wheel, dof: z}
)");
  const double ms = 250, mu = 35, ks = 16000, kt = 160000;
  auto energy = [&](double zs, double zu, double vs, double vu) {
    return 0.5 * ms * vs * vs + 0.5 * mu * vu * vu + 0.5 * ks * (zs - zu) * (zs - zu) + 0.5 * kt * zu * zu;
  };
  for (SolverKind solver : {SolverKind::dopri5, SolverKind::rk4}) {
    SimulationOptions opt;
    opt.solver = solver;
    opt.speed = 1;
    opt.duration = 10;
    opt.rate = 200;
    opt.rtol = 1e-7;
    opt.atol = 1e-10;
    opt.step = 1e-3;
    opt.initial_offset = Eigen::Vector2d(0.02, -0.005);
    double e0 = -1, worst = 0;
    simulate(m, nullptr, opt, [&](double, double, std::span<const double> v) {
      const double e = energy(v[0], v[1], v[2], v[3]);
      if (e0 < 0) e0 = e;
      worst = std::max(worst, std::abs(e - e0) / e0);
    });
    EXPECT_GT(e0, 1.0);
    EXPECT_LT(worst, solver == SolverKind::rk4 ? 2e-5 : 5e-5) << solver_name(solver);
  }
}

TEST(LiftOff, LargeBumpLiftsTheWheelAndForceNeverPulls) {
  const Model m = load_model("quarter-car");
  // A 12 cm, 0.5 m long half-cosine bump at 25 m/s throws the wheel.
  const RoadProfile road = test::make_road(60.0, 0.01, [](double s) {
    const double u = s - 20.0;
    return (u >= 0 && u <= 0.5) ? 0.06 * (1 - std::cos(2 * M_PI * u / 0.5)) : 0.0;
  });
  SimulationOptions opt;
  opt.speed = 25;
  const int total = m.find_channel("tire.force");
  double max_dynamic = -1e300;
  const SimulationSummary s = simulate(m, &road, opt, [&](double, double, std::span<const double> v) {
    max_dynamic = std::max(max_dynamic, v[std::size_t(total)]);
  });
  ASSERT_EQ(s.tires.size(), 1u);
  EXPECT_GE(s.tires[0].lift_off_events, 1);
  EXPECT_GT(s.tires[0].lift_off_share, 0.0);
  EXPECT_GE(s.tires[0].min_load, 0.0);
  EXPECT_NEAR(s.tires[0].min_load, 0.0, 1e-12);
  // The dynamic force (static − contact) never exceeds the static load: the tyre never pulls.
  EXPECT_LE(max_dynamic, s.tires[0].static_load + 1e-9);
  EXPECT_NEAR(max_dynamic, s.tires[0].static_load, 1e-9);
}

TEST(Simulation, RunEndsWhenFrontAxleReachesProfileEnd) {
  const Model m = load_model("truck-trailer-9dof");
  const RoadProfile road = test::make_road(100.0, 0.05, [](double) { return 0.0; });
  SimulationOptions opt;
  opt.speed = 20;
  opt.rate = 100;
  double last_x = 0;
  const SimulationSummary s = simulate(m, &road, opt, [&](double, double x, std::span<const double>) { last_x = x; });
  EXPECT_NEAR(s.duration, 5.0, 1e-12);
  EXPECT_EQ(s.samples, 501u);
  EXPECT_NEAR(last_x, 100.0, 1e-9);
  // A flat road leaves the truck at rest in static equilibrium.
  for (const Statistics& st : s.channel_stats) EXPECT_LT(std::abs(st.max) + std::abs(st.min), 1e-6);
}

TEST(Simulation, StartsInEquilibriumOnARaisedOrLoweredRoad) {
  // A road that starts 0.3 m up, or 5 cm / 1 m down (below the unloaded
  // wheels): the static solution sits on it, so nothing moves.
  for (const char* name : {"quarter-car", "mini-baja"}) {
    const Model m = load_model(name);
    for (double level : {0.3, -0.05, -1.0}) {
      const RoadProfile road = test::make_road(50.0, 0.05, [&](double) { return level; });
      SimulationOptions opt;
      opt.speed = 10;
      const SimulationSummary s = simulate(m, &road, opt);
      for (const Statistics& st : s.channel_stats) EXPECT_LT(std::abs(st.max) + std::abs(st.min), 1e-6) << name << level;
      double load = 0;
      for (const auto& t : s.tires) load += t.static_load;
      EXPECT_NEAR(load, m.total_mass * 9.81, 1e-6 * load) << name << " " << level;
    }
  }
}

TEST(Simulation, BumpStopPushesButNeverPulls) {
  // A body on a soft spring and a stiff, heavily damped compression stop,
  // released 5 cm below equilibrium: on rebound c·v exceeds k·penetration,
  // and the stop must let go instead of pulling.
  const Model m = test::model_from_yaml(R"(
name: stop
bodies:
  b: {mass: 100, position: [0, 0, 1], dofs: [z]}
points:
  p: {body: b, position: [0, 0, 1]}
elements:
  spring: {type: spring, from: p, to: ground, axis: z, stiffness: 10000}
  stop: {type: bump_stop, from: p, to: ground, axis: z, stiffness: 100000, gap: 0.09, damping: 20000}
channels:
  f: {quantity: force, element: stop}
)");
  SimulationOptions opt;
  opt.speed = 1;
  opt.duration = 2;
  opt.initial_offset = Eigen::VectorXd::Constant(1, -0.05);
  double most_tension = 0, most_push = 0;
  simulate(m, nullptr, opt, [&](double, double, std::span<const double> v) {
    most_tension = std::max(most_tension, v[0]);
    most_push = std::min(most_push, v[0]);
  });
  EXPECT_LT(most_push, -100.0);  // it did engage
  EXPECT_LE(most_tension, 0.0);
}

TEST(Simulation, DivergenceIsReportedNotPrinted) {
  // A negative damper makes the oscillator unstable: the run must fail loudly.
  ModelDescription d = parse_model(kOscillator, "osc.yaml");
  d.elements[0].damping = -400;  // not allowed in files; forced here
  const Model unstable = compile_model(d);
  SimulationOptions opt = base_options();
  opt.duration = 200;
  opt.initial_offset = Eigen::VectorXd::Constant(1, 0.01);
  EXPECT_THROW(simulate(unstable, nullptr, opt), NumericalError);
}
