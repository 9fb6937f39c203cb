// The tyre laws of every kind, written once: the time domain, the Jacobian,
// statics, linearisation and the energy account all call these.
//
// A law takes the wheel point's vertical displacement w (m, from the design
// position, where an unloaded tyre just touches a road at zero elevation)
// and its rate, and the road under the tyre, and returns the contact force
// on the wheel in the vehicle's pitch plane: vertical f_z (≥ 0 pushes the
// wheel up) and longitudinal f_x (N, +x forward). Slip forces with
// relaxation (tire/slip.hpp) come on top, from the tyre's internal states.
//
//   point       f_z = max(0, −(k·h + c·h')), h = w − r (tire/point.hpp); f_x = 0.
//   enveloping  the point law on the tandem-cam effective road (height r_e,
//               forward slope β); f_x = −f_z·tan β: the contact force is
//               normal to the effective road plane.
//   footprint   radial springs K over the arc 2α cut off by the terrain
//               (tire/footprint.hpp), normal to the contact chord of
//               gradient γ: F_n = 2KR(sin α − α cos α) − C·ṙ, f_z = F_n cos γ,
//               f_x = −F_n sin γ, ṙ = (w' − U·tan γ)·cos γ the centre's
//               speed away from the chord. F_n ≥ 0: it never pulls.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "roughride/tire/footprint.hpp"
#include "roughride/tire/kinds.hpp"
#include "roughride/tire/point.hpp"

