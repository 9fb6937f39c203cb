#include "roughride/signal/smoothing.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>

#include "roughride/error.hpp"

namespace roughride {

std::vector<double> savitzky_golay_weights(std::size_t window, int order, int derivative, double position) {
  if (window < 1 || window % 2 == 0)
    throw InputError("", 0, "--window", fmt::format("Savitzky-Golay window must be odd (got {})", window));
  if (order < 0 || std::size_t(order) >= window)
    throw InputError("", 0, "--poly",
                     fmt::format("polynomial order {} must be below the window length {}", order, window));
  if (derivative < 0 || derivative > order)
    throw InputError("", 0, "--deriv", fmt::format("derivative {} exceeds the polynomial order {}", derivative, order));
  const int m = int(window);
  const double half = double(m - 1) / 2.0;
  // Offsets scaled to [-1, 1] keep the Vandermonde matrix well conditioned
  // for long windows; the scale is undone on the derivative.
  const double scale = half > 0 ? half : 1.0;
  Eigen::MatrixXd A(m, order + 1);
  for (int j = 0; j < m; ++j) {
    const double u = (double(j) - half) / scale;
    double p = 1;
    for (int k = 0; k <= order; ++k, p *= u) A(j, k) = p;
  }
  // Coefficients c = A⁺ x; weights are the row of A⁺ combined for the
  // requested derivative at `position`.
  const Eigen::MatrixXd pinv = A.colPivHouseholderQr().solve(Eigen::MatrixXd::Identity(m, m));
  const double u = position / scale;
  Eigen::VectorXd e = Eigen::VectorXd::Zero(order + 1);
  for (int k = derivative; k <= order; ++k) {
    double fall = 1;  // k!/(k-d)!
    for (int i = 0; i < derivative; ++i) fall *= double(k - i);
    e(k) = fall * std::pow(u, k - derivative);
  }
  const Eigen::VectorXd w = pinv.transpose() * e / std::pow(scale, derivative);
  return std::vector<double>(w.data(), w.data() + m);
}

std::vector<double> savitzky_golay(std::span<const double> x, std::size_t window, int order, int derivative,
                                   double dt) {
  if (!(dt > 0)) throw InputError("", 0, "dt", "sample interval must be positive");
  if (x.size() < window)
    throw InputError("", 0, "--window",
                     fmt::format("window {} is longer than the signal ({} samples)", window, x.size()));
  const std::size_t h = window / 2;
  const double unit = std::pow(dt, -derivative);
  std::vector<double> y(x.size());
  const auto centre = savitzky_golay_weights(window, order, derivative, 0.0);
  for (std::size_t i = h; i + h < x.size(); ++i) {
    double s = 0;
    for (std::size_t j = 0; j < window; ++j) s += centre[j] * x[i - h + j];
    y[i] = s * unit;
  }
  for (std::size_t i = 0; i < h; ++i) {
    const double off = double(i) - double(h);  // position within the first window
    const auto wl = savitzky_golay_weights(window, order, derivative, off);
    const auto wr = savitzky_golay_weights(window, order, derivative, -off);
    double sl = 0, sr = 0;
    const std::size_t r0 = x.size() - window;
    for (std::size_t j = 0; j < window; ++j) {
      sl += wl[j] * x[j];
      sr += wr[j] * x[r0 + j];
    }
    y[i] = sl * unit;
    y[x.size() - 1 - i] = sr * unit;
  }
  return y;
}

}  // namespace roughride
