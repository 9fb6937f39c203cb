// Cross-spectra, coherence and H1/H2 estimates against closed forms: a
// known FIR filter with independent noise on the output (γ² = S_hx/(S_hx +
// S_n), H1 → H) or on the input (H2 → H), a pure delay, the chi-square
// spread of Welch estimates (the equivalent number of averages), and the
// coverage of the Bendat & Piersol bounds over many bins.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "roughride/signal/frf_estimate.hpp"
#include "roughride/signal/spectrum.hpp"

using namespace roughride;
using cpx = std::complex<double>;

namespace {

std::vector<double> white(std::size_t n, double sigma, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> d(0.0, sigma);
  std::vector<double> x(n);
  for (double& v : x) v = d(rng);
  return x;
}

const std::vector<double> kFir = {0.5, 1.0, -0.3, 0.2};

std::vector<double> fir(const std::vector<double>& x) {
  std::vector<double> y(x.size(), 0.0);
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t k = 0; k < kFir.size() && k <= i; ++k) y[i] += kFir[k] * x[i - k];
  return y;
}

cpx fir_response(double f, double fs) {
  cpx h(0, 0);
  for (std::size_t k = 0; k < kFir.size(); ++k) h += kFir[k] * std::polar(1.0, -2 * M_PI * f * double(k) / fs);
  return h;
}

}  // namespace

TEST(CrossSpectra, NormalQuantileMatchesTables) {
  EXPECT_NEAR(normal_quantile(0.975), 1.959963985, 1e-8);
  EXPECT_NEAR(normal_quantile(0.5), 0.0, 1e-10);
  EXPECT_NEAR(normal_quantile(0.995), 2.575829304, 1e-8);
  EXPECT_NEAR(normal_quantile(0.05), -1.644853627, 1e-8);
}

TEST(CrossSpectra, AutoSpectraEqualWelchPsd) {
  const auto x = white(20000, 1.0, 1), y = white(20000, 2.0, 2);
  const CrossSpectra c = welch_cross_spectra(x, y, 100.0, 512);
  const Spectrum px = welch_psd(x, 100.0, 512), py = welch_psd(y, 100.0, 512);
  ASSERT_EQ(c.frequency.size(), px.frequency.size());
  for (std::size_t k = 0; k < px.value.size(); ++k) {
    EXPECT_NEAR(c.pxx[k], px.value[k], 1e-12 * px.value[k] + 1e-300);
    EXPECT_NEAR(c.pyy[k], py.value[k], 1e-12 * py.value[k] + 1e-300);
  }
  // x with itself: the cross density is the (real) auto density.
  const CrossSpectra s = welch_cross_spectra(x, x, 100.0, 512);
  for (std::size_t k = 0; k < s.pxy.size(); ++k) {
    EXPECT_NEAR(s.pxy[k].real(), px.value[k], 1e-12 * px.value[k]);
    EXPECT_NEAR(s.pxy[k].imag(), 0.0, 1e-12 * px.value[k]);
  }
  EXPECT_THROW(welch_cross_spectra(x, std::vector<double>(10, 0.0), 100.0, 512), std::exception);
}

TEST(CrossSpectra, EquivalentAveragesMatchTheSpreadOfWhiteNoiseEstimates) {
  // A Welch estimate of white noise is χ² with 2 n_d degrees of freedom per
  // bin: var/mean² = 1/n_d. Pooled over 255 bins and 20 records.
  for (std::size_t step : {256u, 512u}) {
    double sum_rel_var = 0;
    double nd = 0;
    int records = 0;
    for (unsigned seed = 0; seed < 20; ++seed) {
      const auto x = white(512 * 40, 1.0, 100 + seed);
      const CrossSpectra c = welch_cross_spectra(x, x, 1.0, 512, Detrend::mean, step);
      nd = c.equivalent_averages;
      double m = 0, v = 0;
      for (std::size_t k = 1; k < 256; ++k) m += c.pxx[k];
      m /= 255;
      for (std::size_t k = 1; k < 256; ++k) v += (c.pxx[k] - m) * (c.pxx[k] - m);
      v /= 254;
      sum_rel_var += v / (m * m);
      ++records;
    }
    const double rel_var = sum_rel_var / records;
    EXPECT_NEAR(rel_var * nd, 1.0, 0.08) << "step " << step << " n_d " << nd;
  }
  // Closed forms: no overlap n_d = K; Hann at 50 % overlap ρ = 1/6.
  const auto x = white(512 * 40, 1.0, 7);
  EXPECT_NEAR(welch_cross_spectra(x, x, 1.0, 512, Detrend::mean, 512).equivalent_averages, 40.0, 1e-9);
  const CrossSpectra half = welch_cross_spectra(x, x, 1.0, 512);
  const double K = double(half.segments);
  EXPECT_EQ(half.segments, 79u);
  EXPECT_NEAR(half.equivalent_averages, K / (1 + 2.0 / 36.0 * (K - 1) / K), 1e-9);
}

