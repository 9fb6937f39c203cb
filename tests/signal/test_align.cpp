// Alignment of two recordings before comparison (signal/align.hpp), checked
// on linear signals, whose linear interpolation is exact.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "roughride/error.hpp"
#include "roughride/signal/align.hpp"

using namespace roughride;

namespace {
std::vector<double> line_on(double t0, double fs, std::size_t n, double a, double b) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = a * (t0 + double(i) / fs) + b;
  return v;
}
}  // namespace

TEST(Align, TimeBasesThatDifferAreInterpolatedOntoTheMeasuredTimes) {
  // Measured 100 Hz from 0 s for 3 s; simulated 40 Hz from 0.5 s for 4 s.
  const auto m = line_on(0.0, 100, 301, 2.0, 1.0), s = line_on(0.5, 40, 161, 2.0, 1.0);
  AlignSource ms{"m.csv", m.size(), Sampling{100, 0.0, true}, {}, {m}};
  AlignSource ss{"s.csv", s.size(), Sampling{40, 0.5, true}, {}, {s}};
  const AlignedSignals a = align_signals(ms, ss, Alignment::time);
  EXPECT_EQ(a.base_name, "t");
  EXPECT_DOUBLE_EQ(a.base_rate, 100);
  // Common span 0.5 .. 3 s on the measured grid: samples 50 .. 300.
  EXPECT_EQ(a.measured_begin, 50u);
  EXPECT_EQ(a.measured_end, 301u);
  ASSERT_EQ(a.base.size(), 251u);
  EXPECT_NEAR(a.base.front(), 0.5, 1e-12);
  EXPECT_NEAR(a.base.back(), 3.0, 1e-12);
  for (std::size_t i = 0; i < a.base.size(); ++i) {
    EXPECT_NEAR(a.measured[0][i], 2 * a.base[i] + 1, 1e-12);
    EXPECT_NEAR(a.simulated[0][i], 2 * a.base[i] + 1, 1e-9);
  }
  // Simulated rows 0 (0.5 s) .. 100 (3.0 s).
  EXPECT_EQ(a.simulated_begin, 0u);
  EXPECT_EQ(a.simulated_end, 101u);
  EXPECT_EQ(a.notes.size(), 1u);
}

