#include "roughride/solve/spectral.hpp"

#include "roughride/tire/contact.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "roughride/assess/third_octave.hpp"
#include "roughride/error.hpp"
#include "roughride/limits.hpp"

namespace roughride {
namespace {

using cpx = std::complex<double>;

// Index range [lo, hi] of grid points bracketing [a, b] (so a partial first
// or last interval is included and band_rms can clip it).
std::pair<std::size_t, std::size_t> bracket(const std::vector<double>& f, double a, double b) {
  std::size_t lo = std::size_t(std::upper_bound(f.begin(), f.end(), a) - f.begin());
  lo = lo > 0 ? lo - 1 : 0;
  std::size_t hi = std::size_t(std::lower_bound(f.begin(), f.end(), b) - f.begin());
  hi = std::min(hi, f.size() - 1);
  return {lo, hi};
}

// The share of the left track in each tyre's input: 1 on "" or "left", 0 on
// "right", and for a `surface` tyre its place between the tracks at
// ±width/2, linear across and clamped outside (as surface_line in the time
// domain). A model whose tyres all read one track has one: two_tracks false
// and every share 1.
std::vector<double> left_shares(const Model& model, double width, bool& two_tracks) {
  std::vector<double> share(model.tires.size(), 1.0);
  for (std::size_t i = 0; i < share.size(); ++i) {
    const Tire& t = model.tires[i];
    if (t.track == TireTrack::right) share[i] = 0.0;
    else if (t.track == TireTrack::surface) share[i] = width > 0 ? std::clamp(0.5 + t.position.y() / width, 0.0, 1.0) : 1.0;
  }
  two_tracks = std::any_of(share.begin(), share.end(), [&](double a) { return a != share.front(); }) ||
               (!share.empty() && share.front() != 0.0 && share.front() != 1.0);
  if (!two_tracks) std::fill(share.begin(), share.end(), 1.0);
  return share;
}

double input_width(const Model& model, const RoadInput& road) {
  return road.track_width > 0 ? road.track_width : model_track_width(model);
}

// A tyre's contact-patch gain on a road wave of wavenumber k (rad/m), at
// its static deflection (tire/contact.hpp): 1 for point and enveloping tyres.
PatchGain patch_gain(const Model& model, std::size_t tyre, double k) {
  return contact_patch_gain(model.tires[tyre], model.static_state.tire_deflection[Eigen::Index(tyre)], k);
}

CoherenceModel effective_coherence(const RoadInput& road) {
  CoherenceModel c = road.coherence;
  if (c.kind == CoherenceModel::Kind::parametric && !c.w_given) c.w = road.psd.waviness();
  return c;
}

void check_band(double f_min, double f_max, int points) {
  if (!(f_min > 0) || !(f_max > f_min) || !std::isfinite(f_max))
    throw InputError("", 0, "--band", fmt::format("band {:.6g}:{:.6g} Hz must have 0 < FMIN < FMAX", f_min, f_max));
  if (points < 2) throw InputError("", 0, "--points", fmt::format("{} points: need at least 2", points));
}

}  // namespace

// ---- Grid ---------------------------------------------------------------------

std::vector<double> log_frequency_grid(double f_min, double f_max, int points) {
  check_band(f_min, f_max, points);
  check_sample_count(double(points), "frequency points", "", 0, "--points");
  std::vector<double> f(static_cast<std::size_t>(points));
  const double step = std::log(f_max / f_min) / double(points - 1);
  for (int i = 0; i < points; ++i) f[std::size_t(i)] = f_min * std::exp(step * double(i));
  f.back() = f_max;
  return f;
}

double integrate_log_trapezoid(std::span<const double> f, std::span<const double> y) {
  if (f.size() != y.size()) throw InputError("", 0, "psd", "frequency and value lengths differ");
  double s = 0;
  for (std::size_t i = 0; i + 1 < f.size(); ++i)
    s += 0.5 * (y[i] * f[i] + y[i + 1] * f[i + 1]) * std::log(f[i + 1] / f[i]);
  return s;
}

// ---- Engine -------------------------------------------------------------------

FrequencyResponseEngine::FrequencyResponseEngine(const LinearModel& lin, const Model* model) {
  check_linear_stability(lin, model, "a frequency response");
  build(lin, lin.channels);
}

FrequencyResponseEngine::FrequencyResponseEngine(const LinearModel& lin, const Model& model) {
  check_linear_stability(lin, &model, "a frequency response");
  std::vector<ChannelRow> rows = lin.channels;
  const Eigen::Index ns = lin.a.rows(), nt = lin.b_road.cols(), n = lin.dof;
  for (Eigen::Index t = 0; t < nt; ++t) {
    ChannelRow r{Eigen::RowVectorXd::Zero(ns), Eigen::RowVectorXd::Zero(ns), Eigen::RowVectorXd::Zero(nt),
                 Eigen::RowVectorXd::Zero(nt)};
    const double k = lin.tire_stiffness[t], c = lin.tire_damping[t];
    r.state.head(n) = k * model.tire_rows.row(t);
    r.state.segment(n, n) = c * model.tire_rows.row(t);
    r.road[t] = -k;
    r.road_rate[t] = -c;
    rows.push_back(std::move(r));
  }
  build(lin, rows);
  channels_ = int(lin.channels.size());
}

void FrequencyResponseEngine::build(const LinearModel& lin, const std::vector<ChannelRow>& rows) {
  const Eigen::Index ns = lin.a.rows();
  const Eigen::Index no = Eigen::Index(rows.size());
  const Eigen::Index nt = lin.b_road.cols();
  states_ = int(ns);
  tyres_ = int(nt);
  outputs_ = int(no);
  channels_ = int(lin.channels.size());
  Eigen::MatrixXd q = Eigen::MatrixXd::Identity(ns, ns);
  Eigen::MatrixXd h = lin.a;
  if (ns > 2) {
    Eigen::HessenbergDecomposition<Eigen::MatrixXd> hd(lin.a);
    h = hd.matrixH();
    q = hd.matrixQ();
  }
  Eigen::MatrixXd cs(no, ns), cr(no, ns), dr(no, nt), dd(no, nt);
  for (Eigen::Index c = 0; c < no; ++c) {
    const ChannelRow& r = rows[std::size_t(c)];
    cs.row(c) = r.state;
    cr.row(c) = r.state_rate;
    dr.row(c) = r.road;
    dd.row(c) = r.road_rate;
  }
  const auto row_major = [](const Eigen::MatrixXd& m) {
    std::vector<double> v(std::size_t(m.size()));
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(v.data(), m.rows(), m.cols()) = m;
    return v;
  };
  h_ = row_major(h);
  b_road_ = row_major(q.transpose() * lin.b_road);
  b_rate_ = row_major(q.transpose() * lin.b_rate);
  c_state_ = row_major(cs * q);
  c_rate_ = row_major(cr * q);
  d_road_ = row_major(dr);
  d_rate_ = row_major(dd);
  work_.assign(std::size_t(ns * ns), cpx(0.0, 0.0));
}

void FrequencyResponseEngine::combined_response(double omega, const Eigen::MatrixXcd& weights,
                                                Eigen::MatrixXcd& out, const Eigen::MatrixXcd* rate_weights) const {
  // Hand-written loops: at this size (tens of states) Eigen's dynamic-size
  // temporaries cost more than the arithmetic, and Eigen has no Hessenberg
  // solver. mul() is the plain complex product (std::complex's operator*
  // adds NaN/Inf recovery that the values here never need).
  const auto mul = [](cpx a, cpx b) {
    return cpx(a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real());
  };
  const int n = states_, nt = tyres_, no = outputs_;
  const int m = int(weights.cols());
  if (weights.rows() != nt) throw InputError("", 0, "weights", "one weight row per tyre expected");
  const Eigen::MatrixXcd& rw = rate_weights ? *rate_weights : weights;
  if (rw.rows() != nt || rw.cols() != m) throw InputError("", 0, "weights", "rate weights must match the weights");
  rhs_.assign(std::size_t(n * m), cpx(0.0, 0.0));
  // Right-hand side Qᵀ(B_road + jω·B_rate)·weights, row-major n × m.
  for (int i = 0; i < n; ++i) {
    const double* br = &b_road_[std::size_t(i * nt)];
    const double* bd = &b_rate_[std::size_t(i * nt)];
    for (int t = 0; t < nt; ++t) {
      if (br[t] == 0.0 && bd[t] == 0.0) continue;
      const cpx rate(0.0, omega * bd[t]);
      for (int k = 0; k < m; ++k) rhs_[std::size_t(i * m + k)] += br[t] * weights(t, k) + mul(rate, rw(t, k));
    }
  }
  // (jωI − H) is upper Hessenberg: eliminate the single subdiagonal entry of
  // each column, swapping with the next row when that is the larger pivot:
  // O(n²) per frequency instead of an LU's O(n³).
  cpx* w = work_.data();
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - 1); j < n; ++j) w[i * n + j] = cpx(-h_[std::size_t(i * n + j)], i == j ? omega : 0.0);
  cpx* x = rhs_.data();
  for (int k = 0; k + 1 < n; ++k) {
    cpx* rk = w + k * n;
    cpx* rk1 = w + (k + 1) * n;
    if (std::norm(rk1[k]) > std::norm(rk[k])) {
      std::swap_ranges(rk + k, rk + n, rk1 + k);
      std::swap_ranges(x + k * m, x + (k + 1) * m, x + (k + 1) * m);
    }
    if (rk[k] == cpx(0.0, 0.0))
      throw NumericalError(fmt::format("frequency response: jωI − A is singular at ω = {} rad/s", omega));
    const cpx l = rk1[k] / rk[k];
    if (l == cpx(0.0, 0.0)) continue;
    for (int j = k + 1; j < n; ++j) rk1[j] -= mul(l, rk[j]);
    for (int c = 0; c < m; ++c) x[(k + 1) * m + c] -= mul(l, x[k * m + c]);
  }
  for (int i = n - 1; i >= 0; --i) {
    const cpx* ri = w + i * n;
    if (ri[i] == cpx(0.0, 0.0))
      throw NumericalError(fmt::format("frequency response: jωI − A is singular at ω = {} rad/s", omega));
    const cpx inv = 1.0 / ri[i];
    for (int c = 0; c < m; ++c) {
      cpx s = x[i * m + c];
      for (int j = i + 1; j < n; ++j) s -= mul(ri[j], x[j * m + c]);
      x[i * m + c] = mul(s, inv);
    }
  }
  // x = Qᵀ·state; the output rows already include Q.
  out.resize(no, m);
  for (int o = 0; o < no; ++o) {
    const double* cs = &c_state_[std::size_t(o * n)];
    const double* cr = &c_rate_[std::size_t(o * n)];
    const double* dr = &d_road_[std::size_t(o * nt)];
    const double* dd = &d_rate_[std::size_t(o * nt)];
    for (int c = 0; c < m; ++c) {
      cpx s(0.0, 0.0);
      for (int i = 0; i < n; ++i) s += mul(cpx(cs[i], omega * cr[i]), x[i * m + c]);
      for (int t = 0; t < nt; ++t) s += dr[t] * weights(t, c) + mul(cpx(0.0, omega * dd[t]), rw(t, c));
      out(o, c) = s;
    }
  }
}

