// The quasi-static load case on a rig: the actuators ramped
// slowly, and from the vehicle's equilibria before and after the ramp, each
// tyre's
//   ride rate   k_ride  = ΔN/Δu  (N/m): its load per unit of pad travel;
//   wheel rate  k_wheel = ΔN/Δs  (N/m): per unit of suspension travel s, the
//               wheel point's vertical motion relative to the sprung body's
//               point above it (small rotations: Δz_cg + θx·r_y − θy·r_x).
// Quasi-static, ΔN is the change of the suspension's vertical force at that
// wheel (its weight does not change), so k_wheel is the suspension's rate at
// the wheel wherever the other corners and the body go (for independent
// corners without an anti-roll bar: what model check computes from the
// geometry), and with the body held by a seven-post rig's posts
// k_ride = k_wheel·k_tyre/(k_wheel + k_tyre).
//
// A pure function of two states: the same code judges a simulated ramp's end
// points and two measured ones.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "roughride/model/model.hpp"
#include "roughride/solve/simulate.hpp"

namespace roughride {

// One equilibrium on the rig.
struct RigEquilibrium {
  Eigen::VectorXd z;          // the model's independent coordinates
  Eigen::VectorXd tire_load;  // N, per tyre
  Eigen::VectorXd pad;        // m, each tyre's actuator displacement
};

struct RigCornerRates {
  std::string tire;
  double pad_travel = 0;         // Δu, m
  double load_change = 0;        // ΔN, N
  double wheel_travel = 0;       // the wheel point's vertical motion, m
  double suspension_travel = 0;  // Δs, m
  double ride_rate = 0;          // N/m; NaN where the pad did not move (|Δu| ≤ 1e-9 m)
  double wheel_rate = 0;         // N/m; NaN where the suspension did not travel (|Δs| ≤ 1e-9 m)
};

struct RigRates {
  std::string sprung_body;  // the body the travel is measured against (the heaviest by default)
  std::vector<RigCornerRates> corners;  // one per tyre, in model order
};

// `sprung_body`: a body name, or empty for the heaviest body. Throws
// InputError naming --sprung for an unknown body, and for states whose sizes
// do not fit the model.
RigRates rig_rates(const Model& model, const RigEquilibrium& before, const RigEquilibrium& after,
                   const std::string& sprung_body = "");

// A rig run's first and last output samples as equilibria: the sink that
// record_rig_ends returns keeps them (and passes every sample on to `next`
// when given); run it with simulate_detailed. `ends` must outlive the run.
struct RigEnds {
  std::optional<RigEquilibrium> first;
  RigEquilibrium last;
};
DetailedSampleSink record_rig_ends(const Model& model, RigEnds& ends, SampleSink next = {});

}  // namespace roughride
