#include "roughride/assess/fatigue.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "roughride/error.hpp"

namespace roughride {

RainflowCounter::RainflowCounter(double hysteresis) : RainflowCounter(hysteresis, Rule::astm) {}

RainflowCounter::RainflowCounter(double hysteresis, Rule rule) : gate_(hysteresis), rule_(rule) {
  if (!(hysteresis >= 0) || !std::isfinite(hysteresis))
    throw InputError("", 0, "hysteresis", "rainflow hysteresis must be >= 0");
}

void RainflowCounter::add(double x) {
  if (finished_) throw NumericalError("RainflowCounter::add after finish");
  if (!std::isfinite(x)) throw NumericalError("rainflow input is not finite");
  if (!started_) {
    // The first point of the history is a reversal (ASTM: the start S).
    started_ = true;
    candidate_ = x;
    push_reversal(x);
    return;
  }
  if (dir_ == 0) {
    // Still on the first sample's level (or within the gate of it).
    const double first = candidate_;
    if (std::abs(x - first) > gate_) {
      dir_ = x > first ? 1 : -1;
      candidate_ = x;
    }
    return;
  }
  if (dir_ > 0) {
    if (x >= candidate_) {
      candidate_ = x;
    } else if (candidate_ - x > gate_) {
      push_reversal(candidate_);
      dir_ = -1;
      candidate_ = x;
    }
  } else {
    if (x <= candidate_) {
      candidate_ = x;
    } else if (x - candidate_ > gate_) {
      push_reversal(candidate_);
      dir_ = 1;
      candidate_ = x;
    }
  }
}

// ASTM E1049-85 §5.4.4, steps 2–5. The start point S is always stack_[0]:
// it moves only when the half cycle that contains it is counted and its
// first point dropped. X is the most recent range, Y the one before it.
void RainflowCounter::push_reversal(double r) {
  stack_.push_back(r);
  if (rule_ == Rule::four_point) {
    // Reversals a, b, c, d on top: b–c closes a full cycle when its range
    // is no larger than a–b's and c–d's.
    while (stack_.size() >= 4) {
      const std::size_t n = stack_.size();
      const double a = stack_[n - 4], b = stack_[n - 3], c = stack_[n - 2], d = stack_[n - 1];
      const double inner = std::abs(c - b);
      if (inner > std::abs(b - a) || inner > std::abs(d - c)) break;
      cycles_.push_back({inner, 0.5 * (b + c), 1.0});
      stack_.erase(stack_.end() - 3, stack_.end() - 1);
    }
    return;
  }
  while (stack_.size() >= 3) {
    const std::size_t n = stack_.size();
    const double a = stack_[n - 3], b = stack_[n - 2], c = stack_[n - 1];
    const double x = std::abs(c - b), y = std::abs(b - a);
    if (x < y) break;
    if (n == 3) {
      cycles_.push_back({y, 0.5 * (a + b), 0.5});
      stack_.erase(stack_.begin());
    } else {
      cycles_.push_back({y, 0.5 * (a + b), 1.0});
      stack_.erase(stack_.end() - 3, stack_.end() - 1);
    }
  }
}

void RainflowCounter::finish() {
  if (finished_) return;
  finished_ = true;
  if (!started_) return;
  // The last leg's extremum ends the history (it is the last sample when the
  // gate is 0).
  if (dir_ != 0) push_reversal(candidate_);
  // Step 6: every range not yet counted is a half cycle.
  for (std::size_t i = 1; i < stack_.size(); ++i) {
    const double a = stack_[i - 1], b = stack_[i];
    cycles_.push_back({std::abs(b - a), 0.5 * (a + b), 0.5});
  }
  stack_.clear();
}

void RainflowCounter::join(const RainflowCounter& later) {
  if (rule_ != Rule::four_point || later.rule_ != Rule::four_point || gate_ != 0 || later.gate_ != 0 || finished_ ||
      later.finished_)
    throw std::invalid_argument("RainflowCounter::join: both counters must be four-point, without hysteresis, open");
  cycles_.insert(cycles_.end(), later.cycles_.begin(), later.cycles_.end());
  if (!later.started_) return;
  // Later's residue as samples: its first sample, its open reversals, and
  // the extremum of its last leg. Without hysteresis every sample between
  // two of them lies on a monotone leg, so leaving those out changes no
  // reversal of the joined history.
  for (double p : later.stack_) add(p);
  if (later.dir_ != 0) add(later.candidate_);
}

std::vector<RainflowCycle> rainflow_count(std::span<const double> x, double hysteresis) {
  RainflowCounter rc(hysteresis);
  for (double v : x) rc.add(v);
  rc.finish();
  return rc.release_cycles();
}

namespace {
void check_curve(const SNCurve& c) {
  if (!(c.m > 0) || !std::isfinite(c.m)) throw InputError("", 0, "basquin_exponent", "S-N exponent m must be positive");
  if (!(c.s_ref > 0) || !std::isfinite(c.s_ref)) throw InputError("", 0, "s_ref", "S-N reference range must be positive");
  if (!(c.n_ref > 0) || !std::isfinite(c.n_ref)) throw InputError("", 0, "n_ref", "S-N reference cycles must be positive");
}

// Σ n_i·S_i^m.
double pseudo(std::span<const RainflowCycle> cycles, double m) {
  double s = 0;
  for (const auto& c : cycles)
    if (c.range > 0) s += c.count * std::pow(c.range, m);
  return s;
}
}  // namespace

double miner_damage(std::span<const RainflowCycle> cycles, const SNCurve& curve) {
  check_curve(curve);
  // (S/S_ref)^m summed as Σ S^m / S_ref^m: one pow per cycle.
  return pseudo(cycles, curve.m) / (std::pow(curve.s_ref, curve.m) * curve.n_ref);
}

double damage_equivalent_range(std::span<const RainflowCycle> cycles, double m, double n_equivalent) {
  if (!(m > 0)) throw InputError("", 0, "basquin_exponent", "S-N exponent m must be positive");
  if (!(n_equivalent > 0)) throw InputError("", 0, "n_equivalent", "equivalent cycle count must be positive");
  return std::pow(pseudo(cycles, m) / n_equivalent, 1.0 / m);
}

// The four-point rule: the same counts as ASTM's, and pieces that join (merge()).
FatigueAccumulator::FatigueAccumulator(const FatigueOptions& options)
    : options_(options), counter_(options.hysteresis, RainflowCounter::Rule::four_point) {
  check_curve(options.curve);
  if (!(options.n_equivalent >= 0)) throw InputError("", 0, "n_equivalent", "equivalent cycle count must be >= 0");
}

void FatigueAccumulator::drain() {
  const double m = options_.curve.m;
  for (const auto& c : counter_.cycles()) {
    sums_.cycles += c.count;
    sums_.max_range = std::max(sums_.max_range, c.range);
    if (c.range > 0) sums_.pseudo_damage += c.count * std::pow(c.range, m);
  }
  counter_.clear_cycles();
}

void FatigueAccumulator::add(double x) {
  counter_.add(x);
  ++samples_;
  if (counter_.cycles().size() >= 256) drain();
}

void FatigueAccumulator::merge(const FatigueAccumulator& later) {
  if (later.options_.curve.m != options_.curve.m || finished_ || later.finished_)
    throw std::invalid_argument("FatigueAccumulator::merge: the pieces differ in S-N exponent or one is finished");
  drain();
  sums_.cycles += later.sums_.cycles;
  sums_.pseudo_damage += later.sums_.pseudo_damage;
  sums_.max_range = std::max(sums_.max_range, later.sums_.max_range);
  samples_ += later.samples_;
  counter_.join(later.counter_);  // later's undrained cycles come along
  drain();
}

FatigueResult FatigueAccumulator::result() {
  if (samples_ == 0) throw InputError("", 0, "signal", "fatigue signal is empty");
  if (!finished_) {
    counter_.finish();
    drain();
    finished_ = true;
  }
  FatigueResult r = sums_;
  const double m = options_.curve.m;
  r.damage = r.pseudo_damage / (std::pow(options_.curve.s_ref, m) * options_.curve.n_ref);
  r.n_equivalent = options_.n_equivalent > 0 ? options_.n_equivalent : r.cycles;
  r.equivalent_range = r.n_equivalent > 0 ? std::pow(r.pseudo_damage / r.n_equivalent, 1.0 / m) : 0.0;
  if (!std::isfinite(r.pseudo_damage) || !std::isfinite(r.damage) || !std::isfinite(r.equivalent_range))
    throw NumericalError(fmt::format("fatigue sums overflow (largest range {:g}, exponent {:g}): rescale the signal "
                                     "or lower the S-N exponent",
                                     r.max_range, m));
  return r;
}

FatigueResult assess_fatigue(std::span<const double> x, const FatigueOptions& options) {
  if (x.empty()) throw InputError("", 0, "signal", "fatigue signal is empty");
  FatigueAccumulator acc(options);
  for (double v : x) acc.add(v);
  return acc.result();
}

}  // namespace roughride
