#include "roughride/road/smoothing.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <vector>

namespace roughride {

// A moving average is written here because it is three lines over prefix sums.
RoadProfile smoothed_profile(const RoadProfile& road, double window) {
  RoadProfile out = road;
  const std::size_t half = std::size_t(std::max(0.0, std::round(0.5 * window / road.dx)));
  for (auto& track : out.tracks) {
    const std::size_t n = track.size();
    std::vector<double> prefix(n + 1, 0.0);
    for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + track[i];
    for (std::size_t i = 0; i < n; ++i) {
      // Centred even near the ends (the window narrows on both sides), so
      // that a straight grade comes out unchanged.
      const std::size_t w = std::min({half, i, n - 1 - i});
      const std::size_t lo = i - w, hi = i + w + 1;
      track[i] = (prefix[hi] - prefix[lo]) / double(hi - lo);
    }
  }
  out.source = road.source + fmt::format(" (smoothed over {:g} m)", window);
  return out;
}

}  // namespace roughride
