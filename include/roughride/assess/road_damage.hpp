// Road damage of dynamic wheel/axle loads: the fourth-power law
// of the AASHO Road Test and the weighted stress factor of the dynamic loads
// (Eisenmann; Cebon 1999, "Handbook of vehicle-road interaction").
// Pure: a load signal in, numbers out. Formulas and meanings: docs/impacts.md.
#pragma once

#include <cstddef>
#include <span>

namespace roughride {

struct RoadDamageOptions {
  // Damage-law exponent n. 4 is the AASHO fourth-power law; pavement studies
  // report roughly 2..6 for flexible pavements, more for cemented layers.
  double exponent = 4.0;
  // Reference (standard) axle load for ESAL equivalence, N: the 18 kip
  // (80 kN) single axle of the AASHO Road Test. A tandem or another
  // standard axle (e.g. 100 kN) changes only this number.
  double reference_axle_load_N = 80e3;
  // The samples are the dynamic load only (total minus static), as the linear
  // models' `tireN.force` channels are.
  bool force_is_dynamic = false;
};

struct RoadDamageResult {
  std::size_t samples = 0;
  double exponent = 4.0;
  double static_load_N = 0;         // as given
  double reference_load_N = 0;      // the ESAL reference axle load used, N
  // Weighted stress factor (dynamic road damage factor): the mean over the
  // record of (P/P_static)^n. 1 for a static load; > 1 means the dynamic
  // load does that many times the damage of the same load applied statically.
  double damage_factor = 0;
  // The constant load doing the same damage: (E[P^n])^(1/n) = P_static·factor^(1/n), N.
  double equivalent_load_N = 0;
  // Peak of (P/P_static)^n over the record: the worst spot's damage relative to static.
  double peak_factor = 0;
  // Standard-axle equivalents per pass of this axle: (P_static/P_ref)^n for
  // the static load, and E[(P/P_ref)^n] = esal_static·damage_factor with the
  // dynamic load.
  double esal_static = 0;
  double esal_dynamic = 0;
};

// Streaming form. static_load_N > 0 (N). Loads below zero (a linear model's
// tyre "pulling" the road) count as zero load: no contact, no damage.
class RoadDamageAccumulator {
 public:
  explicit RoadDamageAccumulator(double static_load_N, const RoadDamageOptions& options = {});
  void add(double load_N);  // total load of the wheel or axle, N (dynamic part when force_is_dynamic)
  // Appends the samples that followed (`later`, same static load and
  // options): the pieces of one history counted in parallel. Throws
  // std::invalid_argument for a `later` of another load or options.
  void merge(const RoadDamageAccumulator& later);
  RoadDamageResult result() const;

 private:
  double static_, n_exp_, ref_;
  bool dynamic_;
  std::size_t count_ = 0;
  double sum_ = 0, peak_ = 0;  // of (P/P_static)^n
};

// load_N: the load of one wheel path (per-location damage, Cebon's criterion)
// or of one axle (AASHO load equivalence). Throws InputError for an empty
// signal, static_load_N <= 0, exponent <= 0 or reference load <= 0.
RoadDamageResult road_damage(std::span<const double> load_N, double static_load_N,
                             const RoadDamageOptions& options = {});

// Sum of several tyre forces sampled together (the tyres of one axle), per
// sample, then road_damage of the sum. Every signal must have the same length.
// static_load_N is the axle's static load (sum of its tyres').
RoadDamageResult axle_road_damage(std::span<const std::span<const double>> tire_loads_N,
                                  double static_load_N, const RoadDamageOptions& options = {});

}  // namespace roughride
