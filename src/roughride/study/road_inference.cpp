#include "roughride/study/road_inference.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>

#include "roughride/error.hpp"
#include "roughride/limits.hpp"
#include "roughride/road/iri.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/signal/filter.hpp"
#include "roughride/signal/spectrum.hpp"
#include "roughride/solve/road_estimator.hpp"

namespace roughride {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// The record on the estimate's grid: each channel, the speed and the step
// durations at x0 + k·dx, linear between the record's rows.
struct Grid {
  double x0 = 0, dx = 0;
  std::size_t points = 0;
  std::vector<std::vector<double>> y;  // per channel
  std::vector<double> speed, time;     // m/s, s
};

Grid make_grid(const DriveRecord& r, double dx) {
  Grid g;
  g.x0 = r.position.front();
  g.dx = dx;
  const double length = r.position.back() - g.x0;
  const double n = std::floor(length / dx + 1e-9) + 1.0;
  check_sample_count(n, fmt::format("a record of {:g} m on a grid of {:g} m", length, dx), r.source, 0, "dx");
  g.points = std::size_t(n);
  if (g.points < 8)
    throw InputError(r.source, 0, "record", fmt::format("the record covers {:g} m: too short for a road", length));
  g.y.assign(r.channels.size(), std::vector<double>(g.points));
  g.speed.resize(g.points);
  g.time.resize(g.points);
  std::size_t i = 0;
  for (std::size_t k = 0; k < g.points; ++k) {
    const double s = std::min(g.x0 + double(k) * dx, r.position.back());
    while (i + 2 < r.position.size() && r.position[i + 1] <= s) ++i;
    const double f = std::clamp((s - r.position[i]) / (r.position[i + 1] - r.position[i]), 0.0, 1.0);
    g.time[k] = r.t[i] + f * (r.t[i + 1] - r.t[i]);
    g.speed[k] = r.speed[i] + f * (r.speed[i + 1] - r.speed[i]);
    for (std::size_t c = 0; c < r.channels.size(); ++c)
      g.y[c][k] = r.channels[c][i] + f * (r.channels[c][i + 1] - r.channels[c][i]);
  }
  return g;
}

// The record's level: its PSD in bands from the body mode to near Nyquist
// fitted as Gd(n0)·U(f) + N (the model's response to the prior's road of
// unit Gd(n0), plus the sensor's white noise), by least squares on the
// bands' relative errors with both terms ≥ 0. Returns, per channel, the
// fitted Gd(n0) (m³) and noise variance.
struct LevelFit {
  double gd = 0, noise_var = 0;
};

LevelFit fit_level(const Model& model, const RoadEstimator& est, const RoadEstimatorOptions& o, int c,
                   const std::vector<double>& y, double fs, std::optional<double> known_gd,
                   std::optional<double> known_noise) {
  std::size_t seg = 1;
  while (seg < std::size_t(fs * 20.0) && seg * 2 <= y.size()) seg *= 2;
  const Spectrum s = welch_psd(y, fs, seg);
  const double nyq = 0.5 * fs;
  const double f_lo = std::max(0.3, 4.0 * fs / double(seg)), f_hi = 0.9 * nyq;
  if (!(f_hi > 1.5 * f_lo)) return {known_gd.value_or(o.prior_gd), known_noise.value_or(0.0)};
  const LinearModel& lin = est.linear_model();
  const int ch = o.channels[std::size_t(c)];
  const double beta = 2.0 * M_PI / o.leak_wavelength, q_unit = 2.0 * M_PI * M_PI * 0.01;
  const int bands = 16;
  std::vector<double> p(bands, 0), u(bands, 0), w(bands, 0);
  for (std::size_t k = 1; k < s.frequency.size(); ++k) {
    const double f = s.frequency[k];
    if (f < f_lo || f >= f_hi) continue;
    const int b = std::min(bands - 1, int(double(bands) * std::log(f / f_lo) / std::log(f_hi / f_lo)));
    const double df = s.frequency[1] - s.frequency[0];
    const double omega = 2.0 * M_PI * f, n = f / o.speed;
    const Eigen::MatrixXcd h = frequency_response(lin, omega);
    const double g_time = 2.0 * q_unit / (beta * beta + 4.0 * M_PI * M_PI * n * n) / o.speed;
    double unit = 0;
    for (int t = 0; t < est.tracks(); ++t) {
      std::complex<double> sum = 0;
      for (Eigen::Index i = 0; i < h.cols(); ++i)
        sum += est.track_shares()(i, t) * h(ch, i) *
               std::exp(std::complex<double>(0, -omega * model.tires[std::size_t(i)].offset / o.speed));
      unit += std::norm(sum) * g_time;
    }
    p[std::size_t(b)] += s.value[k] * df;
    u[std::size_t(b)] += unit * df;
    w[std::size_t(b)] += 2.0 / fs * df;
  }
  // Weighted least squares on the two non-negative amplitudes.
  auto solve = [&](bool fit_g, bool fit_n, double g0, double n0) {
    double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
    for (int b = 0; b < bands; ++b) {
      if (!(p[std::size_t(b)] > 0)) continue;
      const double wt = 1.0 / (p[std::size_t(b)] * p[std::size_t(b)]);
      const double rhs = p[std::size_t(b)] - (fit_g ? 0 : g0 * u[std::size_t(b)]) - (fit_n ? 0 : n0 * w[std::size_t(b)]);
      a11 += wt * u[std::size_t(b)] * u[std::size_t(b)];
      a12 += wt * u[std::size_t(b)] * w[std::size_t(b)];
      a22 += wt * w[std::size_t(b)] * w[std::size_t(b)];
      b1 += wt * u[std::size_t(b)] * rhs;
      b2 += wt * w[std::size_t(b)] * rhs;
    }
    LevelFit r{g0, n0};
    if (fit_g && fit_n) {
      const double det = a11 * a22 - a12 * a12;
      if (det > 0) {
        r.gd = (b1 * a22 - b2 * a12) / det;
        r.noise_var = (a11 * b2 - a12 * b1) / det;
      }
      if (!(r.gd > 0) || !(r.noise_var >= 0)) {  // one term at zero: the better of the two
        const LevelFit only_g{a11 > 0 ? std::max(0.0, b1 / a11) : g0, 0.0};
        const LevelFit only_n{0.0, a22 > 0 ? std::max(0.0, b2 / a22) : n0};
        r = only_g.gd > 0 ? only_g : only_n;
      }
    } else if (fit_g) {
      r.gd = a11 > 0 ? std::max(0.0, b1 / a11) : g0;
    } else if (fit_n) {
      r.noise_var = a22 > 0 ? std::max(0.0, b2 / a22) : n0;
    }
    return r;
  };
  return solve(!known_gd, !known_noise, known_gd.value_or(0), known_noise.value_or(0));
}

IriInterval interval_of(std::span<const double> draws, double of_profile, double start, double end) {
  IriInterval r;
  r.start_m = start;
  r.end_m = end;
  r.of_profile = of_profile;
  if (draws.empty()) {
    r.iri = r.lo = r.hi = of_profile;
    return r;
  }
  const double mean = std::accumulate(draws.begin(), draws.end(), 0.0) / double(draws.size());
  double var = 0;
  for (double d : draws) var += (d - mean) * (d - mean);
  const double sd = draws.size() > 1 ? std::sqrt(var / double(draws.size() - 1)) : 0.0;
  r.iri = mean;
  r.lo = std::max(0.0, mean - 1.96 * sd);
  r.hi = mean + 1.96 * sd;
  return r;
}

}  // namespace

