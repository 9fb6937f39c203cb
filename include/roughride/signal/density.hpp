// Amplitude distribution of a signal: histogram density against the fitted
// Gaussian, and the empirical distribution function against the Gaussian one.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace roughride {

struct DensityEstimate {
  std::vector<double> x;             // bin centres (unit of the signal)
  std::vector<double> density;       // histogram density, 1/unit (integrates to 1)
  std::vector<double> gaussian;      // N(mean, std) density at x
  std::vector<double> cdf;           // empirical P(X <= x)
  std::vector<double> gaussian_cdf;  // Gaussian P(X <= x)
  double mean = 0, std = 0;          // the fit (population std)
  double bin_width = 0;
  // Largest |empirical − Gaussian| distribution difference at the bin
  // centres: a Kolmogorov–Smirnov-like distance from normality.
  double max_cdf_difference = 0;
};

// bins = 0 picks the Freedman–Diaconis width (2·IQR·n^(-1/3)), clamped to
// 10–200 bins. A constant signal gets one bin.
DensityEstimate probability_density(std::span<const double> x, std::size_t bins = 0);

}  // namespace roughride
