// Peak-alignment refinement of a run's position (position_refine.hpp).
#include "roughride/signal/position_refine.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "roughride/error.hpp"

namespace roughride {
namespace {

// Step of a uniform, increasing grid; InputError otherwise.
double grid_step(const DistanceSeries& s, const char* which) {
  if (s.x.size() != s.value.size())
    throw InputError("", 0, which, "distance and values differ in length");
  if (s.x.size() < 2) throw InputError("", 0, which, "needs at least two samples");
  const double dx = (s.x.back() - s.x.front()) / double(s.x.size() - 1);
  if (!(dx > 0) || !std::isfinite(dx)) throw InputError("", 0, which, "distance must increase");
  for (std::size_t i = 1; i < s.x.size(); ++i)
    if (std::abs(s.x[i] - s.x[i - 1] - dx) > 0.01 * dx)
      throw InputError("", 0, which,
                       fmt::format("distance grid not uniform at x = {:.6g} m (step {:.6g} m, mean {:.6g} m)", s.x[i],
                                   s.x[i] - s.x[i - 1], dx));
  return dx;
}

// A reference needs only an increasing distance (it is interpolated).
void check_increasing(const DistanceSeries& s, const char* which) {
  if (s.x.size() != s.value.size())
    throw InputError("", 0, which, "distance and values differ in length");
  if (s.x.size() < 2) throw InputError("", 0, which, "needs at least two samples");
  for (std::size_t i = 1; i < s.x.size(); ++i)
    if (!(s.x[i] > s.x[i - 1]))
      throw InputError("", 0, which, fmt::format("distance does not increase at x = {:.6g} m (sample {})", s.x[i], i));
}

// Pearson correlation of the window a (already centred, sum of squares aa)
// with b[0 .. a.size()).
double window_correlation(std::span<const double> a, double aa, const double* b) {
  const std::size_t n = a.size();
  double sb = 0, sbb = 0, sab = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sb += b[i];
    sbb += b[i] * b[i];
    sab += a[i] * b[i];
  }
  const double vb = sbb - sb * sb / double(n);
  if (!(aa > 0) || !(vb > 1e-300)) return 0.0;
  return sab / std::sqrt(aa * vb);
}

struct ShiftFit {
  std::vector<double> c;
  double rms = 0, max = 0;
};

double eval_poly(const std::vector<double>& c, double u) {
  double s = 0;
  for (std::size_t k = c.size(); k-- > 0;) s = s * u + c[k];
  return s;
}

// Least squares of the used windows' lags against u = (centre − mid)/scale.
ShiftFit fit_shift(std::vector<WindowLag>& w, int degree, double mid, double scale) {
  std::vector<const WindowLag*> used;
  for (const auto& v : w)
    if (v.status == WindowStatus::used) used.push_back(&v);
  const int n = int(used.size());
  Eigen::MatrixXd A(n, degree + 1);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    const double u = (used[std::size_t(i)]->centre - mid) / scale;
    double p = 1;
    for (int k = 0; k <= degree; ++k, p *= u) A(i, k) = p;
    b(i) = used[std::size_t(i)]->lag;
  }
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
  ShiftFit f;
  f.c.assign(c.data(), c.data() + c.size());
  double ss = 0;
  for (auto& v : w) {
    v.residual = 0;
    if (v.status != WindowStatus::used && v.status != WindowStatus::outlier) continue;
    v.residual = v.lag - eval_poly(f.c, (v.centre - mid) / scale);
    if (v.status != WindowStatus::used) continue;
    ss += v.residual * v.residual;
    f.max = std::max(f.max, std::abs(v.residual));
  }
  f.rms = n > 0 ? std::sqrt(ss / n) : 0.0;
  return f;
}

std::size_t count_used(const std::vector<WindowLag>& w) {
  return std::size_t(std::count_if(w.begin(), w.end(), [](const WindowLag& v) { return v.status == WindowStatus::used; }));
}

}  // namespace

