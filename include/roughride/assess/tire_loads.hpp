// Safety figures of tyre–road contact forces: dynamic load
// coefficient, lift-off share and events, minimum load. Pure: a force signal
// in, numbers out, so simulated and measured wheel forces are judged alike.
// Formulas and choices: docs/impacts.md.
#pragma once

#include <cstddef>
#include <span>

namespace roughride {

struct TireLoadOptions {
  // The samples are the dynamic force only (total minus static load), as the
  // linear models' `tireN.force` channels are; the static load is added back.
  bool force_is_dynamic = false;
  // Lift-off when the total force F <= liftoff_fraction · F_static. 1 % rather
  // than exactly 0: a unilateral contact model reports a tiny positive or
  // rounding-level force while airborne, and a measured force has a noise
  // floor. Set 0 for the strict F <= 0 test.
  double liftoff_fraction = 0.01;
};

struct TireLoadResult {
  std::size_t samples = 0;
  double duration_s = 0;          // samples · dt (each sample stands for dt)
  double static_load_N = 0;       // as given
  double mean_load_N = 0;         // mean total force, N
  double std_load_N = 0;          // σ of the total force about its mean (population), N
  double dlc = 0;                 // dynamic load coefficient σ / F_static, dimensionless
  double min_load_N = 0;          // minimum total force, N (negative possible in linear models)
  double max_load_N = 0;          // maximum total force, N
  double min_load_ratio = 0;      // min_load_N / F_static
  double liftoff_threshold_N = 0; // the threshold used, N
  double liftoff_share = 0;       // fraction of samples (= of time) in lift-off, 0..1
  double liftoff_time_s = 0;      // liftoff_share · duration
  std::size_t liftoff_events = 0; // separate lift-off episodes (entries into lift-off)
  double longest_liftoff_s = 0;   // longest single episode, s
};

// Streaming form: feed one sample at a time (O(1) memory).
class TireLoadAccumulator {
 public:
  // static_load_N > 0 (N); dt_s > 0 (s, the constant sample interval).
  TireLoadAccumulator(double static_load_N, double dt_s, const TireLoadOptions& options = {});
  // force_N: total contact force (compression positive), or the dynamic part
  // when options.force_is_dynamic.
  void add(double force_N);
  // Appends the figures of the samples that followed this accumulator's
  // (`later`, same static load, interval and options), as if they had been
  // added here one by one: the pieces of one history counted in parallel.
  // Moments merge by Chan, Golub & LeVeque's pairwise update; a lift-off
  // spanning the joint is one episode. Throws std::invalid_argument for a
  // `later` of another load, interval or threshold.
  void merge(const TireLoadAccumulator& later);
  TireLoadResult result() const;

 private:
  double static_, dt_, threshold_;
  bool dynamic_;
  std::size_t n_ = 0, lift_samples_ = 0, events_ = 0, run_ = 0, longest_run_ = 0;
  std::size_t leading_run_ = 0;  // lift-off samples at the very start (= n_ while every sample was lifted)
  double mean_ = 0, m2_ = 0, min_ = 0, max_ = 0;  // Welford on (F - F_static) for accuracy
};

// Whole-signal form. Throws InputError for static_load_N <= 0, dt_s <= 0 or an empty signal.
TireLoadResult assess_tire_load(std::span<const double> force_N, double static_load_N, double dt_s,
                                const TireLoadOptions& options = {});

}  // namespace roughride
