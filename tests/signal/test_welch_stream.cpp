// The streaming Welch estimate (WelchAccumulator) against the whole-record
// one (welch_psd) on the same samples, and its merge against the average of
// two records' estimates weighted by their segment counts; log_averaged
// keeps the spectrum's integral over the intervals it averages.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "roughride/signal/spectrum.hpp"

using namespace roughride;

namespace {
std::vector<double> noise(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.3, 1.0);
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = g(rng) + std::sin(0.05 * double(i));
  return x;
}
}  // namespace

TEST(WelchStream, EqualsTheWholeRecordEstimate) {
  for (std::size_t len : {64u, 256u, 1000u}) {
    const std::vector<double> x = noise(10007, 3);
    WelchAccumulator acc(200.0, len);
    for (double v : x) acc.add(v);
    const Spectrum a = acc.result(), b = welch_psd(x, 200.0, len);
    ASSERT_EQ(a.value.size(), b.value.size()) << len;
    EXPECT_EQ(acc.segments(), (x.size() - len) / (len / 2) + 1) << len;
    for (std::size_t k = 0; k < a.value.size(); ++k) {
      EXPECT_DOUBLE_EQ(a.frequency[k], b.frequency[k]);
      EXPECT_NEAR(a.value[k], b.value[k], 1e-12 * b.value[k] + 1e-300) << len << " bin " << k;
    }
  }
}

TEST(WelchStream, MergeAveragesBySegments) {
  const std::vector<double> x = noise(5000, 4), y = noise(3000, 5);
  WelchAccumulator a(100.0, 256), b(100.0, 256);
  for (double v : x) a.add(v);
  for (double v : y) b.add(v);
  const std::size_t na = a.segments(), nb = b.segments();
  const Spectrum px = welch_psd(x, 100.0, 256), py = welch_psd(y, 100.0, 256);
  a.merge(b);
  EXPECT_EQ(a.segments(), na + nb);
  const Spectrum m = a.result();
  for (std::size_t k = 0; k < m.value.size(); ++k)
    EXPECT_NEAR(m.value[k], (double(na) * px.value[k] + double(nb) * py.value[k]) / double(na + nb),
                1e-12 * m.value[k]);
  EXPECT_THROW(a.merge(WelchAccumulator(100.0, 128)), std::invalid_argument);
}

TEST(WelchStream, NothingBeforeTheFirstSegment) {
  WelchAccumulator a(10.0, 100);
  for (int i = 0; i < 99; ++i) a.add(1.0);
  EXPECT_TRUE(a.result().value.empty());
  a.add(1.0);
  EXPECT_EQ(a.segments(), 1u);
}

TEST(LogAveraged, KeepsTheIntegralAndOrder) {
  const Spectrum s = welch_psd(noise(1 << 16, 6), 1000.0, 8192);
  const Spectrum l = log_averaged(s, 24);
  ASSERT_GT(l.frequency.size(), 50u);
  EXPECT_LT(l.frequency.size(), 120u);
  for (std::size_t k = 1; k < l.frequency.size(); ++k) EXPECT_GT(l.frequency[k], l.frequency[k - 1]);
  EXPECT_GT(l.frequency.front(), 0.0);
  // Over the top decade (100–500 Hz) the mean level is the same either way.
  double raw = 0, avg = 0;
  std::size_t nraw = 0;
  for (std::size_t k = 0; k < s.frequency.size(); ++k)
    if (s.frequency[k] >= 100) raw += s.value[k], ++nraw;
  // Each averaged point stands for the bins of its interval: weight by their count.
  const double df = s.frequency[1];
  double covered = 0;
  for (std::size_t k = 0; k + 1 < l.frequency.size(); ++k)
    if (l.frequency[k] >= 100) {
      const double lo = std::pow(10.0, std::floor(std::log10(l.frequency[k]) * 24) / 24);
      const double hi = std::pow(10.0, (std::floor(std::log10(l.frequency[k]) * 24) + 1) / 24);
      avg += l.value[k] * (hi - lo) / df;
      covered += (hi - lo) / df;
    }
  EXPECT_NEAR(avg / covered, raw / double(nraw), 0.05 * raw / double(nraw));
}
