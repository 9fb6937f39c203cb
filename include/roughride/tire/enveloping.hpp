// Tandem-cam enveloping: the effective road a tyre feels (docs/tires.md).
//
// A tyre rolling over a short obstacle does not follow its profile: it
// envelops it. Zegelaar (1998) and Schmeitz (2004) (Delft; the enveloping
// model of MF-Swift, Pacejka "Tire and Vehicle Dynamics", ch. 10) found that
// the response is reproduced by a rigid wheel on an *effective road*: height
// w and forward slope β of a plane under the wheel. They obtain it with two
// rigid cams in tandem, each an "ellipse" (x/a_e)^c_e + (z/b_e)^c_e = 1 that
// rests on the profile from above, spaced l_s apart (front cam l_s/2 ahead of
// the wheel centre, rear cam l_s/2 behind):
//   w = ½·(w_front + w_rear),   β = atan((w_front − w_rear)/l_s),
// with w_front, w_rear the heights of the cams' lowest points (so a flat road
// at elevation 0 gives w = 0, β = 0). A single cam on a step traces the
// "basic function" of the step; the tandem averages two shifted copies.
//
// The profile is a polyline (linear between samples, flat beyond the ends,
// as in sample_track); a cam rests on it exactly: on a vertex or tangent to a
// segment (the cam's lower contour is convex for c_e > 1, so the tangent
// point on each segment has a closed form).
#pragma once

#include <vector>

#include "roughride/tire/footprint.hpp"  // TrackView

namespace roughride {

struct TandemCamParameters {
  double half_length = 0;  // a_e (m), half the cam's length
  double height = 0;       // b_e (m), the cam's half-height (its centre is b_e above its lowest point)
  double exponent = 0;     // c_e (−), > 1 (2: an ellipse)
  double spacing = 0;      // l_s (m), distance between the two cams
};

// Throws InputError unless a_e > 0, b_e > 0, c_e > 1, l_s ≥ 0 (all finite).
void validate_tandem_cam(const TandemCamParameters& p);

// Height (m, relative to track.reference) of the lowest point of one cam of
// shape p resting on the track with its centre line at distance `centre`.
double cam_rest_height(const TrackView& track, double centre, const TandemCamParameters& p);

struct EffectiveRoadPoint {
  double height = 0;  // w (m, relative to the reference)
  double slope = 0;   // β (rad), positive when the effective plane rises forward
};

// The effective road under a wheel centre at distance s.
EffectiveRoadPoint tandem_cam_effective_point(const TrackView& track, double s, const TandemCamParameters& p);

struct EffectiveRoad {
  double dx = 0;                 // m, the track's sample interval: value i is at s = i·dx
  std::vector<double> height;    // w (m, relative to the reference)
  std::vector<double> slope;     // β (rad)
  // Effective rolling-radius variation (m). Not modelled: all zeros. The
  // published relation could not be confirmed from the sources available,
  // and the MF-Swift property file has no parameter for it (docs/tires.md,
  // "Tandem-cam enveloping", lists what was searched). Kept so that callers need not change when it is.
  std::vector<double> rolling_radius_variation;
};

// The effective road on the track's own grid (same n and dx). Validates p.
// Cost: n × 2 cams × (2·a_e/dx) samples, with the cam contour tabulated once.
EffectiveRoad tandem_cam_effective_road(const TrackView& track, const TandemCamParameters& p);

// Representative truck tyre (the tractor-semitrailer study, open-source rigid-ring example,
// *representative*): cam order 1.8, spacing 1.1 × the contact length
// (2 × 0.13 m), the cam the size of the unloaded tyre (a_e = b_e = 0.51 m).
TandemCamParameters tandem_cam_representative_truck();

// Representative passenger-car tyre (205/60 R15, r0 ≈ 0.313 m): order 1.8 and
// spacing 0.8 × the contact length, the MF-Swift property-file defaults
// (ELLIPS_ORDER = 1.8, ELLIPS_SHIFT = 0.8); contact length ≈ 0.14 m at its
// nominal 4 kN (representative); a_e = b_e = r0. docs/tires.md.
TandemCamParameters tandem_cam_representative_car();

// The cams of the TNO 205/60 R15 MF-Swift 6.2 sample property file
// (TNO_car205_60R15.tir, docs/tires.md, "Rigid-ring parameter sets"): ELLIPS_ORDER = 1.5257 as
// published; a_e = ELLIPS_LENGTH·r0 = 1.4634·0.3135 m, b_e = ELLIPS_HEIGHT·r0
// = 0.9551·0.3135 m and l_s = ELLIPS_SHIFT·2a = 0.8328 × the 0.1318 m contact
// length at its 4 kN (from Q_RA1, Q_RA2) are our reading of the scalings
// (unconfirmed).
TandemCamParameters tandem_cam_tno_car205();

}  // namespace roughride
