#include "roughride/solve/spectral.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "roughride/assess/third_octave.hpp"
#include "roughride/error.hpp"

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

// Track group of each tyre: 0 for the first track ("" or "left"), 1 for
// "right". A model whose tyres are all on "right" has one track.
std::vector<int> track_groups(const Model& model, bool& two_tracks) {
  std::vector<int> g(model.tires.size(), 0);
  bool any0 = false, any1 = false;
  for (std::size_t i = 0; i < g.size(); ++i) {
    g[i] = model.tires[i].track == "right" ? 1 : 0;
    (g[i] ? any1 : any0) = true;
  }
  two_tracks = any0 && any1;
  if (!two_tracks) std::fill(g.begin(), g.end(), 0);
  return g;
}

CoherenceModel effective_coherence(const RoadInput& road) {
  CoherenceModel c = road.coherence;
  if (c.kind == CoherenceModel::Kind::parametric && !c.w_given) c.w = road.psd.waviness();
  return c;
}

void check_band(double f_min, double f_max, int points) {
  if (!(f_min > 0) || !(f_max > f_min) || !std::isfinite(f_max))
    throw InputError("", 0, "--band", fmt::format("band {}:{} Hz must have 0 < FMIN < FMAX", f_min, f_max));
  if (points < 2) throw InputError("", 0, "--points", fmt::format("{} points: need at least 2", points));
}

}  // namespace

// ---- Grid ---------------------------------------------------------------------

std::vector<double> log_frequency_grid(double f_min, double f_max, int points) {
  check_band(f_min, f_max, points);
  std::vector<double> f(std::size_t(points));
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

FrequencyResponseEngine::FrequencyResponseEngine(const LinearModel& lin) {
  const Eigen::Index ns = lin.a.rows();
  const Eigen::Index nc = Eigen::Index(lin.channels.size());
  const Eigen::Index nt = lin.b_road.cols();
  Eigen::MatrixXd q;
  if (ns > 0) {
    Eigen::HessenbergDecomposition<Eigen::MatrixXd> hd(lin.a);
    h_ = hd.matrixH();
    q = hd.matrixQ();
  } else {
    h_.resize(0, 0);
    q.resize(0, 0);
  }
  qt_road_ = q.transpose() * lin.b_road;
  qt_rate_ = q.transpose() * lin.b_rate;
  Eigen::MatrixXd cs(nc, ns), cr(nc, ns);
  d_road_.resize(nc, nt);
  d_rate_.resize(nc, nt);
  for (Eigen::Index c = 0; c < nc; ++c) {
    const ChannelRow& r = lin.channels[std::size_t(c)];
    cs.row(c) = r.state;
    cr.row(c) = r.state_rate;
    d_road_.row(c) = r.road;
    d_rate_.row(c) = r.road_rate;
  }
  c_state_ = cs * q;
  c_rate_ = cr * q;
  work_.resize(ns, ns);
}

void FrequencyResponseEngine::combined_response(double omega, const Eigen::MatrixXcd& weights,
                                                Eigen::MatrixXcd& out) const {
  const Eigen::Index n = h_.rows();
  const Eigen::Index m = weights.cols();
  const cpx jw(0.0, omega);
  // Right-hand side Qᵀ(B_road + jω·B_rate)·weights.
  rhs_.noalias() = qt_road_.cast<cpx>() * weights;
  rhs_.noalias() += jw * (qt_rate_.cast<cpx>() * weights);
  // (jωI − H) is upper Hessenberg: eliminate the single subdiagonal entry of
  // each column, swapping with the next row when that is the larger pivot.
  // Hand-written because Eigen has no Hessenberg solver; it makes the
  // per-frequency cost O(n²) instead of an LU's O(n³).
  work_ = -h_.cast<cpx>();
  work_.diagonal().array() += jw;
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    if (std::norm(work_(k + 1, k)) > std::norm(work_(k, k))) {
      for (Eigen::Index j = k; j < n; ++j) std::swap(work_(k, j), work_(k + 1, j));
      rhs_.row(k).swap(rhs_.row(k + 1));
    }
    const cpx pivot = work_(k, k);
    if (pivot == cpx(0.0, 0.0))
      throw NumericalError(fmt::format("frequency response: jωI − A is singular at ω = {} rad/s", omega));
    const cpx l = work_(k + 1, k) / pivot;
    if (l != cpx(0.0, 0.0)) {
      for (Eigen::Index j = k + 1; j < n; ++j) work_(k + 1, j) -= l * work_(k, j);
      rhs_.row(k + 1) -= l * rhs_.row(k);
    }
  }
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    if (work_(i, i) == cpx(0.0, 0.0))
      throw NumericalError(fmt::format("frequency response: jωI − A is singular at ω = {} rad/s", omega));
    for (Eigen::Index j = i + 1; j < n; ++j) rhs_.row(i) -= work_(i, j) * rhs_.row(j);
    rhs_.row(i) /= work_(i, i);
  }
  // rhs_ now holds w with x = Q·w; the channel rows already include Q.
  out.noalias() = c_state_.cast<cpx>() * rhs_;
  out.noalias() += jw * (c_rate_.cast<cpx>() * rhs_);
  out.noalias() += d_road_.cast<cpx>() * weights;
  out.noalias() += jw * (d_rate_.cast<cpx>() * weights);
  (void)m;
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
  const std::vector<int> group = track_groups(model, two);
  const CoherenceModel coh = effective_coherence(road);
  const double n = f_hz / speed;
  const double g = road.psd.gd(n) / speed;
  const double gamma = std::sqrt(std::clamp(coh.gamma2(n), 0.0, 1.0));
  const double w = 2.0 * M_PI * f_hz;
  const Eigen::Index nt = Eigen::Index(tau.size());
  Eigen::MatrixXcd s(nt, nt);
  for (Eigen::Index i = 0; i < nt; ++i)
    for (Eigen::Index k = 0; k < nt; ++k) {
      const double c = group[std::size_t(i)] == group[std::size_t(k)] ? 1.0 : gamma;
      s(i, k) = g * c * std::polar(1.0, -w * (tau[std::size_t(i)] - tau[std::size_t(k)]));
    }
  return s;
}

