// ISO 2631-1 frequency weightings: analog response against the ISO 8041-1
// Annex B table of weighting factors, and the digital realisations
// against the analog response with steady sines at fs = 250, 1000, 2000 Hz.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "roughride/assess/weighting.hpp"
#include "roughride/error.hpp"

using namespace roughride;

namespace {

// ISO 8041-1 Annex B.
const double kAnnexFreq[8] = {0.5012, 1, 1.995, 3.981, 7.943, 15.85, 31.62, 63.10};
struct AnnexColumn {
  Weighting w;
  double v[8];
};
const AnnexColumn kAnnex[6] = {
    {Weighting::Wk, {0.4188, 0.4825, 0.5308, 0.9648, 1.037, 0.7743, 0.4031, 0.1857}},
    {Weighting::Wd, {0.854, 1.011, 0.8913, 0.5143, 0.255, 0.1266, 0.06299, 0.02946}},
    {Weighting::Wc, {0.8442, 0.991, 1.012, 1.024, 0.8941, 0.5166, 0.2549, 0.1182}},
    {Weighting::We, {0.8635, 0.8798, 0.5127, 0.2543, 0.1263, 0.06314, 0.03147, 0.01473}},
    {Weighting::Wj, {0.4176, 0.4844, 0.4819, 0.6251, 1.016, 1.019, 1.0, 0.9304}},
    {Weighting::Wb, {0.3347, 0.3853, 0.4168, 0.885, 1.026, 0.8144, 0.4906, 0.2389}},
};

// Response of the digital weighting at each of `freqs`, measured with one
// multi-tone record: the sum of cos(2πf_i t) goes through the weighting, and
// after the start transient has died away (e^-9 of the slowest pole) a joint
// least-squares fit of cos/sin pairs recovers each tone's complex gain
// (exact for a sum of pure tones, whatever the number of periods).
std::vector<std::complex<double>> digital_response(Weighting w, const std::vector<double>& freqs, double fs,
                                                   WeightingMethod m) {
  const double settle = weighting_settling_time(w) / 2.0;
  const double T = settle + 12.0;
  const std::size_t n = std::size_t(T * fs), i0 = std::size_t(settle * fs);
  std::vector<double> x(n, 0.0);
  for (double f : freqs)
    for (std::size_t i = 0; i < n; ++i) x[i] += std::cos(2 * M_PI * f * double(i) / fs);
  const auto y = apply_weighting(x, fs, w, m, /*remove_mean=*/false);
  const int k = int(freqs.size());
  Eigen::MatrixXd A(int(n - i0), 2 * k);
  Eigen::VectorXd b(int(n - i0));
  for (std::size_t i = i0; i < n; ++i) {
    for (int j = 0; j < k; ++j) {
      const double ph = 2 * M_PI * freqs[std::size_t(j)] * double(i) / fs;
      A(int(i - i0), 2 * j) = std::cos(ph);
      A(int(i - i0), 2 * j + 1) = std::sin(ph);
    }
    b(int(i - i0)) = y[i];
  }
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
  std::vector<std::complex<double>> out;  // y = a cos + b sin = Re{(a − jb) e^{jωt}}
  for (int j = 0; j < k; ++j) out.emplace_back(c(2 * j), -c(2 * j + 1));
  return out;
}

const std::vector<double> kAnnexList(std::begin(kAnnexFreq), std::end(kAnnexFreq));

}  // namespace

TEST(VibrationWeighting, AnalogMatchesEveryAnnexBValue) {
  for (const auto& col : kAnnex)
    for (int i = 0; i < 8; ++i)
      EXPECT_NEAR(weighting_magnitude(col.w, kAnnexFreq[i]) / col.v[i], 1.0, 0.005)
          << weighting_name(col.w) << " at " << kAnnexFreq[i] << " Hz";
}

TEST(VibrationWeighting, AnalogWfMatchesTableValues) {
  EXPECT_NEAR(weighting_magnitude(Weighting::Wf, 0.1) / 0.6951, 1.0, 0.005);
  EXPECT_NEAR(weighting_magnitude(Weighting::Wf, 0.1585) / 1.004, 1.0, 0.005);
  EXPECT_NEAR(weighting_magnitude(Weighting::Wf, 0.3162) / 0.6149, 1.0, 0.005);
}