TEST(Align, SameBaseAndSamplesGoIndexByIndex) {
  const std::vector<double> m = {1, 2, 3, 4}, s = {5, 6, 7};
  AlignSource ms{"m", 4, Sampling{10, 0, true}, {}, {m}};
  AlignSource ss{"s", 3, Sampling{20, 0, true}, {}, {s}};
  const AlignedSignals a = align_signals(ms, ss, Alignment::samples);
  ASSERT_EQ(a.base.size(), 3u);
  EXPECT_EQ(a.measured[0], (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(a.simulated[0], s);
  EXPECT_EQ(a.notes.size(), 2u);  // truncated, and rates differ
}

TEST(Align, DistanceGridOverTheCommonSpan) {
  const std::vector<double> xm = {0, 1, 2, 3, 4}, vm = {0, 10, 20, 30, 40};  // v = 10 x
  const std::vector<double> xs = {1.5, 2.5, 3.5, 4.5, 5.5}, vs = {15, 25, 35, 45, 55};
  AlignSource ms{"m", 5, std::nullopt, xm, {vm}};
  AlignSource ss{"s", 5, std::nullopt, xs, {vs}};
  const AlignedSignals a = align_signals(ms, ss, Alignment::distance, 0.5);
  EXPECT_EQ(a.base_name, "x");
  EXPECT_DOUBLE_EQ(a.base_rate, 2.0);
  ASSERT_EQ(a.base.size(), 6u);  // 1.5, 2, …, 4
  for (std::size_t i = 0; i < a.base.size(); ++i) {
    EXPECT_NEAR(a.base[i], 1.5 + 0.5 * double(i), 1e-12);
    EXPECT_NEAR(a.measured[0][i], 10 * a.base[i], 1e-9);
    EXPECT_NEAR(a.simulated[0][i], 10 * a.base[i], 1e-9);
  }
  EXPECT_EQ(a.measured_begin, 2u);  // x = 2 is the first measured row inside
  EXPECT_EQ(a.measured_end, 5u);
}

TEST(Align, RefusesWhatCannotBeAligned) {
  const std::vector<double> v = {1, 2, 3};
  const std::vector<double> down = {3, 2, 1};
  AlignSource a{"a", 3, Sampling{10, 0, true}, down, {v}};
  AlignSource b{"b", 3, Sampling{10, 5, true}, v, {v}};
  EXPECT_THROW(align_signals(a, b, Alignment::time), InputError);      // no common time
  EXPECT_THROW(align_signals(a, b, Alignment::distance), InputError);  // x does not increase
  AlignSource none{"c", 3, std::nullopt, {}, {v}};
  EXPECT_THROW(align_signals(none, b, Alignment::time), InputError);   // no time base
  AlignSource two{"d", 3, Sampling{10, 0, true}, {}, {v, v}};
  EXPECT_THROW(align_signals(two, b, Alignment::samples), InputError); // column counts differ
  EXPECT_THROW(parse_alignment("phase"), InputError);
}

TEST(Align, DistanceColumnIsTheAbscissaWhenThereIsNoTime) {
  const CsvTable t = parse_csv_table("x,v\n10,1\n10.5,2\n11,3\n", "d.csv");
  const Abscissa a = table_abscissa(t, std::nullopt);
  EXPECT_EQ(a.name, "x");
  EXPECT_DOUBLE_EQ(a.sampling.fs, 2.0);
  EXPECT_DOUBLE_EQ(a.sampling.t0, 10.0);
  EXPECT_EQ(table_abscissa(parse_csv_table("t,v\n0,1\n0.1,2\n", "t.csv"), std::nullopt).name, "t");
  EXPECT_THROW(table_abscissa(parse_csv_table("x,v\n0,1\n1,2\n5,3\n", "u.csv"), std::nullopt), InputError);
}

TEST(RecordLag, FindsAKnownSubSampleDelayOfABroadbandRecord) {
  // A sum of 40 sines (0.3–30 Hz, random phases) at 200 Hz and the same sum
  // delayed by τ = 0.3137 s (62.74 samples), each evaluated exactly: the lag
  // is τ to 0.05 sample either way round, and a record against unrelated
  // noise correlates weakly.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> freq(0.3, 30.0), phase(0.0, 2 * M_PI);
  std::vector<std::pair<double, double>> parts(40);
  for (auto& p : parts) p = {freq(rng), phase(rng)};
  const double fs = 200, tau = 0.3137;
  const auto signal = [&](double t) {
    double s = 0;
    for (auto [f, ph] : parts) s += std::sin(2 * M_PI * f * t + ph) / std::sqrt(f);
    return s;
  };
  std::vector<double> a(4000), b(4000), noise(4000);
  std::normal_distribution<double> gauss;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double t = double(i) / fs;
    a[i] = signal(t);
    b[i] = signal(t - tau);  // b's features come τ later
    noise[i] = gauss(rng);
  }
  const RecordLag later = record_lag(a, b, 200), earlier = record_lag(b, a, 200);
  EXPECT_NEAR(later.lag, tau * fs, 0.05);
  EXPECT_NEAR(earlier.lag, -tau * fs, 0.05);
  EXPECT_GT(later.correlation, 0.99);
  EXPECT_FALSE(later.at_limit);
  EXPECT_LT(record_lag(a, noise, 200).correlation, 0.2);
  // A search narrower than the delay misses it: a lower, wrong peak.
  const RecordLag narrow = record_lag(a, b, 20);
  EXPECT_LT(narrow.correlation, later.correlation - 0.1);
  EXPECT_GT(std::abs(narrow.lag - tau * fs), 40.0);
  EXPECT_THROW(record_lag(std::vector<double>(5, 1.0), b, 3), InputError);
}
