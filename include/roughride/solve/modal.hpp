// Modal analysis about static equilibrium: undamped natural frequencies from
// the generalised eigenproblem K·φ = ω²·M·φ, damped frequencies and damping
// ratios from the eigenvalues of the state matrix, each mode labelled by the
// full coordinate holding most of its kinetic energy.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "roughride/model/model.hpp"

namespace roughride {

struct Mode {
  int index = 0;             // 1-based, in order of undamped frequency
  double undamped_hz = 0;    // Hz
  double damped_hz = 0;      // Hz; 0 for an overdamped mode
  double damping_ratio = 0;  // −Re(λ)/|λ| of the matched state-matrix eigenvalue
  std::string dominant;      // e.g. "tractor.pitch"; where modes share it, with the next coordinate and its
                             // phase: "wheel_rl.z + wheel_rr.z" (in phase), "wheel_rl.z − wheel_rr.z"
  Eigen::VectorXd shape;     // mass-normalised, in full coordinates
};

struct ModalResult {
  std::vector<Mode> modes;
  std::vector<std::string> ignored;  // nonlinear effects left out of the linearisation
};

// Series spring-dampers enter the undamped problem as their springs (damper
// locked) and the damped problem exactly, through their internal states.
ModalResult modal_analysis(const Model& model);

// What a reader of the modes should be told: where a damped frequency
// exceeds the undamped one (damping that is not proportional to mass and
// stiffness couples the modes, and the coupled motion can be faster than
// the undamped mode alone; the undamped frequency is the mode's without
// dampers), one sentence naming the modes.
std::vector<std::string> modal_notes(const ModalResult& result);

// The slowest decay rate of the linearised free response at `speed` (m/s):
// min −Re λ over the state matrix's eigenvalues, 1/s. ≤ 0 when some motion
// does not die out (an undamped or unstable mode, a free coordinate). A
// run's memory of its start fades as exp(−rate·t).
double slowest_decay_rate(const Model& model, double speed);

}  // namespace roughride
