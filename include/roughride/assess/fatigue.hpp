// Fatigue and wear of element and tyre forces: rainflow cycle
// counting per ASTM E1049-85 §5.4.4 and Palmgren–Miner damage with a Basquin
// S–N curve. Pure: a signal in, cycles and damage out; the same code counts a
// simulated or a measured load history. Formulas and defaults: docs/impacts.md.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace roughride {

// One counted cycle, in the units of the signal counted (N, m, m/s², …).
struct RainflowCycle {
  double range = 0;  // |peak − valley|
  double mean = 0;   // (peak + valley) / 2
  double count = 0;  // 1 for a full cycle, 0.5 for a half cycle
};

// Streaming rainflow counter. Samples go in one at a time; reversals (peaks
// and valleys) are extracted on the fly, and only the reversals not yet
// closed into cycles are kept (the "stack"), so memory stays small however
// long the record.
//
// Hand-written because no Debian-packaged C/C++ library provides rainflow
// counting (the Python `rainflow` package is not a C++ dependency, and the
// counting is a few dozen lines of the standard's own algorithm).
class RainflowCounter {
 public:
  // hysteresis: a reversal is taken only after the signal has come back by
  // more than this from the last extremum (signal units, >= 0). 0 is the
  // exact ASTM count of every reversal; a small gate suppresses noise cycles.
  explicit RainflowCounter(double hysteresis = 0.0);
  // The four-point form: a cycle closes only as a full cycle (an inner
  // range no larger than its two neighbours), and every half cycle waits
  // for finish(). The counts are the standard's — the three- and four-point
  // rules are equivalent (McInnes & Meehan, Int. J. Fatigue 30, 2008) —
  // found in another order; but what such a counter holds before finish()
  // (its full cycles and its residue) does not depend on where the history
  // started, so a later piece of the history counted on its own can be
  // joined to it (join()).
  enum class Rule { astm, four_point };
  RainflowCounter(double hysteresis, Rule rule);

  void add(double x);
  // Ends the history: the residue left on the stack is counted as half
  // cycles (ASTM step 6). Further add() calls throw NumericalError.
  void finish();
  // Appends `later`, the count of the samples that followed this counter's
  // (both four-point, without hysteresis, neither finished): its full
  // cycles are this history's too, and its residue is counted on after this
  // one's — rainflow(A·B) = closed(A) + closed(B) + rainflow(residue(A)·
  // residue(B)). The result equals counting A·B sample by sample. Throws
  // std::invalid_argument otherwise.
  void join(const RainflowCounter& later);

  // Cycles counted so far (after finish(): all of them), in the order found.
  const std::vector<RainflowCycle>& cycles() const { return cycles_; }
  // Drop the cycles already read: a streaming caller that folds them into a
  // damage sum keeps memory bounded this way.
  void clear_cycles() { cycles_.clear(); }
  // Moves the counted cycles out (the counter's list is left empty).
  std::vector<RainflowCycle> release_cycles() {
    std::vector<RainflowCycle> out;
    out.swap(cycles_);
    return out;
  }
  std::size_t pending_reversals() const { return stack_.size(); }

 private:
  void push_reversal(double r);

  double gate_;
  Rule rule_ = Rule::astm;
  bool started_ = false, finished_ = false;
  int dir_ = 0;          // +1 rising, −1 falling, 0 not yet moved from the first sample
  double candidate_ = 0; // extremum of the current leg, not yet confirmed
  std::vector<double> stack_;
  std::vector<RainflowCycle> cycles_;
};

// Whole-history rainflow count (ASTM E1049-85 §5.4.4, residue as half cycles).
std::vector<RainflowCycle> rainflow_count(std::span<const double> x, double hysteresis = 0.0);

// Basquin S–N curve in range form: N(S) = N_ref · (S / S_ref)^(−m), i.e.
// S^m·N = const. With the defaults (S_ref = 1 signal unit, N_ref = 1) the
// Miner sum is the "pseudo-damage" Σ n_i·S_i^m used to compare load
// histories; give a material curve (e.g. a welded-steel detail class:
// m = 3, S_ref = FAT stress range, N_ref = 2·10⁶) for an absolute damage.
struct SNCurve {
  double m = 3.0;      // Basquin exponent (inverse S–N slope); 3 for welded steel details
  double s_ref = 1.0;  // reference range, signal units
  double n_ref = 1.0;  // cycles to failure at s_ref
};

// Palmgren–Miner sum D = Σ n_i · (S_i / S_ref)^m / N_ref (dimensionless;
// failure expected near D = 1 for a real S–N curve). Cycles with range 0
// add nothing. No endurance limit, no mean-stress correction.
double miner_damage(std::span<const RainflowCycle> cycles, const SNCurve& curve = {});

// Damage-equivalent range S_eq = (Σ n_i · S_i^m / N_eq)^(1/m): the constant
// range that, applied N_eq times, does the same damage (signal units). It
// does not depend on S_ref, N_ref. n_equivalent > 0.
double damage_equivalent_range(std::span<const RainflowCycle> cycles, double m, double n_equivalent);

struct FatigueOptions {
  SNCurve curve{};
  double hysteresis = 0.0;    // rainflow gate, signal units
  // N_eq for the equivalent range. 0: use the counted cycles (the "mean
  // m-power" range, independent of record length); e.g. 1·duration_s for
  // the usual 1 Hz damage-equivalent load.
  double n_equivalent = 0.0;
};

struct FatigueResult {
  double cycles = 0;            // total counted cycles (half cycles count 0.5)
  double damage = 0;            // Miner sum with options.curve
  double pseudo_damage = 0;     // Σ n_i·S_i^m (signal units^m), curve-independent except m
  double equivalent_range = 0;  // damage-equivalent range at n_equivalent cycles, signal units
  double n_equivalent = 0;      // the N_eq used
  double max_range = 0;         // largest counted range, signal units
};

// Streaming form of assess_fatigue: samples in one at a time, the cycles
// folded into the sums as they close (memory: the open reversals only).
// Throws InputError for the same bad options as assess_fatigue.
class FatigueAccumulator {
 public:
  explicit FatigueAccumulator(const FatigueOptions& options = {});
  void add(double x);
  // Appends the samples that followed this accumulator's (`later`, same
  // options, hysteresis 0, neither finished): the pieces of one history
  // counted in parallel, joined in order (RainflowCounter::join). The sums
  // equal those of one accumulator fed every sample, to rounding. Throws
  // std::invalid_argument otherwise.
  void merge(const FatigueAccumulator& later);
  // Ends the history (residue as half cycles) and returns the figures;
  // further add() calls throw. Throws InputError when nothing was added.
  FatigueResult result();

 private:
  void drain();
  FatigueOptions options_;
  RainflowCounter counter_;
  FatigueResult sums_;
  std::size_t samples_ = 0;
  bool finished_ = false;
};

// Rainflow count and Miner damage in one pass, without keeping all cycles.
// Throws InputError for an empty signal, m <= 0, s_ref <= 0, n_ref <= 0,
// hysteresis < 0 or n_equivalent < 0.
FatigueResult assess_fatigue(std::span<const double> x, const FatigueOptions& options = {});

}  // namespace roughride
