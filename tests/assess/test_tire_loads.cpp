#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <random>
#include <vector>

#include "roughride/assess/tire_loads.hpp"
#include "roughride/error.hpp"

using namespace roughride;

namespace {
// F = Fs·(1 + a·sin(2π i / per)) over `periods` whole periods.
std::vector<double> sine_load(double fs, double a, int per, int periods, double phase = 0.0) {
  std::vector<double> f(std::size_t(per) * periods);
  for (std::size_t i = 0; i < f.size(); ++i)
    f[i] = fs * (1 + a * std::sin(2 * M_PI * double(i) / per + phase));
  return f;
}
}  // namespace

TEST(TireLoads, SineLoadHasDlcAOverRoot2AndNoLiftoff) {
  const double fs = 25e3, a = 0.3;
  const auto f = sine_load(fs, a, 1000, 20);
  const TireLoadResult r = assess_tire_load(f, fs, 1e-3);
  EXPECT_NEAR(r.dlc, a / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(r.mean_load_N, fs, 1e-8);
  EXPECT_NEAR(r.min_load_N, fs * (1 - a), 1e-6);   // sample at 3/4 period is exactly the trough
  EXPECT_NEAR(r.max_load_N, fs * (1 + a), 1e-6);
  EXPECT_NEAR(r.min_load_ratio, 1 - a, 1e-10);
  EXPECT_EQ(r.liftoff_events, 0u);
  EXPECT_DOUBLE_EQ(r.liftoff_share, 0.0);
  EXPECT_NEAR(r.duration_s, 20.0, 1e-12);
}

TEST(TireLoads, LargeSineLiftsOffOncePerPeriodForTheClosedFormShare) {
  // 1 + a·sinθ <= q  ⇔  sinθ <= −s0 with s0 = (1 − q)/a: an arc of length
  // π − 2·asin(s0) per period.
  const double fs = 10e3, a = 1.5, q = 0.01;
  const int per = 20000, periods = 5;
  const auto f = sine_load(fs, a, per, periods);
  const TireLoadResult r = assess_tire_load(f, fs, 1e-4);
  const double share = (M_PI - 2 * std::asin((1 - q) / a)) / (2 * M_PI);
  EXPECT_NEAR(r.liftoff_share, share, 2.0 / per);
  EXPECT_EQ(r.liftoff_events, std::size_t(periods));
  EXPECT_NEAR(r.longest_liftoff_s, share * per * 1e-4, 2e-4);
  EXPECT_NEAR(r.liftoff_time_s, share * periods * per * 1e-4, periods * 2e-4);
  EXPECT_NEAR(r.liftoff_threshold_N, q * fs, 1e-9);
  EXPECT_NEAR(r.min_load_N, fs * (1 - a), 1e-6);
}

TEST(TireLoads, GaussianLiftoffShareMatchesNormalTail) {
  // Independent Gaussian samples with DLC s: P(F <= q·Fs) = Φ((q − 1)/s).
  const double fs = 30e3, s = 0.4;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(fs, s * fs);
  std::vector<double> f(400000);
  for (auto& v : f) v = g(rng);
  const TireLoadResult r = assess_tire_load(f, fs, 1e-3);
  const double expect = 0.5 * std::erfc(-((0.01 - 1) / s) / std::sqrt(2.0));
  EXPECT_NEAR(r.dlc, s, 0.005);
  EXPECT_NEAR(r.liftoff_share, expect, 4 * std::sqrt(expect / f.size()));
}

TEST(TireLoads, DynamicOnlyChannelGivesTheSameAsTotal) {
  const double fs = 8e3;
  auto total = sine_load(fs, 1.2, 500, 3, 0.3);
  std::vector<double> dyn(total.size());
  for (std::size_t i = 0; i < dyn.size(); ++i) dyn[i] = total[i] - fs;
  TireLoadOptions o;
  o.force_is_dynamic = true;
  const auto a = assess_tire_load(total, fs, 1e-3);
  const auto b = assess_tire_load(dyn, fs, 1e-3, o);
  EXPECT_NEAR(a.dlc, b.dlc, 1e-12);
  EXPECT_NEAR(a.min_load_N, b.min_load_N, 1e-9);
  EXPECT_EQ(a.liftoff_events, b.liftoff_events);
  EXPECT_DOUBLE_EQ(a.liftoff_share, b.liftoff_share);
}

TEST(TireLoads, EventsCountEntriesAndThresholdOption) {
  // Starts airborne (an event), lands, lifts twice more; the last episode
  // sits at 0.5 % of static: lift-off with the default 1 %, not with 0.
  const double fs = 1000;
  const std::vector<double> f = {0, 0, 500, 1000, -10, 1000, 1000, 5, 5, 5, 1000};
  const auto r = assess_tire_load(f, fs, 0.5);
  EXPECT_EQ(r.liftoff_events, 3u);
  EXPECT_NEAR(r.liftoff_share, 6.0 / 11.0, 1e-15);
  EXPECT_NEAR(r.longest_liftoff_s, 1.5, 1e-15);
  EXPECT_NEAR(r.min_load_N, -10, 1e-12);
  TireLoadOptions strict;
  strict.liftoff_fraction = 0;
  const auto s = assess_tire_load(f, fs, 0.5, strict);
  EXPECT_EQ(s.liftoff_events, 2u);
  EXPECT_NEAR(s.liftoff_share, 3.0 / 11.0, 1e-15);
}

TEST(TireLoads, BadInputThrows) {
  const std::vector<double> f = {1, 2, 3};
  EXPECT_THROW(assess_tire_load(f, 0.0, 1e-3), InputError);
  EXPECT_THROW(assess_tire_load(f, 100.0, 0.0), InputError);
  EXPECT_THROW(assess_tire_load(std::span<const double>{}, 100.0, 1e-3), InputError);
  TireLoadOptions o;
  o.liftoff_fraction = -0.1;
  EXPECT_THROW(assess_tire_load(f, 100.0, 1e-3, o), InputError);
}

TEST(TireLoads, MergedPiecesEqualTheWholeRecord) {
  // Lift-off episodes of random length, some spanning the cuts, one piece
  // lifted from end to end: the merged figures are the whole record's.
  std::mt19937_64 rng(17);
  std::normal_distribution<double> g(0, 3000);
  std::uniform_int_distribution<int> episode(1, 40);
  const double fs = 20000, dt = 1e-3;
  std::vector<double> f;
  while (f.size() < 40000) {
    for (int i = 0; i < 200; ++i) f.push_back(fs + g(rng));
    const int n = episode(rng);
    for (int i = 0; i < n; ++i) f.push_back(0.0);
  }
  TireLoadAccumulator whole(fs, dt), merged(fs, dt);
  for (double v : f) whole.add(v);
  std::vector<std::size_t> cuts = {0, 1, 202, 203, 5000};
  for (std::size_t c = 6000; c < f.size(); c += 997) cuts.push_back(c);
  cuts.push_back(f.size());
  // A piece inside one lift-off episode (all of its samples lifted).
  std::size_t lifted = 0;
  while (f[lifted] > 0 || f[lifted + 1] > 0 || f[lifted + 2] > 0) ++lifted;
  cuts.insert(std::upper_bound(cuts.begin(), cuts.end(), lifted), {lifted, lifted + 1});
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    TireLoadAccumulator piece(fs, dt);
    for (std::size_t i = cuts[k]; i < cuts[k + 1]; ++i) piece.add(f[i]);
    merged.merge(piece);
  }
  const TireLoadResult a = whole.result(), b = merged.result();
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.liftoff_events, b.liftoff_events);
  EXPECT_DOUBLE_EQ(a.longest_liftoff_s, b.longest_liftoff_s);
  EXPECT_DOUBLE_EQ(a.liftoff_share, b.liftoff_share);
  EXPECT_DOUBLE_EQ(a.min_load_N, b.min_load_N);
  EXPECT_DOUBLE_EQ(a.max_load_N, b.max_load_N);
  EXPECT_NEAR(a.mean_load_N, b.mean_load_N, 1e-9);
  EXPECT_NEAR(a.std_load_N, b.std_load_N, 1e-12 * a.std_load_N);
  EXPECT_GT(a.liftoff_events, 100u);
  EXPECT_THROW(merged.merge(TireLoadAccumulator(fs + 1, dt)), std::invalid_argument);
}

TEST(TireLoads, DlcIsNormalisedByTheStaticLoadNotTheMean) {
  // A load whose mean (1.5 kN) is not the static load (1 kN), as on a
  // braking axle or a measured record with an offset: DLC = σ/F_static
  // = 0.15, where σ/mean would give 0.10.
  const double static_load = 1000, mean = 1500, sigma = 150;
  std::vector<double> f;
  for (int k = 0; k < 1000; ++k) f.push_back(mean + sigma * std::sqrt(2.0) * std::sin(2 * M_PI * k / 100.0));
  const TireLoadResult r = assess_tire_load(f, static_load, 0.01);
  EXPECT_NEAR(r.mean_load_N, mean, 1e-9);
  EXPECT_NEAR(r.std_load_N, sigma, 1e-9);
  EXPECT_NEAR(r.dlc, sigma / static_load, 1e-12);
}
