// A tyre's parameters, as the compiled model holds them: its kind, its
// vertical law's constants, its slip forces, its cams or contact variant.
// The laws that read them are this room's (point.hpp, footprint.hpp,
// enveloping.hpp, slip.hpp, contact.hpp); the model room places tyres on
// bodies and stacks their rows.
#pragma once

#include <Eigen/Core>
#include <string>

namespace roughride {

// Tyre kinds (include/roughride/tire/, docs/model-files.md "tires"):
//   point       a radial spring and damper at a point under the wheel;
//   footprint   the adaptive-footprint radial-spring tyre (the forestry-skidder study):
//               radial springs over the arc cut off by the terrain;
//   enveloping  a point tyre on the tandem-cam effective road (two
//               elliptical cams), which filters short obstacles.
enum class TireKind { point, footprint, enveloping };
const char* tire_kind_name(TireKind kind);

// The road track a tyre reads: the only (or first) track of the road, its
// left or right track, or the surface at the tyre's own lateral position
// (between the tracks, or across an OpenCRG grid).
enum class TireTrack { only, left, right, surface };
// "", "left", "right", "surface": as the model file and the road's track names write it.
inline const char* tire_track_name(TireTrack track) {
  switch (track) {
    case TireTrack::left: return "left";
    case TireTrack::right: return "right";
    case TireTrack::surface: return "surface";
    case TireTrack::only: break;
  }
  return "";
}

// A force in the road plane with first-order relaxation (the forestry-skidder study):
// τ·F' + F = C·slip, τ = σ/U, slip = −(contact velocity)/U. Written as a
// spring C/σ in series with a damper C/U, so it stays defined at U = 0.
struct SlipForceDesc {
  double stiffness = 0;           // C: N/rad (lateral, cornering) or N per unit slip (longitudinal); 0 = none
  double relaxation_length = 0;   // σ, m (> 0 when stiffness > 0)
};

// The tandem-cam enveloping model's cams (enveloping kind).
struct CamDesc {
  double half_length = 0;  // a_e, m
  double height = 0;       // b_e, m
  double exponent = 2;     // c_e
  double spacing = 0;      // l_s, m
};

// How a footprint tyre's radial springs meet the terrain: each along its own
// ray (the patch integral, default), or the chord idealisation of the
// forestry-skidder study (the arc cut off by the chord between the circle's
// two crossings).
enum class FootprintContact { radial_springs, chord };

// A slip force of a tyre (lateral or longitudinal), first-order relaxation:
// F' = −(C/σ)·v − (U/σ)·F with v the contact point's velocity (include/roughride/tire/slip.hpp).
struct SlipForce {
  double stiffness = 0;          // C: N/rad or N per unit slip; 0 = none
  double relaxation_length = 0;  // σ, m
  int internal_state = -1;       // its state F (N) among the internal states, −1 when none
  bool active() const { return internal_state >= 0; }
};

struct Tire {
  TireKind kind = TireKind::point;
  double stiffness = 0;  // point/enveloping: N/m; footprint: K, N/m per radian of arc
  double damping = 0;    // N·s/m
  double radius = 0;     // m, undeformed (footprint: the wheel circle; all: depth of the contact point)
  double offset = 0;     // m behind the front-most tyre (sets its input delay)
  TireTrack track = TireTrack::only;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, the wheel point in the vehicle frame (y: lateral)
  SlipForce lateral, longitudinal;
  CamDesc cams;          // enveloping
  FootprintContact contact = FootprintContact::radial_springs;  // footprint
  double rolling_resistance = 0;  // c_rr (resolved: the tyre's own or the model's road_load value)
};

}  // namespace roughride
