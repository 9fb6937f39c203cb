// Force evaluation over a compiled Model — the engine's inner loop (MuJoCo's
// engine_passive). Plain functions over immutable Model data and a mutable
// Workspace; no allocation and no virtual dispatch per call.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "roughride/model/model.hpp"
#include "roughride/road/profile.hpp"

namespace roughride {

// Per-run mutable state (MuJoCo's mjData): scratch vectors sized once.
struct Workspace {
  explicit Workspace(const Model& model);

  Eigen::VectorXd element_deflection, element_rate, element_force;  // per element
  Eigen::VectorXd tire_deflection, tire_rate, tire_load;            // per tyre; load ≥ 0
  Eigen::VectorXd road_elevation, road_rate;                        // per tyre, m and m/s
  Eigen::VectorXd generalized_force;                                // N
  Eigen::VectorXd acceleration;                                     // z'', m/s²
};

// How a run meets its road: which track each tyre reads, and the speed.
struct RoadContact {
  const RoadProfile* road = nullptr;  // nullptr: flat road at zero elevation
  std::vector<int> tire_track;        // track index per tyre
};

// Resolves each tyre's track on this road (left/right on two-track roads; the
// only track otherwise; tyres with no track read the first).
RoadContact make_road_contact(const Model& model, const RoadProfile* road);

// Piecewise-linear table lookup with linear extrapolation beyond both ends.
inline double interpolate_table(const double* x, const double* f, int count, double at, double* slope = nullptr) {
  int i = 0;
  if (at >= x[count - 1]) i = count - 2;
  else if (at > x[0]) i = int(std::upper_bound(x, x + count, at) - x) - 1;
  const double s = (f[i + 1] - f[i]) / (x[i + 1] - x[i]);
  if (slope) *slope = s;
  return f[i] + s * (at - x[i]);
}

// Force of one element (tension positive) at deflection d and rate v; for a
// series element also the internal state s and its rate.
inline double element_force(const Model& model, const ForceElement& e, double d, double v, double s,
                            double* s_rate) {
  switch (e.law) {
    case ForceLaw::linear:
      return e.preload + e.stiffness * d + e.damping * v;
    case ForceLaw::series: {
      const double f = e.stiffness * (d - s);
      *s_rate = f / e.damping;
      return f;
    }
    case ForceLaw::curve: {
      double f = e.preload;
      if (e.curve_d_count)
        f += interpolate_table(&model.curve_x[e.curve_d_begin], &model.curve_f[e.curve_d_begin], e.curve_d_count, d);
      if (e.curve_v_count)
        f += interpolate_table(&model.curve_x[e.curve_v_begin], &model.curve_f[e.curve_v_begin], e.curve_v_count, v);
      return f;
    }
    case ForceLaw::bump_stop: {
      const double penetration = e.side > 0 ? d - e.gap : -d - e.gap;
      if (penetration <= 0) return 0.0;
      // A stop only pushes: on fast rebound the damping cannot make it pull.
      return e.side * std::max(0.0, e.stiffness * penetration + e.side * e.damping * v);
    }
    case ForceLaw::friction:
      return e.friction_force * std::clamp((d - e.reference_deflection) / e.band, -1.0, 1.0);
  }
  return 0.0;
}

// Power dissipated (W, ≥ 0 for passive elements) by one element at deflection
// d, rate v and force f: the damping part times the rate (for a series
// element F²/c, for friction F·v). Springs store and return energy: 0.
inline double element_dissipation(const Model& model, const ForceElement& e, double d, double v, double f) {
  switch (e.law) {
    case ForceLaw::linear: return e.damping * v * v;
    case ForceLaw::series: return f * f / e.damping;
    case ForceLaw::curve:
      return e.curve_v_count
                 ? interpolate_table(&model.curve_x[e.curve_v_begin], &model.curve_f[e.curve_v_begin], e.curve_v_count, v) * v
                 : 0.0;
    case ForceLaw::bump_stop:
      // The damping part of the (clamped) stop force times the rate.
      return f != 0.0 ? (f - e.side * e.stiffness * (e.side > 0 ? d - e.gap : -d - e.gap)) * v : 0.0;
    case ForceLaw::friction: return f * v;
  }
  return 0.0;
}

// Evaluates every element and tyre at state y = [z, z', internal, distance]
// for travel speed `speed` (m/s), and writes dy/dt. Fills the workspace
// (forces, deflections, road input) as a by-product for the channels.
void compute_derivative(const Model& model, const RoadContact& contact, double speed, const double* y,
                        Workspace& ws, double* dydt);

}  // namespace roughride
