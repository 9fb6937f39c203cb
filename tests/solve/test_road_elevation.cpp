// Absolute elevations: a levelling file at any height above (or below) sea
// level gives the same response, and a long climb does not trip the
// divergence guard.
#include <gtest/gtest.h>

#include <vector>

#include "roughride/model/model.hpp"
#include "roughride/solve/simulate.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {

std::vector<std::vector<double>> run_at(const Model& m, double base, double grade) {
  const RoadProfile road = test::make_road(200, 0.05, [&](double s) {
    return base + grade * s + 0.01 * std::sin(2 * M_PI * s / 7.0) + 0.004 * std::sin(2 * M_PI * s / 1.3);
  });
  SimulationOptions opt;
  // 5π m/s: no output instant falls on a road knot, where the road rate (and
  // with tyre damping the tyre force) jumps and the side taken depends on the
  // last bit of the travelled distance.
  opt.speed = 5 * M_PI;
  opt.rate = 200;
  // Tight tolerances: base + bump − base differs from bump in the last bits,
  // which moves an adaptive step sequence by up to the tolerance.
  opt.rtol = 1e-9;
  opt.atol = 1e-12;
  std::vector<std::vector<double>> out;
  simulate(m, &road, opt, [&](double, double, std::span<const double> v) { out.emplace_back(v.begin(), v.end()); });
  return out;
}

}  // namespace

TEST(RoadElevation, ResponseIsTheSameAtAnyAbsoluteElevation) {
  const Model m = load_model("truck-trailer-9dof");
  const auto reference = run_at(m, 0.0, 0.0);
  for (double base : {-400.0, 1200.0, 5000.0}) {
    const auto other = run_at(m, base, 0.0);
    ASSERT_EQ(other.size(), reference.size()) << base;
    double worst = 0, scale = 0;
    for (std::size_t i = 0; i < other.size(); ++i)
      for (std::size_t k = 0; k < other[i].size(); ++k) {
        worst = std::max(worst, std::abs(other[i][k] - reference[i][k]));
        scale = std::max(scale, std::abs(reference[i][k]));
      }
    // The same up to the integration tolerance (the old absolute guard
    // stopped every run above 1 km: "integration diverged at t = 1.4e-05 s").
    EXPECT_LT(worst, 1e-6 * scale) << "base elevation " << base << " m";
  }
}

TEST(RoadElevation, ALongClimbDoesNotLookLikeDivergence) {
  // 8 % over 200 m plus the bumps: the vehicle climbs 16 m; from 3 000 m the
  // absolute coordinates would be beyond any fixed guard.
  const Model m = load_model("quarter-car");
  const auto climb = run_at(m, 3000.0, 0.08);
  ASSERT_FALSE(climb.empty());
  const int acc = m.find_channel("body.az");
  for (const auto& v : climb) EXPECT_LT(std::abs(v[std::size_t(acc)]), 50.0);
}
