#include "roughride/signal/integrate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "roughride/error.hpp"
#include "roughride/signal/filter.hpp"

namespace roughride {

std::vector<double> cumulative_trapezoid(std::span<const double> x, double fs) {
  std::vector<double> y(x.size(), 0.0);
  const double h = 0.5 / fs;
  for (std::size_t i = 1; i < x.size(); ++i) y[i] = y[i - 1] + h * (x[i - 1] + x[i]);
  return y;
}

namespace {

// Zero-phase high-pass of a detrended, oscillating signal. sos_filtfilt
// extends the ends by odd reflection, which continues a straight line well
// but turns a signal that ends away from its mean (a velocity ending at a
// crest) into a step of the mean at the boundary, and the high-pass rings
// on that step for seconds. Mirror (even) extension keeps the mean
// continuous, so the record is padded by mirroring here, by up to 3/fc,
// before sos_filtfilt sees it.
std::vector<double> highpass_mirrored(const SosFilter& hp, double fc, double fs, const std::vector<double>& x) {
  const std::size_t n = x.size();
  const std::size_t pad = std::min<std::size_t>(n - 1, std::size_t(std::ceil(3.0 * fs / fc)));
  std::vector<double> ext;
  ext.reserve(n + 2 * pad);
  for (std::size_t i = pad; i >= 1; --i) ext.push_back(x[i]);
  ext.insert(ext.end(), x.begin(), x.end());
  for (std::size_t i = 1; i <= pad; ++i) ext.push_back(x[n - 1 - i]);
  const std::vector<double> y = sos_filtfilt(hp, ext);
  return std::vector<double>(y.begin() + std::ptrdiff_t(pad), y.begin() + std::ptrdiff_t(pad + n));
}

}  // namespace

IntegratedMotion integrate_acceleration(std::span<const double> a, double fs, const DriftControl& d) {
  if (!(fs > 0)) throw InputError("", 0, "rate", "sampling rate must be positive");
  if (a.size() < 4) throw InputError("", 0, "", "need at least four samples to integrate");
  if (d.highpass_hz < 0 || d.highpass_hz >= fs / 2)
    throw InputError("", 0, "--highpass",
                     fmt::format("drift high-pass {:.6g} Hz must lie between 0 and Nyquist {:.6g} Hz", d.highpass_hz, fs / 2));
  if (d.order < 1) throw InputError("", 0, "--order", "filter order must be at least 1");
  SosFilter hp;
  if (d.highpass_hz > 0) hp = butterworth(d.order, FilterBand::highpass, d.highpass_hz, d.highpass_hz, fs);
  const auto clean = [&](std::vector<double> x) {
    if (d.detrend) x = detrend_linear(x);
    if (d.highpass_hz > 0) x = highpass_mirrored(hp, d.highpass_hz, fs, x);
    return x;
  };
  IntegratedMotion m;
  const std::vector<double> acc = clean(std::vector<double>(a.begin(), a.end()));
  m.velocity = clean(cumulative_trapezoid(acc, fs));
  m.displacement = clean(cumulative_trapezoid(m.velocity, fs));
  return m;
}

}  // namespace roughride
