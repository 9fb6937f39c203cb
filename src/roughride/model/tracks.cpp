#include "roughride/model/tracks.hpp"

#include <algorithm>
#include <cmath>

namespace roughride {

double model_track_width(const Model& model) {
  double yl = 0, yr = 0;
  int nl = 0, nr = 0;
  for (const Tire& t : model.tires) {
    if (t.track == TireTrack::right) yr += t.position.y(), ++nr;
    else if (t.track == TireTrack::left) yl += t.position.y(), ++nl;
  }
  if (!nl && !nr)  // surface tyres: their sides by the sign of y
    for (const Tire& t : model.tires) {
      if (t.track != TireTrack::surface) continue;
      if (t.position.y() > 0) yl += t.position.y(), ++nl;
      else if (t.position.y() < 0) yr += t.position.y(), ++nr;
    }
  if (!nl || !nr) return 0.0;
  return std::abs(yl / nl - yr / nr);
}

bool model_names_tracks(const Model& model) {
  return std::any_of(model.tires.begin(), model.tires.end(), [](const Tire& t) { return t.track != TireTrack::only; });
}

bool model_has_surface_tyres(const Model& model) {
  return std::any_of(model.tires.begin(), model.tires.end(),
                     [](const Tire& t) { return t.track == TireTrack::surface; });
}

bool model_reads_two_tracks(const Model& model) {
  bool any_left = false, any_right = false;
  for (const Tire& t : model.tires)
    (t.track == TireTrack::right || (t.track == TireTrack::surface && t.position.y() < 0) ? any_right : any_left) =
        true;
  return any_left && any_right;
}

}  // namespace roughride