TEST(VibrationWeighting, AnalogLimitsAndSymmetry) {
  // Band limiting: nothing at DC, conjugate symmetry, Wb carries its gain.
  for (Weighting w : all_weightings()) {
    EXPECT_EQ(weighting_magnitude(w, 0.0), 0.0);
    const auto a = weighting_response(w, 3.3), b = weighting_response(w, -3.3);
    EXPECT_NEAR(std::abs(a - std::conj(b)), 0.0, 1e-12);
  }
  // Wj is flat (≈ 1) in its upper band: the Hs step ratio is (ω5/ω6)² below.
  EXPECT_NEAR(weighting_magnitude(Weighting::Wj, 30.0), 1.0, 0.01);
}

TEST(VibrationWeighting, FftMethodMatchesAnnexBAt250And1000And2000Hz) {
  // The FFT method multiplies each bin by the analog W: magnitude within
  // 0.5 % of the printed table and phase within 0.1° of the analog phase.
  double worst = 0;
  for (double fs : {250.0, 1000.0, 2000.0})
    for (const auto& col : kAnnex) {
      const auto h = digital_response(col.w, kAnnexList, fs, WeightingMethod::fft);
      for (int i = 0; i < 8; ++i) {
        const double f = kAnnexFreq[i];
        const auto ha = weighting_response(col.w, f);
        EXPECT_NEAR(std::abs(h[i]) / col.v[i], 1.0, 0.005) << weighting_name(col.w) << " " << f << " Hz fs " << fs;
        EXPECT_NEAR(std::arg(h[i] / ha), 0.0, 0.1 * M_PI / 180) << weighting_name(col.w) << " " << f << " Hz fs " << fs;
        worst = std::max(worst, std::abs(h[i] / ha - 1.0));
      }
    }
  // Against the analog function itself the complex error is below 0.02 %
  // (measured 8e-5, worst for Wj at 250 Hz, whose response is still large at
  // Nyquist).
  EXPECT_LT(worst, 2e-4);
}

TEST(VibrationWeighting, IirMethodErrorAsDocumented) {
  // Pre-warped bilinear cascade: within 0.5 % of Annex B at 2 kHz, within 1 %
  // at 1 kHz; at 250 Hz good to 8 Hz but compressed near Nyquist (documented).
  for (const auto& col : kAnnex) {
    const auto h2000 = digital_response(col.w, kAnnexList, 2000, WeightingMethod::iir);
    const auto h1000 = digital_response(col.w, kAnnexList, 1000, WeightingMethod::iir);
    const auto h250 = digital_response(col.w, kAnnexList, 250, WeightingMethod::iir);
    for (int i = 0; i < 8; ++i) {
      const double f = kAnnexFreq[i];
      EXPECT_NEAR(std::abs(h2000[i]) / col.v[i], 1.0, 0.005) << weighting_name(col.w) << " " << f;
      EXPECT_NEAR(std::abs(h1000[i]) / col.v[i], 1.0, 0.01) << weighting_name(col.w) << " " << f;
      if (f < 9) {
        EXPECT_NEAR(std::abs(h250[i]) / col.v[i], 1.0, 0.005) << weighting_name(col.w) << " " << f;
      }
    }
    if (col.w == Weighting::Wk) {
      EXPECT_LT(std::abs(h250[7]) / col.v[7], 0.9);  // why fft is the default
    }
  }
}

TEST(VibrationWeighting, FftAndIirAgreeSampleBySampleOnNoiseAtHighRate) {
  // Independent check of the FFT method's phase (causality, delay): at
  // 4 kHz the IIR cascade is accurate, so both weightings of the same noise
  // must coincide in time, not only in spectrum.
  const double fs = 4000;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(std::size_t(30 * fs));
  for (auto& v : x) v = g(rng);
  for (Weighting w : {Weighting::Wk, Weighting::Wd, Weighting::Wb}) {
    const auto a = apply_weighting(x, fs, w, WeightingMethod::fft);
    const auto b = apply_weighting(x, fs, w, WeightingMethod::iir);
    double num = 0, den = 0;
    for (std::size_t i = std::size_t(10 * fs); i < x.size(); ++i) {
      num += (a[i] - b[i]) * (a[i] - b[i]);
      den += a[i] * a[i];
    }
    EXPECT_LT(std::sqrt(num / den), 0.01) << weighting_name(w);
  }
}