Eigen::MatrixXcd FrequencyResponseEngine::tyre_response(double omega) const {
  Eigen::MatrixXcd out;
  combined_response(omega, Eigen::MatrixXcd::Identity(tyres(), tyres()), out);
  return out;
}

// ---- Road input ---------------------------------------------------------------

std::vector<double> tyre_delays(const Model& model, double speed) {
  if (!(speed > 0)) throw InputError("", 0, "--speed", "speed must be positive");
  std::vector<double> tau(model.tires.size());
  for (std::size_t i = 0; i < tau.size(); ++i) tau[i] = model.tires[i].offset / speed;
  return tau;
}

Eigen::MatrixXcd road_input_spectrum(const Model& model, const RoadInput& road, double speed, double f_hz) {
  const std::vector<double> tau = tyre_delays(model, speed);
  bool two = false;
  const std::vector<double> share = left_shares(model, input_width(model, road), two);
  const CoherenceModel coh = effective_coherence(road);
  const double n = f_hz / speed;
  const double g = road.psd.gd(n) / speed;
  const double gamma = std::sqrt(std::clamp(coh.gamma2(n), 0.0, 1.0));
  const double w = 2.0 * M_PI * f_hz;
  const Eigen::Index nt = Eigen::Index(tau.size());
  Eigen::MatrixXcd s(nt, nt);
  for (Eigen::Index i = 0; i < nt; ++i)
    for (Eigen::Index k = 0; k < nt; ++k) {
      // Inputs λ·z_left + (1 − λ)·z_right: their cross-spectrum's coherence part.
      const double li = share[std::size_t(i)], lk = share[std::size_t(k)];
      const double c = li * lk + (1 - li) * (1 - lk) + (li * (1 - lk) + lk * (1 - li)) * gamma;
      s(i, k) = g * c * std::polar(1.0, -w * (tau[std::size_t(i)] - tau[std::size_t(k)])) *
                patch_gain(model, std::size_t(i), 2 * M_PI * n).height * patch_gain(model, std::size_t(k), 2 * M_PI * n).height;
    }
  return s;
}


