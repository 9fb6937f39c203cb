// The adaptive-footprint radial-spring tyre: contact chord and spring law
// (include/roughride/tire/footprint.hpp, docs/tires.md).
#include "roughride/tire/footprint.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "roughride/error.hpp"

namespace roughride {
namespace {

struct Point {
  double s, z;
};

// Elevation of sample i (relative to the reference); indices beyond the ends
// read the end values, so the profile extends flat (as sample_track does).
inline double elevation(const TrackView& t, long long i) {
  const long long last = (long long)t.n - 1;
  return t.z[std::size_t(std::clamp(i, 0LL, last))] - t.reference;
}

inline Point sample(const TrackView& t, long long i) { return {double(i) * t.dx, elevation(t, i)}; }

// Elevation of the polyline at s (linear between samples, flat beyond the ends).
double terrain_at(const TrackView& t, double s) {
  const double u = s / t.dx;
  const long long i = (long long)std::floor(u);
  const double f = u - double(i);
  return elevation(t, i) + f * (elevation(t, i + 1) - elevation(t, i));
}

// The point where the segment from `in` (strictly inside the circle) to
// `out` (outside or on it) leaves the circle. The quadratic |in + τ·d − c|² = R²
// has c0 < 0, so one root is positive; it is taken in the cancellation-free form.
Point leave_point(Point in, Point out, Point c, double r) {
  const double ds = out.s - in.s, dz = out.z - in.z;
  const double fs = in.s - c.s, fz = in.z - c.z;
  const double a = ds * ds + dz * dz;
  if (a <= 0) return in;
  const double b = 2 * (fs * ds + fz * dz);
  const double c0 = fs * fs + fz * fz - r * r;
  const double root = std::sqrt(std::max(0.0, b * b - 4 * a * c0));
  double tau;
  if (b >= 0) {
    const double q = -0.5 * (b + root);
    tau = q != 0 ? c0 / q : 0.0;
  } else {
    tau = (-0.5 * (b - root)) / a;
  }
  tau = std::clamp(tau, 0.0, 1.0);
  return {in.s + tau * ds, in.z + tau * dz};
}

// Whether the segment p→q (both endpoints outside the circle) dips into it,
// and if so where it enters and leaves.
bool dip_points(Point p, Point q, Point c, double r, Point& enter, Point& leave) {
  const double ds = q.s - p.s, dz = q.z - p.z;
  const double fs = p.s - c.s, fz = p.z - c.z;
  const double a = ds * ds + dz * dz;
  if (a <= 0) return false;
  const double b = 2 * (fs * ds + fz * dz);
  const double c0 = fs * fs + fz * fz - r * r;
  const double disc = b * b - 4 * a * c0;
  // Closest approach inside the segment and closer than R.
  if (b >= 0 || -b >= 2 * a || disc <= 0) return false;
  const double q0 = -0.5 * (b - std::sqrt(disc));  // > 0
  const double t1 = std::clamp(c0 / q0, 0.0, 1.0), t2 = std::clamp(q0 / a, 0.0, 1.0);
  enter = {p.s + t1 * ds, p.z + t1 * dz};
  leave = {p.s + t2 * ds, p.z + t2 * dz};
  return true;
}

}  // namespace

FootprintGeometry footprint_geometry(const TrackView& track, double s_c, double z_c, double radius) {
  assert(track.z != nullptr && track.n > 0 && track.dx > 0 && radius > 0);
  FootprintGeometry g;
  if (track.z == nullptr || track.n == 0 || !(track.dx > 0) || !(radius > 0)) return g;
  if (!std::isfinite(s_c) || !std::isfinite(z_c)) return g;
  const double r = radius, dx = track.dx;
  // A centre more than R beyond an end sees flat ground: move it to just
  // beyond that end (the geometry does not change) so that the indices stay
  // small, and move P1, P2 back at the end.
  const double s_end = double(track.n - 1) * dx, margin = r + 2 * dx;
  const double s_local = std::clamp(s_c, -margin, s_end + margin);
  const double shift = s_c - s_local;
  s_c = s_local;
  const Point c{s_c, z_c};
  // Index range of the samples with |s_i − s_c| < R.
  const long long lo = (long long)std::ceil((s_c - r) / dx);
  const long long hi = (long long)std::floor((s_c + r) / dx);

  long long rear = 0, front = -1;  // extreme samples inside the circle
  bool any = false;
  for (long long i = lo; i <= hi; ++i) {
    const Point p = sample(track, i);
    const double ds = p.s - s_c, dz = p.z - z_c;
    if (ds * ds + dz * dz < r * r) {
      if (!any) rear = i;
      front = i;
      any = true;
    }
  }
  Point p1{}, p2{};
  if (any) {
    // The outer neighbours lie at |s − s_c| ≥ R or are not inside: outside.
    p1 = leave_point(sample(track, rear), sample(track, rear - 1), c, r);
    p2 = leave_point(sample(track, front), sample(track, front + 1), c, r);
  } else {
    // No sample inside: segments that dip into the circle between samples
    // (all segments that overlap [s_c − R, s_c + R]).
    bool dip = false;
    const long long first = (long long)std::floor((s_c - r) / dx);
    const long long end = (long long)std::ceil((s_c + r) / dx);
    for (long long i = first; i < end; ++i) {
      Point enter, leave;
      if (dip_points(sample(track, i), sample(track, i + 1), c, r, enter, leave)) {
        if (!dip) p1 = enter;
        p2 = leave;
        dip = true;
      }
    }
    if (!dip) {
      const double ground = terrain_at(track, s_c);
      if (ground <= z_c) return g;  // lift-off
      // Buried: the terrain passes above the whole circle. The springs are
      // at their limit (α = π); the chord is the terrain line at s_c.
      const double slope = (terrain_at(track, s_c + 0.5 * dx) - terrain_at(track, s_c - 0.5 * dx)) / dx;
      g.in_contact = true;
      g.half_angle = M_PI;
      g.gamma = std::atan(slope);
      g.normal_distance = -r;
      g.ground_height = ground;
      g.s1 = g.s2 = s_c + shift;
      g.z1 = g.z2 = ground;
      return g;
    }
  }
  const double ds = p2.s - p1.s, dz = p2.z - p1.z;
  double sin_g, cos_g;
  if (ds > 1e-12 * r) {
    g.gamma = std::atan2(dz, ds);
    sin_g = std::sin(g.gamma);
    cos_g = std::cos(g.gamma);
  } else {
    // A single touch point (tangency): the chord is normal to the line from
    // the point to the centre.
    const double ns = c.s - p1.s, nz = c.z - p1.z, len = std::hypot(ns, nz);
    sin_g = len > 0 ? -ns / len : 0.0;
    cos_g = len > 0 ? nz / len : 1.0;
    g.gamma = std::atan2(sin_g, cos_g);
  }
  // Signed distance along the chord's upward normal (−sin γ, cos γ).
  const double d = -(c.s - p1.s) * sin_g + (c.z - p1.z) * cos_g;
  g.in_contact = true;
  g.half_angle = std::acos(std::clamp(d / r, -1.0, 1.0));
  g.normal_distance = r * std::cos(g.half_angle);
  g.ground_height = ds > 1e-12 * r ? p1.z + (s_c - p1.s) * dz / ds : p1.z;
  g.s1 = p1.s + shift;
  g.z1 = p1.z;
  g.s2 = p2.s + shift;
  g.z2 = p2.z;
  return g;
}

double footprint_spring_force(double radial_stiffness, double radius, double half_angle) {
  if (!(half_angle > 0)) return 0.0;
  const double a = std::min(half_angle, M_PI);
  // sin α − α·cos α = α³/3 − α⁵/30 + α⁷/840 − …; the series below 0.01 rad
  // (next term α⁹/45360 < 1e-22) keeps the tiny forces of a light touch exact.
  const double a2 = a * a;
  const double shape = a < 1e-2 ? a * a2 * (1.0 / 3 - a2 / 30 + a2 * a2 / 840) : std::sin(a) - a * std::cos(a);
  return 2 * radial_stiffness * radius * shape;
}

double footprint_spring_tangent(double radial_stiffness, double half_angle) {
  if (!(half_angle > 0)) return 0.0;
  return -2 * radial_stiffness * std::min(half_angle, M_PI);
}

double footprint_flat_half_angle(double radius, double deflection) {
  if (!(radius > 0) || !(deflection > 0)) return 0.0;
  return std::acos(std::clamp((radius - deflection) / radius, -1.0, 1.0));
}

double footprint_stiffness_from_static(double load, double radius, double static_deflection) {
  if (!(load > 0) || !std::isfinite(load))
    throw InputError("adaptive-footprint tyre: the static load must be positive and finite");
  if (!(radius > 0) || !std::isfinite(radius))
    throw InputError("adaptive-footprint tyre: the radius must be positive and finite");
  if (!(static_deflection > 0) || static_deflection > 2 * radius)
    throw InputError("adaptive-footprint tyre: the static deflection must be in (0, 2R]");
  const double alpha = footprint_flat_half_angle(radius, static_deflection);
  return load / footprint_spring_force(1.0, radius, alpha);
}

RadialSpringForce footprint_radial_springs(const TrackView& track, double s_c, double z_c, double radius,
                                           double k) {
  RadialSpringForce out;
  if (!(radius > 0) || !(track.dx > 0) || !std::isfinite(s_c) || !std::isfinite(z_c) || track.n == 0) return out;
  const Point c{s_c, z_c};
  const long long lo = (long long)std::floor((s_c - radius) / track.dx) - 1;
  const long long hi = (long long)std::ceil((s_c + radius) / track.dx) + 1;
  double fs = 0, fz = 0, e2 = 0;
  // Lengths here are a wheel's (metres, never near overflow or underflow):
  // sqrt(x² + y²) instead of hypot, and atan instead of atan2, at a third
  // of the cost, for the inner loop of every footprint evaluation.
  for (long long i = lo; i < hi; ++i) {
    const Point p = sample(track, i), q = sample(track, i + 1);
    // The piece of the segment inside the circle: |p + τ·(q − p) − c| < R.
    const double ds = q.s - p.s, dz = q.z - p.z;
    const double a = ds * ds + dz * dz;
    const double b = 2 * ((p.s - c.s) * ds + (p.z - c.z) * dz);
    const double c0 = (p.s - c.s) * (p.s - c.s) + (p.z - c.z) * (p.z - c.z) - radius * radius;
    const double disc = b * b - 4 * a * c0;
    if (!(a > 0) || disc <= 0) continue;
    const double root = std::sqrt(disc);
    const double t1 = std::max(0.0, (-b - root) / (2 * a)), t2 = std::min(1.0, (-b + root) / (2 * a));
    if (!(t2 > t1)) continue;
    // The segment's line: foot of the perpendicular from the centre, at
    // distance d and angle φ (angles from straight down, forward positive).
    const double tau_f = -((p.s - c.s) * ds + (p.z - c.z) * dz) / a;
    const double foot_s = p.s + tau_f * ds, foot_z = p.z + tau_f * dz;
    const double d = std::sqrt((foot_s - c.s) * (foot_s - c.s) + (foot_z - c.z) * (foot_z - c.z));
    if (!(d > 1e-12 * radius)) continue;  // the line through the centre: a buried wheel
    // At a point of the line at signed distance t along it from the foot and
    // ρ from the centre, ψ (its angle from the foot direction) has
    // cos ψ = d/ρ and tan ψ = t/d, and θ (from straight down) has
    // sin θ = Δs/ρ, cos θ = −Δz/ρ: one atan and two logs per end.
    const double us = (foot_s - c.s) / d, uz = (foot_z - c.z) / d;  // unit vector centre → foot
    const double cp = -uz, sp = us;                                  // cos φ, sin φ (φ from straight down)
    const double len = std::sqrt(a);
    const double ts = ds / len, tz = dz / len;                       // unit vector along the segment
    // ∫ (R − d/cos ψ)·(−sin θ, cos θ) dθ and ½∫ (R − d/cos ψ)² dθ, as antiderivatives at an end.
    auto antiderivative = [&](double tau, double& s_part, double& z_part, double& e_part) {
      const double ps = p.s + tau * ds - c.s, pz = p.z + tau * dz - c.z;
      const double rho = std::sqrt(ps * ps + pz * pz);
      // The along-line coordinate, with the sign that makes ψ turn as θ does
      // (counter-clockwise from straight down).
      const double t = (ps - (foot_s - c.s)) * ts + (pz - (foot_z - c.z)) * tz;
      const double orient = us * tz - uz * ts;  // +1 when +t turns counter-clockwise
      const double tt = orient >= 0 ? t : -t;
      const double psi = std::atan(tt / d);  // d > 0: atan2(tt, d) without its quadrant logic
      const double lc = std::log(d / rho);                // ln cos ψ
      const double lsec = std::log((rho + tt) / d);       // ln(sec ψ + tan ψ)
      s_part = radius * (-pz / rho) + d * (-cp * lc + sp * psi);
      z_part = radius * (ps / rho) - d * (cp * psi + sp * lc);
      e_part = radius * radius * psi - 2 * radius * d * lsec + tt * d;
    };
    double s1, z1, e1, s2, z2, e2b;
    antiderivative(t1, s1, z1, e1);
    antiderivative(t2, s2, z2, e2b);
    fs += s2 - s1;
    fz += z2 - z1;
    e2 += e2b - e1;
    out.in_contact = true;
  }
  out.fs = k * fs;
  out.fz = k * fz;
  out.energy = 0.5 * k * e2;
  return out;
}

}  // namespace roughride
