// A tyre's contact force and its partials at one instant, for every kind:
// what the engine's force evaluation calls (as element_response for the
// elements), so that a kind's law and its tangent live in this room.
#pragma once

#include "roughride/tire/contact.hpp"
#include "roughride/tire/kinds.hpp"

namespace roughride {

// The road under one tyre at one instant, as its law reads it.
struct TireRoadInput {
  double elevation = 0;      // m: the road (enveloping: the effective road) under the contact point
  double rate = 0;           // m/s: its time rate
  double contact_slope = 0;  // m/m: the contact plane's forward slope (enveloping: the effective road's)
  double road_slope = 0;     // m/m: the road's own slope ∂r/∂s under the point
  // Footprint: the terrain and the wheel centre's distance along it (m).
  const TrackView* terrain = nullptr;
  double distance = 0;
  double distance_step = 1;  // m: the terrain's sample interval (sets the finite-difference step in s)
  double speed = 0;          // m/s, forward
};

// The contact force, and with Tangent its partials by the wheel point's
// vertical displacement w (N/m), its rate w' (N·s/m) and the distance along
// the road s (N/m).
struct TireContactResponse {
  ContactForce contact;
  double dfz_dw = 0, dfx_dw = 0, dfz_dv = 0, dfx_dv = 0, dfz_ds = 0, dfx_ds = 0;
};

template <bool Tangent>
inline TireContactResponse tire_response(const Tire& t, double w, double w_rate, const TireRoadInput& in) {
  TireContactResponse r;
  if (tire_kind_traits(t.kind).reads_terrain) {
    const TrackView& view = *in.terrain;
    r.contact = footprint_contact_force(t, view, in.distance, w, w_rate, in.speed);
    if constexpr (Tangent) {
      // The footprint's geometry has no closed-form tangent: central
      // differences in the wheel height, its rate and the distance.
      const double eps = 1e-7 * t.radius, eps_s = 1e-4 * in.distance_step;
      const ContactForce up = footprint_contact_force(t, view, in.distance, w + eps, w_rate, in.speed);
      const ContactForce dn = footprint_contact_force(t, view, in.distance, w - eps, w_rate, in.speed);
      const ContactForce fast = footprint_contact_force(t, view, in.distance, w, w_rate + 1e-4, in.speed);
      const ContactForce slow = footprint_contact_force(t, view, in.distance, w, w_rate - 1e-4, in.speed);
      const ContactForce ahead = footprint_contact_force(t, view, in.distance + eps_s, w, w_rate, in.speed);
      const ContactForce behind = footprint_contact_force(t, view, in.distance - eps_s, w, w_rate, in.speed);
      r.dfz_dw = (up.fz - dn.fz) / (2 * eps);
      r.dfx_dw = (up.fx - dn.fx) / (2 * eps);
      r.dfz_dv = (fast.fz - slow.fz) / 2e-4;
      r.dfx_dv = (fast.fx - slow.fx) / 2e-4;
      r.dfz_ds = (ahead.fz - behind.fz) / (2 * eps_s);
      r.dfx_ds = (ahead.fx - behind.fx) / (2 * eps_s);
    }
    return r;
  }
  // Point and enveloping: the point law at h = w − r on the contact plane.
  r.contact = point_contact_force(t, w - in.elevation, w_rate - in.rate, in.contact_slope);
  if constexpr (Tangent) {
    const TireResponse p = point_tire_response(t, r.contact.deflection, r.contact.deflection_rate);
    // h = w − r(s): ∂h/∂s = −slope (the slope's jump at a knot is not in it).
    const double dfx_dfz = tire_kind_traits(t.kind).horizontal_contact ? -in.contact_slope : 0.0;
    r.dfz_dw = p.dload_dh, r.dfz_dv = p.dload_dhdot;
    r.dfx_dw = dfx_dfz * p.dload_dh, r.dfx_dv = dfx_dfz * p.dload_dhdot;
    r.dfz_ds = -p.dload_dh * in.road_slope;
    r.dfx_ds = dfx_dfz * r.dfz_ds;
  }
  return r;
}

}  // namespace roughride