// ---- Analysis -------------------------------------------------------------------

SpectralResult spectral_analysis(const Model& model, const RoadInput& road, const SpectralOptions& options) {
  const LinearModel lin = linearize(model, options.speed);
  const FrequencyResponseEngine engine(lin, model);
  return spectral_analysis(model, lin, engine, road, options);
}

SpectralResult spectral_analysis(const Model& model, const LinearModel& lin, const FrequencyResponseEngine& engine,
                                 const RoadInput& road, const SpectralOptions& o) {
  check_band(o.f_min, o.f_max, o.points);
  const std::vector<double> tau = tyre_delays(model, o.speed);
  const int nch = int(model.channels.size());
  const int nt = int(model.tires.size());
  if (engine.channels() != nch || engine.tyres() != nt)
    throw InputError("", 0, "model", "the frequency-response engine was built for another model");

  std::vector<int> selected = o.channels;
  if (selected.empty())
    for (int i = 0; i < nch; ++i) selected.push_back(i);
  for (int c : selected)
    if (c < 0 || c >= nch) throw InputError("", 0, "--channels", fmt::format("channel index {} out of range", c));
  const std::vector<std::optional<Weighting>> weightings =
      o.weightings.empty() ? acceleration_weightings(model) : o.weightings;
  if (int(weightings.size()) != nch) throw InputError("", 0, "weightings", "one weighting entry per channel expected");
  int seat = o.seat_channel == -1 ? seat_channel(model, weightings) : o.seat_channel;
  if (seat >= nch) throw InputError("", 0, "--seat", fmt::format("channel index {} out of range", seat));
  if (seat < 0) seat = -1;

  // Channels to compute: the selected ones and the seat.
  std::vector<int> compute = selected;
  if (seat >= 0 && std::find(compute.begin(), compute.end(), seat) == compute.end()) compute.push_back(seat);

  SpectralResult res;
  res.speed = o.speed;
  res.f_min = o.f_min;
  res.f_max = o.f_max;
  res.ignored = lin.ignored;
  res.frequency = log_frequency_grid(o.f_min, o.f_max, o.points);
  const std::vector<double>& f = res.frequency;
  const std::size_t nf = f.size();

  bool two = false;
  const std::vector<double> share = left_shares(model, input_width(model, road), two);
  const CoherenceModel coh = effective_coherence(road);
  const int sources = two ? 2 : 1;

  const bool tyre_rows = engine.has_tyre_forces();
  std::vector<std::vector<double>> psd(compute.size(), std::vector<double>(nf));
  std::vector<std::vector<double>> tyre_psd(tyre_rows ? std::size_t(nt) : 0, std::vector<double>(nf));
  Eigen::MatrixXcd weights(nt, sources), rate_weights(nt, sources), out;

  for (std::size_t i = 0; i < nf; ++i) {
    const double w = 2.0 * M_PI * f[i];
    const double nn = f[i] / o.speed;
    const double g = road.psd.gd(nn) / o.speed;
    const double gamma = two ? std::sqrt(std::clamp(coh.gamma2(nn), 0.0, 1.0)) : 1.0;
    for (int t = 0; t < nt; ++t) {
      const cpx d = std::polar(1.0, -w * tau[std::size_t(t)]);
      const PatchGain pg = patch_gain(model, std::size_t(t), 2 * M_PI * nn);
      // z_left = u1, z_right = γ·u1 + √(1 − γ²)·u2 (u1, u2 independent unit
      // inputs); a tyre reads λ·z_left + (1 − λ)·z_right.
      const double l = share[std::size_t(t)];
      weights(t, 0) = (l + (1 - l) * gamma) * d;
      if (two) weights(t, 1) = (1 - l) * std::sqrt(std::max(0.0, 1.0 - gamma * gamma)) * d;
      rate_weights.row(t) = weights.row(t) * pg.rate;
      weights.row(t) *= pg.height;
    }
    engine.combined_response(w, weights, out, &rate_weights);
    for (std::size_t c = 0; c < compute.size(); ++c) psd[c][i] = g * out.row(compute[c]).squaredNorm();
    if (tyre_rows)
      for (int t = 0; t < nt; ++t) tyre_psd[std::size_t(t)][i] = g * out.row(nch + t).squaredNorm();
  }

  // Bands entirely inside [f_min, f_max].
  std::vector<ThirdOctaveBand> bands;
  for (const ThirdOctaveBand& b : third_octave_bands(o.f_min, o.f_max))
    if (b.lower_hz >= o.f_min * (1 - 1e-9) && b.upper_hz <= o.f_max * (1 + 1e-9)) bands.push_back(b);
  std::vector<std::pair<std::size_t, std::size_t>> ranges;
  for (const auto& b : bands) ranges.push_back(bracket(f, b.lower_hz, b.upper_hz));

  // |W|² on the grid, once per weighting used.
  std::vector<std::pair<Weighting, std::vector<double>>> w2;
  const auto weight2 = [&](Weighting wt) -> const std::vector<double>& {
    for (auto& p : w2)
      if (p.first == wt) return p.second;
    std::vector<double> v(nf);
    for (std::size_t i = 0; i < nf; ++i) {
      const double m = weighting_magnitude(wt, f[i]);
      v[i] = m * m;
    }
    w2.emplace_back(wt, std::move(v));
    return w2.back().second;
  };

  std::vector<double> tmp(nf);
  std::vector<std::vector<ThirdOctaveValue>> band_values(compute.size());
  for (std::size_t c = 0; c < compute.size(); ++c) {
    for (std::size_t b = 0; b < bands.size(); ++b) {
      const auto [lo, hi] = ranges[b];
      const double r = band_rms(std::span(f).subspan(lo, hi - lo + 1), std::span(psd[c]).subspan(lo, hi - lo + 1),
                                bands[b].lower_hz, bands[b].upper_hz);
      band_values[c].push_back({bands[b].nominal_hz, bands[b].center_hz, r});
    }
  }

  for (std::size_t c = 0; c < selected.size(); ++c) {
    const Channel& ch = model.channels[std::size_t(selected[c])];
    ChannelSpectrum s;
    s.channel = selected[c];
    s.name = ch.name;
    s.unit = ch.unit;
    s.quantity = ch.quantity;
    s.rms = std::sqrt(std::max(0.0, integrate_log_trapezoid(f, psd[c])));
    s.third_octave = band_values[c];
    s.weighting = weightings[std::size_t(selected[c])];
    if (s.weighting) {
      const std::vector<double>& ww = weight2(*s.weighting);
      for (std::size_t i = 0; i < nf; ++i) tmp[i] = ww[i] * psd[c][i];
      s.aw = std::sqrt(std::max(0.0, integrate_log_trapezoid(f, tmp)));
    }
    if (o.keep_psd) s.psd = psd[c];
    res.channels.push_back(std::move(s));
  }

  if (seat >= 0) {
    const std::size_t c = std::size_t(std::find(compute.begin(), compute.end(), seat) - compute.begin());
    Boundary1978Comparison cmp;
    cmp.channel = seat;
    cmp.name = model.channels[std::size_t(seat)].name;
    for (const ThirdOctaveValue& b : band_values[c]) {
      const auto l1 = iso2631_1978_boundary(b.nominal_hz, 1.0);
      const auto l8 = iso2631_1978_boundary(b.nominal_hz, 8.0);
      if (!l1 || !l8) continue;
      cmp.bands.push_back({b.nominal_hz, b.rms, *l1, *l8});
      const double r8 = b.rms / *l8;
      if (r8 > cmp.ratio_8h) cmp.ratio_8h = r8, cmp.worst_band_hz = b.nominal_hz;
      cmp.ratio_1h = std::max(cmp.ratio_1h, b.rms / *l1);
    }
    cmp.exceeded_1h = cmp.ratio_1h > 1.0;
    cmp.exceeded_8h = cmp.ratio_8h > 1.0;
    if (!cmp.bands.empty()) res.iso2631_1978 = std::move(cmp);
  }

  for (int t = 0; t < (tyre_rows ? nt : 0); ++t) {
    TyreLoadEstimate e;
    e.name = model.tire_names[std::size_t(t)];
    e.static_load = model.static_state.tire_load.size() > t ? model.static_state.tire_load[t] : 0.0;
    e.dynamic_rms = std::sqrt(std::max(0.0, integrate_log_trapezoid(f, tyre_psd[std::size_t(t)])));
    e.lift_off_probability =
        e.dynamic_rms > 0 ? 0.5 * std::erfc(e.static_load / (e.dynamic_rms * std::sqrt(2.0))) : 0.0;
    res.tyres.push_back(std::move(e));
  }
  return res;
}