const char* window_status_name(WindowStatus s) {
  switch (s) {
    case WindowStatus::used: return "used";
    case WindowStatus::weak: return "weak";
    case WindowStatus::at_limit: return "at_limit";
    case WindowStatus::flat: return "flat";
    case WindowStatus::outlier: return "outlier";
  }
  return "?";
}

double PositionRefinement::shift(double x) const {
  if (coefficients.empty()) return 0.0;
  const double xc = std::clamp(x, x_lo, x_hi);
  return eval_poly(coefficients, (xc - x_mid) / x_scale);
}

double normalised_correlation(std::span<const double> a, std::span<const double> b, long lag) {
  // Overlap: a[i] with b[i + lag].
  const long na = long(a.size()), nb = long(b.size());
  const long i0 = std::max(0L, -lag), i1 = std::min(na, nb - lag);
  if (i1 - i0 < 2) return 0.0;
  const std::size_t n = std::size_t(i1 - i0);
  double ma = 0, mb = 0;
  for (long i = i0; i < i1; ++i) {
    ma += a[std::size_t(i)];
    mb += b[std::size_t(i + lag)];
  }
  ma /= double(n);
  mb /= double(n);
  double sab = 0, saa = 0, sbb = 0;
  for (long i = i0; i < i1; ++i) {
    const double da = a[std::size_t(i)] - ma, db = b[std::size_t(i + lag)] - mb;
    sab += da * db;
    saa += da * da;
    sbb += db * db;
  }
  if (!(saa > 0) || !(sbb > 0)) return 0.0;
  return sab / std::sqrt(saa * sbb);
}

namespace {

// The options' ranges, checked before any work (dx: the run's grid step, m).
void check_refine_options(const RefineOptions& o, double dx) {
  if (o.degree < 0 || o.degree > 12) throw InputError("", 0, "degree", "shift polynomial degree must be 0 to 12");
  if (!(o.max_lag >= dx) || !std::isfinite(o.max_lag))
    throw InputError("", 0, "max_lag", fmt::format("max lag {:.6g} m must be at least one sample ({:.6g} m)", o.max_lag, dx));
  if (!(o.window >= 8 * dx) || !std::isfinite(o.window))
    throw InputError("", 0, "window", fmt::format("window {:.6g} m must hold at least 8 samples ({:.6g} m)", o.window, 8 * dx));
  if (!(o.step >= 0) || !std::isfinite(o.step)) throw InputError("", 0, "step", "window step must be positive");
  if (!(o.min_correlation >= -1 && o.min_correlation <= 1))
    throw InputError("", 0, "min_correlation", "minimum correlation must lie in [-1, 1]");
  if (!(o.outlier_sigma >= 0)) throw InputError("", 0, "outlier_sigma", "outlier gate must be positive (0: none)");

}

// One window's lag: the reference's window `ref` (a.size() samples) against
// the run `run_values` around it (a.size() + 2K samples), the correlation
// at each of the 2K + 1 lags, its peak refined by a parabola through its
// neighbours (dx: m per sample), and the window's status. a, b and rho are
// the caller's buffers, reused.
void window_lag(WindowLag& wl, const double* ref, const double* run_values, long K, double dx, double min_correlation,
                std::vector<double>& a, std::vector<double>& b, std::vector<double>& rho) {
  const std::size_t wn = a.size();
  double ma = 0;
  for (std::size_t i = 0; i < wn; ++i) ma += a[i] = ref[i];
  ma /= double(wn);
  double aa = 0;
  for (double& v : a) {
    v -= ma;
    aa += v * v;
  }
  // The run around the window, less its mean (keeps the sums small).
  double mb = 0;
  for (std::size_t i = 0; i < b.size(); ++i) mb += b[i] = run_values[i];
  mb /= double(b.size());
  for (double& v : b) v -= mb;
  for (long k = -K; k <= K; ++k) rho[std::size_t(k + K)] = window_correlation(a, aa, b.data() + (k + K));
  const std::size_t kp = std::size_t(std::max_element(rho.begin(), rho.end()) - rho.begin());
  wl.correlation = rho[kp];
  double delta = 0;
  if (kp > 0 && kp + 1 < rho.size()) {
    const double rm = rho[kp - 1], r0 = rho[kp], rp = rho[kp + 1];
    const double den = rm - 2 * r0 + rp;
    if (den < 0) delta = std::clamp(0.5 * (rm - rp) / den, -0.5, 0.5);
  }
  wl.lag = (double(long(kp) - K) + delta) * dx;
  if (!(aa > 0) || rho[kp] == 0.0)
    wl.status = WindowStatus::flat;
  else if (wl.correlation < min_correlation)
    wl.status = WindowStatus::weak;
  else if (kp == 0 || kp + 1 == rho.size())
    wl.status = WindowStatus::at_limit;
  else
    wl.status = WindowStatus::used;
}

}  // namespace

