// Spectral estimates: checked against Parseval's theorem, a direct DFT, and
// the known power and amplitude of sines.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>

#include "roughride/signal/spectrum.hpp"

using namespace roughride;

namespace {

std::vector<double> noise(std::size_t n, double sigma, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> x(n);
  // Sum of 12 uniforms minus 6: unit variance, portable enough for a test.
  for (auto& v : x) {
    double s = 0;
    for (int k = 0; k < 12; ++k) s += double(rng() >> 11) * 0x1.0p-53;
    v = sigma * (s - 6.0);
  }
  return x;
}

double integral(const Spectrum& s) {
  double df = s.frequency[1] - s.frequency[0];
  double sum = 0;
  for (double v : s.value) sum += v * df;
  return sum;
}

double variance(const std::vector<double>& x) {
  double m = 0, v = 0;
  for (double a : x) m += a;
  m /= double(x.size());
  for (double a : x) v += (a - m) * (a - m);
  return v / double(x.size());
}

}  // namespace

TEST(SignalSpectrum, RfftMatchesDirectDft) {
  for (std::size_t n : {2u, 3u, 8u, 9u, 30u, 31u, 1024u}) {
    std::vector<double> x(n);
    for (std::size_t j = 0; j < n; ++j) x[j] = std::sin(0.7 * double(j)) + 0.1 * double(j % 3);
    const auto X = rfft(x);
    ASSERT_EQ(X.size(), n / 2 + 1);
    for (std::size_t k = 0; k < X.size(); ++k) {
      std::complex<double> d(0, 0);
      for (std::size_t j = 0; j < n; ++j) d += x[j] * std::polar(1.0, -2.0 * M_PI * double(j * k) / double(n));
      EXPECT_NEAR(std::abs(X[k] - d), 0.0, 1e-10) << "n " << n << " k " << k;
    }
  }
}

TEST(SignalSpectrum, IrfftInvertsRfft) {
  for (std::size_t n : {2u, 6u, 64u, 250u, 1000u}) {
    const auto x = noise(n, 1.0, unsigned(n));
    const auto back = irfft(rfft(x), n);
    ASSERT_EQ(back.size(), n);
    for (std::size_t j = 0; j < n; ++j) EXPECT_NEAR(back[j], x[j], 1e-12);
  }
  EXPECT_THROW(irfft(std::vector<std::complex<double>>(4), 7), std::invalid_argument);
}

TEST(SignalSpectrum, IrfftIsASumOfCosines) {
  // Coefficient n·A/2·exp(iφ) at bin k is the cosine A·cos(2πkj/n + φ).
  const std::size_t n = 48;
  std::vector<std::complex<double>> half(n / 2 + 1);
  half[5] = std::polar(0.5 * double(n) * 0.3, 0.4);
  const auto x = irfft(half, n);
  for (std::size_t j = 0; j < n; ++j) EXPECT_NEAR(x[j], 0.3 * std::cos(2 * M_PI * 5 * double(j) / double(n) + 0.4), 1e-13);
}

TEST(SignalSpectrum, FastSizeIsSmooth) {
  for (std::size_t n : {1u, 2u, 3u, 17u, 1001u, 123457u, 20000001u}) {
    std::size_t m = fft_fast_size(n);
    EXPECT_GE(m, n);
    EXPECT_EQ(m % 2, 0u);
    EXPECT_LE(double(m), 1.1 * double(n) + 2);
    for (std::size_t p : {2u, 3u, 5u})
      while (m % p == 0) m /= p;
    EXPECT_EQ(m, 1u) << n;
  }
}

TEST(SignalSpectrum, PeriodogramParsevalIsExact) {
  const auto x = noise(1000, 2.0, 3);
  double ms = 0;
  for (double v : x) ms += v * v;
  ms /= double(x.size());
  EXPECT_NEAR(integral(periodogram(x, 50.0)), ms, 1e-12 * ms);
  EXPECT_NEAR(integral(periodogram(x, 50.0, 4096)), ms, 1e-12 * ms);  // zero padding keeps the power
}

