// A simulated signal against a measured one: statistics side by
// side, RMS difference, coefficient of determination, PSD levels per
// one-third-octave band, and the dominant (natural) frequency of each.
// ζ is the measured signal, η the simulated one.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "roughride/signal/statistics.hpp"

namespace roughride {

struct CompareOptions {
  double band_lo_hz = 0.5;        // PSD comparison and peak search band
  double band_hi_hz = 30.0;       // (clipped to the lower Nyquist)
  std::size_t segment = 0;        // Welch segment in samples; 0 = auto (see compare_spectra)
  double segment_s = 0;           // or in seconds (each signal at its own rate); used when > 0
};

struct BandComparison {
  double center_hz = 0, nominal_hz = 0;
  double measured_rms = 0, simulated_rms = 0;  // √∫PSD over the band
  double ratio = 0;                            // simulated / measured (NaN when measured is 0)
};

struct SpectralComparison {
  double band_lo_hz = 0, band_hi_hz = 0;       // as used
  std::size_t measured_segment = 0, simulated_segment = 0;
  double measured_band_rms = 0, simulated_band_rms = 0;
  double level_ratio = 0;                      // simulated_band_rms / measured_band_rms
  std::vector<BandComparison> bands;           // one-third-octave bands inside the band
  double measured_peak_hz = 0, simulated_peak_hz = 0;  // PSD maximum in the band
  double peak_relative_error = 0;              // (f_sim − f_meas) / f_meas
};

struct SignalComparison {
  std::size_t samples = 0;
  Statistics measured, simulated;
  double rms_difference_pct = 0;    // 100·(RMS η − RMS ζ)/RMS ζ
  double rms_of_difference_pct = 0; // 100·RMS(η − ζ)/RMS ζ
  double r2 = 0;                    // 1 − Σ(ζ−η)² / Σ(ζ−mean ζ)²
  double correlation = 0;           // Pearson
  SpectralComparison spectral;
};

// Spectra only: each signal at its own rate (Hz). Welch PSD (Hann, 50 %);
// the auto segment is the largest power of two ≤ n/4 (≥ 7 averages), raised
// to at least 8/band_lo seconds when the record allows so the lowest band is
// resolved. The peak is refined by a parabola through the three highest bins.
SpectralComparison compare_spectra(std::span<const double> measured, double fs_measured,
                                   std::span<const double> simulated, double fs_simulated,
                                   const CompareOptions& opt = {});

// Point-by-point comparison of two signals on the same base (equal length,
// rate fs), plus compare_spectra on both at fs.
SignalComparison compare_signals(std::span<const double> measured, std::span<const double> simulated, double fs,
                                 const CompareOptions& opt = {});

// The point-by-point part alone (no spectra): used after alignment by
// distance, where spectra are taken on each signal's own time base.
SignalComparison compare_pointwise(std::span<const double> measured, std::span<const double> simulated);

// Frequency (same unit as f) of the largest value of `value` within
// [lo, hi], parabola-refined; NaN when the band holds no point.
double spectral_peak(std::span<const double> f, std::span<const double> value, double lo, double hi);
// A peak frequency that moves continuously with the spectrum's values (for
// objectives an optimiser follows): the centroid of the contiguous bins
// around the largest value in [lo, hi] that exceed half of it, each weighted
// by its excess over that half. For a symmetric peak, its centre. NaN when
// the band holds no positive value.
double spectral_peak_centroid(std::span<const double> f, std::span<const double> value, double lo, double hi);
// The Welch segment (samples) compare_spectra uses for n samples at fs Hz.
std::size_t comparison_segment(std::size_t n, double fs, const CompareOptions& opt = {});

}  // namespace roughride
