// Spectral estimates of uniformly sampled signals (time or distance).
// Implementation: src/roughride/signal/spectrum.cpp (KissFFT, double).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace roughride {

// One-sided spectrum on frequencies 0 .. fs/2 (Hz for time signals,
// cycles/m for profiles).
struct Spectrum {
  std::vector<double> frequency;
  std::vector<double> value;  // PSD: units²/Hz (one-sided); amplitude spectrum: units
};

// Welch's method: Hann window, 50 % overlap, segments of `segment_length`
// samples (clipped to the signal length), mean removed from each segment,
// one-sided density whose integral over frequency equals the variance.
Spectrum welch_psd(std::span<const double> x, double fs, std::size_t segment_length);

// Periodogram of the whole record, zero-padded to `pad_to` samples when
// larger than the record (rectangular window, one-sided density).
Spectrum periodogram(std::span<const double> x, double fs, std::size_t pad_to = 0);

// Single-sided amplitude spectrum |X(f)|: a sine of amplitude A shows A.
Spectrum amplitude_spectrum(std::span<const double> x, double fs);

}  // namespace roughride
