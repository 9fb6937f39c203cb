// Forces and moments applied to the vehicle over time, beside the road or the
// rig: an engine's shake at its firing frequency, a shaker on
// a body, a force-controlled body actuator, a measured force history.
//
// An input acts at a point of the model (or a body's centre of gravity)
// along an axis of the vehicle frame (x forward, y left, z up): a force
// (N) works through the point's displacement along it, a moment (N·m,
// right-handed about the axis) through its body's rotation. Both are small-
// displacement generalised forces, Q = rowᵀ·f(t), like every other load in
// the engine. The run starts in static equilibrium without them (a history
// that does not start at zero is a step at t = 0).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "roughride/model/model.hpp"

namespace roughride {

struct ForceInput {
  // A point's name, or a body's name (or "<body>.cg") for its centre of gravity.
  std::string at;
  bool moment = false;  // false: a force (N) along `axis`; true: a moment (N·m) about it
  int axis = 2;         // 0, 1, 2: x, y, z of the vehicle frame
  // The time law: amplitude·sin(2π·frequency·t + phase) (N or N·m, Hz, rad),
  // or, when `t` is not empty, a history linear between its samples (t: s
  // from the run's start, increasing; value: N or N·m) and held beyond its
  // ends.
  double amplitude = 0, frequency = 0, phase = 0;
  std::vector<double> t, value;
  std::string source;  // where it came from (the option or the file), for messages
};

// The CLI's form (simulate --force), one input:
//   AT:AXIS=AMPLITUDE@FREQUENCY[,PHASE]   a harmonic: N (N·m), Hz, degrees
//   AT:AXIS=FILE                           a history: CSV with columns t (s)
//                                          and force (N) or moment (N·m)
// AXIS is x, y or z for a force and rx, ry or rz for a moment. Throws
// InputError naming `option` (or the file, line and column).
ForceInput parse_force_input(const std::string& spec, const std::string& option = "--force");
// A history from CSV text (columns t and force or moment), into `input`.
void parse_force_history(const std::string& text, const std::string& source, ForceInput& input);

// A run's inputs resolved against its model: immutable, shared by the
// solvers and the frequency domain.
class Excitation {
 public:
  Excitation() = default;
  // Throws InputError naming the input's source for an unknown point or
  // body, a bad axis, or a law that is not finite (a history's abscissa not
  // increasing, a negative frequency).
  Excitation(const Model& model, const std::vector<ForceInput>& inputs);

  bool empty() const { return inputs_.empty(); }
  std::size_t size() const { return inputs_.size(); }
  const ForceInput& input(std::size_t i) const { return inputs_[i]; }
  // Input i's value at t (N or N·m).
  double value(std::size_t i, double t) const;
  // The generalised force of every input at t: q = Σ rows.col(i)·f_i(t) (n).
  void generalized_force(double t, Eigen::VectorXd& q) const;
  // n × inputs: the generalised force of a unit value of each input (the
  // frequency domain's input matrix, before M⁻¹).
  const Eigen::MatrixXd& rows() const { return rows_; }

 private:
  std::vector<ForceInput> inputs_;
  Eigen::MatrixXd rows_;
};

}  // namespace roughride
