// Densities on shared bins, tables of differences in %, cropping: against
// the Gaussian's closed-form bin probabilities and hand-counted cases.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "roughride/error.hpp"
#include "roughride/signal/density.hpp"
#include "roughride/signal/resample.hpp"
#include "roughride/signal/statistics.hpp"

using namespace roughride;

namespace {

std::vector<double> gaussian(std::size_t n, double mean, double sigma, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> d(mean, sigma);
  std::vector<double> x(n);
  for (double& v : x) v = d(rng);
  return x;
}

double phi(double u) { return 0.5 * std::erfc(-u / std::sqrt(2.0)); }

}  // namespace

TEST(DensityShared, TwoSignalsShareTheBinsAndMatchTheGaussianBinProbabilities) {
  const auto a = gaussian(200000, 0.0, 1.0, 1), b = gaussian(200000, 0.5, 2.0, 2);
  const std::span<const double> both[] = {a, b};
  const DensityBins bins = shared_bins(both, 40, std::pair{-4.0, 4.0});
  const DensityEstimate da = probability_density(a, bins), db = probability_density(b, bins);
  ASSERT_EQ(da.x, db.x);
  EXPECT_DOUBLE_EQ(da.bin_width, 0.2);
  // Outside ±4: 2·Φ(−4) for a; Φ(−2.25) + 1 − Φ(1.75) for b.
  EXPECT_NEAR(da.outside, 2 * phi(-4.0), 2e-4);
  EXPECT_NEAR(db.outside, phi(-2.25) + 1 - phi(1.75), 3e-3);
  for (std::size_t k = 0; k < da.x.size(); ++k) {
    const double lo = da.x[k] - 0.1, hi = da.x[k] + 0.1;
    const double pa = (phi(hi) - phi(lo)) / 0.2, pb = (phi((hi - 0.5) / 2) - phi((lo - 0.5) / 2)) / 0.2;
    EXPECT_NEAR(da.density[k], pa, 4 * std::sqrt(pa / (200000 * 0.2)) + 1e-4) << da.x[k];
    EXPECT_NEAR(db.density[k], pb, 4 * std::sqrt(pb / (200000 * 0.2)) + 1e-4) << db.x[k];
  }
  // The density integrates to the fraction inside.
  double sum = 0;
  for (double v : db.density) sum += v * db.bin_width;
  EXPECT_NEAR(sum, 1 - db.outside, 1e-12);
  // Gaussian CDF at the bin centre; empirical CDF counts the whole sample.
  EXPECT_NEAR(db.cdf[20], phi((db.x[20] - 0.5) / 2), 5e-3);
}

TEST(DensityShared, DefaultBinsSpanThePooledExtremes) {
  const std::vector<double> a = {0, 1, 2, 3}, b = {-2, 5, 1, 1};
  const std::span<const double> both[] = {a, b};
  const DensityBins bins = shared_bins(both, 7);
  EXPECT_EQ(bins.lo, -2);
  EXPECT_EQ(bins.hi, 5);
  const DensityEstimate d = probability_density(a, bins);
  // Bins of width 1 from −2: 0 → bin 2, 1 → 3, 2 → 4, 3 → 5.
  const std::vector<double> expect = {0, 0, 0.25, 0.25, 0.25, 0.25, 0};
  EXPECT_EQ(d.density, expect);
  EXPECT_EQ(d.outside, 0);
  // One signal alone keeps the old behaviour (its own extremes).
  EXPECT_EQ(probability_density(a, 3).x, (std::vector<double>{0.5, 1.5, 2.5}));
  EXPECT_THROW(shared_bins(both, 4, std::pair{1.0, 1.0}), InputError);
}

TEST(StatisticsTable, PercentDifferenceFromTheReference) {
  Statistics ref, sim;
  ref.rms = 2.0;
  sim.rms = 2.5;
  ref.mean = -1.0;
  sim.mean = -0.5;
  ref.skewness = 0.0;
  sim.skewness = 0.1;
  const Statistics d = percent_difference(ref, sim);
  EXPECT_DOUBLE_EQ(d.rms, 25.0);
  EXPECT_DOUBLE_EQ(d.mean, 50.0);  // relative to |reference|
  EXPECT_TRUE(std::isnan(d.skewness));
  // A mean near zero beside the signal's r.m.s. has no percentage: −0.0009
  // against an r.m.s. of 1.2 would read "−839 %".
  ref.rms = 1.2;
  ref.mean = -0.0009;
  sim.mean = 0.0066;
  ref.max = 3.5;
  sim.max = 3.7;
  const Statistics near = percent_difference(ref, sim);
  EXPECT_TRUE(std::isnan(near.mean));
  EXPECT_NEAR(near.max, 100 * 0.2 / 3.5, 1e-12);
  EXPECT_EQ(statistics_fields().size(), 10u);
  EXPECT_EQ(statistics_fields()[1].key, "ra");
}

TEST(Crop, RowsInsideTheClosedRange) {
  std::vector<double> x;
  for (int i = 0; i <= 100; ++i) x.push_back(0.5 * i);  // 0 .. 50 m
  const RowRange r = crop_rows(x, 10.0, 20.25);
  EXPECT_EQ(r.first, 20u);
  EXPECT_EQ(r.last, 41u);  // 20.0 is the last inside
  EXPECT_EQ(crop_rows(x, 60, 70).size(), 0u);
  EXPECT_EQ(crop_rows(x, -INFINITY, INFINITY).size(), x.size());
  x[50] = x[49];
  EXPECT_THROW(crop_rows(x, 0, 1), InputError);
  EXPECT_THROW(crop_rows(x, 2, 1), InputError);
}
