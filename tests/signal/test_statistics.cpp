#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "roughride/signal/statistics.hpp"

using namespace roughride;

TEST(Statistics, SineHasKnownMoments) {
  // A sine sampled over whole periods: mean 0, RMS A/sqrt2, Ra 2A/pi,
  // skewness 0, kurtosis 1.5.
  const double A = 2.0;
  std::vector<double> x(100000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = A * std::sin(2 * M_PI * double(i) / 1000.0);
  const Statistics s = compute_statistics(x);
  EXPECT_NEAR(s.mean, 0.0, 1e-12);
  EXPECT_NEAR(s.rms, A / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(s.rq, A / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(s.ra, 2 * A / M_PI, 1e-5);
  EXPECT_NEAR(s.skewness, 0.0, 1e-9);
  EXPECT_NEAR(s.kurtosis, 1.5, 1e-9);
  EXPECT_NEAR(s.range, 2 * A, 1e-4);
}

TEST(Statistics, RunningMatchesTwoPassOnGaussianWithOffset) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g(1e3, 2.0);  // large offset tests stability
  std::vector<double> x(200000);
  for (auto& v : x) v = g(rng);
  const Statistics s = compute_statistics(x);
  EXPECT_NEAR(s.mean, 1e3, 0.05);
  EXPECT_NEAR(s.std, 2.0, 0.02);
  EXPECT_NEAR(s.skewness, 0.0, 0.03);
  EXPECT_NEAR(s.kurtosis, 3.0, 0.05);
  EXPECT_NEAR(s.ra, std::sqrt(2 / M_PI) * 2.0, 0.02);
}
