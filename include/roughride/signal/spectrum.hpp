// Spectral estimates of uniformly sampled signals (time or distance).
// Implementation: src/roughride/signal/spectrum.cpp (KissFFT, double).
#pragma once

#include <complex>
#include <cstddef>
#include <memory>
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

// ---- Additions for road profiles ----------------------------------------

// What Welch removes from each segment before windowing. Profiles with a real
// grade use `linear`: a straight line is not roughness, and leaks into every
// low-frequency bin through the window.
enum class Detrend { none, mean, linear };

// Welch PSD as above with a chosen per-segment detrend.
Spectrum welch_psd(std::span<const double> x, double fs, std::size_t segment_length, Detrend detrend);

// Magnitude-squared coherence |Pxy|² / (Pxx·Pyy) by Welch averaging (Hann,
// 50 % overlap, mean removed per segment); x and y of equal length. Values in
// [0, 1]; biased upwards by about 1/(number of segments) where the true
// coherence is small.
Spectrum welch_coherence(std::span<const double> x, std::span<const double> y, double fs,
                         std::size_t segment_length);

// Welch averages of the auto- and cross-spectra of two signals of equal
// length on the same abscissa: Hann window, segments of `segment_length`
// samples every `step` samples (0: half a segment, 50 % overlap), `detrend`
// removed per segment. One-sided densities per Hz (per cycle/m for
// profiles): pxx in unit_x²/Hz, pyy in unit_y²/Hz, pxy = 2·conj(X)·Y/(fs·Σw²)
// averaged, in unit_x·unit_y/Hz — scipy.signal.csd(x, y) with the same
// window, overlap and detrend. The FRF estimates built on it are in
// frf_estimate.hpp.
struct CrossSpectra {
  std::vector<double> frequency;
  std::vector<double> pxx, pyy;
  std::vector<std::complex<double>> pxy;
  std::size_t segments = 0;        // K, the segments averaged
  std::size_t segment_length = 0;  // samples
  std::size_t step = 0;            // samples between segment starts
  // n_d: the number of independent averages that gives the same variance as
  // K overlapped segments (Welch 1967, IEEE Trans. Audio Electroacoust.
  // AU-15(2), eq. for overlapped segments):
  //   1/n_d = (1/K)·[1 + 2·Σ_{j=1}^{K-1} (1 − j/K)·ρ²(j)],
  //   ρ(j) = Σ_k w_k·w_{k+jS} / Σ_k w_k²  (the sum over the overlap);
  // for Hann at 50 % overlap ρ(1) = 1/6 (Harris 1978, Proc. IEEE 66(1),
  // table I: 16.7 %), so n_d → K/(1 + 1/18) ≈ 0.947·K.
  // Checked against the spread of white-noise estimates (var/mean² = 1/n_d).
  double equivalent_averages = 0;
};
CrossSpectra welch_cross_spectra(std::span<const double> x, std::span<const double> y, double fs,
                                 std::size_t segment_length, Detrend detrend = Detrend::mean, std::size_t step = 0);

// Forward real FFT, unnormalised: X[k] = Σ x[j]·exp(−2πi·jk/n), k = 0 .. n/2
// (n/2 + 1 values). Any length; even lengths use the half-size complex trick.
std::vector<std::complex<double>> rfft(std::span<const double> x);

// Inverse of rfft for a real signal of even length n from its n/2 + 1
// one-sided coefficients, normalised by 1/n (numpy.fft.irfft convention):
// x[j] = (1/n)·[X0 + X_{n/2}(−1)^j + 2·Re Σ_{k=1}^{n/2−1} X_k·exp(2πi·jk/n)].
// Imaginary parts of X0 and X_{n/2} are ignored. Throws std::invalid_argument
// for odd n or a wrong coefficient count.
std::vector<double> irfft(std::span<const std::complex<double>> half, std::size_t n);

// Smallest even size >= n whose only prime factors are 2, 3 and 5 (fast for
// KissFFT's mixed-radix butterflies).
std::size_t fft_fast_size(std::size_t n);

// Welch's PSD of a stream, one sample at a time: the estimate welch_psd(x,
// fs, segment_length) gives for the samples added (Hann, 50 % overlap, mean
// removed per segment), without holding the record — a ring of one segment
// and the running sum of periodograms. Nothing is allocated after
// construction. merge() adds a later stream's periodograms (the segments
// that would straddle the join are not formed), so pieces of one run
// simulated apart can be joined in order.
class WelchAccumulator {
 public:
  // segment_length ≥ 2 samples, fs > 0 (Hz, or samples per metre).
  WelchAccumulator(double fs, std::size_t segment_length);
  WelchAccumulator(WelchAccumulator&&) noexcept;
  WelchAccumulator& operator=(WelchAccumulator&&) noexcept;
  ~WelchAccumulator();
  void add(double x);
  void merge(const WelchAccumulator& later);
  std::size_t segments() const;      // periodograms averaged so far
  std::size_t segment_length() const;
  // The one-sided density (unit²/Hz); empty when no segment is complete.
  Spectrum result() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// A spectrum averaged over log-spaced intervals, `per_decade` of them per
// decade, for drawing a long spectrum in few points: each interval's value
// is the mean of the bins in it, at the mean of their frequencies; empty
// intervals are left out, and so is the zero-frequency bin.
Spectrum log_averaged(const Spectrum& s, int per_decade);

}  // namespace roughride
