// Linearisation of a compiled Model about its static equilibrium: the basis
// of modal analysis and of every frequency-domain method.
//
// Nonlinear elements are taken at their tangent (curves, engaged bump stops);
// tyres are taken in contact (lift-off ignored) and friction elements are
// dropped; both are listed in `ignored` so callers can warn.
//
// State x = [z − z_static, z', s − s_static] (s: series-element internal
// states); road input r (m) and its rate r' (m/s) per tyre:
//   x' = A·x + B_road·r + B_rate·r'
// Every channel is linear in (x, x', r, r'): see ChannelRow.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

#include "roughride/model/model.hpp"

namespace roughride {

struct ChannelRow {
  Eigen::RowVectorXd state;       // coefficient on x
  Eigen::RowVectorXd state_rate;  // coefficient on x' (accelerations)
  Eigen::RowVectorXd road;        // coefficient on r (per tyre)
  Eigen::RowVectorXd road_rate;   // coefficient on r' (per tyre)
};

struct LinearModel {
  int dof = 0;       // n
  int internal = 0;  // series-element states
  Eigen::MatrixXd mass, stiffness, damping;  // n×n tangent matrices (series elements excluded; see A)
  Eigen::MatrixXd a;                         // (2n+ni)² state matrix
  Eigen::MatrixXd b_road, b_rate;            // (2n+ni)×tyres
  Eigen::VectorXd tire_stiffness, tire_damping;  // per tyre: vertical tangent in contact, N/m and N·s/m
  std::vector<ChannelRow> channels;          // per Model::channels entry
  std::vector<std::string> ignored;          // "friction element 'x'", "tyre lift-off"
};

// `speed` (m/s): the travel speed, which sets the slip forces' relaxation
// (τ = σ/U) and the horizontal push of a sloping contact plane; 0 (modes of
// the standing vehicle) leaves the slip forces as springs C/σ.
LinearModel linearize(const Model& model, double speed = 0.0);

// Frequency response at angular frequency ω (rad/s) of every channel to a unit
// road input at each tyre: H(channel, tyre), complex. Uses an LU of (jωI − A).
Eigen::MatrixXcd frequency_response(const LinearModel& lin, double omega);

// Throws InputError (the model's file, field "model") when the state
// matrix has an eigenvalue with a positive real part (beyond rounding): the
// linearised motion grows, so no steady-state response, spectrum or FRF
// exists, and the cause is the model's data (a negative slope, stiffness or
// damping). The message names the growing motion's frequency, damping ratio
// and dominant coordinate (from `model`, which may be null) and `what` was
// asked for ("a frequency response").
void check_linear_stability(const LinearModel& lin, const Model* model, const std::string& what);

}  // namespace roughride
