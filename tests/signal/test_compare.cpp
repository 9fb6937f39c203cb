// Simulated against measured: R², RMS difference, band levels, peak frequency.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "roughride/error.hpp"
#include "roughride/signal/compare.hpp"

using namespace roughride;

namespace {

// White noise through a lightly damped resonance at fn (exact discrete
// two-pole resonator): a signal with a clear natural frequency.
std::vector<double> resonant_noise(double fn, double zeta, double fs, std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const double r = std::exp(-zeta * 2 * M_PI * fn / fs);
  const double th = 2 * M_PI * fn * std::sqrt(1 - zeta * zeta) / fs;
  const double a1 = 2 * r * std::cos(th), a2 = -r * r;
  std::vector<double> y(n, 0.0);
  for (std::size_t i = 2; i < n; ++i) y[i] = a1 * y[i - 1] + a2 * y[i - 2] + g(rng);
  return y;
}

}  // namespace

TEST(SignalCompare, IdenticalAndScaledSignals) {
  const double fs = 200;
  const auto m = resonant_noise(2.0, 0.05, fs, 60000, 1);
  auto c = compare_signals(m, m, fs);
  EXPECT_NEAR(c.r2, 1.0, 1e-12);
  EXPECT_NEAR(c.rms_difference_pct, 0.0, 1e-9);
  EXPECT_NEAR(c.spectral.level_ratio, 1.0, 1e-12);
  EXPECT_NEAR(c.spectral.peak_relative_error, 0.0, 1e-12);
  // η = 1.2 ζ: RMS difference +20 %, every band ratio 1.2,
  // R² = 1 − 0.04·Σζ²/Σ(ζ−mean)² ≈ 0.96.
  std::vector<double> s(m);
  for (auto& v : s) v *= 1.2;
  c = compare_signals(m, s, fs);
  EXPECT_NEAR(c.rms_difference_pct, 20.0, 1e-9);
  EXPECT_NEAR(c.rms_of_difference_pct, 20.0, 1e-9);
  const double ss = c.measured.rms * c.measured.rms, var = c.measured.variance;
  EXPECT_NEAR(c.r2, 1.0 - 0.04 * ss / var, 1e-9);
  EXPECT_NEAR(c.correlation, 1.0, 1e-12);
  for (const auto& b : c.spectral.bands) EXPECT_NEAR(b.ratio, 1.2, 1e-9);
  // A zero "simulation" explains nothing: R² = 1 − Σζ²/Σ(ζ−mean)² ≈ 0.
  std::vector<double> z(m.size(), 0.0);
  c = compare_signals(m, z, fs);
  EXPECT_NEAR(c.r2, 1.0 - ss / var, 1e-9);
  EXPECT_NEAR(c.rms_difference_pct, -100.0, 1e-9);
}

TEST(SignalCompare, PeakFrequencyOfTwoResonances) {
  // Measured resonance at 1.5 Hz, simulated at 1.65 Hz: +10 %, found to
  // within the PSD resolution at each signal's own rate.
  const auto m = resonant_noise(1.5, 0.03, 100, 200000, 2);
  const auto s = resonant_noise(1.65, 0.03, 250, 500000, 3);
  CompareOptions o;
  o.band_lo_hz = 0.5;
  o.band_hi_hz = 10;
  const auto c = compare_spectra(m, 100, s, 250, o);
  EXPECT_NEAR(c.measured_peak_hz, 1.5, 0.03);
  EXPECT_NEAR(c.simulated_peak_hz, 1.65, 0.03);
  EXPECT_NEAR(c.peak_relative_error, 0.10, 0.03);
  EXPECT_FALSE(c.bands.empty());
  EXPECT_NEAR(c.bands.front().nominal_hz, 0.5, 1e-12);
}

TEST(SignalCompare, SpectralPeakRefinesBetweenBins) {
  // Parabola through (0,1), (1,2), (2,1.5): vertex at 1 + 0.25/1.5·... = 1.1667.
  const std::vector<double> f = {0, 1, 2, 3}, v = {1, 2, 1.5, 0};
  EXPECT_NEAR(spectral_peak(f, v, 0, 3), 1.0 + 0.5 * (1 - 1.5) / (1 - 4 + 1.5), 1e-12);
  EXPECT_TRUE(std::isnan(spectral_peak(f, v, 5, 6)));
}

TEST(SignalCompare, RejectsMismatchedInput) {
  const std::vector<double> a(100, 1.0), b(99, 1.0);
  EXPECT_THROW(compare_pointwise(a, b), InputError);
}