// ---- Single FRF -----------------------------------------------------------------

FrfCurve channel_frf(const Model& model, int channel, int tyre, double speed, double f_min, double f_max,
                     int points) {
  const std::vector<double> f = log_frequency_grid(f_min, f_max, points);
  return channel_frf(model, channel, tyre, speed, f);
}

FrfCurve channel_frf(const Model& model, int channel, int tyre, double speed, std::span<const double> frequencies) {
  const int nt = int(model.tires.size());
  if (channel < 0 || channel >= int(model.channels.size()))
    throw InputError("", 0, "--channel", fmt::format("channel index {} out of range", channel));
  if (tyre < -1 || tyre >= nt) throw InputError("", 0, "--input", fmt::format("tyre index {} out of range", tyre));
  std::vector<double> tau;
  if (tyre < 0) tau = tyre_delays(model, speed);
  LinearModel lin = linearize(model, speed);
  const ChannelRow row = lin.channels[std::size_t(channel)];
  lin.channels.assign(1, row);
  const FrequencyResponseEngine engine(lin, &model);
  FrfCurve out;
  out.frequency.assign(frequencies.begin(), frequencies.end());
  Eigen::MatrixXcd weights = Eigen::MatrixXcd::Zero(nt, 1), h;
  for (double fi : out.frequency) {
    if (!(fi > 0) || !std::isfinite(fi)) throw InputError("", 0, "--band", "frequencies must be positive");
    const double w = 2.0 * M_PI * fi;
    const double k = w / speed;
    Eigen::MatrixXcd rate_weights = Eigen::MatrixXcd::Zero(nt, 1);
    for (int t = 0; t < nt; ++t) {
      if (tyre >= 0 && t != tyre) continue;
      const cpx d = tyre >= 0 ? cpx(1.0, 0.0) : std::polar(1.0, -w * tau[std::size_t(t)]);
      const PatchGain pg = patch_gain(model, std::size_t(t), k);
      weights(t, 0) = d * pg.height;
      rate_weights(t, 0) = d * pg.rate;
    }
    engine.combined_response(w, weights, h, &rate_weights);
    out.response.push_back(h(0, 0));
  }
  return out;
}

