#include "roughride/road/two_track.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "roughride/error.hpp"

namespace roughride {

std::pair<int, int> left_right_tracks(const RoadProfile& road, const char* what) {
  const int l = road.track_index("left"), r = road.track_index("right");
  if (l < 0 || r < 0)
    throw InputError(road.source, 0, "tracks",
                     fmt::format("{} needs a two-track profile (left, right); this one has {} ({})", what,
                                 road.tracks.size() == 1 ? "one track" : fmt::format("{} tracks", road.tracks.size()),
                                 fmt::join(road.track_names, ", ")));
  return {l, r};
}

std::size_t default_coherence_segment(std::size_t samples, double dx) {
  const double target = std::exp2(std::round(std::log2(256.0 / dx)));
  // 15 segments at 50 % overlap span 8 segment lengths.
  double cap = std::exp2(std::floor(std::log2(std::max(1.0, double(samples) / 8.0))));
  return std::size_t(std::max(16.0, std::min(target, cap)));
}

Spectrum track_coherence(const RoadProfile& road, std::size_t segment_samples) {
  const auto [l, r] = left_right_tracks(road, "a coherence estimate");
  const std::size_t n = road.samples();
  if (segment_samples == 0) segment_samples = default_coherence_segment(n, road.dx);
  if (segment_samples < 4 || segment_samples > n)
    throw InputError(road.source, 0, "nperseg",
                     fmt::format("segment of {} samples: use 4 to the record's {} samples", segment_samples, n));
  return welch_coherence(road.tracks[std::size_t(l)], road.tracks[std::size_t(r)], 1.0 / road.dx, segment_samples);
}

RollExcitation roll_excitation(const RoadProfile& road, double track_width) {
  if (!(track_width > 0) || !std::isfinite(track_width))
    throw InputError("", 0, "track-width", "track width must be a positive number of metres");
  const auto [l, r] = left_right_tracks(road, "the roll excitation");
  const std::vector<double>& zl = road.tracks[std::size_t(l)];
  const std::vector<double>& zr = road.tracks[std::size_t(r)];
  RollExcitation out;
  const std::size_t n = zl.size();
  out.angle.resize(n);
  if (n == 0) return out;
  double sum = 0, sum2 = 0;
  std::size_t at = 0;
  out.min = HUGE_VAL;
  out.max = -HUGE_VAL;
  for (std::size_t i = 0; i < n; ++i) {
    // atan, not the small-angle ratio: exact for the line joining the two contact points.
    const double a = std::atan((zl[i] - zr[i]) / track_width);
    out.angle[i] = a;
    sum += a;
    sum2 += a * a;
    out.min = std::min(out.min, a);
    out.max = std::max(out.max, a);
    if (std::abs(a) > std::abs(out.angle[at])) at = i;
  }
  out.mean = sum / double(n);
  out.rms = std::sqrt(sum2 / double(n));
  double dev = 0;  // second pass: no cancellation when the mean is large
  for (double a : out.angle) dev += (a - out.mean) * (a - out.mean);
  out.std = std::sqrt(dev / double(n));
  out.peak = std::abs(out.angle[at]);
  out.peak_at_m = road.x0 + double(at) * road.dx;
  return out;
}

namespace {
// (1 − t)·a + t·b sample by sample: exact at both ends (rather than a + t·(b − a)).
std::vector<double> blend(const std::vector<double>& a, const std::vector<double>& b, double t) {
  std::vector<double> z(a.size());
  for (std::size_t i = 0; i < z.size(); ++i) z[i] = (1.0 - t) * a[i] + t * b[i];
  return z;
}
}  // namespace

std::vector<double> lateral_track(const RoadProfile& road, double offset, double track_width) {
  if (!(track_width > 0) || !std::isfinite(track_width))
    throw InputError("", 0, "track-width", "track width must be a positive number of metres");
  if (!std::isfinite(offset) || std::abs(offset) > 0.5 * track_width * (1 + 1e-12))
    throw InputError("", 0, "offset",
                     fmt::format("offset {:.6g} m lies outside the tracks at ±{:.6g} m (no extrapolation)", offset,
                                 0.5 * track_width));
  const auto [l, r] = left_right_tracks(road, "a lateral interpolation");
  const double t = std::clamp(offset / track_width + 0.5, 0.0, 1.0);  // 0 right, 1 left
  return blend(road.tracks[std::size_t(r)], road.tracks[std::size_t(l)], t);
}

std::vector<double> surface_line(const RoadProfile& road, double v) {
  if (road.tracks.size() == 1) return road.tracks.front();
  if (road.tracks.empty()) return {};
  if (road.track_offsets.size() != road.tracks.size())
    throw InputError(road.source, 0, "tracks",
                     fmt::format("the road's {} tracks have no recorded lateral positions: a tyre reading the "
                                 "surface at y = {:.6g} m cannot be placed between them",
                                 road.tracks.size(), v));
  // Tracks in order of position, right (most negative v) first.
  std::vector<std::size_t> order(road.tracks.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return road.track_offsets[a] < road.track_offsets[b]; });
  const auto at = [&](std::size_t k) { return road.track_offsets[order[k]]; };
  if (v <= at(0)) return road.tracks[order.front()];
  if (v >= at(order.size() - 1)) return road.tracks[order.back()];
  std::size_t k = 0;
  while (k + 2 < order.size() && v > at(k + 1)) ++k;
  const double width = at(k + 1) - at(k);
  const double t = width > 0 ? std::clamp((v - at(k)) / width, 0.0, 1.0) : 0.0;
  return blend(road.tracks[order[k]], road.tracks[order[k + 1]], t);
}

void assume_track_offsets(RoadProfile& road, double track_width) {
  if (road.tracks.size() < 2 || road.track_offsets.size() == road.tracks.size()) return;
  const int l = road.track_index("left"), r = road.track_index("right");
  if (road.tracks.size() != 2 || l < 0 || r < 0 || !(track_width > 0)) return;
  road.track_offsets.assign(2, 0.0);
  road.track_offsets[std::size_t(l)] = 0.5 * track_width;
  road.track_offsets[std::size_t(r)] = -0.5 * track_width;
}

}  // namespace roughride
