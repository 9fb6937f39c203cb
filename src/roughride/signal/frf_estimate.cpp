#include "roughride/signal/frf_estimate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "roughride/error.hpp"

namespace roughride {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double wrap_deg(double d) {
  d = std::fmod(d + 180.0, 360.0);
  if (d < 0) d += 360.0;
  return d - 180.0;
}

}  // namespace

double normal_quantile(double p) {
  if (!(p > 0 && p < 1)) throw InputError("", 0, "confidence", fmt::format("{} is not a probability in (0, 1)", p));
  // Φ(z) = erfc(−z/√2)/2 increases with z; bisect on [−40, 40].
  double lo = -40, hi = 40;
  for (int i = 0; i < 200 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<double> coherence(const CrossSpectra& s) {
  std::vector<double> g(s.frequency.size());
  for (std::size_t k = 0; k < g.size(); ++k) {
    const double d = s.pxx[k] * s.pyy[k];
    g[k] = d > 0 ? std::min(1.0, std::norm(s.pxy[k]) / d) : 0.0;
  }
  return g;
}

FrfEstimate estimate_frf(const CrossSpectra& s, double confidence) {
  if (!(confidence > 0 && confidence < 1))
    throw InputError("", 0, "confidence", fmt::format("confidence {} must lie strictly between 0 and 1", confidence));
  FrfEstimate e;
  const std::size_t m = s.frequency.size();
  e.frequency = s.frequency;
  e.coherence = coherence(s);
  e.confidence = confidence;
  e.equivalent_averages = s.equivalent_averages;
  e.segments = s.segments;
  e.segment_length = s.segment_length;
  const double nd = s.equivalent_averages;
  e.coherence_threshold = nd > 1 ? 1.0 - std::pow(1.0 - confidence, 1.0 / (nd - 1.0)) : 1.0;
  const double z = normal_quantile(0.5 * (1.0 + confidence));
  e.h1.resize(m);
  e.h2.resize(m);
  e.magnitude_lower.resize(m);
  e.magnitude_upper.resize(m);
  e.phase_halfwidth_deg.resize(m);
  e.coherence_lower.resize(m);
  e.coherence_upper.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    const std::complex<double> pxy = s.pxy[k];
    e.h1[k] = s.pxx[k] > 0 ? pxy / s.pxx[k] : std::complex<double>(kNaN, kNaN);
    e.h2[k] = std::norm(pxy) > 0 ? s.pyy[k] / std::conj(pxy) : std::complex<double>(kNaN, kNaN);
    const double g2 = e.coherence[k], g = std::sqrt(g2);
    // Bendat & Piersol, ch. 9 (frf_estimate.hpp): normalised random errors.
    const double eps_gain = g > 0 && nd > 0 ? std::sqrt(1.0 - g2) / (g * std::sqrt(2.0 * nd)) : kNaN;
    const double eps_coh = g > 0 && nd > 0 ? std::sqrt(2.0) * (1.0 - g2) / (g * std::sqrt(nd)) : kNaN;
    const double mag = std::abs(e.h1[k]);
    e.magnitude_lower[k] = std::isfinite(eps_gain) ? mag * std::max(0.0, 1.0 - z * eps_gain) : 0.0;
    e.magnitude_upper[k] = std::isfinite(eps_gain) ? mag * (1.0 + z * eps_gain) : kNaN;
    e.phase_halfwidth_deg[k] = std::isfinite(eps_gain) ? std::min(180.0, z * eps_gain * 180.0 / M_PI) : 180.0;
    e.coherence_lower[k] = std::isfinite(eps_coh) ? std::clamp(g2 * (1.0 - z * eps_coh), 0.0, 1.0) : 0.0;
    e.coherence_upper[k] = std::isfinite(eps_coh) ? std::clamp(g2 * (1.0 + z * eps_coh), 0.0, 1.0) : 1.0;
  }
  return e;
}

FrfAgreement compare_frf(const FrfEstimate& est, std::span<const double> mf,
                         std::span<const std::complex<double>> mh, double band_lo, double band_hi,
                         double min_coherence) {
  if (mf.size() != mh.size() || mf.size() < 2)
    throw InputError("", 0, "model", "the model FRF needs at least two frequencies with a response each");
  for (std::size_t i = 1; i < mf.size(); ++i)
    if (!(mf[i] > mf[i - 1]) || !(mf[i - 1] > 0))
      throw InputError("", 0, "f", fmt::format("model frequencies must be positive and ascend (row {})", i + 1));
  if (!(band_hi > band_lo)) throw InputError("", 0, "--band", "band must be FMIN < FMAX");
  // Unwrapped model phase, so interpolation never crosses a ±180° jump.
  std::vector<double> lf(mf.size()), mag(mf.size()), ph(mf.size());
  for (std::size_t i = 0; i < mf.size(); ++i) {
    lf[i] = std::log(mf[i]);
    mag[i] = std::abs(mh[i]);
    ph[i] = std::arg(mh[i]);
    if (i > 0) ph[i] = ph[i - 1] + std::remainder(ph[i] - ph[i - 1], 2 * M_PI);
  }
  FrfAgreement a;
  const std::size_t m = est.frequency.size();
  a.model_magnitude.assign(m, kNaN);
  a.model_phase_deg.assign(m, kNaN);
  double sum_sq = 0;
  std::size_t in_mag = 0, in_phase = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const double f = est.frequency[k];
    if (!(f >= mf.front() && f <= mf.back())) continue;
    const double l = std::log(f);
    const std::size_t hi = std::size_t(std::upper_bound(lf.begin(), lf.end(), l) - lf.begin());
    const std::size_t i1 = std::clamp<std::size_t>(hi, 1, lf.size() - 1), i0 = i1 - 1;
    const double u = (l - lf[i0]) / (lf[i1] - lf[i0]);
    const double mm = mag[i0] + u * (mag[i1] - mag[i0]);
    const double pm = wrap_deg((ph[i0] + u * (ph[i1] - ph[i0])) * 180.0 / M_PI);
    a.model_magnitude[k] = mm;
    a.model_phase_deg[k] = pm;
    if (f < band_lo || f > band_hi || !(est.coherence[k] >= min_coherence) || !(mm > 0)) continue;
    const double me = std::abs(est.h1[k]);
    const double err_db = 20.0 * std::log10(me / mm);
    const double err_ph = std::abs(wrap_deg(std::arg(est.h1[k]) * 180.0 / M_PI - pm));
    ++a.bins;
    sum_sq += err_db * err_db;
    a.max_magnitude_error_db = std::max(a.max_magnitude_error_db, std::abs(err_db));
    a.max_phase_error_deg = std::max(a.max_phase_error_deg, err_ph);
    if (mm >= est.magnitude_lower[k] && mm <= est.magnitude_upper[k]) ++in_mag;
    if (err_ph <= est.phase_halfwidth_deg[k]) ++in_phase;
  }
  if (a.bins > 0) {
    a.magnitude_within = double(in_mag) / double(a.bins);
    a.phase_within = double(in_phase) / double(a.bins);
    a.rms_magnitude_error_db = std::sqrt(sum_sq / double(a.bins));
  }
  return a;
}

}  // namespace roughride
