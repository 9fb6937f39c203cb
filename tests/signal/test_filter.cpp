// Butterworth design and filtering: -3 dB at the cut-off, closed-form
// second-order coefficients, zero phase of the forward-backward filter.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "roughride/error.hpp"
#include "roughride/signal/filter.hpp"

using namespace roughride;

namespace {

double gain(const SosFilter& f, double freq, double fs) {
  const std::complex<double> z1 = std::polar(1.0, -2 * M_PI * freq / fs);
  std::complex<double> h(1, 0);
  for (const auto& s : f.sections)
    h *= (s[0] + s[1] * z1 + s[2] * z1 * z1) / (s[3] + s[4] * z1 + s[5] * z1 * z1);
  return std::abs(h);
}

std::vector<double> sine(std::size_t n, double f, double fs, double phase = 0) {
  std::vector<double> x(n);
  for (std::size_t j = 0; j < n; ++j) x[j] = std::sin(2 * M_PI * f * double(j) / fs + phase);
  return x;
}

double amplitude_tail(const std::vector<double>& y, std::size_t from, std::size_t to) {
  double m = 0;
  for (std::size_t j = from; j < to; ++j) m = std::max(m, std::abs(y[j]));
  return m;
}

}  // namespace

TEST(SignalFilter, MinusThreeDecibelsAtCutoff) {
  const double fs = 200.0;
  for (int order : {1, 2, 3, 4, 5, 8}) {
    const SosFilter lp = butterworth(order, FilterBand::lowpass, 0, 12.0, fs);
    EXPECT_NEAR(gain(lp, 12.0, fs), 1 / std::sqrt(2.0), 1e-9) << order;
    EXPECT_NEAR(gain(lp, 0.0, fs), 1.0, 1e-12);
    EXPECT_LT(gain(lp, 60.0, fs), 0.35);
    const SosFilter hp = butterworth(order, FilterBand::highpass, 3.0, 0, fs);
    EXPECT_NEAR(gain(hp, 3.0, fs), 1 / std::sqrt(2.0), 1e-9) << order;
    EXPECT_NEAR(gain(hp, 100.0, fs), 1.0, 1e-12);
    const SosFilter bp = butterworth(order, FilterBand::bandpass, 5.0, 20.0, fs);
    EXPECT_NEAR(gain(bp, 5.0, fs), 1 / std::sqrt(2.0), 1e-9) << order;
    EXPECT_NEAR(gain(bp, 20.0, fs), 1 / std::sqrt(2.0), 1e-9) << order;
    // Unit gain at the digital centre: the geometric mean of the pre-warped edges.
    const double f0 = fs / M_PI * std::atan(std::sqrt(std::tan(M_PI * 5 / fs) * std::tan(M_PI * 20 / fs)));
    EXPECT_NEAR(gain(bp, f0, fs), 1.0, 1e-9);
  }
}

TEST(SignalFilter, SecondOrderLowpassMatchesClosedForm) {
  // Bilinear second-order Butterworth: K = tan(π fc/fs),
  // b = K²/(1+√2K+K²)·[1, 2, 1], a = [1, 2(K²−1), 1−√2K+K²]/(1+√2K+K²).
  const double fs = 1000, fc = 50;
  const double k = std::tan(M_PI * fc / fs), d = 1 + std::sqrt(2.0) * k + k * k;
  const SosFilter f = butterworth(2, FilterBand::lowpass, 0, fc, fs);
  ASSERT_EQ(f.sections.size(), 1u);
  const auto& s = f.sections[0];
  EXPECT_NEAR(s[0], k * k / d, 1e-12);
  EXPECT_NEAR(s[1], 2 * k * k / d, 1e-12);
  EXPECT_NEAR(s[2], k * k / d, 1e-12);
  EXPECT_NEAR(s[3], 1.0, 1e-15);
  EXPECT_NEAR(s[4], 2 * (k * k - 1) / d, 1e-12);
  EXPECT_NEAR(s[5], (1 - std::sqrt(2.0) * k + k * k) / d, 1e-12);
}

TEST(SignalFilter, CausalFilterAttenuatesSineAtCutoff) {
  const double fs = 100, fc = 5;
  const SosFilter lp = butterworth(4, FilterBand::lowpass, 0, fc, fs);
  const auto y = sos_filter(lp, sine(4000, fc, fs));
  EXPECT_NEAR(amplitude_tail(y, 2000, 4000), 1 / std::sqrt(2.0), 2e-3);
}

