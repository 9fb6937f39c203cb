#include "roughride/signal/density.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "roughride/error.hpp"
#include "roughride/limits.hpp"
#include "roughride/signal/statistics.hpp"

namespace roughride {

DensityBins shared_bins(std::span<const std::span<const double>> signals, std::size_t bins,
                        std::optional<std::pair<double, double>> range) {
  check_sample_count(double(bins), "a histogram of " + std::to_string(bins) + " bins", "", 0, "--bins");
  std::size_t total = 0;
  for (const auto& s : signals) {
    if (s.size() < 2) throw InputError("", 0, "", "a density needs at least two samples");
    total += s.size();
  }
  if (total == 0) throw InputError("", 0, "", "a density needs at least two samples");
  DensityBins b;
  if (range) {
    if (!(std::isfinite(range->first) && std::isfinite(range->second) && range->second > range->first))
      throw InputError("", 0, "--range", fmt::format("range {}:{} must be LO:HI with LO < HI", range->first,
                                                     range->second));
    b.lo = range->first;
    b.hi = range->second;
  } else {
    b.lo = signals[0][0];
    b.hi = b.lo;
    for (const auto& s : signals) {
      const auto [mn, mx] = std::minmax_element(s.begin(), s.end());
      b.lo = std::min(b.lo, *mn);
      b.hi = std::max(b.hi, *mx);
    }
  }
  if (!(b.hi > b.lo)) {
    b.count = 1;
    return b;
  }
  if (bins > 0) {
    b.count = bins;
    return b;
  }
  // Freedman–Diaconis on the pooled samples.
  std::vector<double> pooled;
  pooled.reserve(total);
  for (const auto& s : signals) pooled.insert(pooled.end(), s.begin(), s.end());
  const double n = double(pooled.size());
  const auto q = [&](double p) {
    const auto it = pooled.begin() + std::ptrdiff_t(std::lround(p * (n - 1)));
    std::nth_element(pooled.begin(), it, pooled.end());
    return *it;
  };
  const double iqr = q(0.75) - q(0.25);
  const double h = 2.0 * iqr * std::cbrt(1.0 / n);
  b.count = h > 0 ? std::size_t(std::ceil((b.hi - b.lo) / h)) : 10;
  b.count = std::clamp<std::size_t>(b.count, 10, 200);
  return b;
}

DensityEstimate probability_density(std::span<const double> x, const DensityBins& bins) {
  if (x.size() < 2) throw InputError("", 0, "", "a density needs at least two samples");
  if (bins.count == 0) throw InputError("", 0, "--bins", "a density needs at least one bin");
  std::vector<double> s(x.begin(), x.end());
  std::sort(s.begin(), s.end());
  const Statistics st = compute_statistics(x);
  DensityEstimate d;
  d.mean = st.mean;
  d.std = st.std;
  const double lo = bins.lo, hi = bins.hi;
  const std::size_t nb = hi > lo ? bins.count : 1;
  const double n = double(s.size());
  const double width = hi > lo ? (hi - lo) / double(nb) : 1.0;
  d.bin_width = width;
  std::vector<double> count(nb, 0.0);
  std::size_t outside = 0;
  for (double v : s) {
    if (hi > lo && (v < lo || v > hi)) {
      ++outside;
      continue;
    }
    if (!(hi > lo) && v != lo) {
      ++outside;
      continue;
    }
    const std::size_t b = hi > lo ? std::size_t((v - lo) / width) : 0;
    count[std::min(b, nb - 1)] += 1;
  }
  d.outside = double(outside) / n;
  const double sq2 = std::sqrt(2.0);
  d.x.reserve(nb);
  for (std::size_t b = 0; b < nb; ++b) {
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

DensityEstimate probability_density(std::span<const double> x, std::size_t bins) {
  if (x.size() < 2) throw InputError("", 0, "", "a density needs at least two samples");
  const std::span<const double> one[] = {x};
  return probability_density(x, shared_bins(one, bins));
}

}  // namespace roughride
