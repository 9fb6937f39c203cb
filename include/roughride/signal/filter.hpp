// Digital filters for signals and profiles: Butterworth designs as
// second-order sections, causal and zero-phase application, moving average,
// detrending. Implementation: src/roughride/signal/filter.cpp.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <vector>

namespace roughride {

enum class FilterBand { lowpass, highpass, bandpass };

// Cascade of biquads; each section is {b0, b1, b2, a0, a1, a2} with a0 = 1.
struct SosFilter {
  std::vector<std::array<double, 6>> sections;
};

// Butterworth of `order` (bandpass: order per edge), cut-offs in the same unit
// as fs (Hz, or cycles/m with fs in samples/m); bilinear transform with
// pre-warped cut-offs so the -3 dB points land exactly.
SosFilter butterworth(int order, FilterBand band, double f_low, double f_high, double fs);

// Causal filtering, zero initial state.
std::vector<double> sos_filter(const SosFilter& filter, std::span<const double> x);
// Zero-phase forward-backward filtering with odd reflection at the ends
// (squared magnitude response, no phase shift).
std::vector<double> sos_filtfilt(const SosFilter& filter, std::span<const double> x);

// Centred moving average over `window` samples (shrinking at the ends).
std::vector<double> moving_average(std::span<const double> x, std::size_t window);
// Removes the least-squares straight line.
std::vector<double> detrend_linear(std::span<const double> x);

}  // namespace roughride
