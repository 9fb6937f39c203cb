#include "roughride/signal/align.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "roughride/error.hpp"
#include "roughride/limits.hpp"
#include "roughride/signal/position_refine.hpp"
#include "roughride/signal/resample.hpp"

namespace roughride {
namespace {

std::vector<double> times(const Sampling& s, std::size_t n) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = s.t0 + double(i) / s.fs;
  return t;
}

std::vector<double> slice(std::span<const double> v, std::size_t begin, std::size_t end) {
  return {v.begin() + std::ptrdiff_t(begin), v.begin() + std::ptrdiff_t(end)};
}

void check_columns(const AlignSource& a, const AlignSource& b) {
  if (a.columns.size() != b.columns.size())
    throw InputError("", 0, "--sim-column",
                     fmt::format("{} simulated columns for {} measured ones", b.columns.size(), a.columns.size()));
  for (const AlignSource* s : {&a, &b})
    for (const auto& c : s->columns)
      if (c.size() != s->rows) throw InputError(s->name, 0, "", "columns of different lengths");
}

const Sampling& need_sampling(const AlignSource& s) {
  if (!s.sampling) throw InputError(s.name, 0, "t", "no time base: give a 't' column or --rate");
  return *s.sampling;
}

AlignedSignals by_distance(const AlignSource& m, const AlignSource& s, double dx) {
  for (const AlignSource* src : {&m, &s}) {
    if (src->x.size() != src->rows || src->rows < 2)
      throw InputError(src->name, 0, "x", "distance alignment needs an 'x' column with at least two rows");
    for (std::size_t i = 1; i < src->x.size(); ++i)
      if (!(src->x[i] > src->x[i - 1])) throw InputError(src->name, 0, "x", "distance column 'x' must increase");
  }
  const auto& xm = m.x;
  const auto& xs = s.x;
  const double lo = std::max(xm.front(), xs.front()), hi = std::min(xm.back(), xs.back());
  if (!(hi > lo)) throw InputError("", 0, "--align", "the two files cover no common distance");
  const double step = dx > 0 ? dx : (xm.back() - xm.front()) / double(xm.size() - 1);
  AlignedSignals r;
  check_sample_count(std::floor((hi - lo) / step + 1e-9) + 1,
                     fmt::format("{:g} m of overlap at a step of {:g} m", hi - lo, step), "", 0, "--dx");
  const std::size_t n = std::size_t(std::floor((hi - lo) / step + 1e-9)) + 1;
  r.base.resize(n);
  for (std::size_t i = 0; i < n; ++i) r.base[i] = lo + double(i) * step;
  r.base_rate = 1.0 / step;
  r.base_name = "x";
  for (std::size_t c = 0; c < m.columns.size(); ++c) {
    r.measured.push_back(interpolate_linear(xm, m.columns[c], r.base));
    r.simulated.push_back(interpolate_linear(xs, s.columns[c], r.base));
  }
  r.notes.push_back(
      fmt::format("aligned by distance: both interpolated (linear) onto x = {:.3f} .. {:.3f} m, step {:.4g} m", lo, hi,
                  step));
  r.measured_begin = std::size_t(std::lower_bound(xm.begin(), xm.end(), lo) - xm.begin());
  r.measured_end = std::size_t(std::upper_bound(xm.begin(), xm.end(), hi) - xm.begin());
  r.simulated_begin = std::size_t(std::lower_bound(xs.begin(), xs.end(), lo) - xs.begin());
  r.simulated_end = std::size_t(std::upper_bound(xs.begin(), xs.end(), hi) - xs.begin());
  return r;
}

AlignedSignals by_time(const AlignSource& m, const AlignSource& s, bool sample_by_sample) {
  const Sampling& ms = need_sampling(m);
  const Sampling& ss = need_sampling(s);
  const std::vector<double> tm = times(ms, m.rows), ts = times(ss, s.rows);
  AlignedSignals r;
  r.base_rate = ms.fs;
  r.base_name = "t";
  const bool same_base =
      m.rows == s.rows && std::abs(ms.fs / ss.fs - 1) < 1e-9 && std::abs(ms.t0 - ss.t0) < 1e-6 / ms.fs;
  if (sample_by_sample || same_base) {
    const std::size_t n = std::min(m.rows, s.rows);
    if (m.rows != s.rows) r.notes.push_back(fmt::format("compared sample by sample over the first {} samples", n));
    if (std::abs(ms.fs / ss.fs - 1) > 1e-9)
      r.notes.push_back(fmt::format("sample by sample although the rates differ ({:g} and {:g} Hz)", ms.fs, ss.fs));
    r.base.assign(tm.begin(), tm.begin() + std::ptrdiff_t(n));
    r.measured_end = r.simulated_end = n;
    for (std::size_t c = 0; c < m.columns.size(); ++c) {
      r.measured.push_back(slice(m.columns[c], 0, n));
      r.simulated.push_back(slice(s.columns[c], 0, n));
    }
    return r;
  }
  const double lo = std::max(tm.front(), ts.front()), hi = std::min(tm.back(), ts.back());
  if (!(hi > lo)) throw InputError("", 0, "--align", "the two files cover no common time span");
  r.measured_begin = std::size_t(std::lower_bound(tm.begin(), tm.end(), lo - 1e-9 / ms.fs) - tm.begin());
  r.measured_end = std::size_t(std::upper_bound(tm.begin(), tm.end(), hi + 1e-9 / ms.fs) - tm.begin());
  r.simulated_begin = std::size_t(std::lower_bound(ts.begin(), ts.end(), lo - 1e-9 / ss.fs) - ts.begin());
  r.simulated_end = std::size_t(std::upper_bound(ts.begin(), ts.end(), hi + 1e-9 / ss.fs) - ts.begin());
  r.base = slice(tm, r.measured_begin, r.measured_end);
  for (std::size_t c = 0; c < m.columns.size(); ++c) {
    r.measured.push_back(slice(m.columns[c], r.measured_begin, r.measured_end));
    r.simulated.push_back(interpolate_linear(ts, s.columns[c], r.base));
  }
  r.notes.push_back(fmt::format("time bases differ (measured {:g} Hz from {:g} s, {} samples; simulated {:g} Hz from {:g} "
                                "s, {} samples): simulated resampled (linear) onto the measured times {:.4g} .. {:.4g} s",
                                ms.fs, ms.t0, m.rows, ss.fs, ss.t0, s.rows, lo, hi));
  return r;
}

}  // namespace