FrfCurve force_frf(const Model& model, int channel, const ForceInput& input, double speed,
                   std::span<const double> frequencies) {
  if (channel < 0 || channel >= int(model.channels.size()))
    throw InputError("", 0, "--channel", fmt::format("channel index {} out of range", channel));
  const Excitation excitation(model, {input});
  const LinearModel lin = linearize(model, speed);
  check_linear_stability(lin, &model, "a force FRF");
  const Eigen::Index n = model.dof(), ns = lin.a.rows();
  Eigen::VectorXcd b = Eigen::VectorXcd::Zero(ns);
  b.segment(n, n) = (model.mass_inverse * excitation.rows().col(0)).cast<cpx>();
  const ChannelRow& row = lin.channels[std::size_t(channel)];
  FrfCurve out;
  out.frequency.assign(frequencies.begin(), frequencies.end());
  for (double fi : out.frequency) {
    if (!(fi > 0) || !std::isfinite(fi)) throw InputError("", 0, "--band", "frequencies must be positive");
    const cpx jw(0.0, 2.0 * M_PI * fi);
    Eigen::MatrixXcd sys = -lin.a.cast<cpx>();
    sys.diagonal().array() += jw;
    const Eigen::VectorXcd x = sys.partialPivLu().solve(b);
    const Eigen::RowVectorXcd on_x = row.state.cast<cpx>() + jw * row.state_rate.cast<cpx>();
    out.response.push_back((on_x * x)(0));
  }
  return out;
}

}  // namespace roughride
