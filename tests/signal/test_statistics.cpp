#include <gtest/gtest.h>

#include <algorithm>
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

// The single-pass RunningStatistics and compute_statistics against a
// two-pass computation written here: the mean first, then the central
// moments Σ(x − mean)^k/n in long double. A 1000 offset on σ = 2 makes the
// naive one-pass Σx² − n·mean² lose ~12 of 16 digits, so agreement to 1e-9
// shows the running update is the stable kind.
TEST(Statistics, RunningMatchesTwoPassOnGaussianWithOffset) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g(1e3, 2.0);  // large offset tests stability
  std::vector<double> x(200000);
  for (auto& v : x) v = g(rng);
  long double sum = 0;
  for (double v : x) sum += v;
  const long double n = (long double)x.size(), mean = sum / n;
  long double m1 = 0, m2 = 0, m3 = 0, m4 = 0, raw2 = 0;
  double lo = x[0], hi = x[0];
  for (double v : x) {
    const long double d = v - mean;
    m1 += std::fabs(d);
    m2 += d * d;
    m3 += d * d * d;
    m4 += d * d * d * d;
    raw2 += (long double)v * v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  m1 /= n, m2 /= n, m3 /= n, m4 /= n;
  const double var = double(m2), skew = double(m3 / std::pow(m2, 1.5L)), kurt = double(m4 / (m2 * m2));
  const double ra = double(m1), rms = double(std::sqrt(raw2 / n));

  RunningStatistics running;
  for (double v : x) running.add(v);
  for (const Statistics& s : {running.result(), compute_statistics(x)}) {
    EXPECT_EQ(s.count, x.size());
    EXPECT_NEAR(s.mean, double(mean), 1e-12 * double(mean));
    EXPECT_NEAR(s.variance, var, 1e-9 * var);
    EXPECT_NEAR(s.std, std::sqrt(var), 1e-9 * std::sqrt(var));
    EXPECT_NEAR(s.rq, std::sqrt(var), 1e-9 * std::sqrt(var));
    EXPECT_NEAR(s.rms, rms, 1e-12 * rms);
    EXPECT_NEAR(s.skewness, skew, 1e-7);
    EXPECT_NEAR(s.kurtosis, kurt, 1e-7);
    EXPECT_EQ(s.min, lo);
    EXPECT_EQ(s.max, hi);
    EXPECT_EQ(s.range, hi - lo);
  }
  // Ra: exact in the two-pass form; the running one reports √(2/π)·Rq.
  EXPECT_NEAR(compute_statistics(x).ra, ra, 1e-9 * ra);
  EXPECT_NEAR(running.result().ra, std::sqrt(2 / M_PI) * std::sqrt(var), 1e-9 * ra);
  // And the population values of the Gaussian drawn from.
  EXPECT_NEAR(double(mean), 1e3, 0.05);
  EXPECT_NEAR(std::sqrt(var), 2.0, 0.02);
  EXPECT_NEAR(skew, 0.0, 0.03);
  EXPECT_NEAR(kurt, 3.0, 0.05);
  EXPECT_NEAR(ra, std::sqrt(2 / M_PI) * 2.0, 0.02);
}

// Blocks whose means differ widely (a step of 100 σ half way, at a count
// that is no multiple of the accumulator's block) exercise the merge's δ
// terms; against the long-double two-pass moments.
TEST(Statistics, RunningMergesBlocksOfDifferentMeans) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(1001);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = g(rng) + (i < 437 ? -50.0 : 50.0);
  long double sum = 0;
  for (double v : x) sum += v;
  const long double n = (long double)x.size(), mean = sum / n;
  long double m2 = 0, m3 = 0, m4 = 0;
  for (double v : x) {
    const long double d = v - mean;
    m2 += d * d, m3 += d * d * d, m4 += d * d * d * d;
  }
  m2 /= n, m3 /= n, m4 /= n;
  for (const std::size_t count : {std::size_t(1), std::size_t(5), x.size()}) {
    RunningStatistics running;
    for (std::size_t i = 0; i < count; ++i) running.add(x[i]);
    const Statistics s = running.result();
    EXPECT_EQ(s.count, count);
    if (count < x.size()) {  // a partial block alone
      double first = 0;
      for (std::size_t i = 0; i < count; ++i) first += x[i];
      EXPECT_NEAR(s.mean, first / double(count), 1e-12);
      EXPECT_EQ(s.min, *std::min_element(x.begin(), x.begin() + long(count)));
      continue;
    }
    EXPECT_NEAR(s.mean, double(mean), 1e-12 * 50);
    EXPECT_NEAR(s.variance, double(m2), 1e-12 * double(m2));
    EXPECT_NEAR(s.skewness, double(m3 / std::pow(m2, 1.5L)), 1e-10);
    EXPECT_NEAR(s.kurtosis, double(m4 / (m2 * m2)), 1e-10);
  }
}
