#include "roughride/signal/density.hpp"

#include <algorithm>
#include <cmath>

#include "roughride/error.hpp"
#include "roughride/limits.hpp"
#include "roughride/signal/statistics.hpp"

namespace roughride {

DensityEstimate probability_density(std::span<const double> x, std::size_t bins) {
  if (x.size() < 2) throw InputError("", 0, "", "a density needs at least two samples");
  check_sample_count(double(bins), "a histogram of " + std::to_string(bins) + " bins", "", 0, "--bins");
  std::vector<double> s(x.begin(), x.end());
  std::sort(s.begin(), s.end());
  const Statistics st = compute_statistics(x);
  DensityEstimate d;
  d.mean = st.mean;
  d.std = st.std;
  const double lo = s.front(), hi = s.back();
  const double n = double(s.size());
  if (!(hi > lo)) {
    bins = 1;
  } else if (bins == 0) {
    const auto q = [&](double p) { return s[std::size_t(std::lround(p * (n - 1)))]; };
    const double iqr = q(0.75) - q(0.25);
    const double h = 2.0 * iqr * std::cbrt(1.0 / n);
    bins = h > 0 ? std::size_t(std::ceil((hi - lo) / h)) : 10;
    bins = std::clamp<std::size_t>(bins, 10, 200);
  }
  const double width = hi > lo ? (hi - lo) / double(bins) : 1.0;
  d.bin_width = width;
  std::vector<double> count(bins, 0.0);
  for (double v : s) {
    std::size_t b = hi > lo ? std::size_t((v - lo) / width) : 0;
    count[std::min(b, bins - 1)] += 1;
  }
  const double sq2 = std::sqrt(2.0);
  for (std::size_t b = 0; b < bins; ++b) {
    const double c = hi > lo ? lo + (double(b) + 0.5) * width : lo;
    d.x.push_back(c);
    d.density.push_back(count[b] / (n * width));
    if (d.std > 0) {
      const double u = (c - d.mean) / d.std;
      d.gaussian.push_back(std::exp(-0.5 * u * u) / (d.std * std::sqrt(2 * M_PI)));
      d.gaussian_cdf.push_back(0.5 * std::erfc(-u / sq2));
    } else {
      d.gaussian.push_back(0.0);
      d.gaussian_cdf.push_back(c >= d.mean ? 1.0 : 0.0);
    }
    d.cdf.push_back(double(std::upper_bound(s.begin(), s.end(), c) - s.begin()) / n);
    d.max_cdf_difference = std::max(d.max_cdf_difference, std::abs(d.cdf.back() - d.gaussian_cdf.back()));
  }
  return d;
}

}  // namespace roughride
