#include "roughride/signal/spectrum.hpp"
#include "roughride/signal/filter.hpp"

#include <fmt/format.h>
#include <kissfft.hh>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "roughride/error.hpp"
#include "roughride/limits.hpp"

namespace roughride {
namespace {

using cpx = std::complex<double>;

// Periodic Hann window (scipy's default for Welch): the segments tile
// without a doubled end sample, so 50 % overlap sums to a constant.
std::vector<double> hann(std::size_t n) {
  std::vector<double> w(n);
  for (std::size_t j = 0; j < n; ++j) w[j] = 0.5 - 0.5 * std::cos(2.0 * M_PI * double(j) / double(n));
  return w;
}

void remove_trend(std::vector<double>& seg, Detrend detrend) {
  const std::size_t n = seg.size();
  if (detrend == Detrend::none || n == 0) return;
  const LineFit fit = fit_line(seg);
  if (detrend == Detrend::mean || n < 2) {
    for (double& v : seg) v -= fit.mean;
    return;
  }
  for (std::size_t j = 0; j < n; ++j) seg[j] -= fit.at(j);
}

// A real FFT of one length, planned once, for the many equal segments of
// Welch's method. Even n: one complex FFT of n/2 points of the samples taken
// in pairs (z_j = x_2j + i·x_2j+1), unpacked with precomputed twiddles;
// kissfft's own transform_real recomputes its unpacking twiddles with exp()
// on every call (a tenth of a long profile's analysis). Odd n: the complex
// FFT of n points. Written here because KissFFT has no reusable real plan.
class RealFft {
 public:
  explicit RealFft(std::size_t n)
      : n_(n), m_(n / 2), fft_(n % 2 == 0 ? n / 2 : n, false), buffer_(n % 2 == 0 ? n / 2 : n) {
    if (n % 2 == 0) {
      twiddle_.resize(m_ + 1);
      for (std::size_t k = 0; k <= m_; ++k) twiddle_[k] = std::polar(1.0, -2.0 * M_PI * double(k) / double(n));
    } else {
      input_.resize(n);
    }
  }
  std::size_t bins() const { return n_ / 2 + 1; }
  // out[0 .. n/2] = X_k of x[0 .. n).
  void transform(const double* x, cpx* out) {
    if (n_ % 2 != 0) {
      for (std::size_t j = 0; j < n_; ++j) input_[j] = cpx(x[j], 0.0);
      fft_.transform(input_.data(), buffer_.data());
      std::copy(buffer_.begin(), buffer_.begin() + std::ptrdiff_t(bins()), out);
      return;
    }
    // std::complex<double> is layout-compatible with double[2].
    fft_.transform(reinterpret_cast<const cpx*>(x), buffer_.data());
    const cpx* z = buffer_.data();
    out[0] = cpx(z[0].real() + z[0].imag(), 0.0);
    out[m_] = cpx(z[0].real() - z[0].imag(), 0.0);
    for (std::size_t k = 1; k < m_; ++k) {
      const cpx a = z[k], b = std::conj(z[m_ - k]);
      const cpx even = 0.5 * (a + b), odd = cpx(0.0, -0.5) * (a - b);
      out[k] = even + twiddle_[k] * odd;
    }
  }

