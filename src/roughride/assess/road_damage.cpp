#include "roughride/assess/road_damage.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "roughride/error.hpp"

namespace roughride {

namespace {
// x^n for x >= 0; integer exponents by multiplication (the default 4 is the
// hot path and std::pow is much slower than two squarings).
inline double power(double x, double n) {
  if (n == 4.0) {
    const double x2 = x * x;
    return x2 * x2;
  }
  if (n == 2.0) return x * x;
  return std::pow(x, n);
}
}  // namespace

RoadDamageAccumulator::RoadDamageAccumulator(double static_load_N, const RoadDamageOptions& options)
    : static_(static_load_N), n_exp_(options.exponent), ref_(options.reference_axle_load_N),
      dynamic_(options.force_is_dynamic) {
  if (!(static_load_N > 0) || !std::isfinite(static_load_N))
    throw InputError("", 0, "static_load", "static load must be a positive number of newtons");
  if (!(options.exponent > 0) || !std::isfinite(options.exponent))
    throw InputError("", 0, "exponent", "damage-law exponent must be positive");
  if (!(options.reference_axle_load_N > 0) || !std::isfinite(options.reference_axle_load_N))
    throw InputError("", 0, "reference_axle_load", "reference axle load must be positive");
}

void RoadDamageAccumulator::add(double load_N) {
  if (!std::isfinite(load_N)) throw NumericalError("road load is not finite");
  const double total = dynamic_ ? load_N + static_ : load_N;
  const double ratio = std::max(total, 0.0) / static_;
  const double w = power(ratio, n_exp_);
  sum_ += w;
  peak_ = std::max(peak_, w);
  ++count_;
}

void RoadDamageAccumulator::merge(const RoadDamageAccumulator& later) {
  if (later.static_ != static_ || later.n_exp_ != n_exp_ || later.ref_ != ref_ || later.dynamic_ != dynamic_)
    throw std::invalid_argument("RoadDamageAccumulator::merge: the pieces differ in static load or options");
  sum_ += later.sum_;
  peak_ = std::max(peak_, later.peak_);
  count_ += later.count_;
}

RoadDamageResult RoadDamageAccumulator::result() const {
  RoadDamageResult r;
  r.samples = count_;
  r.exponent = n_exp_;
  r.static_load_N = static_;
  r.reference_load_N = ref_;
  r.esal_static = std::pow(static_ / ref_, n_exp_);
  if (count_ == 0) return r;
  r.damage_factor = sum_ / double(count_);
  r.equivalent_load_N = static_ * std::pow(r.damage_factor, 1.0 / n_exp_);
  r.peak_factor = peak_;
  r.esal_dynamic = r.esal_static * r.damage_factor;
  return r;
}

RoadDamageResult road_damage(std::span<const double> load_N, double static_load_N,
                             const RoadDamageOptions& options) {
  if (load_N.empty()) throw InputError("", 0, "load", "load signal is empty");
  RoadDamageAccumulator acc(static_load_N, options);
  for (double p : load_N) acc.add(p);
  return acc.result();
}

RoadDamageResult axle_road_damage(std::span<const std::span<const double>> tire_loads_N,
                                  double static_load_N, const RoadDamageOptions& options) {
  if (tire_loads_N.empty()) throw InputError("", 0, "load", "no tyre signals for the axle");
  const std::size_t n = tire_loads_N[0].size();
  if (n == 0) throw InputError("", 0, "load", "load signal is empty");
  for (const auto& s : tire_loads_N)
    if (s.size() != n) throw InputError("", 0, "load", "tyre signals of one axle differ in length");
  RoadDamageAccumulator acc(static_load_N, options);
  for (std::size_t i = 0; i < n; ++i) {
    double sum = 0;
    for (const auto& s : tire_loads_N) sum += s[i];
    acc.add(sum);
  }
  return acc.result();
}

}  // namespace roughride
