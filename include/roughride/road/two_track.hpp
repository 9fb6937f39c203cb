// Two-track profiles: the Welch coherence estimate between
// the left and right tracks, the roll excitation (the angle of the line
// joining the two wheel paths), and a track at any lateral offset between
// them. Implementation: src/roughride/road/two_track.cpp.
#pragma once

#include <cstddef>
#include <vector>

#include "roughride/road/profile.hpp"
#include "roughride/signal/spectrum.hpp"

namespace roughride {

// Indices of the `left` and `right` tracks; throws InputError(field
// "tracks", naming road.source) when the profile does not have both.
std::pair<int, int> left_right_tracks(const RoadProfile& road, const char* what);

// Welch segment for a coherence estimate when none is given: the power of
// two nearest 256 m of profile (as the PSD uses), but short enough for at
// least 15 half-overlapping segments (a coherence from few segments is biased
// upwards by about 1/segments) and at least 16 samples.
std::size_t default_coherence_segment(std::size_t samples, double dx);

// Magnitude-squared coherence of left and right against spatial frequency
// (cycles/m): Welch, Hann, 50 % overlap, mean removed per segment.
// segment_samples = 0 picks default_coherence_segment.
Spectrum track_coherence(const RoadProfile& road, std::size_t segment_samples = 0);

// Roll excitation: angle = atan((left − right)/track_width) per sample, rad,
// positive with the left track higher. Statistics in rad, peak_at_m the
// distance (x0 + i·dx) of the largest |angle|.
struct RollExcitation {
  std::vector<double> angle;
  double mean = 0, std = 0, rms = 0, min = 0, max = 0, peak = 0, peak_at_m = 0;
};
RollExcitation roll_excitation(const RoadProfile& road, double track_width);

// Elevations along the line at lateral offset v (m, positive left, 0 the
// centre line) of a two-track profile whose tracks lie at ±track_width/2:
// linear interpolation across, the one assumption a profile of two lines
// allows. |v| > track_width/2 would be extrapolation and is refused.
std::vector<double> lateral_track(const RoadProfile& road, double offset, double track_width);

// The road surface along the line at lateral position v (m, positive left)
// from a profile whose tracks' positions are known (road.track_offsets):
// linear interpolation between the two tracks either side of v; beyond the
// outermost track, that track (a surface flat across outside the measured
// lines: extrapolating a slope across would amplify their difference). A
// one-track profile is the same at every v. Throws InputError (field
// "tracks") when a multi-track profile has no positions.
std::vector<double> surface_line(const RoadProfile& road, double v);

// Records left/right tracks at ±track_width/2 when the profile does not say
// where its tracks lie (a two-track CSV measured in the wheel paths). Does
// nothing when the positions are known or the profile has one track.
void assume_track_offsets(RoadProfile& road, double track_width);

}  // namespace roughride
