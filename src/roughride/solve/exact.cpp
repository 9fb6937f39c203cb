#include "exact.hpp"
#include "roughride/tire/kinds.hpp"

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
    if (!tire_kind_traits(model.tires[i].kind).exact_stepping) {
      if (why) *why = fmt::format("tyre '{}' is a {} tyre, not linear in contact", model.tire_names[i],
                                  tire_kind_name(model.tires[i].kind));
      return false;
    }
  return true;
}

ExactStepper::ExactStepper(const Model& model, double speed) : model_(model), lin_(linearize(model, speed)) {
  const Eigen::Index N = lin_.a.rows(), m = Eigen::Index(model.tires.size());
  input_ = Eigen::VectorXd::Zero(N + 2 * m + 1);
  input_[N + 2 * m] = 1.0;
  after_ = Eigen::VectorXd::Zero(3 * N + 2 * m);
  acceleration_rate_ = lin_.a * lin_.b_rate + lin_.b_road;
}

const ExactStepper::Transition& ExactStepper::transition(double h) {
  const long long key = std::llround(h * 1e12);
  if (key == last_key_) return *last_;
  auto it = cache_.find(key);
  if (it == cache_.end()) {
    // exp of [[A, I, 0], [0, 0, I], [0, 0, 0]]·h has, in its first block
    // row, Φ = e^{Ah}, Γ = ∫₀ʰ e^{As} ds and Γ₁ = ∫₀ʰ e^{A(h−s)}·s ds (Van
    // Loan 1978): the responses to a constant and to a ramp input.
    const Eigen::Index N = lin_.a.rows(), n = lin_.dof, m = Eigen::Index(model_.tires.size());
    Eigen::MatrixXd block = Eigen::MatrixXd::Zero(3 * N, 3 * N);
    block.block(0, 0, N, N) = lin_.a * h;
    block.block(0, N, N, N) = Eigen::MatrixXd::Identity(N, N) * h;
    block.block(N, 2 * N, N, N) = Eigen::MatrixXd::Identity(N, N) * h;
    const Eigen::MatrixXd e = block.exp();
    // (With the blocks scaled by h, the second block is Σ A^{k−1}h^k/k! = Γ
    // and the third Σ A^{k−2}h^k/k! = Γ₁.)
    const Eigen::MatrixXd gamma = e.block(0, N, N, N), gamma1 = e.block(0, 2 * N, N, N);
    // r(τ) = r + r'·τ, its rate r': x_b = Φ·x + Γ·B_road·r + (Γ₁·B_road + Γ·B_rate)·r'.
    Eigen::MatrixXd to_state(N, N + 2 * m + 1);
    to_state << e.block(0, 0, N, N), gamma * lin_.b_road, gamma1 * lin_.b_road + gamma * lin_.b_rate,
        Eigen::VectorXd::Zero(N);
    // dx/dt at b = A·x_b + B_road·(r + r'·h) + B_rate·r'.
    Eigen::MatrixXd at_end = Eigen::MatrixXd::Zero(N, N + 2 * m + 1);
    at_end.middleCols(N, m) = lin_.b_road;
    at_end.middleCols(N + m, m) = lin_.b_road * h + lin_.b_rate;
    // The tyres' dynamic deflection T·z_b − r_b and their load
    // F_static − k·(deflection) − c·(T·ż_b − r').
    const Eigen::MatrixXd& rows = model_.tire_rows;
    Eigen::MatrixXd deflection = rows * to_state.topRows(n), deflection_rate = rows * to_state.middleRows(n, n);
    deflection.middleCols(N, m) -= Eigen::MatrixXd::Identity(m, m);
    deflection.middleCols(N + m, m) -= Eigen::MatrixXd::Identity(m, m) * h;
    deflection_rate.middleCols(N + m, m) -= Eigen::MatrixXd::Identity(m, m);
    Eigen::MatrixXd load = -(lin_.tire_stiffness.asDiagonal() * deflection) - lin_.tire_damping.asDiagonal() * deflection_rate;
    load.col(N + 2 * m) += model_.static_state.tire_load;
    // d²x/dt² at b = A·(dx/dt at b) + B_road·r' (r' constant in the step).
    const Eigen::MatrixXd rate_at_end = lin_.a * to_state + at_end;
    Eigen::MatrixXd acceleration_at_end = lin_.a * rate_at_end;
    acceleration_at_end.middleCols(N + m, m) += lin_.b_road;
    Transition t(3 * N + 2 * m, N + 2 * m + 1);
    t << to_state, rate_at_end, acceleration_at_end, deflection, load;
    it = cache_.emplace(key, std::move(t)).first;
  }
  last_key_ = key;
  last_ = &it->second;
  return *last_;
}

void ExactStepper::step(double h, const Eigen::VectorXd& x_a, const Eigen::VectorXd& r, const Eigen::VectorXd& rate) {
  const Transition& t = transition(h);
  const Eigen::Index N = x_a.size(), m = r.size();
  input_.head(N) = x_a;
  input_.segment(N, m) = r;
  input_.segment(N + m, m) = rate;
  after_.noalias() = t * input_;
}

bool ExactStepper::in_contact_after() const {
  const Eigen::Index N = size(), m = Eigen::Index(model_.tires.size());
  const StaticState& st = model_.static_state;
  for (Eigen::Index i = 0; i < m; ++i) {
    const double deflection = after_[3 * N + i], load = after_[3 * N + m + i];
    if (!(load > 0) || !(st.tire_deflection[i] + deflection < 0)) return false;
  }
  return true;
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

namespace roughride::detail {

Eigen::MatrixXd ExactStepper::output_map(const std::vector<int>& channels) const {
  const Eigen::Index N = size(), n = lin_.dof, m = Eigen::Index(model_.tires.size()), nc = Eigen::Index(channels.size());
  Eigen::MatrixXd map = Eigen::MatrixXd::Zero(nc + m, N + 2 * m + 1);
  for (Eigen::Index c = 0; c < nc; ++c) {
    // y = row·x + row'·ẋ + road·r + road_rate·r', with ẋ = A·x + B_road·r + B_rate·r'.
    const ChannelRow& row = lin_.channels[std::size_t(channels[std::size_t(c)])];
    map.row(c).head(N) = row.state + row.state_rate * lin_.a;
    map.row(c).segment(N, m) = row.road + row.state_rate * lin_.b_road;
    map.row(c).segment(N + m, m) = row.road_rate + row.state_rate * lin_.b_rate;
  }
  // Tyre load F_static − k·(T·z − r) − c·(T·ż − r').
  for (Eigen::Index i = 0; i < m; ++i) {
    map.row(nc + i).head(n) = -lin_.tire_stiffness[i] * model_.tire_rows.row(i);
    map.row(nc + i).segment(n, n) = -lin_.tire_damping[i] * model_.tire_rows.row(i);
    map(nc + i, N + i) = lin_.tire_stiffness[i];
    map(nc + i, N + m + i) = lin_.tire_damping[i];
  }
  return map;
}

}  // namespace roughride::detail