TEST(CrossSpectra, OutputNoiseGivesTheKnownCoherenceAndH1TheFilter) {
  const double fs = 200, sx = 1.0, sn = 0.6;
  const auto x = white(256 * 200, sx, 11);
  auto y = fir(x);
  const auto noise = white(y.size(), sn, 12);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] += noise[i];
  const FrfEstimate e = estimate_frf(welch_cross_spectra(x, y, fs, 256));
  std::size_t in_mag = 0, in_phase = 0, in_coh = 0, bins = 0;
  double coh_err = 0;
  for (std::size_t k = 1; k + 1 < e.frequency.size(); ++k) {
    const cpx h = fir_response(e.frequency[k], fs);
    const double g2 = std::norm(h) * sx * sx / (std::norm(h) * sx * sx + sn * sn);
    if (g2 < 0.3) continue;  // the bounds are for a small normalised error
    ++bins;
    coh_err += e.coherence[k] - g2;
    in_mag += std::abs(h) >= e.magnitude_lower[k] && std::abs(h) <= e.magnitude_upper[k];
    const double dphi = std::abs(std::remainder(std::arg(e.h1[k]) - std::arg(h), 2 * M_PI)) * 180 / M_PI;
    in_phase += dphi <= e.phase_halfwidth_deg[k];
    in_coh += g2 >= e.coherence_lower[k] && g2 <= e.coherence_upper[k];
    EXPECT_NEAR(std::abs(e.h1[k]) / std::abs(h), 1.0, 0.2) << e.frequency[k];
  }
  ASSERT_GT(bins, 100u);
  // Mean error of γ̂² within its bias (≈ (1 − γ²)²/n_d) and sampling error.
  EXPECT_NEAR(coh_err / double(bins), 0.0, 0.01);
  // 95 % bounds cover about 95 % of the bins.
  for (std::size_t in : {in_mag, in_phase, in_coh}) {
    EXPECT_GT(double(in) / double(bins), 0.88);
    EXPECT_LT(double(in) / double(bins), 0.995);
  }
  // Uncorrelated signals stay under the significance threshold in ~95 % of bins.
  const FrfEstimate z = estimate_frf(welch_cross_spectra(x, noise, fs, 256));
  std::size_t below = 0;
  for (double g : z.coherence) below += g < z.coherence_threshold;
  EXPECT_GT(double(below) / double(z.coherence.size()), 0.9);
}

TEST(CrossSpectra, InputNoiseBiasesH1AndLeavesH2) {
  const double fs = 100, sm = 0.5;
  const auto x = white(256 * 400, 1.0, 21);
  const auto y = fir(x);
  auto xm = x;
  const auto m = white(x.size(), sm, 22);
  for (std::size_t i = 0; i < x.size(); ++i) xm[i] += m[i];
  const FrfEstimate e = estimate_frf(welch_cross_spectra(xm, y, fs, 256));
  double h1_ratio = 0, h2_ratio = 0;
  std::size_t bins = 0;
  for (std::size_t k = 5; k + 5 < e.frequency.size(); ++k) {
    const double h = std::abs(fir_response(e.frequency[k], fs));
    if (h < 0.3) continue;
    h1_ratio += std::abs(e.h1[k]) / h;
    h2_ratio += std::abs(e.h2[k]) / h;
    ++bins;
  }
  // H1 → H·Sxx/(Sxx + Smm) = H/(1 + 0.25); H2 → H.
  EXPECT_NEAR(h1_ratio / double(bins), 1.0 / 1.25, 0.01);
  EXPECT_NEAR(h2_ratio / double(bins), 1.0, 0.015);
}

TEST(CrossSpectra, PureDelayGivesLinearPhase) {
  const double fs = 1000;
  const std::size_t d = 3;
  const auto x = white(1024 * 50, 1.0, 31);
  std::vector<double> y(x.size(), 0.0);
  for (std::size_t i = d; i < x.size(); ++i) y[i] = 2.0 * x[i - d];
  const FrfEstimate e = estimate_frf(welch_cross_spectra(x, y, fs, 1024));
  for (std::size_t k = 10; k < e.frequency.size() - 10; k += 25) {
    const double expect = std::remainder(-2 * M_PI * e.frequency[k] * double(d) / fs, 2 * M_PI);
    EXPECT_NEAR(std::remainder(std::arg(e.h1[k]) - expect, 2 * M_PI), 0.0, 0.02) << e.frequency[k];
    EXPECT_NEAR(std::abs(e.h1[k]), 2.0 * (1.0 - double(d) / 1024.0), 0.05);
    EXPECT_GT(e.coherence[k], 0.98);
  }
}

TEST(CrossSpectra, CompareFrfAcceptsTheTrueFilterAndRejectsAScaledOne) {
  const double fs = 200;
  const auto x = white(256 * 200, 1.0, 41);
  auto y = fir(x);
  const auto n = white(y.size(), 0.4, 42);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] += n[i];
  const FrfEstimate e = estimate_frf(welch_cross_spectra(x, y, fs, 256));
  std::vector<double> f;
  std::vector<cpx> h, h_big;
  for (double v = 0.1; v <= 100.0; v *= 1.01) {
    f.push_back(v);
    h.push_back(fir_response(v, fs));
    h_big.push_back(1.5 * fir_response(v, fs));
  }
  const FrfAgreement good = compare_frf(e, f, h, 1.0, 90.0, 0.5);
  EXPECT_GT(good.bins, 50u);
  EXPECT_GT(good.magnitude_within, 0.88);
  EXPECT_GT(good.phase_within, 0.88);
  EXPECT_LT(good.rms_magnitude_error_db, 0.5);
  const FrfAgreement bad = compare_frf(e, f, h_big, 1.0, 90.0, 0.5);
  EXPECT_LT(bad.magnitude_within, 0.05);
  EXPECT_NEAR(bad.rms_magnitude_error_db, 20 * std::log10(1.5), 0.5);
  EXPECT_GT(bad.phase_within, 0.88);  // a gain does not move the phase
}
