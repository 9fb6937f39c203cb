// Two bodies joined by a pin against a hand derivation in the coordinates
// (zA, θA, θB), with zB eliminated by the pin.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "roughride/solve/modal.hpp"
#include "roughride/solve/simulate.hpp"
#include "roughride/model/statics.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {
const char* kPinned = R"(
name: pinned-pair
parameters: {m1: 1000, I1: 900, m2: 400, I2: 300, k: 50000, k2: 30000, xp: -1.8, xb: -3.0, xr: -4.2, a: 1.2}
bodies:
  A: {mass: m1, inertia: {pitch: I1}, position: [0, 0, 1], dofs: [z, pitch]}
  B: {mass: m2, inertia: {pitch: I2}, position: [xb, 0, 1], dofs: [z, pitch]}
points:
  front: {body: A, position: [a, 0, 1]}
  rear:  {body: A, position: [-a, 0, 1]}
  pin:   {body: A, position: [xp, 0, 1]}
  tail:  {body: B, position: [xr, 0, 1]}
elements:
  kf: {type: spring, from: front, to: ground, axis: z, stiffness: k}
  kr: {type: spring, from: rear, to: ground, axis: z, stiffness: k}
  kb: {type: spring, from: tail, to: ground, axis: z, stiffness: k2}
joints:
  hinge: {type: pin, bodies: [A, B], at: pin}
)";
}  // namespace

TEST(Joints, PinnedPairMatchesHandDerivation) {
  const Model m = test::model_from_yaml(kPinned);
  ASSERT_EQ(m.dof(), 3);
  const double m1 = 1000, I1 = 900, m2 = 400, I2 = 300, k = 50000, k2 = 30000, xp = -1.8, xb = -3.0, xr = -4.2, a = 1.2;
  // Pin: zA + xp·θA = zB + (xp − xb)·θB  =>  zB = u·q, q = (zA, θA, θB).
  const Eigen::Vector3d u(1, xp, -(xp - xb));
  Eigen::Matrix3d mass = Eigen::Vector3d(m1, I1, I2).asDiagonal();
  mass += m2 * u * u.transpose();
  const Eigen::Vector3d rf(1, a, 0), rr(1, -a, 0), rt = u + Eigen::Vector3d(0, 0, xr - xb);
  const Eigen::Matrix3d stiff = k * rf * rf.transpose() + k * rr * rr.transpose() + k2 * rt * rt.transpose();
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix3d> hand(stiff, mass);
  const ModalResult r = modal_analysis(m);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(r.modes[std::size_t(i)].undamped_hz, std::sqrt(hand.eigenvalues()[i]) / (2 * M_PI), 1e-9);
  // Static: the spring forces carry the whole weight, and the moments balance.
  const StaticState& st = m.static_state;
  const double g = 9.81;
  EXPECT_NEAR(-st.element_force.sum(), (m1 + m2) * g, 1e-6);
  // The eliminated coordinate is B's vertical translation.
  EXPECT_EQ(m.dof_names, (std::vector<std::string>{"A.z", "A.pitch", "B.pitch"}));
  // Hand static solution: stiff·q = gravity generalised force.
  const Eigen::Vector3d gravity = -g * (m1 * Eigen::Vector3d(1, 0, 0) + m2 * u);
  const Eigen::Vector3d q = stiff.ldlt().solve(gravity);
  EXPECT_NEAR((m.static_state.z - q).norm(), 0.0, 1e-12);
}

// The same pair in motion, undamped, released from a deflected shape about
// its equilibrium: the hand-derived modal superposition in (zA, θA, θB), and
// the eliminated zB following the pin.
TEST(Joints, PinnedPairInMotionFollowsTheHandModalSolution) {
  const Model m = test::model_from_yaml(std::string(kPinned) + R"(
channels:
  zA: {quantity: displacement, body: A, dof: z}
  thA: {quantity: displacement, body: A, dof: pitch}
  thB: {quantity: displacement, body: B, dof: pitch}
  zB: {quantity: displacement, body: B, dof: z}
)");
  const double m1 = 1000, I1 = 900, m2 = 400, I2 = 300, k = 50000, k2 = 30000, xp = -1.8, xb = -3.0, xr = -4.2, a = 1.2;
  const Eigen::Vector3d u(1, xp, -(xp - xb));  // zB = u·q
  Eigen::Matrix3d mass = Eigen::Vector3d(m1, I1, I2).asDiagonal();
  mass += m2 * u * u.transpose();
  const Eigen::Vector3d rf(1, a, 0), rr(1, -a, 0), rt = u + Eigen::Vector3d(0, 0, xr - xb);
  const Eigen::Matrix3d stiff = k * rf * rf.transpose() + k * rr * rr.transpose() + k2 * rt * rt.transpose();
  // Undamped modes: q(t) = Φ·cos(ωt)·Φᵀ·M·q0 with Φᵀ·M·Φ = I.
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix3d> hand(stiff, mass);
  const Eigen::Matrix3d phi = hand.eigenvectors();
  const Eigen::Vector3d q0(0.01, -0.004, 0.006);
  const Eigen::Vector3d modal0 = phi.transpose() * mass * q0;
  SimulationOptions opt;
  opt.speed = 1, opt.duration = 2.0, opt.rate = 1000, opt.rtol = 1e-9, opt.atol = 1e-12;
  opt.initial_offset = q0;
  double worst = 0;
  simulate(m, nullptr, opt, [&](double t, double, std::span<const double> y) {
    Eigen::Vector3d modal;
    for (int i = 0; i < 3; ++i) modal[i] = modal0[i] * std::cos(std::sqrt(hand.eigenvalues()[i]) * t);
    const Eigen::Vector3d q = phi * modal;
    for (int j = 0; j < 3; ++j) worst = std::max(worst, std::abs(y[std::size_t(j)] - q[j]));
    worst = std::max(worst, std::abs(y[3] - u.dot(q)));
  });
  EXPECT_LT(worst, 1e-8);
}
