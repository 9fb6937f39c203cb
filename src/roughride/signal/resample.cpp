#include "roughride/signal/resample.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "roughride/error.hpp"
#include "roughride/limits.hpp"
#include "roughride/signal/filter.hpp"

namespace roughride {

std::vector<double> interpolate_linear(std::span<const double> t, std::span<const double> x,
                                       std::span<const double> t_new) {
  if (t.size() != x.size()) throw InputError("", 0, "", "abscissa and values differ in length");
  if (t.empty()) throw InputError("", 0, "", "nothing to interpolate");
  std::vector<double> out(t_new.size());
  if (t.size() == 1) {
    std::fill(out.begin(), out.end(), x[0]);
    return out;
  }
  std::size_t j = 0;
  for (std::size_t i = 0; i < t_new.size(); ++i) {
    const double q = t_new[i];
    if (q <= t.front()) {
      out[i] = x.front();
      continue;
    }
    if (q >= t.back()) {
      out[i] = x.back();
      continue;
    }
    // Monotone queries (the common case) walk forward; others search.
    if (!(t[j] <= q && q < t[j + 1])) {
      if (j + 2 < t.size() && t[j + 1] <= q && q < t[j + 2])
        ++j;
      else
        j = std::size_t(std::upper_bound(t.begin(), t.end(), q) - t.begin()) - 1;
    }
    const double u = (q - t[j]) / (t[j + 1] - t[j]);
    out[i] = x[j] + u * (x[j + 1] - x[j]);
  }
  return out;
}

std::vector<double> resample(std::span<const double> x, double fs, double fs_new, bool antialias) {
  if (!(fs > 0) || !(fs_new > 0)) throw InputError("", 0, "--to-rate", "rates must be positive");
  if (x.size() < 2) return std::vector<double>(x.begin(), x.end());
  std::vector<double> src(x.begin(), x.end());
  if (antialias && fs_new < fs) {
    const SosFilter lp = butterworth(8, FilterBand::lowpass, 0.45 * fs_new, 0.45 * fs_new, fs);
    src = sos_filtfilt(lp, src);
  }
  const double T = double(x.size() - 1) / fs;
  check_sample_count(std::floor(T * fs_new + 1e-9) + 1, fmt::format("{:g} s resampled at {:g} Hz", T, fs_new), "",
                     0, "--to-rate");
  const std::size_t n_new = std::size_t(std::floor(T * fs_new + 1e-9)) + 1;
  std::vector<double> out(n_new);
  for (std::size_t i = 0; i < n_new; ++i) {
    const double pos = double(i) / fs_new * fs;
    const std::size_t k = std::min(std::size_t(pos), src.size() - 2);
    const double u = pos - double(k);
    out[i] = src[k] + u * (src[k + 1] - src[k]);
  }
  return out;
}

double DistanceFit::distance(double t) const {
  const double u = (t - t_mid) / t_scale;
  double s = 0;
  for (std::size_t k = coefficients.size(); k-- > 0;) s = s * u + coefficients[k];
  return s;
}

double DistanceFit::speed(double t) const {
  const double u = (t - t_mid) / t_scale;
  double s = 0;
  for (std::size_t k = coefficients.size(); k-- > 1;) s = s * u + double(k) * coefficients[k];
  return s / t_scale;
}

DistanceFit fit_distance_polynomial(std::span<const double> tm, std::span<const double> xm, int degree) {
  if (tm.size() != xm.size()) throw InputError("", 0, "marks", "mark times and distances differ in count");
  if (degree < 1) throw InputError("", 0, "--degree", "degree must be at least 1");
  if (tm.size() <= std::size_t(degree))
    throw InputError("", 0, "marks",
                     fmt::format("{} marks cannot fix a polynomial of degree {} (need at least {})", tm.size(),
                                 degree, degree + 1));
  DistanceFit f;
  f.degree = degree;
  const auto [lo, hi] = std::minmax_element(tm.begin(), tm.end());
  f.t_mid = 0.5 * (*lo + *hi);
  f.t_scale = *hi > *lo ? 0.5 * (*hi - *lo) : 1.0;
  const int n = int(tm.size());
  Eigen::MatrixXd A(n, degree + 1);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    const double u = (tm[std::size_t(i)] - f.t_mid) / f.t_scale;
    double p = 1;
    for (int k = 0; k <= degree; ++k, p *= u) A(i, k) = p;
    b(i) = xm[std::size_t(i)];
  }
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
  f.coefficients.assign(c.data(), c.data() + c.size());
  double ss = 0;
  for (int i = 0; i < n; ++i) {
    const double r = f.distance(tm[std::size_t(i)]) - xm[std::size_t(i)];
    ss += r * r;
    f.max_residual = std::max(f.max_residual, std::abs(r));
  }
  f.rms_residual = std::sqrt(ss / n);
  return f;
}

