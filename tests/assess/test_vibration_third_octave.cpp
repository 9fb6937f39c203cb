// One-third-octave bands and the ISO 2631 (1978) boundary table
// (docs/human-vibration.md).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "roughride/assess/third_octave.hpp"
#include "roughride/error.hpp"

using namespace roughride;

TEST(ThirdOctave, CentresEdgesAndNominalValues) {
  const auto b = third_octave_band(0);
  EXPECT_DOUBLE_EQ(b.center_hz, 1.0);
  EXPECT_NEAR(b.lower_hz, std::pow(10.0, -0.05), 1e-12);
  EXPECT_NEAR(b.upper_hz, std::pow(10.0, 0.05), 1e-12);
  // Adjacent bands share edges; three bands make an octave (factor 10^0.3 ≈ 2).
  EXPECT_NEAR(third_octave_band(1).lower_hz, b.upper_hz, 1e-12);
  EXPECT_NEAR(third_octave_band(3).center_hz, std::pow(10.0, 0.3), 1e-12);
  const double nominal[] = {0.5, 0.63, 0.8, 1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8, 10, 12.5, 16, 20, 25, 31.5, 40, 50, 63, 80};
  const auto bands = third_octave_bands(0.5, 80);
  ASSERT_EQ(bands.size(), std::size(nominal));
  for (std::size_t i = 0; i < bands.size(); ++i) {
    EXPECT_NEAR(bands[i].nominal_hz, nominal[i], 1e-9);
    EXPECT_NEAR(bands[i].center_hz / nominal[i], 1.0, 0.015);  // nominal values are rounded
  }
  EXPECT_EQ(third_octave_index(3.981), 6);
  EXPECT_EQ(third_octave_index(4.0), 6);
  EXPECT_THROW(third_octave_index(0.0), InputError);
}

TEST(ThirdOctave, BandRmsFromAPsd) {
  // White PSD G: band r.m.s. √(G·(upper − lower)) exactly, including partial
  // bins at the edges.
  std::vector<double> f, p;
  for (int i = 0; i <= 1000; ++i) {
    f.push_back(0.1 * i);
    p.push_back(0.04);
  }
  const auto b = third_octave_band(10);  // 10 Hz
  EXPECT_NEAR(band_rms(f, p, b.lower_hz, b.upper_hz), std::sqrt(0.04 * (b.upper_hz - b.lower_hz)), 1e-12);
  // A linear PSD is integrated exactly too: ∫_2^6 f df = 16.
  for (std::size_t i = 0; i < f.size(); ++i) p[i] = f[i];
  EXPECT_NEAR(band_rms(f, p, 2.0, 6.0), 4.0, 1e-12);
  // Bands tile the total.
  const auto bands = third_octave_bands(1, 40);
  const auto rms = third_octave_rms(f, p, bands);
  double total = 0;
  for (double r : rms) total += r * r;
  EXPECT_NEAR(total, 0.5 * (bands.back().upper_hz * bands.back().upper_hz - bands.front().lower_hz * bands.front().lower_hz),
              1e-9);
}

TEST(ThirdOctave, Boundaries1978AreTheTable) {
  EXPECT_NEAR(*iso2631_1978_boundary(1, 8), 0.63, 1e-12);
  EXPECT_NEAR(*iso2631_1978_boundary(3.15, 8), 0.355, 1e-12);
  for (double f : {4.0, 5.0, 6.3, 8.0}) EXPECT_NEAR(*iso2631_1978_boundary(f, 8), 0.315, 1e-12);
  EXPECT_NEAR(*iso2631_1978_boundary(3.981, 8), 0.315, 1e-12);  // exact centre of the 4 Hz band
  EXPECT_NEAR(*iso2631_1978_boundary(80, 8), 3.15, 1e-12);
  // 1 h: the flat level is 1.18 m/s², same shape.
  EXPECT_NEAR(*iso2631_1978_boundary(5, 1), 1.18, 1e-12);
  EXPECT_NEAR(*iso2631_1978_boundary(16, 1), 0.63 * 1.18 / 0.315, 1e-12);
  // Reduced comfort = /3.15, exposure limit = ×2.
  EXPECT_NEAR(*iso2631_1978_boundary(5, 8, Boundary1978::reduced_comfort), 0.1, 1e-12);
  EXPECT_NEAR(*iso2631_1978_boundary(2, 8, Boundary1978::exposure_limit), 0.9, 1e-12);
  EXPECT_FALSE(iso2631_1978_boundary(0.5, 8).has_value());
  EXPECT_THROW(iso2631_1978_boundary(5, 25.0), InputError);
  EXPECT_THROW(iso2631_1978_boundary(5, 0.5 / 60), InputError);
  EXPECT_EQ(iso2631_1978_durations().size(), 9u);
  EXPECT_EQ(iso2631_1978_table().size(), 20u);
}

// Between tabulated exposure times the flat level follows a straight line on
// log–log axes: at the geometric mean of 4 h and 8 h it is the geometric mean
// of their levels; at a tabulated time it is the table's value.
TEST(ThirdOctave, Boundaries1978InterpolateLogLog) {
  EXPECT_NEAR(*iso2631_1978_boundary(5, 4), 0.53, 1e-12);
  EXPECT_NEAR(*iso2631_1978_boundary(5, 2.5), 0.71, 1e-12);
  EXPECT_NEAR(*iso2631_1978_boundary(5, 24), 0.14, 1e-12);
  EXPECT_NEAR(*iso2631_1978_boundary(5, 1.0 / 60), 2.80, 1e-12);
  EXPECT_NEAR(*iso2631_1978_boundary(5, std::sqrt(32.0)), std::sqrt(0.53 * 0.315), 1e-12);
  // Monotone: a longer exposure never allows more.
  double previous = 1e9;
  for (double h = 1.0 / 60; h <= 24; h *= 1.1) {
    const double v = *iso2631_1978_boundary(2, h);
    EXPECT_LE(v, previous * (1 + 1e-12));
    previous = v;
  }
}

TEST(ThirdOctave, HorizontalBoundaries1978) {
  const auto h = Boundary1978Direction::horizontal;
  const auto fdp = Boundary1978::fatigue_decreased_proficiency;
  for (double f : {1.0, 1.25, 1.6, 2.0}) EXPECT_NEAR(*iso2631_1978_boundary(f, 8, fdp, h), 0.224, 1e-12);
  // Above 2 Hz in proportion to frequency (the nominal values within their 1.3 % rounding).
  for (double f : {2.5, 4.0, 8.0, 16.0, 31.5, 80.0})
    EXPECT_NEAR(*iso2631_1978_boundary(f, 8, fdp, h) / (0.112 * f), 1.0, 0.013) << f;
  // Every duration and kind scales it as the vertical curve.
  for (double hours : {1.0, 2.5, 16.0})
    for (auto kind : {fdp, Boundary1978::reduced_comfort, Boundary1978::exposure_limit}) {
      const double ratio_v = *iso2631_1978_boundary(5, hours, kind) / *iso2631_1978_boundary(5, 8);
      EXPECT_NEAR(*iso2631_1978_boundary(5, hours, kind, h) / *iso2631_1978_boundary(5, 8, fdp, h), ratio_v, 1e-12);
    }
  EXPECT_FALSE(iso2631_1978_boundary(100, 8, fdp, h));
}
