// Savitzky–Golay smoothing and differentiation: a least-squares polynomial
// fitted to each window of samples. Designed here with Eigen (a QR solve of the
// small Vandermonde system) rather than taken from a library: none of the
// project's dependencies has it, and the design is twenty lines.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace roughride {

// Weights that, applied to the `window` samples (odd count) around a point,
// give the `derivative`-th derivative of the fitted polynomial of `order` at
// offset `position` samples from the window centre (0 = centre), per sample
// interval^derivative. Sum of x[i+j]·w[j] over j = 0..window-1.
std::vector<double> savitzky_golay_weights(std::size_t window, int order, int derivative = 0,
                                           double position = 0.0);

// Smoothed signal (derivative 0) or its derivative in unit/s^d with dt the
// sample interval. The first and last window/2 samples are evaluated on the
// polynomial fitted to the first/last whole window (no padding, no shrinking),
// so polynomials up to `order` pass through exactly everywhere.
std::vector<double> savitzky_golay(std::span<const double> x, std::size_t window, int order,
                                   int derivative = 0, double dt = 1.0);

}  // namespace roughride