DistanceSeries time_to_distance(std::span<const double> t, std::span<const double> values, const DistanceFit& fit,
                                double dx) {
  if (t.size() != values.size() || t.size() < 2)
    throw InputError("", 0, "", "need at least two samples with times");
  std::vector<double> s(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    s[i] = fit.distance(t[i]);
    if (i && !(s[i] > s[i - 1]))
      throw InputError("", 0, "marks",
                       fmt::format("fitted distance stops increasing at t = {:.6g} s (vehicle stopped, or the "
                                   "polynomial degree is too high for the marks)",
                                   t[i]));
  }
  DistanceSeries out;
  out.dx = dx > 0 ? dx : (s.back() - s.front()) / double(s.size() - 1);
  check_sample_count(std::floor((s.back() - s.front()) / out.dx + 1e-9) + 1,
                     fmt::format("{:g} m at a step of {:g} m", s.back() - s.front(), out.dx), "", 0, "--dx");
  const std::size_t n = std::size_t(std::floor((s.back() - s.front()) / out.dx + 1e-9)) + 1;
  out.x.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.x[i] = s.front() + double(i) * out.dx;
  out.value = interpolate_linear(s, values, out.x);
  return out;
}

RunAverage average_runs(const std::vector<std::vector<double>>& axes, const std::vector<std::vector<double>>& values,
                        double step) {
  if (axes.empty() || axes.size() != values.size()) throw InputError("", 0, "", "no runs to average");
  if (!(step > 0)) throw InputError("", 0, "step", "grid step must be positive");
  double lo = -INFINITY, hi = INFINITY;
  for (std::size_t r = 0; r < axes.size(); ++r) {
    if (axes[r].size() != values[r].size() || axes[r].size() < 2)
      throw InputError("", 0, "", fmt::format("run {} has no usable samples", r + 1));
    lo = std::max(lo, axes[r].front());
    hi = std::min(hi, axes[r].back());
  }
  if (!(hi > lo)) throw InputError("", 0, "", "the runs do not overlap");
  RunAverage out;
  out.runs = axes.size();
  check_sample_count(std::floor((hi - lo) / step + 1e-9) + 1,
                     fmt::format("a common abscissa of {:g} at a step of {:g}", hi - lo, step), "", 0, "--step");
  const std::size_t n = std::size_t(std::floor((hi - lo) / step + 1e-9)) + 1;
  out.axis.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.axis[i] = lo + double(i) * step;
  std::vector<std::vector<double>> on_grid;
  for (std::size_t r = 0; r < axes.size(); ++r) on_grid.push_back(interpolate_linear(axes[r], values[r], out.axis));
  out.mean.assign(n, 0.0);
  out.std.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double m = 0;
    for (const auto& g : on_grid) m += g[i];
    m /= double(on_grid.size());
    double v = 0;
    for (const auto& g : on_grid) v += (g[i] - m) * (g[i] - m);
    out.mean[i] = m;
    out.std[i] = on_grid.size() > 1 ? std::sqrt(v / double(on_grid.size() - 1)) : 0.0;
  }
  return out;
}

namespace {

void check_increasing(std::span<const double> a, const char* field) {
  for (std::size_t i = 1; i < a.size(); ++i)
    if (!(a[i] > a[i - 1]))
      throw InputError("", 0, field,
                       fmt::format("row {}: the abscissa does not increase ({} after {})", i + 1, a[i], a[i - 1]));
}

}  // namespace

ResampledColumns resample_onto(std::span<const double> axis, const std::vector<std::span<const double>>& columns,
                               std::span<const double> onto, bool crop) {
  if (axis.size() < 2) throw InputError("", 0, "axis", "need at least two samples to interpolate");
  if (onto.empty()) throw InputError("", 0, "onto", "no abscissa to resample onto");
  check_increasing(axis, "axis");
  check_increasing(onto, "onto");
  ResampledColumns out;
  out.rows = crop_rows(onto, axis.front(), axis.back());
  if (!crop && out.rows.size() != onto.size()) {
    const double bad = onto.front() < axis.front() ? onto.front() : onto.back();
    throw InputError("", 0, "range",
                     fmt::format("{} lies outside the data's {} to {} (crop to the overlap to keep it)", bad,
                                 axis.front(), axis.back()));
  }
  if (out.rows.size() == 0)
    throw InputError("", 0, "range",
                     fmt::format("{} to {} does not overlap the data's {} to {}", onto.front(), onto.back(),
                                 axis.front(), axis.back()));
  const auto kept = onto.subspan(out.rows.first, out.rows.size());
  for (const auto& c : columns) out.columns.push_back(interpolate_linear(axis, c, kept));
  return out;
}

RowRange crop_rows(std::span<const double> axis, double from, double to) {
  if (!(to >= from)) throw InputError("", 0, "--to", fmt::format("--to {} lies before --from {}", to, from));
  for (std::size_t i = 1; i < axis.size(); ++i)
    if (!(axis[i] > axis[i - 1]))
      throw InputError("", 0, "axis", fmt::format("row {}: the abscissa does not increase ({} after {})", i + 1,
                                                  axis[i], axis[i - 1]));
  RowRange r;
  r.first = std::size_t(std::lower_bound(axis.begin(), axis.end(), from) - axis.begin());
  r.last = std::size_t(std::upper_bound(axis.begin(), axis.end(), to) - axis.begin());
  r.last = std::max(r.first, r.last);
  return r;
}

}  // namespace roughride