PositionRefinement refine_position(const DistanceSeries& run, const DistanceSeries& reference,
                                   const RefineOptions& o) {
  const double dx = grid_step(run, "run");
  check_increasing(reference, "reference");
  check_refine_options(o, dx);

  const std::size_t n = run.x.size();
  const double x0 = run.x.front();
  // Reference on the run's grid, valid on run indices [ia, ib].
  const double r_lo = reference.x.front(), r_hi = reference.x.back();
  const long ia = std::max(0L, long(std::ceil((r_lo - x0) / dx - 1e-9)));
  const long ib = std::min(long(n) - 1, long(std::floor((r_hi - x0) / dx + 1e-9)));
  if (ib - ia < 8) throw InputError("", 0, "reference", "the run and the reference share no span of distance");
  std::vector<double> grid(std::size_t(ib - ia + 1));
  for (std::size_t i = 0; i < grid.size(); ++i) grid[i] = x0 + double(long(i) + ia) * dx;
  const std::vector<double> ref_on = interpolate_linear(reference.x, reference.value, grid);

  const long h = std::max(4L, long(std::lround(0.5 * o.window / dx)));
  const long K = std::max(1L, long(std::floor(o.max_lag / dx + 1e-9)));
  const long lo_c = std::max(ia + h, h + K), hi_c = std::min(ib - h, long(n) - 1 - h - K);
  if (hi_c < lo_c)
    throw InputError("", 0, "window",
                     fmt::format("window {:.6g} m plus twice the max lag {:.6g} m is longer than the common span {:.6g} m",
                                 o.window, o.max_lag, double(ib - ia) * dx));
  const long st = std::max(1L, long(std::lround((o.step > 0 ? o.step : 0.5 * o.window) / dx)));
  const long m = (hi_c - lo_c) / st + 1;
  const long first = lo_c + (hi_c - lo_c - (m - 1) * st) / 2;

  PositionRefinement out;
  out.degree = o.degree;
  const std::size_t wn = std::size_t(2 * h + 1);
  std::vector<double> a(wn), b(wn + std::size_t(2 * K)), rho(std::size_t(2 * K + 1));
  for (long w = 0; w < m; ++w) {
    const long c = first + w * st;
    WindowLag wl;
    wl.centre = x0 + double(c) * dx;
    window_lag(wl, ref_on.data() + (c - h - ia), run.value.data() + (c - h - K), K, dx, o.min_correlation, a, b, rho);
    out.windows.push_back(wl);
  }

  const std::size_t need = std::size_t(o.degree) + 2;
  auto too_few = [&](const char* when) {
    std::size_t weak = 0, limit = 0, flat = 0, outl = 0;
    for (const auto& v : out.windows) {
      weak += v.status == WindowStatus::weak;
      limit += v.status == WindowStatus::at_limit;
      flat += v.status == WindowStatus::flat;
      outl += v.status == WindowStatus::outlier;
    }
    return fmt::format("the run does not correlate with the reference{}: {} of {} windows kept, {} needed for a "
                       "degree-{} shift ({} below correlation {}, {} peaked at the ±{:.6g} m lag limit, {} flat, {} "
                       "outliers)",
                       when, count_used(out.windows), out.windows.size(), need, o.degree, weak, o.min_correlation,
                       limit, o.max_lag, flat, outl);
  };
  auto give_up = [&](const std::string& why) {
    if (o.require) throw InputError("", 0, "reference", why);
    out.note = why;
    out.refined = false;
    out.series = run;
    out.series.dx = dx;
    out.windows_used = count_used(out.windows);
    out.correlation_before = out.correlation_after = normalised_correlation(
        ref_on, std::span<const double>(run.value).subspan(std::size_t(ia), grid.size()), 0);
    return out;
  };
  if (count_used(out.windows) < need) return give_up(too_few(""));

  // The polynomial's domain: the kept centres ± half a window.
  auto set_domain = [&] {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& v : out.windows)
      if (v.status == WindowStatus::used) {
        lo = std::min(lo, v.centre);
        hi = std::max(hi, v.centre);
      }
    out.x_lo = std::max(x0, lo - double(h) * dx);
    out.x_hi = std::min(run.x.back(), hi + double(h) * dx);
    out.x_mid = 0.5 * (out.x_lo + out.x_hi);
    out.x_scale = out.x_hi > out.x_lo ? 0.5 * (out.x_hi - out.x_lo) : 1.0;
  };
  set_domain();
  ShiftFit f = fit_shift(out.windows, o.degree, out.x_mid, out.x_scale);
  if (o.outlier_sigma > 0) {
    std::vector<double> res;
    for (const auto& v : out.windows)
      if (v.status == WindowStatus::used) res.push_back(std::abs(v.residual));
    std::nth_element(res.begin(), res.begin() + std::ptrdiff_t(res.size() / 2), res.end());
    const double gate = std::max(o.outlier_sigma * 1.4826 * res[res.size() / 2], 0.1 * dx);
    bool dropped = false;
    for (auto& v : out.windows)
      if (v.status == WindowStatus::used && std::abs(v.residual) > gate) {
        v.status = WindowStatus::outlier;
        dropped = true;
      }
    if (dropped) {
      if (count_used(out.windows) < need) return give_up(too_few(" after dropping outliers"));
      set_domain();
      f = fit_shift(out.windows, o.degree, out.x_mid, out.x_scale);
    }
  }
  out.coefficients = f.c;
  out.rms_residual = f.rms;
  out.max_residual = f.max;
  out.windows_used = count_used(out.windows);
  out.refined = true;

  // Resample the run at x + s(x) on its own grid.
  out.series.dx = dx;
  std::size_t j_first = n;
  for (std::size_t i = 0; i < n; ++i) {
    const double q = run.x[i] + out.shift(run.x[i]);
    const double pos = (q - x0) / dx;
    if (pos < -1e-9 || pos > double(n - 1) + 1e-9) continue;
    if (j_first == n) j_first = i;
    const std::size_t k = std::min(std::size_t(std::max(0.0, pos)), n - 2);
    const double u = std::clamp(pos - double(k), 0.0, 1.0);
    out.series.x.push_back(x0 + double(i) * dx);
    out.series.value.push_back(run.value[k] + u * (run.value[k + 1] - run.value[k]));
  }
  if (out.series.x.size() < 2) return give_up("the fitted shift moves the whole run outside its own span");
  // Correlations over the span shared by the reference, the run and the result.
  const long lo = std::max(ia, long(j_first)), hi = std::min(ib, long(j_first + out.series.x.size()) - 1);
  if (hi - lo >= 2) {
    const std::size_t len = std::size_t(hi - lo + 1);
    const std::span<const double> ref_part = std::span<const double>(ref_on).subspan(std::size_t(lo - ia), len);
    out.correlation_before =
        normalised_correlation(ref_part, std::span<const double>(run.value).subspan(std::size_t(lo), len), 0);
    out.correlation_after = normalised_correlation(
        ref_part, std::span<const double>(out.series.value).subspan(std::size_t(lo) - j_first, len), 0);
  }
  return out;
}

}  // namespace roughride