RoadInferenceResult infer_road(const Model& model, const DriveRecord& record, const RoadInferenceOptions& options) {
  const std::size_t nc = record.channels.size();
  if (nc == 0) throw InputError(record.source, 0, "channels", "no channel to infer the road from");
  if (record.t.size() < 8) throw InputError(record.source, 0, "record", "fewer than 8 rows: too short a record");
  RoadEstimatorOptions eo;
  for (const auto& name : record.channel_names) {
    const int ch = model.find_channel(name);
    if (ch < 0) {
      std::vector<std::string> names;
      for (const Channel& c : model.channels) names.push_back(c.name);
      throw InputError(record.source, 0, "--channels",
                       fmt::format("the model '{}' has no channel '{}' (channels: {})", model.name, name,
                                   fmt::join(names, ", ")));
    }
    eo.channels.push_back(ch);
  }
  std::vector<double> steps;
  for (std::size_t i = 1; i < record.position.size(); ++i) steps.push_back(record.position[i] - record.position[i - 1]);
  const double speed = median(record.speed);
  const double dx = options.dx > 0 ? options.dx : median(steps);
  if (!(dx > 0) || !std::isfinite(dx)) throw InputError(record.source, 0, "--dx", "the grid interval must be positive");
  if (!(options.segment >= 0)) throw InputError("", 0, "--segment", "the segment length must be zero or positive");
  if (!(options.highpass >= 0)) throw InputError("", 0, "--highpass", "the high-pass wavelength must be zero or positive");
  if (options.highpass > 0 && options.highpass < 4.0 * dx)
    throw InputError("", 0, "--highpass",
                     fmt::format("a cut-off of {:g} m is too short for the grid of {:g} m", options.highpass, dx));
  const Grid grid = make_grid(record, dx);

  eo.speed = speed;
  eo.dx = dx;
  eo.draws = options.draws;
  eo.seed = options.seed;
  eo.track_width = options.track_width;
  eo.leak_wavelength = options.highpass > 0 ? options.highpass : 91.0;
  eo.noise_sd.assign(nc, 1.0);  // placeholders until the level is fitted
  std::optional<double> known_gd;
  if (!options.prior.empty()) {
    const RoadPsd psd = parse_psd_spec(options.prior);
    if (psd.kind != PsdKind::iso8608 || psd.w1 != 2.0 || psd.w2 != 2.0)
      throw InputError("", 0, "--prior", fmt::format("'{}': the prior is an ISO 8608 class of waviness 2 "
                                                      "(iso8608:C or iso8608:Gd=2.56e-4)", options.prior));
    known_gd = psd.g0 * (psd.n0 / 0.1) * (psd.n0 / 0.1);  // Gd at n0 = 0.1 for w = 2
  }
  std::vector<std::optional<double>> known_noise(nc);
  for (const auto& [name, sigma] : options.noise) {
    const auto it = std::find(record.channel_names.begin(), record.channel_names.end(), name);
    if (it == record.channel_names.end())
      throw InputError("", 0, "--noise", fmt::format("'{}' is not one of the channels inferred from", name));
    if (!(sigma > 0) || !std::isfinite(sigma))
      throw InputError("", 0, "--noise", fmt::format("the noise σ of '{}' must be positive", name));
    const std::size_t c = std::size_t(it - record.channel_names.begin());
    known_noise[c] = sigma * (c < record.scale.size() ? record.scale[c] : 1.0);
  }

  RoadInferenceResult res;
  res.model = model.name;
  res.speed = speed;
  res.length = double(grid.points - 1) * dx;
  res.highpass = options.highpass;
  {
    // The level: one model, linearised once for the fit.
    RoadEstimatorOptions probe = eo;
    probe.draws = 0;
    probe.lag = 0;
    const RoadEstimator est(model, probe);
    const double fs = speed / dx;
    std::vector<double> gds;
    std::vector<LevelFit> fits(nc);
    for (std::size_t c = 0; c < nc; ++c) {
      fits[c] = fit_level(model, est, probe, int(c), grid.y[c], fs, known_gd,
                          known_noise[c] ? std::optional<double>(*known_noise[c] * *known_noise[c]) : std::nullopt);
      if (fits[c].gd > 0) gds.push_back(std::log(fits[c].gd));
    }
    res.prior_estimated = !known_gd;
    res.prior_gd = known_gd ? *known_gd
                            : (gds.empty() ? 256e-6 : std::exp(std::accumulate(gds.begin(), gds.end(), 0.0) / double(gds.size())));
    if (!(res.prior_gd > 0)) res.prior_gd = 256e-6;
    for (std::size_t c = 0; c < nc; ++c) {
      ChannelFit f;
      f.name = record.channel_names[c];
      f.noise_estimated = !known_noise[c];
      if (known_noise[c]) {
        f.noise_sd = *known_noise[c];
      } else {
        // With the common level fixed, the noise that closes each channel's fit.
        const LevelFit again = fit_level(model, est, probe, int(c), grid.y[c], fs, res.prior_gd, std::nullopt);
        double rms = 0;
        for (double v : grid.y[c]) rms += v * v;
        rms = std::sqrt(rms / double(grid.points));
        // Floor: a channel the model explains fully still has some noise.
        f.noise_sd = std::max(std::sqrt(again.noise_var), 1e-3 * std::max(rms, 1e-12));
      }
      eo.noise_sd[c] = f.noise_sd;
      res.fit.push_back(f);
    }
    res.lag = options.lag > 0 ? options.lag : std::clamp(3.0 * est.slowest_decay() * speed, 10.0, 60.0);
  }
  eo.lag = res.lag;
  eo.prior_gd = res.prior_gd;
  eo.bias_sd.resize(nc);
  eo.bias_drift.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    double mean = 0, var = 0;
    for (double v : grid.y[c]) mean += v;
    mean /= double(grid.points);
    for (double v : grid.y[c]) var += (v - mean) * (v - mean);
    // The bias starts anywhere the record's level allows and wanders slowly.
    eo.bias_sd[c] = std::abs(mean) + 3.0 * std::sqrt(var / double(grid.points)) + eo.noise_sd[c];
    eo.bias_drift[c] = options.bias_drift * eo.noise_sd[c];
  }

  RoadEstimator est(model, eo);
  const int tracks = est.tracks();
  const int m = est.draws();
  res.draws = m;
  const std::int64_t first = est.first_exit_index();
  // Elevations by grid index from `first` (behind the start: the rear axles'
  // road) to points (one ahead of the last): the re-simulation reads them.
  std::vector<std::vector<double>> mean(static_cast<std::size_t>(tracks)), var(static_cast<std::size_t>(tracks));
  for (int t = 0; t < tracks; ++t) {
    mean[std::size_t(t)].reserve(grid.points + std::size_t(est.window()));
    var[std::size_t(t)].reserve(grid.points + std::size_t(est.window()));
  }
  std::vector<IriStream> streams;
  for (int t = 0; t < tracks * m; ++t) streams.emplace_back(dx, options.segment, grid.x0);
  const auto sink = [&](const RoadEstimateExit& e) {
    for (int t = 0; t < tracks; ++t) {
      mean[std::size_t(t)].push_back(e.mean[std::size_t(t)]);
      var[std::size_t(t)].push_back(e.variance[std::size_t(t)]);
    }
    if (e.index < 0 || e.index >= std::int64_t(grid.points)) return;
    for (int i = 0; i < tracks * m; ++i) streams[std::size_t(i)].push(e.draws[std::size_t(i)]);
  };
  std::vector<double> y(nc);
  for (std::size_t k = 0; k < grid.points; ++k) {
    for (std::size_t c = 0; c < nc; ++c) y[c] = grid.y[c][k];
    const double h = k + 1 < grid.points ? grid.time[k + 1] - grid.time[k] : 0.0;
    sink(est.step(y, grid.speed[k], h));
  }
  est.finish(sink);

  // The profile on [x0, x0 + (points − 1)·dx]; IRI per track from the draws.
  res.profile.source = record.source + " (estimated)";
  res.profile.x0 = grid.x0;
  res.profile.dx = dx;
  res.profile.track_names = est.track_names();
  const std::size_t off = std::size_t(-first);
  std::vector<double> track_iri_draws;
  std::vector<std::vector<double>> draws_total(static_cast<std::size_t>(tracks));
  for (int t = 0; t < tracks; ++t) {
    std::vector<double> z(mean[std::size_t(t)].begin() + std::ptrdiff_t(off),
                          mean[std::size_t(t)].begin() + std::ptrdiff_t(off + grid.points));
    std::vector<double> sd(grid.points);
    for (std::size_t k = 0; k < grid.points; ++k) sd[k] = std::sqrt(var[std::size_t(t)][off + k]);
    const double of_profile = iri(z, dx);
    const auto seg_profile = options.segment > 0 ? iri_segments(z, dx, options.segment, grid.x0)
                                                 : std::vector<IriSegment>{};
    std::vector<std::vector<IriSegment>> seg_draws;
    for (int d = 0; d < m; ++d) {
      IriStream& s = streams[std::size_t(t * m + d)];
      seg_draws.push_back(s.finish());
      draws_total[std::size_t(t)].push_back(s.total());
    }
    res.iri.push_back(interval_of(draws_total[std::size_t(t)], of_profile, grid.x0, grid.x0 + res.length));
    std::vector<IriInterval> segs;
    for (std::size_t i = 0; i < seg_profile.size(); ++i) {
      std::vector<double> v;
      for (const auto& sd_ : seg_draws)
        if (i < sd_.size()) v.push_back(sd_[i].iri);
      segs.push_back(interval_of(v, seg_profile[i].iri, seg_profile[i].start_m, seg_profile[i].end_m));
    }
    res.segments.push_back(std::move(segs));
    if (options.highpass > 0)
      z = sos_filtfilt(butterworth(2, FilterBand::highpass, 1.0 / options.highpass, 0, 1.0 / dx), z);
    res.profile.tracks.push_back(std::move(z));
    res.sd.push_back(std::move(sd));
  }
  if (tracks == 2) {
    std::vector<double> v;
    for (int d = 0; d < m; ++d) v.push_back(0.5 * (draws_total[0][std::size_t(d)] + draws_total[1][std::size_t(d)]));
    res.mri = interval_of(v, 0.5 * (res.iri[0].of_profile + res.iri[1].of_profile), grid.x0, grid.x0 + res.length);
  }

  // The fit: the model re-simulated on the estimated road (unfiltered, the
  // rear axles' start included) against the record, after the start's
  // transient; R² of the mean-removed signals.
  {
    const int nt = int(model.tires.size());
    const Eigen::MatrixXd& shares = est.track_shares();
    std::vector<double> pos(static_cast<std::size_t>(nt));
    for (int i = 0; i < nt; ++i) pos[std::size_t(i)] = 1.0 + std::max(0.0, model.tires[std::size_t(i)].offset) / dx;
    auto road_at = [&](std::size_t k, int i, double back) {  // tyre i's road at grid step k, `back` points behind
      double r = 0;
      for (int t = 0; t < tracks; ++t) {
        if (shares(i, t) == 0) continue;
        // Logical index p at step k is grid index k + 1 − p, stored at + off.
        const double g = double(k) + 1.0 - (pos[std::size_t(i)] + back) + double(off);
        const double f = std::floor(g);
        const auto& z = mean[std::size_t(t)];
        const std::size_t j = std::size_t(std::clamp(f, 0.0, double(z.size() - 2)));
        const double w = std::clamp(g - double(j), 0.0, 1.0);
        r += shares(i, t) * ((1 - w) * z[j] + w * z[j + 1]);
      }
      return r;
    };
    Eigen::VectorXd x = Eigen::VectorXd::Zero(est.linear_model().a.rows()), x_next(x.size());
    Eigen::VectorXd r(nt), rate(nt), r_next(nt);
    const std::size_t skip = std::min(grid.points / 2, std::size_t(std::ceil(8.0 * est.slowest_decay() * speed / dx)));
    std::vector<double> sum_e(nc, 0), sum_e2(nc, 0), sum_y(nc, 0), sum_y2(nc, 0);
    std::size_t count = 0;
    for (std::size_t k = 0; k < grid.points; ++k) {
      for (int i = 0; i < nt; ++i) {
        r[i] = road_at(k, i, 0.0);
        rate[i] = grid.speed[k] * (road_at(k, i, -1.0) - road_at(k, i, 1.0)) / (2.0 * dx);
      }
      if (k >= skip) {
        ++count;
        for (std::size_t c = 0; c < nc; ++c) {
          const auto& row = est.measurement_row(int(c));
          const double pred = row.on_state.dot(x) + row.on_road.dot(r) + row.on_rate.dot(rate);
          const double e = grid.y[c][k] - pred;
          sum_e[c] += e;
          sum_e2[c] += e * e;
          sum_y[c] += grid.y[c][k];
          sum_y2[c] += grid.y[c][k] * grid.y[c][k];
        }
      }
      if (k + 1 == grid.points) break;
      const double h = grid.time[k + 1] - grid.time[k];
      const auto& tr = est.transition(h);
      for (int i = 0; i < nt; ++i) r_next[i] = (road_at(k, i, -1.0) - r[i]) / h;  // the rate over the step
      x_next.noalias() = tr.phi * x;
      x_next.noalias() += tr.g_road * r;
      x_next.noalias() += tr.g_rate * r_next;
      x.swap(x_next);
    }
    for (std::size_t c = 0; c < nc; ++c) {
      const double n = double(count);
      const double var_e = sum_e2[c] / n - (sum_e[c] / n) * (sum_e[c] / n);
      const double var_y = sum_y2[c] / n - (sum_y[c] / n) * (sum_y[c] / n);
      ChannelFit& f = res.fit[c];
      f.r2 = var_y > 0 ? 1.0 - var_e / var_y : 0.0;
      const InnovationStatistics s = est.innovations(int(c));
      f.whiteness = s.whiteness;
      f.innovation_variance = s.normalised_variance;
      const bool judged = s.count > 0;  // a record shorter than the start's settling has no statistics
      // Thresholds above what a right model shows on a record whose road has
      // content shorter than the grid (variance ≈ 2, autocorrelation ≈ 0.45
      // in the closed-loop checks): these flag a model that does not fit.
      if (f.r2 < 0.5)
        res.warnings.push_back(fmt::format(
            "channel {}: the model re-simulated on the estimated road explains R² = {:.2f} of the record: the model "
            "does not describe this vehicle (calibrate it) and the road estimate is not to be trusted",
            f.name, f.r2));
      if (judged && (f.innovation_variance > 3.0 || f.innovation_variance < 1.0 / 3.0))
        res.warnings.push_back(fmt::format(
            "channel {}: the filter's innovations have {:.2f} times the variance it predicts: the model or the "
            "noise σ ({:.3g}) does not fit the record",
            f.name, f.innovation_variance, f.noise_sd));
      if (judged && f.whiteness > 0.6)
        res.warnings.push_back(fmt::format(
            "channel {}: the innovations are not white (autocorrelation up to {:.2f} at lags 1-10): the model "
            "leaves structure in the record unexplained",
            f.name, f.whiteness));
    }
  }
  for (int t = 0; t < tracks; ++t) {
    const IriInterval& i = res.iri[std::size_t(t)];
    const double half = 0.5 * (i.hi - i.lo) / std::max(i.iri, 1e-12);
    if (half > 0.1)
      res.warnings.push_back(fmt::format(
          "track {}: the record determines its IRI only to ±{:.0f} % ({:.2f} to {:.2f} m/km): the channels see "
          "little of the IRI's wavelengths (1.3-30 m) at this speed and noise",
          res.profile.track_names[std::size_t(t)], 100.0 * half, i.lo, i.hi));
  }
  return res;
}

}  // namespace roughride
