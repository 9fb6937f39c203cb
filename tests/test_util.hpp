// Helpers shared by the tests.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "roughride/model/model.hpp"
#include "roughride/road/profile.hpp"

namespace roughride::test {

inline Model model_from_yaml(const std::string& yaml, const ParameterOverrides& sets = {}) {
  return compile_model(parse_model(yaml, "test.yaml", sets));
}

// One-track profile from a function of distance (m), sampled every dx.
template <class F>
RoadProfile make_road(double length, double dx, F elevation) {
  RoadProfile r;
  r.source = "test road";
  r.dx = dx;
  r.track_names = {"z"};
  const std::size_t n = std::size_t(std::llround(length / dx)) + 1;
  r.tracks.assign(1, std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i) r.tracks[0][i] = elevation(double(i) * dx);
  return r;
}

}  // namespace roughride::test