namespace roughride {

struct ContactForce {
  double fz = 0, fx = 0;        // N
  double deflection = 0;        // m, negative when compressed (point: h; footprint: −(R − d))
  double deflection_rate = 0;   // m/s
  double gamma = 0;             // rad, the contact plane's forward slope
  double spring = 0;            // N, the springs' force along the contact normal (before damping and clamping)
  double energy = 0;            // J, stored in the tyre's springs
  bool in_contact = false;
};

// Point and enveloping kinds: the point law at deflection h = w − r, rate
// h' = w' − r', on a contact plane of forward slope `slope` (m/m).
inline ContactForce point_contact_force(const Tire& t, double h, double h_rate, double slope) {
  ContactForce c;
  c.deflection = h;
  c.deflection_rate = h_rate;
  c.spring = h < 0 ? -t.stiffness * h : 0.0;
  c.energy = point_tire_stored_energy(t, h);
  const TireResponse r = point_tire_response(t, h, h_rate);
  if (r.load <= 0) return c;
  c.in_contact = true;
  c.fz = r.load;
  if (tire_kind_traits(t.kind).horizontal_contact) c.fx = -r.load * slope, c.gamma = std::atan(slope);
  return c;
}

// Energy in the chord model's radial springs (J): the work of
// 2KR(sin α − α cos α) over the penetration δ = R(1 − cos α),
// 2KR²·[α/2 + α·cos 2α/4 − 3·sin 2α/8].
inline double chord_spring_energy(double k, double r, double a) {
  return 2 * k * r * r * (a / 2 + a * std::cos(2 * a) / 4 - 3 * std::sin(2 * a) / 8);
}

// The flat-ground penetration δ (m) at which the springs push `spring` (N):
// Newton on the convex F(δ) = 2KR(sin α − α cos α), F'(δ) = 2Kα, from the
// small-α estimate F ≈ ⅔KRα³ (after its first step it approaches from above).
inline double footprint_equivalent_penetration(const Tire& t, double spring) {
  const double r = t.radius;
  double delta = r * (1 - std::cos(std::min(std::cbrt(1.5 * spring / (t.stiffness * r)), 0.5 * std::numbers::pi)));
  for (int i = 0; i < 30; ++i) {
    const double a = footprint_flat_half_angle(r, delta);
    if (!(a > 0)) { delta = 1e-9 * r; continue; }
    const double step = (footprint_spring_force(t.stiffness, r, a) - spring) / (2 * t.stiffness * a);
    delta = std::clamp(delta - step, 0.0, 2 * r);
    if (std::abs(step) <= 1e-12 * r) break;
  }
  return delta;
}

// Footprint kind: wheel centre at distance s along `track` and height R + w
// above the design ground (the track's reference), travel speed U. The
// springs' force F_s (radial springs or chord) acts along the contact normal
// at angle γ; the damper on ṙ = (w' − U·tan γ)·cos γ, the centre's speed
// away from the contact plane; F_n = F_s − C·ṙ ≥ 0.
inline ContactForce footprint_contact_force(const Tire& t, const TrackView& track, double s, double w, double w_rate,
                                            double speed) {
  ContactForce c;
  const double zc = t.radius + w;
  double spring = 0, gamma = 0;
  if (t.contact == FootprintContact::chord) {
    const FootprintGeometry g = footprint_geometry(track, s, zc, t.radius);
    c.deflection = g.in_contact ? -(t.radius - g.normal_distance) : w - g.ground_height;
    if (!g.in_contact) return c;
    spring = footprint_spring_force(t.stiffness, t.radius, g.half_angle);
    gamma = g.gamma;
    c.energy = chord_spring_energy(t.stiffness, t.radius, g.half_angle);
  } else {
    const RadialSpringForce r = footprint_radial_springs(track, s, zc, t.radius, t.stiffness);
    if (!r.in_contact) {
      c.deflection = w;  // above the terrain: no spring is pressed (the value only marks the gap's sign)
      return c;
    }
    spring = std::hypot(r.fs, r.fz);
    gamma = std::atan2(-r.fs, r.fz);
    c.energy = r.energy;
    // Deflection: the flat-ground penetration that gives the same spring force.
    c.deflection = -footprint_equivalent_penetration(t, spring);
  }
  const double cg = std::cos(gamma), sg = std::sin(gamma);
  const double approach = (w_rate - speed * std::tan(gamma)) * cg;  // ṙ: centre moving away from the contact plane
  c.deflection_rate = approach;
  c.gamma = gamma;
  c.spring = spring;
  const double normal = spring - t.damping * approach;
  if (normal <= 0) return c;
  c.in_contact = true;
  c.fz = normal * cg;
  c.fx = -normal * sg;
  return c;
}

// Static vertical force of a tyre whose wheel sits at deflection h (m,
// negative compressed) above a flat road, and its tangent ∂f_z/∂h (N/m):
// the statics' and linearisation's form of every kind.
struct StaticContact {
  double load = 0;     // N
  double tangent = 0;  // ∂load/∂h, N/m (≤ 0)
  double damping = 0;  // ∂load/∂h' in contact, N·s/m (≤ 0)
};
inline StaticContact static_contact(const Tire& t, double h) {
  if (!tire_kind_traits(t.kind).reads_terrain) {
    const TireResponse r = point_tire_static(t, h);
    return {r.load, r.dload_dh, r.dload_dhdot};
  }
  const double alpha = footprint_flat_half_angle(t.radius, -h);
  if (alpha <= 0) return {};
  return {footprint_spring_force(t.stiffness, t.radius, alpha), footprint_spring_tangent(t.stiffness, alpha), -t.damping};
}

// The tangent of a loaded tyre (linearisation): at its static deflection h.
inline StaticContact contact_tangent(const Tire& t, double h_static) {
  if (!tire_kind_traits(t.kind).reads_terrain) {
    const TireResponse r = point_tire_contact_tangent(t);
    return {0.0, r.dload_dh, r.dload_dhdot};
  }
  // A footprint tyre's stiffness 2Kα vanishes as it touches: below a tenth
  // of its radius of deflection (or in the air) take the tangent at 0.1·R,
  // so that statics' Newton iteration sees the tyre it is pressing down.
  return static_contact(t, std::min(h_static, -0.1 * t.radius));
}

// Power turned into heat by the radial springs and damper (W), as
// point_tire_dissipation: the power the wheel puts in less the growth of
// the stored energy, for a contact force along the deflection.
inline double contact_dissipation(const Tire& t, const ContactForce& c) {
  if (!tire_kind_traits(t.kind).reads_terrain) return point_tire_dissipation(t, c.deflection, c.deflection_rate);
  // F_s − F_n = C·ṙ in contact (C·ṙ² ≥ 0); F_s·ṙ on a rebound too fast to follow.
  const double normal = c.in_contact ? std::hypot(c.fz, c.fx) : 0.0;
  return c.spring > 0 ? (c.spring - normal) * c.deflection_rate : 0.0;
}

// The small-motion gains of a tyre's contact patch on a road wave of
// wavenumber k (rad/m), about its static deflection h (m, negative): what
// the linear model multiplies each tyre's road input by, for the road's
// height (the springs) and for its rate (the damper's U·tan γ and the
// horizontal push −W·tan γ, both read from the tilt of the contact plane).
// A point (and the enveloping tyre, whose cams are not linear even for
// small waves) has 1 and 1.
// Radial springs on flat ground at distance d = R + h from the centre: a
// road raised by δz(x) shortens the ray at θ by δz/cos θ, so
// δF_z = K∫δz dθ and δF_x = −K∫δz·tan θ dθ over |θ| ≤ α (x = d·tan θ);
// normalised by 2Kα and by W = 2KR(sin α − α cos α)·k (the slope's gain at
// k → 0 is 1), the gains are ∫cos(k·x)dθ / 2α and ∫sin(k·x)·tan θ dθ /
// (k·2R(sin α − α cos α)). The chord reads the road at its two ends ±a,
// a = R·sin α: cos(k·a) for the height and sin(k·a)/(k·a) for its slope.
struct PatchGain {
  double height = 1, rate = 1;
};
inline PatchGain contact_patch_gain(const Tire& t, double h_static, double k) {
  if (!tire_kind_traits(t.kind).reads_terrain) return {};
  const double alpha = footprint_flat_half_angle(t.radius, -h_static);
  if (!(alpha > 0) || !(k > 0)) return {};
  const double half = t.radius * std::sin(alpha);
  if (t.contact == FootprintContact::chord) return {std::cos(k * half), std::sin(k * half) / (k * half)};
  const double d = t.radius * std::cos(alpha);
  // Simpson's rule in θ, 128 intervals.
  const int n = 128;
  double height = 0, rate = 0;
  for (int i = 0; i <= n; ++i) {
    const double th = -alpha + 2 * alpha * double(i) / n;
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    const double x = d * std::tan(th);
    height += w * std::cos(k * x);
    rate += w * std::sin(k * x) * std::tan(th);
  }
  const double h = 2 * alpha / n / 3;
  return {height * h / (2 * alpha), rate * h / (k * 2 * t.radius * (std::sin(alpha) - alpha * std::cos(alpha)))};
}

}  // namespace roughride
