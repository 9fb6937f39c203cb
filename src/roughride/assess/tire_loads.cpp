#include "roughride/assess/tire_loads.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "roughride/error.hpp"

namespace roughride {

TireLoadAccumulator::TireLoadAccumulator(double static_load_N, double dt_s, const TireLoadOptions& options)
    : static_(static_load_N), dt_(dt_s), threshold_(options.liftoff_fraction * static_load_N),
      dynamic_(options.force_is_dynamic) {
  if (!(static_load_N > 0) || !std::isfinite(static_load_N))
    throw InputError("", 0, "static_load", "static tyre load must be a positive number of newtons");
  if (!(dt_s > 0) || !std::isfinite(dt_s))
    throw InputError("", 0, "dt", "sample interval must be positive");
  if (!(options.liftoff_fraction >= 0) || !(options.liftoff_fraction < 1))
    throw InputError("", 0, "liftoff_fraction", "lift-off fraction must lie in [0, 1)");
}

void TireLoadAccumulator::add(double force_N) {
  if (!std::isfinite(force_N)) throw NumericalError("tyre force is not finite");
  // Moments of the deviation from the static load: the dynamic part is a few
  // percent of a large number, so working on it keeps the digits.
  const double dyn = dynamic_ ? force_N : force_N - static_;
  const double total = dyn + static_;
  ++n_;
  const double d = dyn - mean_;
  mean_ += d / double(n_);
  m2_ += d * (dyn - mean_);
  if (n_ == 1) {
    min_ = max_ = dyn;
  } else {
    min_ = std::min(min_, dyn);
    max_ = std::max(max_, dyn);
  }
  if (total <= threshold_) {
    ++lift_samples_;
    if (run_ == 0) ++events_;
    ++run_;
    longest_run_ = std::max(longest_run_, run_);
    if (run_ == n_) leading_run_ = n_;
  } else {
    run_ = 0;
  }
}

void TireLoadAccumulator::merge(const TireLoadAccumulator& later) {
  if (later.static_ != static_ || later.dt_ != dt_ || later.threshold_ != threshold_ || later.dynamic_ != dynamic_)
    throw std::invalid_argument("TireLoadAccumulator::merge: the pieces differ in static load, interval or options");
  if (later.n_ == 0) return;
  if (n_ == 0) {
    *this = later;
    return;
  }
  const double na = double(n_), nb = double(later.n_), n = na + nb;
  const double delta = later.mean_ - mean_;
  mean_ += delta * (nb / n);
  m2_ += later.m2_ + delta * delta * (na * nb / n);
  min_ = std::min(min_, later.min_);
  max_ = std::max(max_, later.max_);
  lift_samples_ += later.lift_samples_;
  // A lift-off running over the joint: one episode, as long as both parts.
  const bool joined = run_ > 0 && later.leading_run_ > 0;
  events_ += later.events_ - (joined ? 1 : 0);
  longest_run_ = std::max({longest_run_, later.longest_run_, joined ? run_ + later.leading_run_ : 0});
  if (leading_run_ == n_) leading_run_ += later.leading_run_;
  run_ = later.run_ == later.n_ ? run_ + later.n_ : later.run_;
  n_ += later.n_;
}

TireLoadResult TireLoadAccumulator::result() const {
  TireLoadResult r;
  r.samples = n_;
  r.duration_s = double(n_) * dt_;
  r.static_load_N = static_;
  r.liftoff_threshold_N = threshold_;
  if (n_ == 0) return r;
  r.mean_load_N = static_ + mean_;
  r.std_load_N = std::sqrt(m2_ / double(n_));
  r.dlc = r.std_load_N / static_;
  r.min_load_N = static_ + min_;
  r.max_load_N = static_ + max_;
  r.min_load_ratio = r.min_load_N / static_;
  r.liftoff_share = double(lift_samples_) / double(n_);
  r.liftoff_time_s = double(lift_samples_) * dt_;
  r.liftoff_events = events_;
  r.longest_liftoff_s = double(longest_run_) * dt_;
  return r;
}

TireLoadResult assess_tire_load(std::span<const double> force_N, double static_load_N, double dt_s,
                                const TireLoadOptions& options) {
  if (force_N.empty()) throw InputError("", 0, "force", "tyre force signal is empty");
  TireLoadAccumulator acc(static_load_N, dt_s, options);
  for (double f : force_N) acc.add(f);
  return acc.result();
}

}  // namespace roughride
