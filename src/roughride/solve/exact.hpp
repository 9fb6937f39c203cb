// Exact stepping of a model that is linear while its tyres touch the road
// (issue 12): between two road knots every tyre's input is linear in time,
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
  // x_b = state after h seconds from x_a with road r and rate r' per tyre.
  void step(double h, const Eigen::VectorXd& x_a, const Eigen::VectorXd& r, const Eigen::VectorXd& rate,
            Eigen::VectorXd& x_b);
  // dx/dt at x with road r and rate r'.
  void derivative(const Eigen::VectorXd& x, const Eigen::VectorXd& r, const Eigen::VectorXd& rate,
                  Eigen::VectorXd& dxdt) const;
  // Whether every tyre presses on the road at x (load > 0 and below the
  // road surface): the condition of the linear regime.
  bool in_contact(const Eigen::VectorXd& x, const Eigen::VectorXd& r, const Eigen::VectorXd& rate) const;
  std::size_t transitions() const { return cache_.size(); }

 private:
  struct Transition {
    Eigen::MatrixXd phi, g_road, g_rate;
  };
  const Transition& transition(double h);

  const Model& model_;
  LinearModel lin_;
  std::map<long long, Transition> cache_;  // by h in picoseconds
};

}  // namespace roughride::detail
