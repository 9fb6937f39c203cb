#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "roughride/assess/road_damage.hpp"
#include "roughride/error.hpp"

using namespace roughride;

namespace {
std::vector<double> sine_load(double fs, double a, int per, int periods) {
  std::vector<double> f(std::size_t(per) * periods);
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = fs * (1 + a * std::sin(2 * M_PI * double(i) / per));
  return f;
}
}  // namespace

TEST(RoadDamage, ConstantLoadHasFactorOne) {
  const std::vector<double> f(1000, 100e3);
  const auto r = road_damage(f, 100e3);
  EXPECT_DOUBLE_EQ(r.damage_factor, 1.0);
  EXPECT_DOUBLE_EQ(r.peak_factor, 1.0);
  EXPECT_NEAR(r.equivalent_load_N, 100e3, 1e-9);
  // AASHO fourth-power law: a 100 kN axle is (100/80)^4 = 2.4414 standard axles.
  EXPECT_NEAR(r.esal_static, 2.44140625, 1e-12);
  EXPECT_NEAR(r.esal_dynamic, 2.44140625, 1e-12);
}

TEST(RoadDamage, SineLoadMatchesClosedFormFourthMoment) {
  // E[(1 + a sinθ)^4] = 1 + 3a² + 3a⁴/8; evenly spaced samples over whole
  // periods average sin^k exactly for k < samples per period.
  for (double a : {0.1, 0.35, 0.8, 1.0}) {
    const auto f = sine_load(50e3, a, 64, 10);
    const auto r = road_damage(f, 50e3);
    const double expect = 1 + 3 * a * a + 3 * std::pow(a, 4) / 8;
    EXPECT_NEAR(r.damage_factor, expect, 1e-12) << "a=" << a;
    EXPECT_NEAR(r.equivalent_load_N, 50e3 * std::pow(expect, 0.25), 1e-6);
    EXPECT_NEAR(r.peak_factor, std::pow(1 + a, 4), 1e-9);
    EXPECT_NEAR(r.esal_dynamic, std::pow(50.0 / 80.0, 4) * expect, 1e-12);
  }
}

TEST(RoadDamage, ExponentIsAnOption) {
  // n = 2: E[(1 + a sinθ)²] = 1 + a²/2; n = 6: 1 + 15a²/2 + 45a⁴/8 + 5a⁶/16.
  const double a = 0.4;
  const auto f = sine_load(20e3, a, 64, 4);
  RoadDamageOptions o;
  o.exponent = 2;
  EXPECT_NEAR(road_damage(f, 20e3, o).damage_factor, 1 + a * a / 2, 1e-12);
  o.exponent = 6;
  EXPECT_NEAR(road_damage(f, 20e3, o).damage_factor,
              1 + 7.5 * a * a + 45 * std::pow(a, 4) / 8 + 5 * std::pow(a, 6) / 16, 1e-12);
  o.reference_axle_load_N = 100e3;
  EXPECT_NEAR(road_damage(f, 20e3, o).esal_static, std::pow(0.2, 6), 1e-15);
}

TEST(RoadDamage, GaussianLoadMatchesEisenmannFormula) {
  // Gaussian dynamic load with DLC s: E[(P/Ps)^4] = 1 + 6s² + 3s⁴.
  const double fs = 40e3, s = 0.15;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(fs, s * fs);
  std::vector<double> f(400000);
  for (auto& v : f) v = g(rng);
  const auto r = road_damage(f, fs);
  EXPECT_NEAR(r.damage_factor, 1 + 6 * s * s + 3 * std::pow(s, 4), 0.005);
}

TEST(RoadDamage, NegativeLoadCountsAsNoContact) {
  auto f = sine_load(10e3, 1.6, 100, 3);
  auto clipped = f;
  for (auto& v : clipped) v = std::max(v, 0.0);
  RoadDamageOptions o;
  o.exponent = 3.5;  // a non-integer power of a negative load would be NaN
  const auto a = road_damage(f, 10e3, o), b = road_damage(clipped, 10e3, o);
  EXPECT_TRUE(std::isfinite(a.damage_factor));
  EXPECT_DOUBLE_EQ(a.damage_factor, b.damage_factor);
}

TEST(RoadDamage, AxleSumAndDynamicChannels) {
  // Two tyres each carrying half the axle with the same fluctuation give the
  // factor of the axle signal; dynamic-only channels give the same again.
  const double fs = 60e3, a = 0.25;
  const auto axle = sine_load(fs, a, 64, 5);
  std::vector<double> half(axle.size()), dyn(axle.size());
  for (std::size_t i = 0; i < axle.size(); ++i) {
    half[i] = axle[i] / 2;
    dyn[i] = axle[i] / 2 - fs / 2;
  }
  const std::span<const double> tyres[2] = {half, half};
  const std::span<const double> dyns[2] = {dyn, dyn};
  RoadDamageOptions od;
  od.force_is_dynamic = true;
  const double expect = 1 + 3 * a * a + 3 * std::pow(a, 4) / 8;
  EXPECT_NEAR(road_damage(axle, fs).damage_factor, expect, 1e-12);
  EXPECT_NEAR(axle_road_damage(tyres, fs).damage_factor, expect, 1e-12);
  EXPECT_NEAR(axle_road_damage(dyns, fs, od).damage_factor, expect, 1e-12);
  const std::vector<double> shorter(3, 1.0);
  const std::span<const double> bad[2] = {half, shorter};
  EXPECT_THROW(axle_road_damage(bad, fs), InputError);
}

TEST(RoadDamage, BadInputThrows) {
  const std::vector<double> f = {1, 2};
  EXPECT_THROW(road_damage(f, -1), InputError);
  RoadDamageOptions o;
  o.exponent = 0;
  EXPECT_THROW(road_damage(f, 1, o), InputError);
  EXPECT_THROW(road_damage(std::span<const double>{}, 1), InputError);
}

TEST(RoadDamage, MergedPiecesEqualTheWholeRecord) {
  std::mt19937_64 rng(23);
  std::normal_distribution<double> g(30000, 6000);
  std::vector<double> p(9001);
  for (auto& v : p) v = g(rng);
  RoadDamageAccumulator whole(30000), merged(30000);
  for (double v : p) whole.add(v);
  for (std::size_t a = 0; a < p.size(); a += 1000) {
    RoadDamageAccumulator piece(30000);
    for (std::size_t i = a; i < std::min(p.size(), a + 1000); ++i) piece.add(p[i]);
    merged.merge(piece);
  }
  const RoadDamageResult a = whole.result(), b = merged.result();
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_NEAR(a.damage_factor, b.damage_factor, 1e-13 * a.damage_factor);
  EXPECT_DOUBLE_EQ(a.peak_factor, b.peak_factor);
  EXPECT_THROW(merged.merge(RoadDamageAccumulator(20000)), std::invalid_argument);
}