TEST(VibrationWeighting, PairEqualsTwoSingleCalls) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> a(5000), b(5000);
  for (auto& v : a) v = g(rng);
  for (auto& v : b) v = 2 + g(rng);
  std::vector<double> ya, yb;
  apply_weighting_pair(a, Weighting::Wd, b, Weighting::Wk, 500, ya, yb);
  const auto ra = apply_weighting(a, 500, Weighting::Wd);
  const auto rb = apply_weighting(b, 500, Weighting::Wk);
  ASSERT_EQ(ya.size(), ra.size());
  for (std::size_t i = 0; i < ya.size(); ++i) {
    ASSERT_NEAR(ya[i], ra[i], 1e-9);
    ASSERT_NEAR(yb[i], rb[i], 1e-9);
  }
}

// The streaming filter (the IIR path impact uses) against the analog
// weighting, not against apply_weighting (which loops over the same filter):
// at fs = 4 kHz, where the pre-warped cascade is accurate, a steady sine of
// amplitude A at each Annex B frequency comes out with r.m.s. |W(f)|·A/√2
// (printed table within 0.5 %: its values carry 3–4 digits; analog function
// within 0.1 %, measured 4.8e-4 at worst), and the a_w of a sum of three
// sines is √(Σ (|W(f_i)|·A_i)²/2) (within 2e-4, measured 2e-6). The r.m.s.
// is taken over whole periods after the start transient (e^-9 of the
// slowest pole).
TEST(VibrationWeighting, StreamingFilterMatchesAnalogWeightingOnSines) {
  const double fs = 4000;
  const auto streamed_rms = [&](Weighting w, const std::vector<std::pair<double, double>>& tones, double period) {
    WeightingFilter filter(w, fs);
    const double settle = weighting_settling_time(w) / 2.0;
    const std::size_t i0 = std::size_t(std::ceil(settle * fs));
    const std::size_t n = i0 + std::size_t(std::llround(std::ceil(10.0 / period) * period * fs));
    double sum2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      double x = 0;
      for (const auto& [f, a] : tones) x += a * std::sin(2 * M_PI * f * double(i) / fs + 0.4);
      const double y = filter.process(x);
      if (i >= i0) sum2 += y * y;
    }
    return std::sqrt(sum2 / double(n - i0));
  };
  for (const auto& col : kAnnex)
    for (int i = 0; i < 8; ++i) {
      const double f = kAnnexFreq[i], a = 1.7;
      // Whole periods: 4000/f is not an integer, so take the length in samples
      // nearest to an integer number of periods (error < 1/(4π·periods)).
      const double got = streamed_rms(col.w, {{f, a}}, 1.0 / f);
      EXPECT_NEAR(got / (col.v[i] * a / std::sqrt(2.0)), 1.0, 0.005) << weighting_name(col.w) << " " << f << " Hz";
      EXPECT_NEAR(got / (weighting_magnitude(col.w, f) * a / std::sqrt(2.0)), 1.0, 0.001)
          << weighting_name(col.w) << " " << f << " Hz";
    }
  // Three tones, 2, 5 and 16 Hz: 1 s holds whole periods of each.
  for (Weighting w : {Weighting::Wk, Weighting::Wd, Weighting::Wb}) {
    const std::vector<std::pair<double, double>> tones = {{2.0, 1.0}, {5.0, 0.6}, {16.0, 0.3}};
    double expected2 = 0;
    for (const auto& [f, a] : tones) expected2 += std::pow(weighting_magnitude(w, f) * a, 2) / 2;
    EXPECT_NEAR(streamed_rms(w, tones, 1.0), std::sqrt(expected2), 2e-4 * std::sqrt(expected2)) << weighting_name(w);
  }
}

TEST(VibrationWeighting, ParsesNamesAndRejectsUnknown) {
  EXPECT_EQ(parse_weighting("Wk"), Weighting::Wk);
  EXPECT_EQ(parse_weighting("wb"), Weighting::Wb);
  EXPECT_EQ(parse_weighting("f"), Weighting::Wf);
  EXPECT_THROW(parse_weighting("Wz"), InputError);
  EXPECT_THROW(apply_weighting(std::vector<double>{1, 2}, 0.0, Weighting::Wk), InputError);
}
