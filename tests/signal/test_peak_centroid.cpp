// The continuous peak estimator of the calibration's frequency term
// (signal/compare.hpp spectral_peak_centroid): the centre of a symmetric
// peak between bins, and no jumps as the peak slides across bins.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "roughride/signal/compare.hpp"

using namespace roughride;

namespace {
// A triangular peak of half-width 0.5 at `centre` on a grid of step 0.1.
void triangle(double centre, std::vector<double>& f, std::vector<double>& v) {
  f.clear();
  v.clear();
  for (int i = 0; i <= 100; ++i) {
    f.push_back(0.1 * i);
    v.push_back(std::max(0.0, 1.0 - std::abs(f.back() - centre) / 0.5) + 0.05);
  }
}
}  // namespace

TEST(PeakCentroid, CentreOfASymmetricPeakBetweenBins) {
  std::vector<double> f, v;
  for (double c : {3.0, 5.23, 7.05}) {
    triangle(c, f, v);
    EXPECT_NEAR(spectral_peak_centroid(f, v, 0.5, 9.5), c, 0.01) << c;
  }
}

TEST(PeakCentroid, MovesWithoutJumpsAsThePeakSlidesAcrossBins) {
  std::vector<double> f, v;
  double previous = 0, largest_step = 0;
  for (int k = 0; k <= 2000; ++k) {
    const double c = 5.0 + 1e-4 * k;  // across two bins
    triangle(c, f, v);
    const double e = spectral_peak_centroid(f, v, 0.5, 9.5);
    if (k > 0) largest_step = std::max(largest_step, std::abs(e - previous));
    previous = e;
  }
  EXPECT_LT(largest_step, 2e-3);  // steps of 1e-4 in the centre: no jump of a bin fraction
}

TEST(PeakCentroid, NoPeakInAnEmptyOrZeroBand) {
  std::vector<double> f{0, 1, 2, 3}, v{0, 0, 0, 0};
  EXPECT_TRUE(std::isnan(spectral_peak_centroid(f, v, 0.5, 2.5)));
  const std::vector<double> rising{1, 2, 3, 4};
  EXPECT_TRUE(std::isnan(spectral_peak_centroid(f, rising, 5, 6)));
}