// ---- Channel helpers ------------------------------------------------------------

std::vector<std::optional<Weighting>> acceleration_weightings(const Model& model, const ModelDescription* description) {
  std::vector<std::optional<Weighting>> out(model.channels.size());
  for (std::size_t i = 0; i < model.channels.size(); ++i) {
    const Channel& ch = model.channels[i];
    if (ch.quantity != ChannelQuantity::acceleration) continue;
    const ChannelDesc* cd = nullptr;
    if (description)
      for (const ChannelDesc& c : description->channels)
        if (c.name == ch.name) cd = &c;
    if (cd && !cd->body.empty()) {
      const int d = int(cd->dof);
      out[i] = d >= 3 ? Weighting::We : d == int(Dof::z) ? Weighting::Wk : Weighting::Wd;
    } else if (cd && !cd->point.empty()) {
      const Eigen::Vector3d a = cd->axis.cwiseAbs();
      out[i] = a.z() >= std::max(a.x(), a.y()) ? Weighting::Wk : Weighting::Wd;
    } else {
      const auto ends = [&](const char* s) {
        const std::string suf(s);
        return ch.name.size() >= suf.size() && ch.name.compare(ch.name.size() - suf.size(), suf.size(), suf) == 0;
      };
      if (ch.unit.rfind("rad", 0) == 0) out[i] = Weighting::We;
      else if (ends(".ax") || ends(".ay")) out[i] = Weighting::Wd;
      else out[i] = Weighting::Wk;
    }
  }
  return out;
}

int seat_channel(const Model& model, const std::vector<std::optional<Weighting>>& weightings) {
  int first = -1;
  for (std::size_t i = 0; i < model.channels.size() && i < weightings.size(); ++i) {
    if (weightings[i] != Weighting::Wk) continue;
    if (model.channels[i].name.rfind("seat", 0) == 0) return int(i);
    if (first < 0) first = int(i);
  }
  return first;
}

double model_track_width(const ModelDescription& d) {
  double yl = 0, yr = 0;
  int nl = 0, nr = 0;
  for (const TireDesc& t : d.tires) {
    const auto p = std::find_if(d.points.begin(), d.points.end(), [&](const PointDesc& pd) { return pd.name == t.point; });
    if (p == d.points.end()) continue;
    if (t.track == "right") yr += p->position.y(), ++nr;
    else if (t.track == "left") yl += p->position.y(), ++nl;
  }
  if (!nl || !nr) return 0.0;
  return std::abs(yl / nl - yr / nr);
}

// ---- Analysis -------------------------------------------------------------------

