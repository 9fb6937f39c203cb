#include "roughride/assess/vibration.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "roughride/error.hpp"

namespace roughride {
namespace {

constexpr double kEightHours = 8 * 3600.0;

double nan_to_zero(double v) { return std::isfinite(v) ? v : 0.0; }

}  // namespace

double WeightedSums::rms() const { return n ? double(std::sqrt(a2 / (long double)n)) : 0.0; }

double WeightedSums::vdv(double fs) const {
  check_sampling_rate(fs);
  return double(std::pow(a4 / fs, 0.25L));
}

double weighted_rms(std::span<const double> aw) {
  WeightedSums s;
  for (double v : aw) s.add(v);
  return s.rms();
}

double vibration_dose_value(std::span<const double> aw, double fs) {
  WeightedSums s;
  for (double v : aw) s.add(v);
  return s.vdv(fs);
}

double motion_sickness_dose(std::span<const double> awf, double fs) {
  check_sampling_rate(fs);
  long double s = 0;
  for (double v : awf) s += (long double)v * v;
  return double(std::sqrt(s / fs));
}

std::vector<double> running_rms_linear(std::span<const double> aw, double fs, double tau_s) {
  check_sampling_rate(fs);
  if (!(tau_s > 0)) throw InputError("", 0, "tau", "integration time must be positive");
  const std::size_t m = std::max<std::size_t>(1, std::size_t(std::lround(tau_s * fs)));
  const double norm = 1.0 / double(m);  // (1/τ)·Σ a² dt with τ = m·dt
  std::vector<double> out(aw.size());
  // Sliding sum in long double: 3.6 M additions and subtractions leave no
  // visible drift, where double would after hours of record.
  long double sum = 0;
  for (std::size_t i = 0; i < aw.size(); ++i) {
    sum += (long double)aw[i] * aw[i];
    if (i >= m) sum -= (long double)aw[i - m] * aw[i - m];
    out[i] = std::sqrt(std::max(0.0, double(sum) * norm));
  }
  return out;
}

std::vector<double> running_rms_exponential(std::span<const double> aw, double fs, double tau_s) {
  check_sampling_rate(fs);
  if (!(tau_s > 0)) throw InputError("", 0, "tau", "integration time must be positive");
  // Exact discretisation of dy/dt = (a² − y)/τ with a² held over each sample
  // interval: unit DC gain, stable at any τ·fs.
  const double alpha = std::exp(-1.0 / (tau_s * fs));
  std::vector<double> out(aw.size());
  double y = 0;
  for (std::size_t i = 0; i < aw.size(); ++i) {
    y = alpha * y + (1 - alpha) * aw[i] * aw[i];
    out[i] = std::sqrt(y);
  }
  return out;
}

AxisVibration evaluate_weighted(std::span<const double> aw, double fs, double tau_s) {
  check_sampling_rate(fs);
  AxisVibration r;
  if (aw.empty()) return r;
  const double T = double(aw.size()) / fs;
  r.aw = weighted_rms(aw);
  r.vdv = vibration_dose_value(aw, fs);
  const auto lin = running_rms_linear(aw, fs, tau_s);
  const auto ex = running_rms_exponential(aw, fs, tau_s);
  r.mtvv = *std::max_element(lin.begin(), lin.end());
  r.mtvv_exponential = *std::max_element(ex.begin(), ex.end());
  for (double v : aw) r.peak = std::max(r.peak, std::abs(v));
  if (r.aw > 0) {
    r.crest_factor = r.peak / r.aw;
    r.mtvv_ratio = r.mtvv / r.aw;
    r.vdv_ratio = r.vdv / (r.aw * std::pow(T, 0.25));
  }
  r.mtvv_flag = r.mtvv_ratio > 1.5;
  r.vdv_flag = r.vdv_ratio > 1.75;
  r.crest_flag = r.crest_factor > 9.0;
  return r;
}

double daily_exposure_a8(double a, double exposure_s) { return a * std::sqrt(exposure_s / kEightHours); }

double scale_vdv(double vdv, double record_s, double exposure_s) {
  if (!(record_s > 0)) return vdv;
  return vdv * std::pow(exposure_s / record_s, 0.25);
}

double vibration_total_value(std::span<const double> k, std::span<const double> a) {
  double s = 0;
  for (std::size_t i = 0; i < std::min(k.size(), a.size()); ++i) s += (k[i] * a[i]) * (k[i] * a[i]);
  return std::sqrt(s);
}

EuDirectiveCheck eu_directive_check(double awx, double awy, double awz, double vdvx, double vdvy,
                                    double vdvz, double record_s, double exposure_s) {
  EuDirectiveCheck c;
  for (double v : {awx, awy, awz, vdvx, vdvy, vdvz, record_s, exposure_s})
    if (std::isinf(v)) throw NumericalError("EU directive check of an infinite vibration level: no verdict");
  const std::array<double, 3> a = {1.4 * nan_to_zero(awx), 1.4 * nan_to_zero(awy), nan_to_zero(awz)};
  const std::array<double, 3> v = {1.4 * nan_to_zero(vdvx), 1.4 * nan_to_zero(vdvy), nan_to_zero(vdvz)};
  const std::size_t i = std::size_t(std::max_element(a.begin(), a.end()) - a.begin());
  c.dominant_axis = std::string(1, "xyz"[i]);
  c.a8 = daily_exposure_a8(a[i], exposure_s);
  c.vdv = scale_vdv(*std::max_element(v.begin(), v.end()), record_s, exposure_s);
  c.action_exceeded = c.a8 > EuDirectiveCheck::kActionA8;
  c.limit_exceeded = c.a8 > EuDirectiveCheck::kLimitA8;
  c.vdv_action_exceeded = c.vdv > EuDirectiveCheck::kActionVdv;
  c.vdv_limit_exceeded = c.vdv > EuDirectiveCheck::kLimitVdv;
  return c;
}

std::vector<std::string> comfort_reactions(double av) {
  struct Band {
    double lo, hi;
    const char* label;
  };
  static const std::array<Band, 6> bands = {{{-1.0, 0.315, "not uncomfortable"},
                                             {0.315, 0.63, "a little uncomfortable"},
                                             {0.5, 1.0, "fairly uncomfortable"},
                                             {0.8, 1.6, "uncomfortable"},
                                             {1.25, 2.5, "very uncomfortable"},
                                             {2.0, INFINITY, "extremely uncomfortable"}}};
  std::vector<std::string> out;
  for (const auto& b : bands)
    if (av >= b.lo && av < b.hi) out.emplace_back(b.label);
  return out;
}

std::string comfort_label(double av) {
  const auto r = comfort_reactions(av);
  std::string s;
  for (std::size_t i = 0; i < r.size(); ++i) s += (i ? " to " : "") + r[i];
  return s;
}

const char* a8_form_name(A8Form form) {
  return form == A8Form::vibration_total_value ? "vibration-total-value" : "highest-axis";
}

namespace {
// No verdict from numbers that are not finite (a sum of a⁴ overflows long
// before the samples do).
void check_finite(const WholeBodyVibration& r) {
  const auto need = [](double v, const std::string& what) {
    if (!std::isfinite(v))
      throw NumericalError(fmt::format("{} is not finite: the accelerations are too large to evaluate (sums "
                                       "overflow), so no verdict is given; check the units of the input",
                                       what));
  };
  for (const auto& a : r.axes) {
    need(a.aw, "a_w of axis " + a.axis);
    need(a.vdv, "VDV of axis " + a.axis);
    need(a.mtvv, "MTVV of axis " + a.axis);
    need(a.mtvv_exponential, "exponential MTVV of axis " + a.axis);
    need(a.peak, "peak of axis " + a.axis);
  }
  need(r.av_health, "a_v (health)");
  need(r.av_comfort, "a_v (comfort)");
  need(r.a8_highest_axis, "A(8)");
  need(r.a8_vibration_total_value, "A(8) (vibration total value)");
  need(r.eu.vdv, "VDV over the exposure");
  need(r.health_aw, "the health guidance level");
  if (r.msdv_z) need(*r.msdv_z, "MSDV_z");
}
}  // namespace

WholeBodyVibration evaluate_whole_body(const WholeBodyInput& in, const VibrationOptions& opt) {
  check_sampling_rate(in.fs);
  if (!(opt.exposure_s > 0)) throw InputError("", 0, "exposure", "exposure time must be positive");
  struct Channel {
    const char* name;
    std::span<const double> data;
    Weighting w;
    double k_health, k_comfort;
  };
  // ISO 2631-1 seated, seat surface: health Wd, Wd, Wk with k = 1.4, 1.4, 1;
  // comfort k = 1; rotational axes We with k = 0.63, 0.4, 0.2 m/rad (comfort only).
  const std::array<Channel, 6> channels = {{{"x", in.x, Weighting::Wd, 1.4, 1.0},
                                            {"y", in.y, Weighting::Wd, 1.4, 1.0},
                                            {"z", in.z, opt.z_weighting, 1.0, 1.0},
                                            {"rx", in.rx, Weighting::We, 0.0, 0.63},
                                            {"ry", in.ry, Weighting::We, 0.0, 0.4},
                                            {"rz", in.rz, Weighting::We, 0.0, 0.2}}};
  std::size_t n = 0;
  for (const auto& c : channels) {
    if (c.data.empty()) continue;
    if (n && c.data.size() != n)
      throw InputError("", 0, c.name, "all channels must have the same number of samples");
    n = c.data.size();
  }
  if (n == 0) throw InputError("", 0, "z", "no acceleration channel given");

  // Below this much data there is no verdict, not a verdict with a warning:
  // the record must span one period of the lowest band edge of the
  // weightings (0.5 Hz: 2 s), and the rate must reach past the band where
  // the seated body is most sensitive (4 to 8 Hz in Wk: 20 Hz, Nyquist 10 Hz).
  if (in.fs < kMinVerdictRate)
    throw InputError("", 0, "rate",
                     fmt::format("a sampling rate of {:.6g} Hz is too low for an ISO 2631-1 evaluation: the "
                                 "weightings reach their peak at 4 to 8 Hz, which needs at least {:g} Hz",
                                 in.fs, kMinVerdictRate));
  if (double(n) / in.fs < kMinVerdictSeconds)
    throw InputError("", 0, "z",
                     fmt::format("{} samples at {:.6g} Hz ({:.3g} s) are too few for an ISO 2631-1 evaluation: it "
                                 "needs at least {:g} s (one period of the weightings' lowest band edge, 0.5 Hz)",
                                 n, in.fs, double(n) / in.fs, kMinVerdictSeconds));

  WholeBodyVibration r;
  r.duration_s = double(n) / in.fs;
  r.exposure_s = opt.exposure_s;
  if (in.fs < 250.0)
    r.warnings.push_back(fmt::format(
        "sampling rate {:.6g} Hz is below 250 Hz: the weightings' band up to 100 Hz is cut at {:.6g} Hz", in.fs,
        in.fs / 2));
  if (r.duration_s < 60.0)
    r.warnings.push_back(fmt::format(
        "record of {:.1f} s is shorter than 60 s: too short for a representative a_w (ISO 2631-1 asks for at "
        "least 108 s)", r.duration_s));
  // The pre-warped bilinear cascade meets the FFT path's 0.5 % of Annex B
  // from 2 kHz up (1 % at 1 kHz, 1.2 % low at 500 Hz near the top band).
  if (opt.method == WeightingMethod::iir && in.fs < 2000.0)
    r.warnings.push_back(fmt::format(
        "the IIR weighting at {:.6g} Hz is off ISO 2631-1 Annex B by more than 0.5 % near the top bands (it meets "
        "0.5 % from 2 000 Hz); the FFT weighting (the default) meets it at any rate", in.fs));

  // Weight the channels two at a time (one complex FFT carries two real
  // signals); z is paired with its own Wf weighting for MSDV.
  std::vector<std::span<const double>> sig;
  std::vector<Weighting> wts;
  std::vector<int> owner;  // channel index, or -1 for the Wf copy of z
  for (std::size_t i = 0; i < channels.size(); ++i)
    if (!channels[i].data.empty()) {
      sig.push_back(channels[i].data);
      wts.push_back(channels[i].w);
      owner.push_back(int(i));
    }
  if (!in.z.empty()) {
    sig.push_back(in.z);
    wts.push_back(Weighting::Wf);
    owner.push_back(-1);
  }
  std::vector<std::vector<double>> weighted(sig.size());
  if (opt.method == WeightingMethod::fft) {
    for (std::size_t i = 0; i < sig.size(); i += 2) {
      std::vector<double> unused;
      if (i + 1 < sig.size())
        apply_weighting_pair(sig[i], wts[i], sig[i + 1], wts[i + 1], in.fs, weighted[i], weighted[i + 1],
                             opt.remove_mean);
      else
        apply_weighting_pair(sig[i], wts[i], {}, wts[i], in.fs, weighted[i], unused, opt.remove_mean);
    }
  } else {
    for (std::size_t i = 0; i < sig.size(); ++i)
      weighted[i] = apply_weighting(sig[i], in.fs, wts[i], WeightingMethod::iir, opt.remove_mean);
  }

  std::array<double, 6> aw{}, vdv{};
  std::array<bool, 6> present{};
  std::vector<double> kh, kc, ah, ac;
  for (std::size_t s = 0; s < sig.size(); ++s) {
    if (owner[s] < 0) {
      r.msdv_z = motion_sickness_dose(weighted[s], in.fs);
      continue;
    }
    const auto& c = channels[std::size_t(owner[s])];
    AxisVibration a = evaluate_weighted(weighted[s], in.fs, opt.tau_s);
    a.axis = c.name;
    a.weighting = c.w;
    aw[std::size_t(owner[s])] = a.aw;
    vdv[std::size_t(owner[s])] = a.vdv;
    present[std::size_t(owner[s])] = true;
    if (c.k_health > 0) {
      kh.push_back(c.k_health);
      ah.push_back(a.aw);
    }
    kc.push_back(c.k_comfort);
    ac.push_back(a.aw);
    r.axes.push_back(std::move(a));
  }
  r.av_health = vibration_total_value(kh, ah);
  r.av_comfort = vibration_total_value(kc, ac);
  r.eu = eu_directive_check(aw[0], aw[1], aw[2], vdv[0], vdv[1], vdv[2], r.duration_s, opt.exposure_s);
  r.a8 = r.eu.a8;
  r.a8_form = opt.a8_form;
  r.a8_highest_axis = r.eu.a8;
  r.a8_vibration_total_value = daily_exposure_a8(r.av_health, opt.exposure_s);
  if (opt.a8_form == A8Form::vibration_total_value) {
    r.eu.a8 = r.a8_vibration_total_value;
    r.eu.dominant_axis = "a_v";
    r.eu.action_exceeded = r.eu.a8 > EuDirectiveCheck::kActionA8;
    r.eu.limit_exceeded = r.eu.a8 > EuDirectiveCheck::kLimitA8;
  }
  r.a8 = r.eu.a8;
  r.health_aw = std::max({1.4 * aw[0], 1.4 * aw[1], aw[2]});
  r.health_zone = r.health_aw < 0.45 ? "below" : (r.health_aw <= 0.9 ? "caution" : "above");
  r.comfort_reactions = comfort_reactions(r.av_comfort);
  r.comfort = comfort_label(r.av_comfort);
  if (!present[2] && (present[0] || present[1]))
    r.warnings.push_back("no z axis: a_v and A(8) from the horizontal axes only");
  check_finite(r);
  return r;
}

}  // namespace roughride
