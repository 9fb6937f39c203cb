#include "roughride/assess/energy.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "roughride/error.hpp"

namespace roughride {

DissipationAccumulator::DissipationAccumulator(double dt_s) : dt_(dt_s) {
  if (!(dt_s > 0) || !std::isfinite(dt_s)) throw InputError("", 0, "dt", "sample interval must be positive");
}

void DissipationAccumulator::add_power(double p) {
  if (!std::isfinite(p)) throw NumericalError("dissipated power is not finite");
  if (n_ == 0) {
    first_ = p;
    peak_ = p;
  } else {
    peak_ = std::max(peak_, p);
  }
  last_ = p;
  sum_ += p;
  ++n_;
}

void DissipationAccumulator::merge(const DissipationAccumulator& later) {
  if (later.dt_ != dt_) throw std::invalid_argument("DissipationAccumulator::merge: the pieces differ in interval");
  if (later.n_ == 0) return;
  if (n_ == 0) {
    *this = later;
    return;
  }
  peak_ = std::max(peak_, later.peak_);
  last_ = later.last_;
  sum_ += later.sum_;
  n_ += later.n_;
}

DissipationResult DissipationAccumulator::result(double speed_m_s) const {
  if (!(speed_m_s >= 0) || !std::isfinite(speed_m_s))
    throw InputError("", 0, "speed", "speed must be >= 0");
  DissipationResult r;
  r.samples = n_;
  r.peak_power_W = peak_;
  if (n_ < 2) return r;
  r.duration_s = double(n_ - 1) * dt_;
  // Trapezoid: dt·(Σp − (p_first + p_last)/2).
  r.energy_J = dt_ * (sum_ - 0.5 * (first_ + last_));
  r.mean_power_W = r.energy_J / r.duration_s;
  if (speed_m_s > 0) {
    r.distance_km = speed_m_s * r.duration_s / 1000.0;
    r.energy_per_km_J = r.energy_J / r.distance_km;
  }
  return r;
}

DissipationResult dissipation(std::span<const double> force_N, std::span<const double> rate_m_s,
                              double dt_s, double speed_m_s) {
  if (force_N.size() != rate_m_s.size())
    throw InputError("", 0, "rate", "force and rate signals differ in length");
  if (force_N.size() < 2) throw InputError("", 0, "force", "need at least 2 samples to integrate power");
  DissipationAccumulator acc(dt_s);
  for (std::size_t i = 0; i < force_N.size(); ++i) acc.add(force_N[i], rate_m_s[i]);
  return acc.result(speed_m_s);
}

DissipationResult linear_damper_dissipation(std::span<const double> rate_m_s, double c_N_s_m,
                                            double dt_s, double speed_m_s) {
  if (!(c_N_s_m >= 0) || !std::isfinite(c_N_s_m))
    throw InputError("", 0, "damping", "damping coefficient must be >= 0");
  if (rate_m_s.size() < 2) throw InputError("", 0, "rate", "need at least 2 samples to integrate power");
  DissipationAccumulator acc(dt_s);
  for (double v : rate_m_s) acc.add_power(c_N_s_m * v * v);
  return acc.result(speed_m_s);
}

}  // namespace roughride
