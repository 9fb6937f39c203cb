// Exact stepping of a model that is linear while its tyres touch the road:
// between two road knots every tyre's input is linear in time,
// so the state after a step of h seconds is, exactly,
//   x(h) = Φ(h)·x(0) + G_road(h)·r + G_rate(h)·r'
// with r the road elevations under the tyres at the step's start and r'
// their rates (constant until the next knot). Φ, G come from one matrix
// exponential (Van Loan's block form), cached per distinct step length: at
// constant speed the knots' pattern repeats every road interval, so a run
// needs only a handful. The state is the linearisation's (solve/
// linearize.hpp), exact for a model whose laws are linear. Private to
// src/roughride/solve/.
#pragma once

#include <Eigen/Core>
#include <map>
#include <vector>
#include <string>

#include "roughride/model/model.hpp"
#include "roughride/solve/linearize.hpp"

namespace roughride::detail {

// Whether exact stepping applies: every element linear (plain or series
// spring–damper), every tyre a point tyre. Otherwise false, with the reason.
bool exact_stepping_applies(const Model& model, std::string* why);

class ExactStepper {
 public:
  ExactStepper(const Model& model, double speed);

  int size() const { return int(lin_.a.rows()); }  // 2n + internal states
  // One step of h seconds from x_a with road r and rate r' per tyre. One
  // product with a stacked matrix, cached per h, gives the state after the
  // step, its derivative there (with the same rate r') and every tyre's
  // dynamic deflection and load: what a step needs, in one pass over memory.
  void step(double h, const Eigen::VectorXd& x_a, const Eigen::VectorXd& r, const Eigen::VectorXd& rate);
  // After step(): the state, dx/dt at the step's end (rate r'), and whether
  // every tyre still presses on the road there.
  auto state_after() const { return after_.head(size()); }
  auto derivative_after() const { return after_.segment(size(), size()); }
  auto acceleration_after() const { return after_.segment(2 * size(), size()); }  // d²x/dt² (rate r')
  bool in_contact_after() const;
  // Where the road's slope changes at a knot, dx/dt changes by B_rate·Δr'
  // and d²x/dt² by (A·B_rate + B_road)·Δr'.
  void add_rate_change(const Eigen::VectorXd& rate_change, Eigen::VectorXd& dxdt, Eigen::VectorXd& d2xdt2) const {
    dxdt.noalias() += lin_.b_rate * rate_change;
    d2xdt2.noalias() += acceleration_rate_ * rate_change;
  }
  // dx/dt at x with road r and rate r'.
  void derivative(const Eigen::VectorXd& x, const Eigen::VectorXd& r, const Eigen::VectorXd& rate,
                  Eigen::VectorXd& dxdt) const;
  // d²x/dt² where the state's rate is dxdt and the road's rate r' is
  // constant: A·dxdt + B_road·r'.
  void second_derivative(const Eigen::VectorXd& dxdt, const Eigen::VectorXd& rate, Eigen::VectorXd& out) const {
    out.noalias() = lin_.a * dxdt;
    out.noalias() += lin_.b_road * rate;
  }
  // Whether every tyre presses on the road at x (load > 0 and below the
  // road surface): the condition of the linear regime.
  bool in_contact(const Eigen::VectorXd& x, const Eigen::VectorXd& r, const Eigen::VectorXd& rate) const;
  std::size_t transitions() const { return cache_.size(); }
  // The reported channels (Model::channels indices, each as the recorder
  // reports it), then every tyre's load, as affine functions of [x; r; r'; 1]:
  // the linearisation's rows, exact for the linear regime, with the constant
  // column left zero (the caller fills it from one full evaluation, which
  // carries the static offsets each channel is reported against).
  Eigen::MatrixXd output_map(const std::vector<int>& channels) const;

 private:
  // Rows: x_b (N), dx/dt at b (N), d²x/dt² at b (N), dynamic tyre
  // deflection (m), tyre load (m); columns: x_a (N), r (m), r' (m), 1.
  using Transition = Eigen::MatrixXd;
  const Transition& transition(double h);

  const Model& model_;
  LinearModel lin_;
  std::map<long long, Transition> cache_;  // by h in picoseconds
  long long last_key_ = -1;
  const Transition* last_ = nullptr;
  Eigen::VectorXd input_, after_;  // [x_a; r; r'; 1] and the stacked result
  Eigen::MatrixXd acceleration_rate_;  // A·B_rate + B_road
};

}  // namespace roughride::detail
