// The IRI from a time-domain run of the golden-car model file equals the
// road module's ASTM E1926 calculation (two independent implementations:
// DOPRI5 over the model file's equations vs the exact discrete transition).
#include <gtest/gtest.h>

#include <cmath>

#include "roughride/road/generate.hpp"
#include "roughride/road/iri.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/signal/filter.hpp"
#include "roughride/solve/simulate.hpp"

using namespace roughride;

TEST(IriBySimulation, GoldenCarRunMatchesRoadAnalysisWithinOnePercent) {
  GenerateOptions g;
  g.length = 2000;
  g.dx = 0.05;
  g.seed = 7;
  RoadProfile road = generate_profile(parse_psd_spec("iso8608:C"), g);
  const double expected = iri(road, 0);  // m/km, applies the 250 mm moving average itself

  // The IRI drives the golden car over the profile smoothed by the 250 mm
  // moving average (5 samples at 5 cm).
  road.tracks[0] = moving_average(road.tracks[0], 5);
  const Model car = load_model("golden-car");
  SimulationOptions opt;
  opt.speed = 80 / 3.6;
  opt.rate = 2000;
  opt.rtol = 1e-6;
  opt.atol = 1e-9;
  const int velocity = car.find_channel("susp.velocity");
  ASSERT_GE(velocity, 0);
  opt.channels = {velocity};
  double sum = 0;
  std::size_t n = 0;
  simulate(car, &road, opt, [&](double, double, std::span<const double> v) {
    sum += std::abs(v[0]);
    ++n;
  });
  // IRI = (1/L)·∫|zs' − zu'| dt = mean|zs' − zu'| / v, in m/km.
  const double simulated = 1000.0 * (sum / double(n)) / opt.speed;
  EXPECT_GT(expected, 1.0);
  EXPECT_NEAR(simulated, expected, 0.01 * expected) << "simulated " << simulated << " vs analysed " << expected;
}
