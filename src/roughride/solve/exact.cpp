#include "exact.hpp"

#include <fmt/format.h>

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

namespace roughride::detail {

bool exact_stepping_applies(const Model& model, std::string* why) {
  for (std::size_t i = 0; i < model.elements.size(); ++i) {
    const ForceLaw law = model.elements[i].law;
    if (law != ForceLaw::linear && law != ForceLaw::series) {
      if (why) *why = fmt::format("element '{}' is not linear (curve, bump stop or friction)", model.element_names[i]);
      return false;
    }
  }
  for (std::size_t i = 0; i < model.tires.size(); ++i)
    if (model.tires[i].kind != TireKind::point) {
      if (why) *why = fmt::format("tyre '{}' is not a point tyre", model.tire_names[i]);
      return false;
    }
  return true;
}

ExactStepper::ExactStepper(const Model& model, double speed) : model_(model), lin_(linearize(model, speed)) {}

const ExactStepper::Transition& ExactStepper::transition(double h) {
  const long long key = std::llround(h * 1e12);
  auto it = cache_.find(key);
  if (it != cache_.end()) return it->second;
  // exp of [[A, I, 0], [0, 0, I], [0, 0, 0]]·h has, in its first block row,
  // Φ = e^{Ah}, Γ = ∫₀ʰ e^{As} ds and Γ₁ = ∫₀ʰ e^{A(h−s)}·s ds (Van Loan
  // 1978): the responses to a constant and to a ramp input.
  const Eigen::Index N = lin_.a.rows();
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(3 * N, 3 * N);
  m.block(0, 0, N, N) = lin_.a * h;
  m.block(0, N, N, N) = Eigen::MatrixXd::Identity(N, N) * h;
  m.block(N, 2 * N, N, N) = Eigen::MatrixXd::Identity(N, N) * h;
  const Eigen::MatrixXd e = m.exp();
  // (With the blocks scaled by h, the second block is Σ A^{k−1}h^k/k! = Γ
  // and the third Σ A^{k−2}h^k/k! = Γ₁.)
  const Eigen::MatrixXd gamma = e.block(0, N, N, N), gamma1 = e.block(0, 2 * N, N, N);
  Transition t;
  t.phi = e.block(0, 0, N, N);
  // r(τ) = r + r'·τ, its rate r': x(h) = Φ·x + Γ·B_road·r + (Γ₁·B_road + Γ·B_rate)·r'.
  t.g_road = gamma * lin_.b_road;
  t.g_rate = gamma1 * lin_.b_road + gamma * lin_.b_rate;
  return cache_.emplace(key, std::move(t)).first->second;
}

void ExactStepper::step(double h, const Eigen::VectorXd& x_a, const Eigen::VectorXd& r, const Eigen::VectorXd& rate,
                        Eigen::VectorXd& x_b) {
  const Transition& t = transition(h);
  x_b.noalias() = t.phi * x_a;
  x_b.noalias() += t.g_road * r;
  x_b.noalias() += t.g_rate * rate;
}

void ExactStepper::derivative(const Eigen::VectorXd& x, const Eigen::VectorXd& r, const Eigen::VectorXd& rate,
                              Eigen::VectorXd& dxdt) const {
  dxdt.noalias() = lin_.a * x;
  dxdt.noalias() += lin_.b_road * r;
  dxdt.noalias() += lin_.b_rate * rate;
}

bool ExactStepper::in_contact(const Eigen::VectorXd& x, const Eigen::VectorXd& r, const Eigen::VectorXd& rate) const {
  const int n = lin_.dof;
  const StaticState& st = model_.static_state;
  for (Eigen::Index i = 0; i < Eigen::Index(model_.tires.size()); ++i) {
    const double defl = model_.tire_rows.row(i).dot(x.head(n)) - r[i];         // dynamic part
    const double defl_rate = model_.tire_rows.row(i).dot(x.segment(n, n)) - rate[i];
    const double load = st.tire_load[i] - lin_.tire_stiffness[i] * defl - lin_.tire_damping[i] * defl_rate;
    if (!(load > 0) || !(st.tire_deflection[i] + defl < 0)) return false;
  }
  return true;
}

}  // namespace roughride::detail
