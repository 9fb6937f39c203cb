// Every element law and the joints in a time-domain simulation, each against
// an independent result: a hand-built state-space solution (series
// spring–damper; pinned bodies in test_joints.cpp), closed-form free decay (curve tables,
// rotational elements), the closed-form period of a piecewise-linear
// oscillator (bump stop), and the energy balance (nonlinear curves).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <complex>
#include <vector>

#include "roughride/error.hpp"
#include "roughride/solve/modal.hpp"
#include "roughride/solve/simulate.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {

// exp(A·t)·x0 by eigen-decomposition (A diagonalisable), real part.
Eigen::VectorXd propagate(const Eigen::MatrixXd& a, const Eigen::VectorXd& x0, double t) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(a);
  const Eigen::MatrixXcd v = es.eigenvectors();
  const Eigen::VectorXcd c = v.partialPivLu().solve(x0.cast<std::complex<double>>());
  Eigen::VectorXcd e(c.size());
  for (Eigen::Index i = 0; i < c.size(); ++i) e[i] = std::exp(es.eigenvalues()[i] * t) * c[i];
  return (v * e).real();
}

struct Trace {
  std::vector<double> t;
  std::vector<std::vector<double>> y;  // per output sample, the channels
};

Trace run(const Model& m, const Eigen::VectorXd& offset, double duration, double rate = 1000) {
  SimulationOptions opt;
  opt.speed = 1;
  opt.duration = duration;
  opt.rate = rate;
  opt.rtol = 1e-9;
  opt.atol = 1e-12;
  opt.initial_offset = offset;
  Trace tr;
  simulate(m, nullptr, opt, [&](double t, double, std::span<const double> v) {
    tr.t.push_back(t);
    tr.y.emplace_back(v.begin(), v.end());
  });
  return tr;
}

// Upward zero crossings of channel k, linearly interpolated.
std::vector<double> upward_crossings(const Trace& tr, std::size_t k) {
  std::vector<double> out;
  for (std::size_t i = 1; i < tr.t.size(); ++i) {
    const double a = tr.y[i - 1][k], b = tr.y[i][k];
    if (a < 0 && b >= 0) out.push_back(tr.t[i - 1] + (tr.t[i] - tr.t[i - 1]) * (-a / (b - a)));
  }
  return out;
}

}  // namespace

// A mass on a spring k0 to ground and a series spring k – damper c (a
// Maxwell element, the lateral force of a relaxation tyre): states
// (x, x', s), m·x'' = −k0·x − k·(x − s), c·s' = k·(x − s).
TEST(ElementsInMotion, SeriesSpringDamperMatchesHandStateSpace) {
  const Model model = test::model_from_yaml(R"(
name: maxwell
gravity: 0
bodies:
  mass: {mass: 50, position: [0, 0, 0], dofs: [z]}
points:
  p: {body: mass, position: [0, 0, 0]}
elements:
  k0: {type: spring, from: p, to: ground, axis: z, stiffness: 20000}
  maxwell: {type: series_spring_damper, from: p, to: ground, axis: z, stiffness: 60000, damping: 900}
channels:
  x: {quantity: displacement, body: mass, dof: z}
  F: {quantity: force, element: maxwell}
)");
  const double m = 50, k0 = 2e4, k = 6e4, c = 900, x0 = 0.01;
  Eigen::Matrix3d a;
  a << 0, 1, 0, -(k0 + k) / m, 0, k / m, k / c, 0, -k / c;
  const Trace tr = run(model, Eigen::VectorXd::Constant(1, x0), 1.0);
  double worst = 0, worst_f = 0;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    const Eigen::Vector3d x = propagate(a, Eigen::Vector3d(x0, 0, 0), tr.t[i]);
    worst = std::max(worst, std::abs(tr.y[i][0] - x[0]));
    worst_f = std::max(worst_f, std::abs(tr.y[i][1] - k * (x[0] - x[2])));
  }
  EXPECT_LT(worst, 1e-7 * x0 * 100);
  EXPECT_LT(worst_f, 1e-5 * k * x0);
}

// Two-point tables with slopes k and c are a linear spring–damper: the
// closed-form damped free decay.
TEST(ElementsInMotion, LinearCurveTablesGiveTheClosedFormDecay) {
  const Model model = test::model_from_yaml(R"(
name: curve-oscillator
gravity: 0
bodies:
  mass: {mass: 10, position: [0, 0, 0], dofs: [z]}
points:
  p: {body: mass, position: [0, 0, 0]}
elements:
  c: {type: curve, from: p, to: ground, axis: z,
      force_deflection: [[-1, -4000], [1, 4000]], force_velocity: [[-1, -25], [1, 25]]}
channels:
  x: {quantity: displacement, body: mass, dof: z}
)");
  const double m = 10, k = 4000, c = 25, x0 = 0.02;
  const double wn = std::sqrt(k / m), zeta = c / (2 * std::sqrt(k * m)), wd = wn * std::sqrt(1 - zeta * zeta);
  const Trace tr = run(model, Eigen::VectorXd::Constant(1, x0), 2.0);
  double worst = 0;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    const double t = tr.t[i];
    const double exact = std::exp(-zeta * wn * t) * x0 * (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t));
    worst = std::max(worst, std::abs(tr.y[i][0] - exact));
  }
  EXPECT_LT(worst, 1e-6 * x0);
}

