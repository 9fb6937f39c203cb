// Frequency-response estimates between measured channels: coherence, H1 and
// H2 from Welch cross-spectra (spectrum.hpp), with the random-error bounds
// of Bendat & Piersol, and the agreement of an estimate with a model's FRF.
// Implementation: src/roughride/signal/frf_estimate.cpp.
//
// Bounds (J. S. Bendat, A. G. Piersol, Random Data: Analysis and Measurement
// Procedures, 4th ed., Wiley 2010, ch. 9, the normalised random errors of
// coherence, gain and phase estimates), with n_d the equivalent number of
// independent averages (CrossSpectra::equivalent_averages) and γ² the
// estimated coherence:
//   ε[|Ĥ|]  = √(1 − γ²) / (|γ|·√(2 n_d))      normalised error of the gain
//   σ[φ̂]   = √(1 − γ²) / (|γ|·√(2 n_d))      standard deviation of the phase, rad
//   ε[γ̂²]  = √2·(1 − γ²) / (|γ|·√n_d)        normalised error of the coherence
// and the intervals at confidence p with z = Φ⁻¹((1 + p)/2) (1.96 at 95 %):
//   |Ĥ|·(1 ± z·ε[|Ĥ|]),  φ̂ ± z·σ[φ̂],  γ̂²·(1 ± z·ε[γ̂²]) clipped to [0, 1].
// They assume ε small (say < 0.2): where the coherence is low they are
// only indicative. The coherence that uncorrelated signals exceed with
// probability 1 − p is 1 − (1 − p)^(1/(n_d − 1)) (Carter, Knapp & Nuttall
// 1973, IEEE Trans. Audio Electroacoust. AU-21(4)).
#pragma once

#include <complex>
#include <cstddef>
#include <span>
#include <vector>

#include "roughride/signal/spectrum.hpp"

namespace roughride {

// Φ⁻¹(p), the standard normal quantile, 0 < p < 1 (bisection on erfc to
// 1e-12).
double normal_quantile(double p);

// Magnitude-squared coherence |Pxy|²/(Pxx·Pyy) per frequency (0 where a
// density vanishes).
std::vector<double> coherence(const CrossSpectra& s);

struct FrfEstimate {
  std::vector<double> frequency;            // Hz (cycles/m for profiles)
  std::vector<std::complex<double>> h1, h2; // H1 = Pxy/Pxx, H2 = Pyy/Pyx: unit_y per unit_x
  std::vector<double> coherence;            // γ²
  // Bounds of |H1| and its phase, and of γ², at `confidence` (header note).
  std::vector<double> magnitude_lower, magnitude_upper;
  std::vector<double> phase_halfwidth_deg;
  std::vector<double> coherence_lower, coherence_upper;
  double confidence = 0.95;
  double equivalent_averages = 0;           // n_d
  std::size_t segments = 0, segment_length = 0;
  double coherence_threshold = 0;           // γ² uncorrelated signals exceed with probability 1 − confidence
};

// From the cross-spectra of input x and output y. H1 is unbiased by noise on
// the output, H2 by noise on the input; γ² = H1/H2 (real part).
FrfEstimate estimate_frf(const CrossSpectra& s, double confidence = 0.95);

// How a model's FRF (frequencies ascending, complex response) sits in an
// estimate's bounds, over the bins in [band_lo, band_hi] whose coherence
// reaches min_coherence. The model is interpolated onto the estimate's
// frequencies: magnitude and unwrapped phase linearly in log f.
struct FrfAgreement {
  std::size_t bins = 0;                 // bins compared
  double magnitude_within = 0;          // fraction of them with |H_model| inside the |H1| bounds
  double phase_within = 0;              // fraction with the phase inside φ̂ ± halfwidth
  double max_magnitude_error_db = 0;    // max |20 log10(|H1|/|H_model|)|
  double rms_magnitude_error_db = 0;
  double max_phase_error_deg = 0;       // max |φ̂ − φ_model| (wrapped to ±180)
  std::vector<double> model_magnitude;  // at every estimate frequency (NaN outside the model's range)
  std::vector<double> model_phase_deg;
};
FrfAgreement compare_frf(const FrfEstimate& estimate, std::span<const double> model_frequency,
                         std::span<const std::complex<double>> model_response, double band_lo, double band_hi,
                         double min_coherence = 0.5);

}  // namespace roughride
