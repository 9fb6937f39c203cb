// Energy dissipated in dampers, friction elements and tyre damping.
// Pure: force and deflection-rate signals in, power and energy out.
// Formulas: docs/impacts.md.
#pragma once

#include <cstddef>
#include <span>

namespace roughride {

// Sign convention: force_N is the element's force in the sense of its
// deflection (a linear damper has force = c·rate), so F·v > 0 is power taken
// out of the vehicle by the element. A force that also holds a spring part
// (a tyre's kt·h + ct·h') adds the change of stored spring energy, which is
// zero only over a whole stationary record: pass the damping part alone, or
// use linear_damper_dissipation with the rate.
struct DissipationResult {
  std::size_t samples = 0;
  double duration_s = 0;        // (samples − 1)·dt, the span the trapezoid covers
  double energy_J = 0;          // ∫ F·v dt by the trapezoidal rule, J
  double mean_power_W = 0;      // energy_J / duration_s, W
  double peak_power_W = 0;      // max F·v, W
  double distance_km = 0;       // speed · duration / 1000 when a speed is given, else 0
  double energy_per_km_J = 0;   // energy_J / distance_km, J/km (0 without a speed)
};

// Streaming form: power samples p_i = F_i·v_i in, trapezoid accumulated.
class DissipationAccumulator {
 public:
  explicit DissipationAccumulator(double dt_s);   // dt_s > 0, s
  void add_power(double power_W);
  void add(double force_N, double rate_m_s) { add_power(force_N * rate_m_s); }
  // Appends the samples that followed (`later`, same interval): the pieces
  // of one history summed in parallel. Throws std::invalid_argument for
  // another interval.
  void merge(const DissipationAccumulator& later);
  // speed_m_s >= 0: forward speed for the per-km figure (0: no per-km figure).
  DissipationResult result(double speed_m_s = 0.0) const;

 private:
  double dt_;
  std::size_t n_ = 0;
  double sum_ = 0, first_ = 0, last_ = 0, peak_ = 0;
};

// Element force (N) and deflection rate (m/s, or rad/s with a moment in N·m),
// same length, constant sample interval dt_s (s). Works for dampers, friction
// elements (F the friction force, v the sliding rate) and tyre damping.
// Throws InputError for different lengths, fewer than 2 samples, dt_s <= 0,
// speed_m_s < 0.
DissipationResult dissipation(std::span<const double> force_N, std::span<const double> rate_m_s,
                              double dt_s, double speed_m_s = 0.0);

// Linear viscous element with coefficient c_N_s_m (N·s/m) and rate signal
// (m/s): P = c·v². For tyre damping ct·h'² where only the deflection rate is
// at hand.
DissipationResult linear_damper_dissipation(std::span<const double> rate_m_s, double c_N_s_m,
                                            double dt_s, double speed_m_s = 0.0);

}  // namespace roughride