// A progressive spring table and a digressive damper table: the energy
// balance (kinetic + the table's exact integral + heat) closes.
TEST(ElementsInMotion, NonlinearCurveClosesTheEnergyBalance) {
  const Model model = test::model_from_yaml(R"(
name: curve-nonlinear
bodies:
  mass: {mass: 80, position: [0, 0, 0], dofs: [z]}
points:
  p: {body: mass, position: [0, 0, 0]}
elements:
  c: {type: curve, from: p, to: ground, axis: z,
      force_deflection: [[-0.1, -9000], [-0.05, -3000], [0, 0], [0.05, 2500], [0.1, 8000]],
      force_velocity: [[-1, -900], [-0.1, -300], [0, 0], [0.1, 400], [1, 1100]]}
channels:
  x: {quantity: displacement, body: mass, dof: z}
)");
  SimulationOptions opt;
  opt.speed = 1, opt.duration = 3.0, opt.rate = 2000, opt.rtol = 1e-9, opt.atol = 1e-12;
  opt.initial_offset = Eigen::VectorXd::Constant(1, 0.06);
  const test::EnergyAccount acc = test::energy_account(model, nullptr, opt);
  EXPECT_GT(acc.dissipated, 0.5 * (acc.start - acc.end));
  EXPECT_LT(std::abs(acc.residual()), 1e-4 * acc.scale());
}

// A mass on a spring k released from X0 hits a compression stop (gap g,
// stiffness kb): a piecewise-linear oscillator whose period is
// 2·arccos(−g/X0)/ω1 + (2π − 2φ)/ω2 (free arc plus contact arc, the contact
// arc about the shifted centre −kb·g/(k + kb)); without damping the energy
// is conserved.
TEST(ElementsInMotion, BumpStopGivesThePiecewiseLinearPeriodAndConservesEnergy) {
  const Model model = test::model_from_yaml(R"(
name: bump-oscillator
gravity: 0
bodies:
  mass: {mass: 20, position: [0, 0, 0], dofs: [z]}
points:
  p: {body: mass, position: [0, 0, 0]}
elements:
  k: {type: spring, from: p, to: ground, axis: z, stiffness: 5000}
  stop: {type: bump_stop, from: p, to: ground, axis: z, stiffness: 45000, gap: 0.01}
channels:
  x: {quantity: displacement, body: mass, dof: z}
  F: {quantity: force, element: stop}
)");
  const double m = 20, k = 5000, kb = 45000, g = 0.01, x0 = 0.03;
  const double w1 = std::sqrt(k / m), w2 = std::sqrt((k + kb) / m);
  const double v1 = -w1 * std::sqrt(x0 * x0 - g * g);  // speed reaching the stop
  const double xe = -kb * g / (k + kb);                // centre of the contact arc
  const double phi = std::atan2(-v1 / w2, -g - xe);
  const double period = 2 * std::acos(-g / x0) / w1 + (2 * M_PI - 2 * phi) / w2;
  const Trace tr = run(model, Eigen::VectorXd::Constant(1, x0), 3.0, 4000);
  const std::vector<double> up = upward_crossings(tr, 0);
  ASSERT_GE(up.size(), 3u);
  EXPECT_NEAR((up.back() - up.front()) / double(up.size() - 1), period, 1e-5 * period);
  // The stop pushed (compression: tension-negative) and never pulled.
  double most = 0;
  for (const auto& y : tr.y) {
    EXPECT_LE(y[1], 1e-12);
    most = std::min(most, y[1]);
  }
  EXPECT_LT(most, -0.5 * kb * (0.0125 - g));  // it was engaged: about 2 cm beyond the gap at 3 cm
  SimulationOptions opt;
  opt.speed = 1, opt.duration = 3.0, opt.rate = 4000, opt.rtol = 1e-9, opt.atol = 1e-12;
  opt.initial_offset = Eigen::VectorXd::Constant(1, x0);
  const test::EnergyAccount acc = test::energy_account(model, nullptr, opt);
  EXPECT_NEAR(acc.end, acc.start, 1e-6 * acc.start);
}