Abscissa table_abscissa(const CsvTable& table, std::optional<double> rate) {
  if (rate || !time_column_name(table).empty() || table.find("x") < 0) return {table_sampling(table, rate), "t"};
  const auto& x = table.column("x");
  if (x.size() < 2) throw InputError(table.source, 0, "x", "need at least two samples");
  const double mean_dx = (x.back() - x.front()) / double(x.size() - 1);
  for (std::size_t i = 1; i < x.size(); ++i) {
    const double d = x[i] - x[i - 1];
    if (!(d > 0) || std::abs(d - mean_dx) > 0.01 * mean_dx)
      throw InputError(table.source, table.lines[i], "x",
                       fmt::format("the distance column (no time column) is not uniformly spaced ({} after {}, mean "
                                   "step {}); give --rate, or resample it first",
                                   x[i], x[i - 1], mean_dx));
  }
  Abscissa a;
  a.sampling.fs = 1.0 / mean_dx;
  a.sampling.t0 = x.front();
  a.sampling.from_time_column = false;
  a.name = "x";
  return a;
}

Alignment parse_alignment(const std::string& text, const std::string& option) {
  if (text == "time") return Alignment::time;
  if (text == "distance") return Alignment::distance;
  if (text == "samples") return Alignment::samples;
  throw InputError("", 0, option, fmt::format("unknown alignment '{}' (time, distance or samples)", text));
}

AlignedSignals align_signals(const AlignSource& measured, const AlignSource& simulated, Alignment how, double dx) {
  check_columns(measured, simulated);
  if (how == Alignment::distance) return by_distance(measured, simulated, dx);
  AlignedSignals r = by_time(measured, simulated, how == Alignment::samples);
  return r;
}

RecordLag record_lag(std::span<const double> a, std::span<const double> b, long max_lag) {
  const long shorter = long(std::min(a.size(), b.size()));
  if (shorter < 8) throw InputError("", 0, "max_lag", fmt::format("records of {} samples are too short to correlate", shorter));
  if (max_lag < 1) throw InputError("", 0, "max_lag", "the largest lag searched must be at least one sample");
  // The overlap a[i]·b[i + k] has min(na, nb − k) − max(0, −k) samples.
  const long na = long(a.size()), nb = long(b.size());
  // No lag beyond the records' lengths overlaps them at all: the search
  // (and the loops below) is bounded by the data, not by the argument.
  max_lag = std::min(max_lag, na + nb);
  const auto overlap = [&](long k) { return std::min(na, nb - k) - std::max(0L, -k); };
  long lo = -max_lag, hi = max_lag;
  while (lo < 0 && overlap(lo) < shorter / 2) ++lo;
  while (hi > 0 && overlap(hi) < shorter / 2) --hi;
  std::vector<double> rho(std::size_t(hi - lo + 1));
  for (long k = lo; k <= hi; ++k) rho[std::size_t(k - lo)] = normalised_correlation(a, b, k);
  const std::size_t p = std::size_t(std::max_element(rho.begin(), rho.end()) - rho.begin());
  RecordLag out;
  out.correlation = rho[p];
  out.at_limit = p == 0 || p + 1 == rho.size();
  double delta = 0;
  if (!out.at_limit) {
    const double rm = rho[p - 1], r0 = rho[p], rp = rho[p + 1], den = rm - 2 * r0 + rp;
    if (den < 0) delta = std::clamp(0.5 * (rm - rp) / den, -0.5, 0.5);
  }
  out.lag = double(long(p) + lo) + delta;
  return out;
}

}  // namespace roughride
