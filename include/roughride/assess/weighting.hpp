// ISO 2631-1 / ISO 8041-1 frequency weightings for whole-body vibration
// (ISO 2631-1 Annex A, ISO 8041-1): the analog response functions W(jω) and their
// digital realisations.
//
// Two digital realisations:
//  * WeightingMethod::fft (default): the whole record, zero-padded past the
//    weighting's impulse-response decay, is transformed once, multiplied bin
//    by bin by the complex analog W(j2πf) and transformed back. Every bin gets
//    the exact analog magnitude AND phase (the phase matters for the peak-based
//    quantities: MTVV, VDV, crest factor), at any sampling rate, so the
//    digital filter equals the analog definition up to the record's frequency
//    resolution. Measured error at the Annex B frequencies (steady sines,
//    tests/assess/test_vibration.cpp): < 0.01 % at fs = 250, 1000 and 2000 Hz.
//    Cost O(N log N), memory about 50 bytes per sample.
//  * WeightingMethod::iir: a causal, streaming cascade of biquads, one per
//    factor of W, each by the bilinear transform pre-warped at its own corner
//    (Hh at f1, Hl at f2, Ht at f4, Hs at √(f5·f6)). Exact at DC and at each
//    corner, but the frequency axis is still compressed towards Nyquist:
//    measured error at the Annex B frequencies up to 63.1 Hz is
//    < 0.2 % at fs = 2000 Hz, < 0.8 % at 1000 Hz, and up to −16 % at 63 Hz
//    when fs = 250 Hz. Use it for streaming at fs ≥ 1 kHz; the record-based
//    evaluation uses the FFT method.
#pragma once

#include <complex>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "roughride/signal/filter.hpp"

namespace roughride {

// The least output rate at which a run's seat is weighted (the weightings'
// band reaches 100 Hz), Hz; check_weighting_rate throws InputError naming
// `field` below it.
inline constexpr double kMinWeightingRate = 250;
void check_weighting_rate(double rate_hz, const std::string& field);
// Throws InputError (field "rate") unless fs_hz is a positive, finite sampling rate, Hz.
void check_sampling_rate(double fs_hz);

enum class Weighting { Wk, Wd, Wf, Wc, We, Wj, Wb };

// Corner frequencies (Hz), quality factors and gain of ISO 2631-1 Annex A, ISO 8041-1.
// A corner at infinity (std::numeric_limits<double>::infinity()) makes its
// factor 1.
struct WeightingDefinition {
  Weighting id;
  const char* name;  // "Wk", ...
  const char* use;   // "z seat, feet", ...
  double f1, f2, f3, f4, q4, f5, q5, f6, q6, k;
};

const WeightingDefinition& weighting_definition(Weighting w);
std::string_view weighting_name(Weighting w);
// "Wk", "wk", "k" -> Weighting::Wk. Throws InputError naming `field`.
Weighting parse_weighting(std::string_view text, const std::string& field = "weighting");
// All seven, in the order Wk, Wd, Wf, Wc, We, Wj, Wb.
std::span<const Weighting> all_weightings();

// Analog response W(j2πf), f in Hz (negative f gives the complex conjugate).
// Dimensionless: weighted acceleration per unweighted acceleration.
std::complex<double> weighting_response(Weighting w, double f_hz);
// |W(j2πf)|.
double weighting_magnitude(Weighting w, double f_hz);

enum class WeightingMethod { fft, iir };

// Frequency-weighted signal a_w (same unit as a, same length, same rate).
// fs in Hz. The mean of `a` is removed first (remove_mean): the weightings
// reject DC anyway, but a static offset (gravity on an accelerometer) would
// otherwise start a long high-pass transient at t = 0. Filtering starts from
// rest at the first sample.
std::vector<double> apply_weighting(std::span<const double> a, double fs, Weighting w,
                                    WeightingMethod method = WeightingMethod::fft,
                                    bool remove_mean = true);

// Two signals of equal length weighted at once (one complex FFT pair carries
// both: half the cost of two calls). wa/wb may differ. Either span may be
// empty (its output is then empty).
void apply_weighting_pair(std::span<const double> a, Weighting wa, std::span<const double> b,
                          Weighting wb, double fs, std::vector<double>& out_a,
                          std::vector<double>& out_b, bool remove_mean = true);

// Seconds after which the weighting's impulse response has decayed by e^-18
// (from its slowest pole); the FFT method zero-pads by this much.
double weighting_settling_time(Weighting w);

// The IIR realisation as second-order sections (gain K folded into the first).
SosFilter weighting_sos(Weighting w, double fs);

// Streaming IIR weighting (method iir): one sample in, one out, m/s² both.
class WeightingFilter {
 public:
  WeightingFilter(Weighting w, double fs);
  double process(double a) { return stream_.process(a); }
  void reset() { stream_.reset(); }
  const SosFilter& sos() const { return stream_.filter(); }

 private:
  SosStream stream_;  // transposed direct form II
};

}  // namespace roughride
