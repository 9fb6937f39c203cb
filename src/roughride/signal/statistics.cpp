#include "roughride/signal/statistics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace roughride {

RunningStatistics::Moments RunningStatistics::block_moments(const double* x, std::size_t count) {
  Moments b;
  b.n = double(count);
  double sum = 0, sum_sq = 0, lo = x[0], hi = x[0];
  for (std::size_t i = 0; i < count; ++i) {
    sum += x[i];
    sum_sq += x[i] * x[i];
    lo = std::min(lo, x[i]);
    hi = std::max(hi, x[i]);
  }
  b.mean = sum / b.n;
  double m2 = 0, m3 = 0, m4 = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const double d = x[i] - b.mean, d2 = d * d;
    m2 += d2;
    m3 += d2 * d;
    m4 += d2 * d2;
  }
  b.m2 = m2, b.m3 = m3, b.m4 = m4;
  b.sum_sq = sum_sq, b.min = lo, b.max = hi;
  return b;
}

void RunningStatistics::merge(Moments& a, const Moments& b) {
  if (b.n == 0) return;
  if (a.n == 0) {
    a = b;
    return;
  }
  // Central moment sums of the union of two parts (Pébay 2008, eqs. 3.1 to
  // 3.3, with δ the difference of the parts' means).
  const double na = a.n, nb = b.n, n = na + nb, d = b.mean - a.mean, dn = d / n;
  const double m2 = a.m2 + b.m2 + d * dn * na * nb;
  const double m3 = a.m3 + b.m3 + d * dn * dn * na * nb * (na - nb) + 3 * dn * (na * b.m2 - nb * a.m2);
  const double m4 = a.m4 + b.m4 + d * dn * dn * dn * na * nb * (na * na - na * nb + nb * nb) +
                    6 * dn * dn * (na * na * b.m2 + nb * nb * a.m2) + 4 * dn * (na * b.m3 - nb * a.m3);
  a.mean += dn * nb;
  a.m2 = m2, a.m3 = m3, a.m4 = m4;
  a.n = n;
  a.sum_sq += b.sum_sq;
  a.min = std::min(a.min, b.min);
  a.max = std::max(a.max, b.max);
}

void RunningStatistics::flush() {
  merge(total_, block_moments(block_, fill_));
  fill_ = 0;
}

Statistics RunningStatistics::result() const {
  Moments m = total_;
  if (fill_ > 0) merge(m, block_moments(block_, fill_));
  Statistics s;
  s.count = std::size_t(m.n);
  if (s.count == 0) return s;
  const double n = m.n;
  s.mean = m.mean;
  s.variance = m.m2 / n;
  s.std = s.rq = std::sqrt(s.variance);
  s.rms = std::sqrt(m.sum_sq / n);
  s.skewness = m.m2 > 0 ? std::sqrt(n) * m.m3 / std::pow(m.m2, 1.5) : 0.0;
  s.kurtosis = m.m2 > 0 ? n * m.m4 / (m.m2 * m.m2) : 0.0;
  // Ra is not available in one pass without the samples; for a Gaussian it is
  // sqrt(2/pi)·Rq. Callers that need it exactly use compute_statistics().
  s.ra = std::sqrt(2.0 / M_PI) * s.rq;
  s.min = m.min;
  s.max = m.max;
  s.range = m.max - m.min;
  return s;
}

Statistics compute_statistics(std::span<const double> x) {
  RunningStatistics acc;
  for (double v : x) acc.add(v);
  Statistics s = acc.result();
  if (x.empty()) return s;
  double sum_abs = 0;
  for (double v : x) sum_abs += std::abs(v - s.mean);
  s.ra = sum_abs / double(x.size());
  return s;
}

std::span<const StatisticsField> statistics_fields() {
  static const std::array<StatisticsField, 10> fields = {{{"mean", "mean", &Statistics::mean},
                                                           {"ra", "Ra", &Statistics::ra},
                                                           {"rq", "Rq (std)", &Statistics::rq},
                                                           {"variance", "variance", &Statistics::variance},
                                                           {"rms", "RMS", &Statistics::rms},
                                                           {"skewness", "skewness", &Statistics::skewness},
                                                           {"kurtosis", "kurtosis", &Statistics::kurtosis},
                                                           {"min", "min", &Statistics::min},
                                                           {"max", "max", &Statistics::max},
                                                           {"range", "range", &Statistics::range}}};
  return fields;
}

Statistics percent_difference(const Statistics& reference, const Statistics& value, bool near_zero_rule) {
  Statistics d = value;
  // A percentage of a number near zero says nothing (a mean of −0.0009 m/s²
  // beside an r.m.s. of 1.2 would differ by "−839 %"): the location figures
  // (mean, min, max) count as near zero below 5 % of the reference's r.m.s.,
  // the skewness below 0.05 in size.
  const double scale = std::abs(reference.rms);
  for (const auto& f : statistics_fields()) {
    const double r = reference.*f.member;
    const bool location = f.member == &Statistics::mean || f.member == &Statistics::min || f.member == &Statistics::max;
    const double near_zero =
        !near_zero_rule ? 0.0 : location ? 0.05 * scale : f.member == &Statistics::skewness ? 0.05 : 0.0;
    d.*f.member = std::abs(r) > near_zero && r != 0 ? 100.0 * (value.*f.member - r) / std::abs(r)
                                                     : std::numeric_limits<double>::quiet_NaN();
  }
  d.std = value.std;
  return d;
}

}  // namespace roughride