TEST(SignalSpectrum, WelchIntegralEqualsVariance) {
  // Sine (power A²/2) plus white noise (σ²): the density integrates to the variance.
  const double fs = 100.0, a = 1.5, sigma = 0.5;
  auto x = noise(200000, sigma, 7);
  for (std::size_t j = 0; j < x.size(); ++j) x[j] += 3.0 + a * std::sin(2 * M_PI * 7.3 * double(j) / fs);
  const Spectrum s = welch_psd(x, fs, 1024);
  EXPECT_NEAR(integral(s), variance(x), 0.01 * variance(x));
  // The sine's power sits around 7.3 Hz.
  double peak = 0, fpeak = 0, around = 0;
  const double df = s.frequency[1];
  for (std::size_t k = 0; k < s.value.size(); ++k) {
    if (s.value[k] > peak) {
      peak = s.value[k];
      fpeak = s.frequency[k];
    }
    if (std::abs(s.frequency[k] - 7.3) < 4 * df) around += (s.value[k] - 2 * sigma * sigma / fs) * df;
  }
  EXPECT_NEAR(fpeak, 7.3, df);
  EXPECT_NEAR(around, a * a / 2, 0.02 * a * a / 2);
  // White noise level: one-sided density 2σ²/fs.
  double level = 0;
  int cnt = 0;
  for (std::size_t k = 0; k < s.value.size(); ++k)
    if (s.frequency[k] > 20 && s.frequency[k] < 45) {
      level += s.value[k];
      ++cnt;
    }
  EXPECT_NEAR(level / cnt, 2 * sigma * sigma / fs, 0.03 * 2 * sigma * sigma / fs);
}

TEST(SignalSpectrum, WelchLinearDetrendRemovesGrade) {
  // A steep grade leaks into the low bins through the window unless each
  // segment's line is removed.
  const double fs = 4.0;
  auto x = noise(40000, 0.001, 11);
  for (std::size_t j = 0; j < x.size(); ++j) x[j] += 500.0 + 0.03 * double(j) / fs;
  const Spectrum mean_only = welch_psd(x, fs, 1024, Detrend::mean);
  const Spectrum linear = welch_psd(x, fs, 1024, Detrend::linear);
  const double white = 2 * 0.001 * 0.001 / fs;
  EXPECT_GT(mean_only.value[3], 100 * white);
  EXPECT_NEAR(linear.value[3], white, 0.5 * white);
}

TEST(SignalSpectrum, AmplitudeSpectrumShowsSineAmplitude) {
  const double fs = 64.0;
  const std::size_t n = 256;  // 4 s: 5 Hz and 12.25 Hz on bins
  std::vector<double> x(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double t = double(j) / fs;
    x[j] = 0.2 + 1.3 * std::sin(2 * M_PI * 5.0 * t) + 0.4 * std::cos(2 * M_PI * 12.25 * t);
  }
  const Spectrum s = amplitude_spectrum(x, fs);
  EXPECT_NEAR(s.value[0], 0.2, 1e-12);
  EXPECT_NEAR(s.value[20], 1.3, 1e-12);
  EXPECT_NEAR(s.frequency[20], 5.0, 1e-12);
  EXPECT_NEAR(s.value[49], 0.4, 1e-12);
  EXPECT_NEAR(s.value[30], 0.0, 1e-12);
}

TEST(SignalSpectrum, CoherenceOfRelatedAndUnrelatedSignals) {
  const auto x = noise(65536, 1.0, 1), n2 = noise(65536, 1.0, 2);
  std::vector<double> y(x.size());
  // y = x + equal-power independent noise: coherence 1/2 at every frequency.
  for (std::size_t j = 0; j < x.size(); ++j) y[j] = x[j] + n2[j];
  const Spectrum same = welch_coherence(x, x, 1.0, 512);
  const Spectrum half = welch_coherence(x, y, 1.0, 512);
  const Spectrum none = welch_coherence(x, n2, 1.0, 512);
  double mh = 0, mn = 0;
  for (std::size_t k = 5; k < half.value.size() - 5; ++k) {
    EXPECT_NEAR(same.value[k], 1.0, 1e-9);
    mh += half.value[k];
    mn += none.value[k];
  }
  mh /= double(half.value.size() - 10);
  mn /= double(half.value.size() - 10);
  EXPECT_NEAR(mh, 0.5, 0.03);
  EXPECT_LT(mn, 0.03);  // bias ~ 1/segments
}
