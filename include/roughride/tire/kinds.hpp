// What each tyre kind is and what the engine may do with it: the one table
// the engine asks instead of naming kinds. A new kind adds a row here, its
// law in tire_response (response.hpp) and its keys in the parser.
#pragma once

#include <array>
#include <cstddef>

#include "roughride/tire/tire.hpp"

namespace roughride {

struct TireKindTraits {
  TireKind kind;
  const char* name;           // as the model file writes it
  // The law reads the terrain around the wheel (the track itself, at the
  // wheel's distance), not the road height under a point.
  bool reads_terrain = false;
  // The law reads a tandem-cam effective road made from the track once per
  // run (RoadContact::effective_roads).
  bool effective_road = false;
  // The contact force has a horizontal part (its normal tilts with the
  // contact plane); a kind without one leaves the road slope's push on the
  // forward motion to the engine (−N·slope).
  bool horizontal_contact = false;
  // Linear while in contact: exact stepping between road knots applies.
  bool exact_stepping = false;
  // A rig's actuator can drive it (a plate under a point).
  bool rig = false;
  // What the linearisation leaves out for this kind (nullptr: nothing
  // beyond lift-off), completed by the tyre's name.
  const char* linearisation_ignores = nullptr;
};

inline constexpr std::array<TireKindTraits, 3> kTireKinds = {{
    {TireKind::point, "point", false, false, false, true, true, nullptr},
    {TireKind::footprint, "footprint", true, false, true, false, false,
     "the footprint of tyre '{}' beyond small motions (its patch filters the road input linearly)"},
    {TireKind::enveloping, "enveloping", false, true, true, false, false,
     "the enveloping of tyre '{}' (the road taken as the tyre's input)"},
}};

// A row by its kind's value: asked per tyre in every force evaluation, so
// an index, not a search (the rows stand in the enum's order).
constexpr const TireKindTraits& tire_kind_traits(TireKind kind) { return kTireKinds[std::size_t(kind)]; }
static_assert(kTireKinds[std::size_t(TireKind::point)].kind == TireKind::point &&
                  kTireKinds[std::size_t(TireKind::footprint)].kind == TireKind::footprint &&
                  kTireKinds[std::size_t(TireKind::enveloping)].kind == TireKind::enveloping,
              "kTireKinds stands in TireKind's order");

}  // namespace roughride
