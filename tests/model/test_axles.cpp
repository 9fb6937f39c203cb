// Axle groups of compiled models: the tractor-semitrailer's 22 tyres fall
// into its six axles (2 + 5 × 4 tyres) named after the tyres, whose loads
// carry the weight; a point tyre's static compression is its load over its
// stiffness (Hooke, computed apart).
#include <gtest/gtest.h>

#include "roughride/model/axles.hpp"
#include "test_util.hpp"

using namespace roughride;

TEST(Axles, TheSemitrailersSixAxles) {
  const Model m = load_model("tractor-semitrailer");
  const std::vector<AxleGroup> g = axle_groups(m);
  ASSERT_EQ(g.size(), 6u);
  const std::vector<std::size_t> tyres = {2, 4, 4, 4, 4, 4};
  double load = 0, share = 0;
  for (std::size_t k = 0; k < g.size(); ++k) {
    EXPECT_EQ(g[k].tires.size(), tyres[k]) << k;
    EXPECT_EQ(g[k].name, "a" + std::to_string(k + 1));
    if (k > 0) EXPECT_GT(g[k].offset_m, g[k - 1].offset_m);
    EXPECT_NEAR(g[k].load_kg, g[k].load_N / m.gravity, 1e-9);
    load += g[k].load_N;
    share += g[k].load_share;
  }
  EXPECT_NEAR(load, m.total_mass * m.gravity, 1e-6 * load);
  EXPECT_NEAR(share, 1.0, 1e-12);
  EXPECT_EQ(g.front().offset_m, 0.0);
}

TEST(Axles, APointTyreCompressesByItsLoadOverItsStiffness) {
  const Model m = load_model("quarter-car");
  const std::vector<AxleGroup> g = axle_groups(m);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0].name, "tire");
  EXPECT_NEAR(g[0].deflection_m, (250.0 + 35.0) * m.gravity / 160000.0, 1e-9);
  const std::vector<AxleGroup> two = axle_groups(load_model("mini-baja"));
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].tires.size(), 2u);
  EXPECT_EQ(two[0].name, "tire_f");
}