// A body pitching on a rotational spring–damper: the closed-form decay of
// a rotational oscillator, I·θ'' + c·θ' + k·θ = 0.
TEST(ElementsInMotion, RotationalSpringDamperGivesTheClosedFormDecay) {
  const Model model = test::model_from_yaml(R"(
name: torsion
gravity: 0
bodies:
  beam: {mass: 100, inertia: {pitch: 30}, position: [0, 0, 0], dofs: [pitch]}
elements:
  torsion: {type: rotational, from: beam, to: ground, axis: y, stiffness: 12000, damping: 40}
channels:
  theta: {quantity: displacement, body: beam, dof: pitch}
  M: {quantity: force, element: torsion}
)");
  const double inertia = 30, k = 12000, c = 40, th0 = 0.02;
  const double wn = std::sqrt(k / inertia), zeta = c / (2 * std::sqrt(k * inertia)), wd = wn * std::sqrt(1 - zeta * zeta);
  const Trace tr = run(model, Eigen::VectorXd::Constant(1, th0), 1.5);
  double worst = 0;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    const double t = tr.t[i];
    const double th = std::exp(-zeta * wn * t) * th0 * (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t));
    worst = std::max(worst, std::abs(tr.y[i][0] - th));
  }
  EXPECT_LT(worst, 1e-6 * th0);
  // A model with no tyres and no internal states linearises (UBSan once
  // flagged the zero-size tyre blocks): the same frequency and damping.
  const ModalResult modes = modal_analysis(model);
  ASSERT_EQ(modes.modes.size(), 1u);
  EXPECT_NEAR(modes.modes[0].undamped_hz, wn / (2 * M_PI), 1e-9 * wn);
  EXPECT_NEAR(modes.modes[0].damping_ratio, zeta, 1e-9);
  // Moment at t = 0 (at rest, θ0): k·θ0 in magnitude.
  EXPECT_NEAR(std::abs(tr.y[0][1]), k * th0, 1e-9 * k * th0);
}

// Two bodies welded by a rigid joint ring as one body of their combined
// mass on the same springs: f = √(2k/(m1 + m2))/2π in bounce.
TEST(ElementsInMotion, RigidJointMakesOneBody) {
  const Model model = test::model_from_yaml(R"(
name: welded
gravity: 0
bodies:
  A: {mass: 300, position: [0, 0, 0], dofs: [z]}
  B: {mass: 500, position: [0, 0, 0], dofs: [z]}
points:
  pa: {body: A, position: [0, 0, 0]}
  pb: {body: B, position: [0, 0, 0]}
elements:
  ka: {type: spring, from: pa, to: ground, axis: z, stiffness: 40000}
  kb: {type: spring, from: pb, to: ground, axis: z, stiffness: 40000}
joints:
  weld: {type: rigid, bodies: [A, B], at: pa}
channels:
  zA: {quantity: displacement, body: A, dof: z}
  zB: {quantity: displacement, body: B, dof: z}
)");
  ASSERT_EQ(model.dof(), 1);
  const Trace tr = run(model, Eigen::VectorXd::Constant(1, 0.01), 3.0);
  const std::vector<double> up = upward_crossings(tr, 0);
  ASSERT_GE(up.size(), 3u);
  const double f = double(up.size() - 1) / (up.back() - up.front());
  EXPECT_NEAR(f, std::sqrt(80000.0 / 800.0) / (2 * M_PI), 1e-5);
  for (const auto& y : tr.y) EXPECT_NEAR(y[0], y[1], 1e-15);
}

// A body held sideways only by a series spring–damper (the lateral force
// of a relaxation tyre): no static stiffness along y, but no static load
// either, so the model is accepted, starts at its design position, and a
// lateral push relaxes as the Maxwell element says.
TEST(ElementsInMotion, BodyHeldSidewaysOnlyByASeriesElementIsAccepted) {
  const Model model = test::model_from_yaml(R"(
name: lateral-relaxation
bodies:
  wheel: {mass: 40, position: [0, 0, 0.3], dofs: [z, y]}
points:
  p: {body: wheel, position: [0, 0, 0.3]}
elements:
  lateral: {type: series_spring_damper, from: p, to: ground, axis: y, stiffness: 80000, damping: 2000}
tires:
  t: {point: p, stiffness: 200000}
channels:
  y: {quantity: displacement, body: wheel, dof: y}
)");
  ASSERT_EQ(model.dof(), 2);
  EXPECT_NEAR(model.static_state.z[1], 0.0, 1e-15);
  // Pushed 5 mm sideways: the Maxwell element first rings at √(k/m) then the
  // damper creeps and the wheel stays where it is left (no static stiffness).
  Eigen::VectorXd off = Eigen::VectorXd::Zero(2);
  off[1] = 0.005;
  const Trace tr = run(model, off, 3.0);
  EXPECT_TRUE(std::isfinite(tr.y.back()[0]));
  // Hand state space (y, y', s): m·y'' = −k·(y − s), c·s' = k·(y − s).
  const double m = 40, k = 8e4, c = 2000;
  Eigen::Matrix3d a;
  a << 0, 1, 0, -k / m, 0, k / m, k / c, 0, -k / c;
  const Eigen::Vector3d end = propagate(a, Eigen::Vector3d(0.005, 0, 0), tr.t.back());
  EXPECT_NEAR(tr.y.back()[0], end[0], 1e-7);
}

TEST(ElementsInMotion, LoadAlongADirectionHeldOnlyByADamperIsRefused) {
  // Gravity along z and only a damper along z: no static equilibrium.
  EXPECT_THROW(test::model_from_yaml(R"(
name: damper-only
bodies:
  b: {mass: 10, position: [0, 0, 0], dofs: [z]}
points:
  p: {body: b, position: [0, 0, 0]}
elements:
  d: {type: damper, from: p, to: ground, axis: z, damping: 100}
)"), InputError);
}