SpectralResult spectral_analysis(const Model& model, const RoadInput& road, const SpectralOptions& options) {
  const LinearModel lin = linearize(model);
  const FrequencyResponseEngine engine(lin);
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
  const std::vector<int> group = track_groups(model, two);
  const CoherenceModel coh = effective_coherence(road);
  const int sources = two ? 2 : 1;

  // Dynamic tyre force k·h + c·h' of every tyre, from the state rows (not
  // from the engine's channels: a model need not expose them).
  const int n = lin.dof;
  const Eigen::Index ns = lin.a.rows();

  std::vector<std::vector<double>> psd(compute.size(), std::vector<double>(nf));
  std::vector<std::vector<double>> tyre_psd(std::size_t(nt), std::vector<double>(nf));
  Eigen::MatrixXcd weights(nt, sources), out;
  // Tyre deflection h = T·z − r: rows on the state, evaluated with the
  // tyre-deflection response obtained from the engine's combined input.
  // The engine solves for the channels only, so the tyre forces use the
  // frequency response of a second engine built on tyre-force rows.
  LinearModel tyre_lin;
  tyre_lin.a = lin.a;
  tyre_lin.b_road = lin.b_road;
  tyre_lin.b_rate = lin.b_rate;
  for (int t = 0; t < nt; ++t) {
    ChannelRow r{Eigen::RowVectorXd::Zero(ns), Eigen::RowVectorXd::Zero(ns), Eigen::RowVectorXd::Zero(nt),
                 Eigen::RowVectorXd::Zero(nt)};
    const double kt = model.tires[std::size_t(t)].stiffness, ct = model.tires[std::size_t(t)].damping;
    r.state.head(n) = kt * model.tire_rows.row(t);
    r.state.segment(n, n) = ct * model.tire_rows.row(t);
    r.road[t] = -kt;
    r.road_rate[t] = -ct;
    tyre_lin.channels.push_back(std::move(r));
  }
  // Combining both into one engine call halves the work: stack the rows.
  LinearModel all = tyre_lin;
  all.channels.clear();
  for (int c : compute) all.channels.push_back(lin.channels[std::size_t(c)]);
  for (auto& r : tyre_lin.channels) all.channels.push_back(r);
  const bool same_a = lin.a.rows() == ns;
  (void)same_a;
  const FrequencyResponseEngine stacked(all);
  (void)engine;

  for (std::size_t i = 0; i < nf; ++i) {
    const double w = 2.0 * M_PI * f[i];
    const double nn = f[i] / o.speed;
    const double g = road.psd.gd(nn) / o.speed;
    const double gamma = two ? std::sqrt(std::clamp(coh.gamma2(nn), 0.0, 1.0)) : 1.0;
    for (int t = 0; t < nt; ++t) {
      const cpx d = std::polar(1.0, -w * tau[std::size_t(t)]);
      if (group[std::size_t(t)] == 0) {
        weights(t, 0) = d;
        if (two) weights(t, 1) = 0.0;
      } else {
        weights(t, 0) = gamma * d;
        weights(t, 1) = std::sqrt(std::max(0.0, 1.0 - gamma * gamma)) * d;
      }
    }
    stacked.combined_response(w, weights, out);
    for (std::size_t c = 0; c < compute.size(); ++c) psd[c][i] = g * out.row(Eigen::Index(c)).squaredNorm();
    for (int t = 0; t < nt; ++t)
      tyre_psd[std::size_t(t)][i] = g * out.row(Eigen::Index(compute.size()) + t).squaredNorm();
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

  for (int t = 0; t < nt; ++t) {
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
  const int nt = int(model.tires.size());
  if (channel < 0 || channel >= int(model.channels.size()))
    throw InputError("", 0, "--channel", fmt::format("channel index {} out of range", channel));
  if (tyre < -1 || tyre >= nt) throw InputError("", 0, "--input", fmt::format("tyre index {} out of range", tyre));
  std::vector<double> tau;
  if (tyre < 0) tau = tyre_delays(model, speed);
  LinearModel lin = linearize(model);
  ChannelRow row = lin.channels[std::size_t(channel)];
  lin.channels.assign(1, row);
  const FrequencyResponseEngine engine(lin);
  FrfCurve out;
  out.frequency = log_frequency_grid(f_min, f_max, points);
  Eigen::MatrixXcd weights = Eigen::MatrixXcd::Zero(nt, 1), h;
  for (double fi : out.frequency) {
    const double w = 2.0 * M_PI * fi;
    if (tyre >= 0) weights(tyre, 0) = 1.0;
    else
      for (int t = 0; t < nt; ++t) weights(t, 0) = std::polar(1.0, -w * tau[std::size_t(t)]);
    engine.combined_response(w, weights, h);
    out.response.push_back(h(0, 0));
  }
  return out;
}

}  // namespace roughride
