// Double integration of acceleration to displacement with drift control.
//
// Integrating a measured acceleration twice turns any offset into a parabola
// and low-frequency noise into a random walk; the standard remedy is to take
// out, before and after each integration, what the sensor cannot resolve:
// the linear trend and everything below a high-pass corner. Each stage here
// is: remove the least-squares line, zero-phase Butterworth high-pass (order
// `order`, applied forward and backward, so 2·order in magnitude with no
// phase shift), trapezoidal integration. Content well above the corner (say
// 3× and up) is integrated to within a fraction of a per cent; content near
// and below it is removed on purpose. The filters ring for about 2/fc seconds
// at each end of the record (a 0.2 Hz corner: the first and last 10 s), so
// record that much longer than the stretch to be judged.
// Removing the linear trend of the acceleration also removes a small slope
// that a finite stretch of pure vibration has; the high-pass takes out the
// parabola that this would leave in the velocity. Use highpass_hz = 0 only
// for short records of well-zeroed sensors.
#pragma once

#include <span>
#include <vector>

namespace roughride {

struct DriftControl {
  double highpass_hz = 0.1;  // corner of the high-pass between integrations; 0 = detrend only
  int order = 2;             // Butterworth order per pass
  bool detrend = true;       // remove the linear trend before each stage
};

struct IntegratedMotion {
  std::vector<double> velocity;      // m/s for a in m/s²
  std::vector<double> displacement;  // m
};

// a sampled at fs Hz.
IntegratedMotion integrate_acceleration(std::span<const double> a, double fs, const DriftControl& drift = {});

// Cumulative trapezoidal integral, starting at 0 (unit·s).
std::vector<double> cumulative_trapezoid(std::span<const double> x, double fs);

}  // namespace roughride
