// The force laws of the compiled force elements, each written once.
//
// One function evaluates an element at a deflection d, a rate v and (for the
// laws with memory) an internal state s: the force, its partial derivatives
// (the tangent used by the implicit solver's Jacobian, statics and
// linearisation), and the rate of the internal state with its partials. The
// time domain, static equilibrium, linearisation and the energy account all
// call these functions; no other file spells a law out.
//
// Sign conventions: d is the extension (m, or rad for rotational elements),
// v = d', and the force F is tension-positive (it pulls the two points
// together), so a damper is F = c·v and a friction element F ≈ f·sign(v).
#pragma once

#include <algorithm>
#include <cmath>

#include "roughride/model/model.hpp"

namespace roughride {

// An element's response at one instant. Partial derivatives are with respect
// to (d, v, s); for laws without an internal state the s-parts are zero.
struct ElementResponse {
  double force = 0;        // N (N·m)
  double dforce_dd = 0;    // N/m, tangent stiffness
  double dforce_dv = 0;    // N·s/m, tangent damping
  double dforce_ds = 0;    // N per unit of the internal state
  double state_rate = 0;   // s'
  double drate_dd = 0, drate_dv = 0, drate_ds = 0;
};

// Piecewise-linear table lookup with linear extrapolation beyond both ends.
inline double interpolate_table(const double* x, const double* f, int count, double at, double* slope = nullptr) {
  int i = 0;
  if (at >= x[count - 1]) i = count - 2;
  else if (at > x[0]) i = int(std::upper_bound(x, x + count, at) - x) - 1;
  const double s = (f[i + 1] - f[i]) / (x[i + 1] - x[i]);
  if (slope) *slope = s;
  return f[i] + s * (at - x[i]);
}

// Whether the element has an internal state (ForceElement::internal_state).
constexpr bool law_has_state(ForceLaw law) { return law == ForceLaw::series || law == ForceLaw::stick_slip_friction; }

// Whether the element carries load at rest: springs, curves and stops do;
// dampers-in-series and friction do not (their static force is zero, so they
// add nothing to the static stiffness either).
constexpr bool law_carries_static_load(ForceLaw law) {
  return law == ForceLaw::linear || law == ForceLaw::curve || law == ForceLaw::bump_stop;
}

// Whether a linearisation about rest is meaningful: dry friction's tangent at
// v = 0 is either the regularisation's artificial damping f/v_c or the stuck
// presliding stiffness, neither of which describes motion at ride
// amplitudes; linearisation leaves friction out and says so.
constexpr bool law_is_linearizable(ForceLaw law) {
  return law != ForceLaw::coulomb_friction && law != ForceLaw::stick_slip_friction;
}

// The internal state at rest for deflection d: a series damper has relaxed
// (s = d, no force), friction bristles start unstrained.
inline double static_internal_state(const ForceElement& e, double d) { return e.law == ForceLaw::series ? d : 0.0; }

// The response of element e. With Tangent = false only force and state_rate
// are filled (the explicit solvers' inner loop).
template <bool Tangent>
inline ElementResponse element_response(const Model& model, const ForceElement& e, double d, double v, double s) {
  ElementResponse r;
  switch (e.law) {
    case ForceLaw::linear:
      r.force = e.preload + e.stiffness * d + e.damping * v;
      if constexpr (Tangent) r.dforce_dd = e.stiffness, r.dforce_dv = e.damping;
      break;
    case ForceLaw::series: {
      // Spring k in series with damper c; s is the damper's end: F = k·(d − s), s' = F/c.
      r.force = e.stiffness * (d - s);
      r.state_rate = r.force / e.damping;
      if constexpr (Tangent) {
        r.dforce_dd = e.stiffness, r.dforce_ds = -e.stiffness;
        r.drate_dd = e.stiffness / e.damping, r.drate_ds = -e.stiffness / e.damping;
      }
      break;
    }
    case ForceLaw::curve: {
      r.force = e.preload;
      double slope = 0;
      if (e.curve_d_count) {
        r.force += interpolate_table(&model.curve_x[e.curve_d_begin], &model.curve_f[e.curve_d_begin], e.curve_d_count,
                                     d, &slope);
        r.dforce_dd = slope;
      }
      if (e.curve_v_count) {
        r.force += interpolate_table(&model.curve_x[e.curve_v_begin], &model.curve_f[e.curve_v_begin], e.curve_v_count,
                                     v, &slope);
        r.dforce_dv = slope;
      }
      break;
    }
    case ForceLaw::bump_stop: {
      const double penetration = e.side > 0 ? d - e.gap : -d - e.gap;
      if (penetration <= 0) break;
      // A stop only pushes: on fast rebound the damping cannot make it pull.
      const double push = e.stiffness * penetration + e.side * e.damping * v;
      if (push <= 0) break;
      r.force = e.side * push;
      if constexpr (Tangent) r.dforce_dd = e.stiffness, r.dforce_dv = e.damping;
      break;
    }
    case ForceLaw::coulomb_friction: {
      // F = f·tanh(v/v_c): Coulomb friction opposing the rate, smooth through v = 0.
      const double th = std::tanh(v / e.velocity_band);
      r.force = e.friction_force * th;
      if constexpr (Tangent) r.dforce_dv = e.friction_force / e.velocity_band * (1 - th * th);
      break;
    }
    case ForceLaw::stick_slip_friction: {
      // Dahl's bristle model: the bristle deflection s loads like a spring of
      // presliding stiffness σ0 and saturates at the Coulomb level f while
      // sliding (Dahl 1968; Åström & Canudas de Wit 2008, "Revisiting the
      // LuGre friction model" with σ1 = σ2 = 0): F = σ0·s, s' = v − σ0·|v|·s/f.
      const double k0 = e.presliding_stiffness, ratio = k0 * s / e.friction_force;
      r.force = k0 * s;
      r.state_rate = v - std::abs(v) * ratio;
      if constexpr (Tangent) {
        r.dforce_ds = k0;
        r.drate_dv = 1 - (v > 0 ? ratio : v < 0 ? -ratio : 0.0);
        r.drate_ds = -std::abs(v) * k0 / e.friction_force;
      }
      break;
    }
  }
  return r;
}

// Power turned into heat (W, ≥ 0 for passive elements) at deflection d, rate
// v and internal state s: the rate at which the element's work exceeds the
// growth of the energy it stores. Springs store and return energy: 0.
inline double element_dissipation(const Model& model, const ForceElement& e, double d, double v, double s) {
  switch (e.law) {
    case ForceLaw::linear: return e.damping * v * v;
    case ForceLaw::series: {
      const double f = e.stiffness * (d - s);
      return f * f / e.damping;
    }
    case ForceLaw::curve:
      return e.curve_v_count ? interpolate_table(&model.curve_x[e.curve_v_begin], &model.curve_f[e.curve_v_begin],
                                                 e.curve_v_count, v) * v
                             : 0.0;
    case ForceLaw::bump_stop: {
      // F·v less the growth of ½·k·p² (p the penetration, p' = side·v): c·v²
      // while the stop pushes, and the spring energy lost while a fast
      // rebound clamps its force at zero.
      const double penetration = e.side > 0 ? d - e.gap : -d - e.gap;
      if (penetration <= 0) return 0.0;
      const double f = element_response<false>(model, e, d, v, s).force;
      return f * v - e.stiffness * penetration * e.side * v;
    }
    case ForceLaw::coulomb_friction: return e.friction_force * std::tanh(v / e.velocity_band) * v;
    case ForceLaw::stick_slip_friction: {
      // F·v − d/dt(½σ0·s²) = σ0·s·(v − s') = σ0²·s²·|v|/f.
      const double f = e.presliding_stiffness * s;
      return f * f * std::abs(v) / e.friction_force;
    }
  }
  return 0.0;
}

// Energy stored in the element (J) at deflection d and state s, measured from
// zero deflection; the linear preload counts as a constant force. Dampers
// and Coulomb friction store nothing. For the energy balance.
inline double element_stored_energy(const Model& model, const ForceElement& e, double d, double s) {
  switch (e.law) {
    case ForceLaw::linear: return e.preload * d + 0.5 * e.stiffness * d * d;
    case ForceLaw::series: return 0.5 * e.stiffness * (d - s) * (d - s);
    case ForceLaw::curve: {
      // ∫₀^d f(x) dx of the piecewise-linear table, exactly (trapezoids over the knots).
      double energy = e.preload * d;
      if (e.curve_d_count) {
        const double* x = &model.curve_x[e.curve_d_begin];
        const double* f = &model.curve_f[e.curve_d_begin];
        const int n = e.curve_d_count;
        const double lo = std::min(0.0, d), hi = std::max(0.0, d);
        double a = lo, integral = 0;
        for (int k = 0; k <= n && a < hi; ++k) {
          double b = k < n ? x[k] : hi;
          if (b <= a) continue;
          b = std::min(b, hi);
          integral += 0.5 * (interpolate_table(x, f, n, a) + interpolate_table(x, f, n, b)) * (b - a);
          a = b;
        }
        energy += d >= 0 ? integral : -integral;
      }
      return energy;
    }
    case ForceLaw::bump_stop: {
      const double penetration = e.side > 0 ? d - e.gap : -d - e.gap;
      return penetration > 0 ? 0.5 * e.stiffness * penetration * penetration : 0.0;
    }
    case ForceLaw::coulomb_friction: return 0.0;
    case ForceLaw::stick_slip_friction: return 0.5 * e.presliding_stiffness * s * s;
  }
  return 0.0;
}

}  // namespace roughride
