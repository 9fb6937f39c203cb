// The distance-domain low-pass (filter.hpp: lowpass_wavenumber) against the
// Butterworth closed-form magnitude of the forward-backward pass.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "input_error_util.hpp"
#include "roughride/signal/filter.hpp"

using namespace roughride;

namespace {

// Amplitude of the wavenumber-k sinusoid in y (least squares on sin and cos)
// over the middle half of the record, away from the filter's end effects.
double amplitude_at(const std::vector<double>& y, double dx, double k) {
  const std::size_t n = y.size(), i0 = n / 4, i1 = 3 * n / 4;
  double ss = 0, sc = 0, cc = 0, ys = 0, yc = 0;
  for (std::size_t i = i0; i < i1; ++i) {
    const double s = std::sin(2 * M_PI * k * double(i) * dx), c = std::cos(2 * M_PI * k * double(i) * dx);
    ss += s * s;
    sc += s * c;
    cc += c * c;
    ys += y[i] * s;
    yc += y[i] * c;
  }
  const double det = ss * cc - sc * sc;
  const double as = (ys * cc - yc * sc) / det, ac = (yc * ss - ys * sc) / det;
  return std::hypot(as, ac);
}

std::vector<double> sine(std::size_t n, double dx, double k) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = std::sin(2 * M_PI * k * double(i) * dx + 0.3);
  return v;
}

// Forward-backward Butterworth of `order` per pass, cut-off kc, step dx.
double closed_form_gain(double k, double kc, double dx, int order) {
  const double r = std::tan(M_PI * k * dx) / std::tan(M_PI * kc * dx);
  return 1.0 / (1.0 + std::pow(r, 2 * order));
}

}  // namespace

TEST(DistanceLowpass, PassesHalfACyclePerMetreAndAttenuatesEightPerTheClosedForm) {
  const double dx = 0.01;
  const std::size_t n = 20001;  // 200 m
  const auto pass = lowpass_wavenumber(sine(n, dx, 0.5), dx, 2.0);
  EXPECT_NEAR(amplitude_at(pass, dx, 0.5), 1.0, 0.01);
  EXPECT_NEAR(amplitude_at(pass, dx, 0.5), closed_form_gain(0.5, 2.0, dx, 4), 1e-4);
  const auto stop = lowpass_wavenumber(sine(n, dx, 8.0), dx, 2.0);
  const double g8 = closed_form_gain(8.0, 2.0, dx, 4);  // ≈ 1.3e-5
  EXPECT_LT(g8, 2e-5);
  EXPECT_NEAR(amplitude_at(stop, dx, 8.0) / g8, 1.0, 0.02);
  // The cut-off itself: −6 dB after both passes.
  EXPECT_NEAR(amplitude_at(lowpass_wavenumber(sine(n, dx, 2.0), dx, 2.0), dx, 2.0), 0.5, 0.005);
  // Order 2 per pass at 8 cycles/m: the closed form again.
  const auto stop2 = lowpass_wavenumber(sine(n, dx, 8.0), dx, 2.0, 2);
  EXPECT_NEAR(amplitude_at(stop2, dx, 8.0) / closed_form_gain(8.0, 2.0, dx, 2), 1.0, 0.02);
}

TEST(DistanceLowpass, ACutOffAtOrAboveNyquistIsAnInputError) {
  const std::vector<double> v(100, 1.0);
  EXPECT_EQ(test::expect_input_error([&] { lowpass_wavenumber(v, 0.1, 5.0); }).field(), "lowpass_wavenumber");
  EXPECT_EQ(test::expect_input_error([&] { lowpass_wavenumber(v, 0.1, 0.0); }).field(), "lowpass_wavenumber");
  EXPECT_EQ(test::expect_input_error([&] { lowpass_wavenumber(v, 0.0, 1.0); }).field(), "dx");
}

