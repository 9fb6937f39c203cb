// The smoothed profile behind the roughness share of fuel and of a
// coastdown's E_kg: a centred moving average of 30 m. On a sine of
// wavelength λ its gain is the Dirichlet kernel of the window's N samples,
// sin(πN·dx/λ) / (N·sin(π·dx/λ)) (about sinc(L/λ)); a straight grade is kept
// exactly, also near the ends where the window narrows.
#include <gtest/gtest.h>

#include <cmath>

#include "roughride/road/smoothing.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {
// The least-squares amplitude of sin(2πx/λ) in the middle third of a track.
double gain_on_sine(const RoadProfile& smooth, double wavelength) {
  const std::size_t n = smooth.samples();
  double num = 0, den = 0;
  for (std::size_t i = n / 3; i < 2 * n / 3; ++i) {
    const double s = std::sin(2 * M_PI * (smooth.x0 + double(i) * smooth.dx) / wavelength);
    num += smooth.tracks[0][i] * s;
    den += s * s;
  }
  return num / den;
}

double dirichlet(double window, double dx, double wavelength) {
  const double samples = std::round(window / dx) + 1;  // a centred window of odd length
  return std::sin(M_PI * samples * dx / wavelength) / (samples * std::sin(M_PI * dx / wavelength));
}
}  // namespace

TEST(Smoothing, ThirtyMetreWindowHasTheDirichletGainOnASine) {
  const double dx = 0.05;
  for (const double wavelength : {45.0, 60.0, 100.0, 20.0}) {
    const RoadProfile road = test::make_road(1800, dx, [&](double x) { return std::sin(2 * M_PI * x / wavelength); });
    const double gain = gain_on_sine(smoothed_profile(road), wavelength);
    // The window's width is what the gain measures: 25 m or 35 m would give
    // 0.56 or 0.26 at 45 m, against 0.41 for 30 m.
    EXPECT_NEAR(gain, dirichlet(kRoughnessSmoothingWindow, dx, wavelength), 0.003) << "wavelength " << wavelength;
  }
}

TEST(Smoothing, AStraightGradeIsKeptToTheEnds) {
  const RoadProfile road = test::make_road(200, 0.1, [](double x) { return 0.02 * x - 1.0; });
  const RoadProfile smooth = smoothed_profile(road);
  for (std::size_t i = 0; i < road.samples(); ++i) EXPECT_NEAR(smooth.tracks[0][i], road.tracks[0][i], 1e-9);
}
