#include "roughride/signal/statistics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace roughride {

void RunningStatistics::add(double x) {
  // One-pass update of the central moments up to the fourth (Pébay 2008).
  const std::size_t n1 = n_;
  ++n_;
  const double n = double(n_);
  const double delta = x - mean_;
  const double delta_n = delta / n;
  const double delta_n2 = delta_n * delta_n;
  const double term1 = delta * delta_n * double(n1);
  mean_ += delta_n;
  m4_ += term1 * delta_n2 * (n * n - 3 * n + 3) + 6 * delta_n2 * m2_ - 4 * delta_n * m3_;
  m3_ += term1 * delta_n * (n - 2) - 3 * delta_n * m2_;
  m2_ += term1;
  sum_sq_ += x * x;
  if (n1 == 0) {
    min_ = max_ = x;
  } else {
    min_ = std::min(min_, x);
    max_ = std::max(max_, x);
  }
}

Statistics RunningStatistics::result() const {
  Statistics s;
  s.count = n_;
  if (n_ == 0) return s;
  const double n = double(n_);
  s.mean = mean_;
  s.variance = m2_ / n;
  s.std = s.rq = std::sqrt(s.variance);
  s.rms = std::sqrt(sum_sq_ / n);
  s.skewness = m2_ > 0 ? std::sqrt(n) * m3_ / std::pow(m2_, 1.5) : 0.0;
  s.kurtosis = m2_ > 0 ? n * m4_ / (m2_ * m2_) : 0.0;
  // Ra is not available in one pass without the samples; for a Gaussian it is
  // sqrt(2/pi)·Rq. Callers that need it exactly use compute_statistics().
  s.ra = std::sqrt(2.0 / M_PI) * s.rq;
  s.min = min_;
  s.max = max_;
  s.range = max_ - min_;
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

Statistics percent_difference(const Statistics& reference, const Statistics& value) {
  Statistics d = value;
  for (const auto& f : statistics_fields()) {
    const double r = reference.*f.member;
    d.*f.member = r != 0 ? 100.0 * (value.*f.member - r) / std::abs(r) : std::numeric_limits<double>::quiet_NaN();
  }
  d.std = value.std;
  return d;
}

}  // namespace roughride