TEST(SignalFilter, FiltfiltIsZeroPhaseWithSquaredGain) {
  const double fs = 50, f0 = 2.0, fc = 3.0;
  const SosFilter lp = butterworth(3, FilterBand::lowpass, 0, fc, fs);
  const std::size_t n = 5000;
  const auto x = sine(n, f0, fs, 0.3);
  const auto y = sos_filtfilt(lp, x);
  const double g2 = gain(lp, f0, fs) * gain(lp, f0, fs);
  // Interior samples: y = |H|²·x exactly in phase.
  for (std::size_t j = 500; j < n - 500; ++j) EXPECT_NEAR(y[j], g2 * x[j], 2e-3);
  // A symmetric pulse keeps its peak position.
  std::vector<double> p(401, 0.0);
  for (int j = -20; j <= 20; ++j) p[std::size_t(200 + j)] = std::exp(-0.02 * j * j);
  const auto q = sos_filtfilt(butterworth(2, FilterBand::lowpass, 0, 0.05, 1.0), p);
  std::size_t imax = 0;
  for (std::size_t j = 0; j < q.size(); ++j)
    if (q[j] > q[imax]) imax = j;
  EXPECT_EQ(imax, 200u);
  EXPECT_NEAR(q[190], q[210], 1e-9);
}

TEST(SignalFilter, FiltfiltHighpassRemovesOffsetUpToTheEnds) {
  // A 583 m offset with a 1-cycle/m, 10 mm sine through the 91 m high-pass at
  // 20 samples/m: the offset goes everywhere, the ends included (steady-state
  // initial states, long enough padding). Near the ends the odd reflection
  // leaves a transient of the order of the signal, never of the offset.
  const double fs = 20;
  std::vector<double> x(20000);
  for (std::size_t j = 0; j < x.size(); ++j) x[j] = 583.0 + 0.01 * std::sin(2 * M_PI * 1.0 * double(j) / fs + 0.7);
  const auto y = sos_filtfilt(butterworth(2, FilterBand::highpass, 1.0 / 91.0, 0, fs), x);
  for (std::size_t j = 0; j < y.size(); ++j) {
    const double err = std::abs(y[j] - (x[j] - 583.0));
    if (j > 4000 && j < y.size() - 4000)
      ASSERT_LT(err, 2e-4) << j;
    else
      ASSERT_LT(err, 0.03) << j;
  }
}

TEST(SignalFilter, MovingAverage) {
  const std::vector<double> x = {1, 2, 3, 4, 5, 6, 7};
  const auto y = moving_average(x, 3);
  EXPECT_DOUBLE_EQ(y[0], 1.5);  // shrinking window at the ends
  EXPECT_DOUBLE_EQ(y[1], 2.0);
  EXPECT_DOUBLE_EQ(y[3], 4.0);
  EXPECT_DOUBLE_EQ(y[6], 6.5);
  const auto w1 = moving_average(x, 1);
  EXPECT_EQ(w1, x);
  std::vector<double> big(1000, 583.137);
  for (double v : moving_average(big, 5)) EXPECT_NEAR(v, 583.137, 1e-10);
}

TEST(SignalFilter, DetrendLinear) {
  const std::size_t n = 501;
  std::vector<double> line(n), wave(n), both(n);
  for (std::size_t j = 0; j < n; ++j) {
    line[j] = 583.0 + 0.01 * double(j);
    wave[j] = 0.002 * std::sin(2 * M_PI * double(j) / 47.3);
    both[j] = line[j] + wave[j];
  }
  for (double v : detrend_linear(line)) EXPECT_NEAR(v, 0.0, 1e-9);
  // Linear in the input: the line goes, the rest is the wave's own residual.
  const auto y = detrend_linear(both), w = detrend_linear(wave);
  for (std::size_t j = 0; j < n; ++j) EXPECT_NEAR(y[j], w[j], 1e-9);
  // That residual has zero mean and zero least-squares slope.
  double m = 0, st = 0;
  for (std::size_t j = 0; j < n; ++j) {
    m += w[j];
    st += (double(j) - 250.0) * w[j];
  }
  EXPECT_NEAR(m, 0.0, 1e-12);
  EXPECT_NEAR(st, 0.0, 1e-9);
  // What was removed is a straight line.
  auto removed = [&](std::size_t j) { return wave[j] - w[j]; };
  EXPECT_NEAR(removed(250), 0.5 * (removed(0) + removed(500)), 1e-12);
  EXPECT_NEAR(removed(100), removed(0) + 0.2 * (removed(500) - removed(0)), 1e-12);
}

TEST(SignalFilter, RejectsBadDesigns) {
  EXPECT_THROW(butterworth(0, FilterBand::lowpass, 0, 1, 10), InputError);
  EXPECT_THROW(butterworth(2, FilterBand::lowpass, 0, 6, 10), InputError);
  EXPECT_THROW(butterworth(2, FilterBand::bandpass, 3, 2, 10), InputError);
  EXPECT_THROW(butterworth(2, FilterBand::highpass, -1, 0, 10), InputError);
}