 private:
  std::size_t n_, m_;
  kissfft<double> fft_;
  std::vector<cpx> buffer_, twiddle_, input_;
};

// Index of the last bin that is doubled in a one-sided density: every bin but
// DC and (for even lengths) Nyquist has a mirror image at negative frequency.
bool is_mirrored(std::size_t k, std::size_t n) { return k > 0 && !(n % 2 == 0 && k == n / 2); }

}  // namespace

std::size_t fft_fast_size(std::size_t n) {
  if (n < 2) return 2;
  std::size_t best = 0;
  // Enumerate 2^a·3^b·5^c >= n with a >= 1; at most a few hundred candidates.
  for (std::size_t p5 = 1;; p5 *= 5) {
    for (std::size_t p35 = p5;; p35 *= 3) {
      std::size_t v = 2 * p35;
      while (v < n) v *= 2;
      if (best == 0 || v < best) best = v;
      if (p35 * 2 >= n) break;
    }
    if (p5 * 2 >= n) break;
  }
  return best;
}

std::vector<cpx> rfft(std::span<const double> x) {
  const std::size_t n = x.size();
  if (n == 0) return {};
  if (n == 1) return {cpx(x[0], 0.0)};
  RealFft plan(n);
  std::vector<cpx> out(plan.bins());
  plan.transform(x.data(), out.data());
  return out;
}

std::vector<double> irfft(std::vector<cpx>&& half, std::size_t n) {
  if (n == 0 || n % 2 != 0) throw std::invalid_argument("irfft: length must be even and positive");
  const std::size_t m = n / 2;
  if (half.size() != m + 1) throw std::invalid_argument("irfft: expected n/2 + 1 coefficients");
  // Half-size complex inverse: z[j] = x[2j] + i·x[2j+1] has the spectrum
  // Z[k] = E[k] + i·O[k] with E, O the spectra of the even and odd samples,
  // recovered pairwise (k, m−k) from X. Done in place in `half`, so the peak
  // memory is the coefficients plus the output.
  half[0] = cpx(half[0].real(), 0.0);
  half[m] = cpx(half[m].real(), 0.0);
  for (std::size_t k = 0; k <= m / 2; ++k) {
    const std::size_t k2 = m - k;
    const cpx xa = half[k], xb = half[k2];
    auto z_of = [m](cpx xk, cpx xmk, std::size_t kk) {
      const cpx e = 0.5 * (xk + std::conj(xmk));
      const cpx o = 0.5 * (xk - std::conj(xmk)) * std::polar(1.0, M_PI * double(kk) / double(m));
      return e + cpx(0.0, 1.0) * o;
    };
    const cpx za = z_of(xa, xb, k);
    const cpx zb = z_of(xb, xa, k2);
    half[k] = za;
    if (k2 < m) half[k2] = zb;
  }
  std::vector<double> out(n);
  kissfft<double> fft(m, true);
  // std::complex<double> is layout-compatible with double[2] (C++11
  // [complex.numbers]), so the interleaved result is the real signal.
  fft.transform(half.data(), reinterpret_cast<cpx*>(out.data()));
  const double scale = 1.0 / double(m);
  for (double& v : out) v *= scale;
  return out;
}

std::vector<double> irfft(std::span<const cpx> half, std::size_t n) {
  return irfft(std::vector<cpx>(half.begin(), half.end()), n);
}

Spectrum welch_psd(std::span<const double> x, double fs, std::size_t segment_length) {
  return welch_psd(x, fs, segment_length, Detrend::mean);
}

Spectrum welch_psd(std::span<const double> x, double fs, std::size_t segment_length, Detrend detrend) {
  Spectrum s;
  const std::size_t n = x.size();
  if (n < 2) return s;
  if (!(fs > 0)) throw InputError("", 0, "fs", "sampling rate must be positive");
  const std::size_t len = std::max<std::size_t>(2, std::min(segment_length, n));
  const std::size_t step = std::max<std::size_t>(1, len / 2);
  const std::vector<double> w = hann(len);
  double u = 0;
  for (double v : w) u += v * v;
  const std::size_t bins = len / 2 + 1;
  std::vector<double> acc(bins, 0.0);
  std::vector<double> seg(len);
  std::vector<cpx> spec(bins);
  RealFft plan(len);
  std::size_t count = 0;
  for (std::size_t start = 0; start + len <= n; start += step) {
    seg.assign(x.begin() + std::ptrdiff_t(start), x.begin() + std::ptrdiff_t(start + len));
    remove_trend(seg, detrend);
    for (std::size_t j = 0; j < len; ++j) seg[j] *= w[j];
    plan.transform(seg.data(), spec.data());
    for (std::size_t k = 0; k < bins; ++k) acc[k] += std::norm(spec[k]);
    ++count;
  }
  s.frequency.resize(bins);
  s.value.resize(bins);
  const double scale = 1.0 / (double(count) * fs * u);
  for (std::size_t k = 0; k < bins; ++k) {
    s.frequency[k] = double(k) * fs / double(len);
    s.value[k] = acc[k] * scale * (is_mirrored(k, len) ? 2.0 : 1.0);
  }
  return s;
}

CrossSpectra welch_cross_spectra(std::span<const double> x, std::span<const double> y, double fs,
                                 std::size_t segment_length, Detrend detrend, std::size_t step) {
  if (x.size() != y.size())
    throw InputError("", 0, "y", fmt::format("cross-spectra need two signals of equal length ({} and {} samples)",
                                             x.size(), y.size()));
  CrossSpectra s;
  const std::size_t n = x.size();
  if (n < 2) return s;
  if (!(fs > 0)) throw InputError("", 0, "fs", "sampling rate must be positive");
  const std::size_t len = std::max<std::size_t>(2, std::min(segment_length, n));
  if (step == 0) step = std::max<std::size_t>(1, len / 2);
  const std::vector<double> w = hann(len);
  double u = 0;
  for (double v : w) u += v * v;
  const std::size_t bins = len / 2 + 1;
  s.pxx.assign(bins, 0.0);
  s.pyy.assign(bins, 0.0);
  s.pxy.assign(bins, cpx(0.0, 0.0));
  std::vector<double> sx(len), sy(len);
  std::vector<cpx> fx(bins), fy(bins);
  RealFft plan(len);
  std::size_t count = 0;
  for (std::size_t start = 0; start + len <= n; start += step) {
    sx.assign(x.begin() + std::ptrdiff_t(start), x.begin() + std::ptrdiff_t(start + len));
    sy.assign(y.begin() + std::ptrdiff_t(start), y.begin() + std::ptrdiff_t(start + len));
    remove_trend(sx, detrend);
    remove_trend(sy, detrend);
    for (std::size_t j = 0; j < len; ++j) {
      sx[j] *= w[j];
      sy[j] *= w[j];
    }
    plan.transform(sx.data(), fx.data());
    plan.transform(sy.data(), fy.data());
    for (std::size_t k = 0; k < bins; ++k) {
      s.pxx[k] += std::norm(fx[k]);
      s.pyy[k] += std::norm(fy[k]);
      s.pxy[k] += std::conj(fx[k]) * fy[k];
    }
    ++count;
  }
  s.segments = count;
  s.segment_length = len;
  s.step = step;
  s.frequency.resize(bins);
  const double scale = 1.0 / (double(count) * fs * u);
  for (std::size_t k = 0; k < bins; ++k) {
    s.frequency[k] = double(k) * fs / double(len);
    const double m = scale * (is_mirrored(k, len) ? 2.0 : 1.0);
    s.pxx[k] *= m;
    s.pyy[k] *= m;
    s.pxy[k] *= m;
  }
  // Welch's variance factor of overlapped segments (spectrum.hpp).
  double sum = 0;
  for (std::size_t j = 1; j < count && j * step < len; ++j) {
    double c = 0;
    for (std::size_t k = 0; k + j * step < len; ++k) c += w[k] * w[k + j * step];
    const double rho = c / u;
    sum += (1.0 - double(j) / double(count)) * rho * rho;
  }
  s.equivalent_averages = double(count) / (1.0 + 2.0 * sum);
  return s;
}

Spectrum welch_coherence(std::span<const double> x, std::span<const double> y, double fs,
                         std::size_t segment_length) {
  const CrossSpectra c = welch_cross_spectra(x, y, fs, segment_length, Detrend::mean);
  Spectrum s;
  s.frequency = c.frequency;
  s.value.resize(c.frequency.size());
  for (std::size_t k = 0; k < s.value.size(); ++k) {
    const double d = c.pxx[k] * c.pyy[k];
    s.value[k] = d > 0 ? std::norm(c.pxy[k]) / d : 0.0;
  }
  return s;
}

Spectrum periodogram(std::span<const double> x, double fs, std::size_t pad_to) {
  Spectrum s;
  const std::size_t n = x.size();
  if (n == 0) return s;
  if (!(fs > 0)) throw InputError("", 0, "fs", "sampling rate must be positive");
  check_sample_count(double(pad_to), "zero-padding to " + std::to_string(pad_to), "", 0, "--pad");
  const std::size_t m = std::max(n, pad_to);
  std::vector<double> buf(m, 0.0);
  std::copy(x.begin(), x.end(), buf.begin());
  const std::vector<cpx> spec = rfft(buf);
  s.frequency.resize(spec.size());
  s.value.resize(spec.size());
  const double scale = 1.0 / (fs * double(n));
  for (std::size_t k = 0; k < spec.size(); ++k) {
    s.frequency[k] = double(k) * fs / double(m);
    s.value[k] = std::norm(spec[k]) * scale * (is_mirrored(k, m) ? 2.0 : 1.0);
  }
  return s;
}

Spectrum amplitude_spectrum(std::span<const double> x, double fs) {
  Spectrum s;
  const std::size_t n = x.size();
  if (n == 0) return s;
  if (!(fs > 0)) throw InputError("", 0, "fs", "sampling rate must be positive");
  const std::vector<cpx> spec = rfft(x);
  s.frequency.resize(spec.size());
  s.value.resize(spec.size());
  for (std::size_t k = 0; k < spec.size(); ++k) {
    s.frequency[k] = double(k) * fs / double(n);
    s.value[k] = std::abs(spec[k]) / double(n) * (is_mirrored(k, n) ? 2.0 : 1.0);
  }
  return s;
}

// ---- streaming Welch ------------------------------------------------------------

struct WelchAccumulator::State {
  double fs;
  std::size_t len, step;
  std::vector<double> window, ring, segment, sum;
  std::vector<cpx> spec;
  double window_power = 0;
  std::size_t added = 0;        // samples seen
  std::size_t head = 0;         // ring index of the next sample
  std::size_t count = 0;        // periodograms in `sum`
  RealFft plan;
  State(double fs_, std::size_t n)
      : fs(fs_), len(n), step(std::max<std::size_t>(1, n / 2)), window(hann(n)), ring(n, 0.0), segment(n),
        sum(n / 2 + 1, 0.0), spec(n / 2 + 1), plan(n) {
    for (double v : window) window_power += v * v;
  }
};

WelchAccumulator::WelchAccumulator(double fs, std::size_t segment_length) {
  if (!(fs > 0) || !std::isfinite(fs)) throw InputError("", 0, "fs", "sampling rate must be positive");
  if (segment_length < 2) throw InputError("", 0, "segment_length", "a Welch segment needs at least 2 samples");
  state_ = std::make_unique<State>(fs, segment_length);
}
WelchAccumulator::WelchAccumulator(WelchAccumulator&&) noexcept = default;
WelchAccumulator& WelchAccumulator::operator=(WelchAccumulator&&) noexcept = default;
WelchAccumulator::~WelchAccumulator() = default;

void WelchAccumulator::add(double x) {
  State& s = *state_;
  s.ring[s.head] = x;
  s.head = s.head + 1 == s.len ? 0 : s.head + 1;
  ++s.added;
  // A segment ends at samples len, len + step, len + 2·step, … as welch_psd's do.
  if (s.added < s.len || (s.added - s.len) % s.step != 0) return;
  double mean = 0;
  for (std::size_t j = 0; j < s.len; ++j) {
    const std::size_t r = s.head + j < s.len ? s.head + j : s.head + j - s.len;  // oldest first
    s.segment[j] = s.ring[r];
    mean += s.ring[r];
  }
  mean /= double(s.len);
  for (std::size_t j = 0; j < s.len; ++j) s.segment[j] = (s.segment[j] - mean) * s.window[j];
  s.plan.transform(s.segment.data(), s.spec.data());
  for (std::size_t k = 0; k < s.sum.size(); ++k) s.sum[k] += std::norm(s.spec[k]);
  ++s.count;
}

void WelchAccumulator::merge(const WelchAccumulator& later) {
  State& s = *state_;
  const State& o = *later.state_;
  if (o.len != s.len || o.fs != s.fs)
    throw std::invalid_argument("WelchAccumulator::merge: different segment lengths or rates");
  for (std::size_t k = 0; k < s.sum.size(); ++k) s.sum[k] += o.sum[k];
  s.count += o.count;
}

std::size_t WelchAccumulator::segments() const { return state_->count; }
std::size_t WelchAccumulator::segment_length() const { return state_->len; }

Spectrum WelchAccumulator::result() const {
  const State& s = *state_;
  Spectrum out;
  if (s.count == 0) return out;
  const std::size_t bins = s.sum.size();
  out.frequency.resize(bins);
  out.value.resize(bins);
  const double scale = 1.0 / (double(s.count) * s.fs * s.window_power);
  for (std::size_t k = 0; k < bins; ++k) {
    out.frequency[k] = double(k) * s.fs / double(s.len);
    out.value[k] = s.sum[k] * scale * (is_mirrored(k, s.len) ? 2.0 : 1.0);
  }
  return out;
}

Spectrum log_averaged(const Spectrum& s, int per_decade) {
  if (per_decade < 1) throw std::invalid_argument("log_averaged: per_decade must be at least 1");
  Spectrum out;
  std::size_t k = 0;
  while (k < s.frequency.size() && !(s.frequency[k] > 0)) ++k;
  while (k < s.frequency.size()) {
    const double lo = std::floor(std::log10(s.frequency[k]) * per_decade);
    const double hi = std::pow(10.0, (lo + 1) / per_decade);
    double f = 0, v = 0;
    std::size_t n = 0;
    for (; k < s.frequency.size() && s.frequency[k] < hi; ++k, ++n) {
      f += s.frequency[k];
      v += s.value[k];
    }
    if (n == 0) {  // a rounding edge: the bin sits on the boundary
      f = s.frequency[k];
      v = s.value[k];
      n = 1;
      ++k;
    }
    out.frequency.push_back(f / double(n));
    out.value.push_back(v / double(n));
  }
  return out;
}

}  // namespace roughride
