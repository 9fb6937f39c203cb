// Which road tracks a model's tyres read, and how far apart: what road
// loading, the frequency domain and road inference ask of a model.
#pragma once

#include "roughride/model/model.hpp"

namespace roughride {

// The model's own track width (m): the distance between the mean lateral
// positions of its left and right tyres (surface tyres by the sign of y);
// 0 when it has no tyres on one side.
double model_track_width(const Model& model);
// Whether any tyre names its track (left, right or surface).
bool model_names_tracks(const Model& model);
// Whether any tyre reads the surface at its own lateral position.
bool model_has_surface_tyres(const Model& model);
// Whether the tyres read two tracks: some on the left (or the only track,
// or the surface left of centre) and some on the right (or the surface
// right of centre).
bool model_reads_two_tracks(const Model& model);

}  // namespace roughride
