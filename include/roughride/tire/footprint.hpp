// The adaptive-footprint radial-spring tyre (the forestry-skidder study; docs/tires.md).
//
// A wheel of undeformed radius R whose tread is a ring of radial springs of
// stiffness K per radian of arc. Where the wheel circle cuts the terrain the
// springs are compressed; the model idealises the compressed terrain under
// the wheel as the straight chord P1P2 between the two points where the
// circle cuts the terrain. With α the half-angle of the arc cut off by the
// chord and d = R·cos α the distance from the centre to the chord, a spring
// at angle θ from the chord normal is compressed by R − d/cos θ, and the sum
// of the spring forces' components normal to the chord is
//   F = ∫_{−α}^{α} K·(R·cos θ − d) dθ = 2·K·R·(sin α − α·cos α),
// pushing the wheel along the chord normal (F_z = F·cos γ, F_x = F·sin γ
// with γ the chord's gradient; the caller adds the damping).
//
// These are pure geometry and law functions: plain numbers in, plain structs
// out, no allocation (footprint_geometry runs in the ODE right-hand side),
// no exceptions on the hot path (bad arguments give "not in contact" and
// trip an assert in debug builds).
#pragma once

#include <cstddef>

namespace roughride {

// One track sampled at uniform dx: elevation z[i] at distance s = i·dx (m),
// minus `reference` (m); beyond both ends the profile extends flat at its end
// values (as sample_track does). The view does not own the samples.
struct TrackView {
  const double* z = nullptr;
  std::size_t n = 0;
  double dx = 0;
  double reference = 0;
};

struct FootprintGeometry {
  bool in_contact = false;
  double half_angle = 0;       // α_w (rad): half the arc cut off by the contact chord P1P2, in [0, π]
  double gamma = 0;            // rad, gradient angle of the chord P1P2, positive when it rises forward (+s)
  double normal_distance = 0;  // m, wheel centre to the chord line (R·cos α; negative when the centre is below it)
  double ground_height = 0;    // m, the chord line's elevation at the wheel centre's s (relative to reference)
  double s1 = 0, z1 = 0, s2 = 0, z2 = 0;  // m, P1 (rear) and P2 (front)
};

// Wheel centre at distance s_c along the track, height z_c (same reference),
// undeformed radius R.
//
// P1, P2 (the forestry-skidder study): the rear-most and front-most terrain samples inside
// the circle (only samples with |s_i − s_c| < R can be), and the circle's
// intersections with the segments from them to their outer neighbours. If no
// sample is inside but segments dip into the circle (a small penetration
// between two samples, or dx > R), the rear-most entry and front-most exit of
// those segments. If the terrain under the centre is higher than the whole
// circle (buried wheel), α = π, the chord is the terrain line through the
// centre's s. Otherwise not in contact (all other fields zero).
FootprintGeometry footprint_geometry(const TrackView& track, double s_c, double z_c, double radius);

// Normal force of the radial springs: 2·K·R·(sin α − α·cos α) (N); K in N/m
// per radian of arc (N/(m·rad)). A series near α = 0 avoids the cancellation
// (the force is α³·2KR/3 there). Zero for α ≤ 0.
double footprint_spring_force(double radial_stiffness, double radius, double half_angle);

// Tangent of the spring force with respect to the centre height on flat
// ground: dF/dz_c = dF/dα · dα/dz_c = 2KRα·sin α · (−1/(R·sin α)) = −2·K·α
// (N/m), for linearisation.
double footprint_spring_tangent(double radial_stiffness, double half_angle);

// Half-angle (rad) of the contact arc on flat ground at deflection δ (m):
// cos α = (R − δ)/R, clamped to [0, π].
double footprint_flat_half_angle(double radius, double deflection);

// K from a static load W (N) on flat ground at static deflection δ_st (m):
// α from cos α = (R − δ_st)/R, K = W / (2·R·(sin α − α·cos α)).
// Throws InputError unless W > 0, R > 0 and 0 < δ_st ≤ 2R.
double footprint_stiffness_from_static(double load, double radius, double static_deflection);

// The same radial springs without the chord idealisation: every spring of the
// arc pressed by the terrain along its own ray, R − ρ(θ), summed exactly over
// the piecewise-linear terrain (each straight piece inside the circle has a
// closed-form integral; ρ = d/cos(θ − φ) for a line at distance d). This is
// a true patch average: terrain features shorter than the contact are
// averaged over it, where the chord (two end points) is not.
struct RadialSpringForce {
  bool in_contact = false;
  double fs = 0, fz = 0;  // N, on the wheel: forward (+s) and up, for K = 1 multiplied by K
  double energy = 0;      // J, ½·K·∫(R − ρ)² dθ
};
RadialSpringForce footprint_radial_springs(const TrackView& track, double s_c, double z_c, double radius,
                                           double radial_stiffness);

}  // namespace roughride
