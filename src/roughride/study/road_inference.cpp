#include "roughride/study/road_inference.hpp"

#include "road_inference_detail.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>

#include "roughride/error.hpp"
#include "roughride/limits.hpp"
#include "roughride/model/channel_lookup.hpp"
#include "roughride/road/iri.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/signal/filter.hpp"
#include "roughride/signal/spectrum.hpp"
#include "roughride/solve/road_estimator.hpp"

namespace roughride {
using detail::Grid;
using detail::InferenceSetup;
using detail::make_grid;
using detail::median;
using detail::GridPoint;

namespace {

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

// The report's series: a window of the record beside the model
// re-simulated on the estimated road (shifted by their mean difference, the
// sensor's offset), and both signals' Welch PSDs over the whole record past
// the start's transient. `time`, `y`: every grid point's; `resimulated`:
// from `skip` on.
void series_of(const std::vector<double>& time, const std::vector<std::vector<double>>& y_all, std::size_t skip,
               const std::vector<std::vector<double>>& resimulated, const std::vector<double>& sum_e, double count,
               RoadInferenceSeries& out) {
  const std::size_t nc = y_all.size(), n = resimulated.empty() ? 0 : resimulated[0].size();
  const double fs = 1.0 / std::max(1e-9, (time.back() - time.front()) / double(time.size() - 1));
  const std::size_t window = std::min(n, std::size_t(std::ceil(30.0 * fs)));  // 30 s
  out.t.assign(time.begin() + std::ptrdiff_t(skip), time.begin() + std::ptrdiff_t(skip + window));
  out.measured.assign(nc, {});
  out.resimulated.assign(nc, {});
  out.psd_measured.assign(nc, {});
  out.psd_resimulated.assign(nc, {});
  std::size_t seg = 16;
  while (seg * 2 <= n && double(seg) < 20.0 * fs) seg *= 2;
  for (std::size_t c = 0; c < nc; ++c) {
    const double shift = sum_e[c] / count;
    const std::span<const double> y(y_all[c].data() + skip, n);
    out.measured[c].assign(y.begin(), y.begin() + std::ptrdiff_t(window));
    for (std::size_t k = 0; k < window; ++k) out.resimulated[c].push_back(resimulated[c][k] + shift);
    const Spectrum pm = welch_psd(y, fs, seg), ps = welch_psd(resimulated[c], fs, seg);
    out.psd_f = pm.frequency;
    out.psd_measured[c] = pm.value;
    out.psd_resimulated[c] = ps.value;
  }
}

// The fit: the model re-simulated on the estimated road (unfiltered, the
// rear axles' start included) against the record, after the start's
// transient; R² of the mean-removed signals. Run a grid point at a time
// behind the estimator (step k once the smoothed road at k + 1 is final),
// so that the record is never held: the statistics of the points before
// twice the transient wait in a buffer until the record's length says
// where the transient ends (half the record, for a short one).
class Resimulation {
 public:
  Resimulation(const Model& model, RoadEstimator& est, const RoadInferenceOptions& options, std::size_t nc, double dx,
               double speed)
      : model_(model), est_(est), series_(options.series), nc_(nc), dx_(dx),
        skip_full_(std::size_t(std::ceil(8.0 * est.slowest_decay() * speed / dx))) {
    const int nt = int(model.tires.size());
    pos_.resize(std::size_t(nt));
    for (int i = 0; i < nt; ++i) pos_[std::size_t(i)] = 1.0 + std::max(0.0, model.tires[std::size_t(i)].offset) / dx;
    x_ = Eigen::VectorXd::Zero(est.linear_model().a.rows());
    x_next_.resize(x_.size());
    r_.resize(nt);
    rate_.resize(nt);
    r_next_.resize(nt);
    sum_e_.assign(nc, 0);
    sum_e2_.assign(nc, 0);
    sum_y_.assign(nc, 0);
    sum_y2_.assign(nc, 0);
    early_.resize(nc);
    if (series_) {
      y_all_.resize(nc);
      pred_all_.resize(nc);
    }
  }
  std::size_t done() const { return k_; }

  // Grid point k = done(); `after` the next one (nullptr at the last).
  void step(const GridPoint& p, const GridPoint* after, const std::vector<std::vector<double>>& mean, std::size_t off) {
    const int nt = int(model_.tires.size());
    const Eigen::MatrixXd& shares = est_.track_shares();
    auto road_at = [&](int i, double back) {  // tyre i's road at this step, `back` points behind
      double r = 0;
      for (int t = 0; t < int(mean.size()); ++t) {
        if (shares(i, t) == 0) continue;
        // Logical index p at step k is grid index k + 1 − p, stored at + off.
        const double g = double(k_) + 1.0 - (pos_[std::size_t(i)] + back) + double(off);
        const double f = std::floor(g);
        const auto& z = mean[std::size_t(t)];
        const std::size_t j = std::size_t(std::clamp(f, 0.0, double(z.size() - 2)));
        const double w = std::clamp(g - double(j), 0.0, 1.0);
        r += shares(i, t) * ((1 - w) * z[j] + w * z[j + 1]);
      }
      return r;
    };
    for (int i = 0; i < nt; ++i) {
      r_[i] = road_at(i, 0.0);
      rate_[i] = p.speed * (road_at(i, -1.0) - road_at(i, 1.0)) / (2.0 * dx_);
    }
    for (std::size_t c = 0; c < nc_; ++c) {
      const auto& row = est_.measurement_row(int(c));
      const double pred = row.on_state.dot(x_) + row.on_road.dot(r_) + row.on_rate.dot(rate_);
      const double e = p.y[c] - pred;
      if (k_ < 2 * skip_full_) {
        early_[c].push_back({e, p.y[c]});
      } else {
        sum_e_[c] += e;
        sum_e2_[c] += e * e;
        sum_y_[c] += p.y[c];
        sum_y2_[c] += p.y[c] * p.y[c];
      }
      if (series_) {
        y_all_[c].push_back(p.y[c]);
        pred_all_[c].push_back(pred);
      }
    }
    if (series_) time_.push_back(p.time);
    if (after != nullptr) {
      const double h = after->time - p.time;
      const auto& tr = est_.transition(h);
      for (int i = 0; i < nt; ++i) r_next_[i] = (road_at(i, -1.0) - r_[i]) / h;  // the rate over the step
      x_next_.noalias() = tr.phi * x_;
      x_next_.noalias() += tr.g_road * r_;
      x_next_.noalias() += tr.g_rate * r_next_;
      x_.swap(x_next_);
    }
    ++k_;
  }

  // After the last point: each channel's R² into `fit`, the series.
  void finish(std::vector<ChannelFit>& fit, RoadInferenceSeries& series) {
    const std::size_t points = k_, skip = std::min(points / 2, skip_full_);
    std::vector<double> se(nc_, 0), se2(nc_, 0), sy(nc_, 0), sy2(nc_, 0);
    for (std::size_t c = 0; c < nc_; ++c) {
      for (std::size_t k = skip; k < early_[c].size(); ++k) {
        const auto [e, y] = early_[c][k];
        se[c] += e;
        se2[c] += e * e;
        sy[c] += y;
        sy2[c] += y * y;
      }
      se[c] += sum_e_[c];
      se2[c] += sum_e2_[c];
      sy[c] += sum_y_[c];
      sy2[c] += sum_y2_[c];
    }
    const double n = double(points - skip);
    for (std::size_t c = 0; c < nc_; ++c) {
      const double var_e = se2[c] / n - (se[c] / n) * (se[c] / n);
      const double var_y = sy2[c] / n - (sy[c] / n) * (sy[c] / n);
      fit[c].r2 = var_y > 0 ? 1.0 - var_e / var_y : 0.0;
    }
    if (series_ && points - skip > 16) {
      std::vector<std::vector<double>> resimulated(nc_);
      for (std::size_t c = 0; c < nc_; ++c)
        resimulated[c].assign(pred_all_[c].begin() + std::ptrdiff_t(skip), pred_all_[c].end());
      series_of(time_, y_all_, skip, resimulated, se, n, series);
    }
  }

 private:
  const Model& model_;
  RoadEstimator& est_;
  bool series_;
  std::size_t nc_;
  double dx_;
  std::size_t skip_full_, k_ = 0;
  std::vector<double> pos_;
  Eigen::VectorXd x_, x_next_, r_, rate_, r_next_;
  std::vector<double> sum_e_, sum_e2_, sum_y_, sum_y2_;
  std::vector<std::vector<std::pair<double, double>>> early_;  // per channel, (error, record) before 2·skip
  std::vector<double> time_;                                    // series: every point's
  std::vector<std::vector<double>> y_all_, pred_all_;
};

}  // namespace

namespace detail {

InferenceSetup prepare_inference(const Model& model, const DriveRecord& record, const RoadInferenceOptions& options) {
  const std::size_t nc = record.channels.size();
  if (nc == 0) throw InputError(record.source, 0, "channels", "no channel to infer the road from");
  if (record.t.size() < 8) throw InputError(record.source, 0, "record", "fewer than 8 rows: too short a record");
  std::vector<int> channels;
  for (const auto& name : record.channel_names) {
    const int ch = require_channel(model, name, "--channels", record.source);
    channels.push_back(ch);
  }
  std::vector<double> steps;
  for (std::size_t i = 1; i < record.position.size(); ++i) steps.push_back(record.position[i] - record.position[i - 1]);
  const double speed = median(record.speed);
  const double dx = options.dx > 0 ? options.dx : axle_aligned_step(model, channels, speed, median(steps));
  if (!(dx > 0) || !std::isfinite(dx)) throw InputError(record.source, 0, "--dx", "the grid interval must be positive");
  if (!(options.segment >= 0)) throw InputError("", 0, "--segment", "the segment length must be zero or positive");
  if (!(options.highpass >= 0)) throw InputError("", 0, "--highpass", "the high-pass wavelength must be zero or positive");
  if (options.highpass > 0 && options.highpass < 4.0 * dx)
    throw InputError("", 0, "--highpass",
                     fmt::format("a cut-off of {:g} m is too short for the grid of {:g} m", options.highpass, dx));
  InferenceSetup setup;
  setup.grid = make_grid(record, dx);
  const Grid& grid = setup.grid;
  RoadEstimatorOptions& eo = setup.estimator;
  RoadInferenceResult& res = setup.result;

  eo.channels = channels;
  eo.speed = speed;
  eo.dx = dx;
  eo.draws = options.draws;
  eo.seed = options.seed;
  eo.track_width = options.track_width;
  eo.leak_wavelength = options.highpass > 0 ? options.highpass : 91.0;
  eo.noise_sd.assign(nc, 1.0);  // placeholders until the level is fitted
  std::optional<double> known_gd;
  res.warnings = record.notes;
  if (!options.prior.empty()) {
    RoadPsd psd;
    try {
      psd = parse_psd_spec(options.prior);
    } catch (const InputError& e) {
      throw InputError("", 0, "--prior", fmt::format("'{}': {}", options.prior, e.detail()));
    }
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

  res.model = model.name;
  res.speed = speed;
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
    res.prior_gd =
        known_gd ? *known_gd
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
  {
    std::vector<bool> given(nc);
    for (std::size_t c = 0; c < nc; ++c) given[c] = known_noise[c].has_value();
    // Two kilometres (at least 2000 points) pin the level to a few per cent;
    // beyond, the cost grows and a road's level varies along it anyway.
    setup.spectral_gd = res.prior_gd;
    setup.spectral_noise_sd = eo.noise_sd;
    const LikelihoodFit ml = fit_by_likelihood(model, eo, grid, res.prior_estimated, given, nullptr,
                                               std::max<std::size_t>(2000, std::size_t(2000.0 / grid.dx)));
    setup.noise_given = given;
    res.prior_gd = ml.gd;
    // The level's uncertainty: the likelihood's own (its curvature) and the
    // disagreement between the two estimates of it (the spectrum's and the
    // likelihood's), which measures how far the prior's shape (waviness 2,
    // the grid's piecewise-linear road) is from the road's: the level of the
    // wavelengths the channels do not see is extrapolated through that shape.
    res.prior_sd_log = res.prior_estimated ? std::hypot(ml.sd_log, std::log(ml.gd / setup.spectral_gd)) : 0.0;
    res.prior_gd_spectral = setup.spectral_gd;
    eo.prior_gd = res.prior_gd;
    for (std::size_t c = 0; c < nc; ++c) {
      eo.noise_sd[c] = ml.noise_sd[c];
      res.fit[c].effective_noise_sd = ml.noise_sd[c];
      if (!given[c]) res.fit[c].noise_sd = ml.noise_sd[c];
    }
  }

  return setup;
}

DriveRecord record_prefix(const DriveRecord& record) {
  const double end = record.position.front() + kPrefixLength;
  std::size_t n = 0;
  while (n < record.position.size() && record.position[n] <= end) ++n;
  n = std::max<std::size_t>(n, std::min<std::size_t>(record.position.size(), 2));
  if (n == record.position.size()) return record;
  DriveRecord p;
  p.source = record.source;
  p.channel_names = record.channel_names;
  p.scale = record.scale;
  p.notes = record.notes;
  auto head = [n](const std::vector<double>& v) { return std::vector<double>(v.begin(), v.begin() + std::ptrdiff_t(n)); };
  p.t = head(record.t);
  p.position = head(record.position);
  p.speed = head(record.speed);
  p.lines.assign(record.lines.begin(), record.lines.begin() + std::ptrdiff_t(std::min(n, record.lines.size())));
  for (const auto& c : record.channels) p.channels.push_back(head(c));
  return p;
}

// The level's own uncertainty: where the record leaves a share φ of the
// draws' roughness (IRI² adds as the slope's variance does) to the prior,
// IRI ∝ Gd^(φ/2) there, and σ(ln Gd) widens the interval by φ/2·σ(ln Gd)
// (added in quadrature to the draws' spread).
static IriInterval widened(IriInterval i, double error2, double draw2, double sd_log) {
  if (!(draw2 > 0) || sd_log == 0) return i;
  const double share = std::min(1.0, error2 / draw2);
  const double sd_draws = (i.hi - i.iri) / 1.96;
  const double sd = std::hypot(sd_draws, 0.5 * share * sd_log * i.iri);
  i.lo = std::max(0.0, i.iri - 1.96 * sd);
  i.hi = i.iri + 1.96 * sd;
  return i;
}

// The fit's verdicts: the re-simulation's R² and the innovations'
// statistics per channel, the prior's level and each track's IRI interval,
// as warnings a user reads before trusting the estimate.
static void judge_fit(RoadInferenceResult& res, const RoadEstimator& est, int tracks) {
  const std::size_t nc = res.fit.size();
  for (std::size_t c = 0; c < nc; ++c) {
    ChannelFit& f = res.fit[c];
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
  if (res.prior_estimated && !std::isfinite(res.prior_sd_log))
    res.warnings.push_back(
        "the record is too short (or too quiet) to fix the road's roughness level: the prior's level is the "
        "spectral estimate, counted as known to a factor of 4 in the IRI intervals; give --prior where it is known");
  for (int t = 0; t < tracks; ++t) {
    const IriInterval& i = res.iri[std::size_t(t)];
    const double half = 0.5 * (i.hi - i.lo) / std::max(i.iri, 1e-12);
    if (half > 0.1)
      res.warnings.push_back(fmt::format(
          "track {}: the record determines its IRI only to ±{:.0f} % ({:.2f} to {:.2f} m/km): the channels see "
          "little of the IRI's wavelengths (1.3-30 m) at this speed and noise",
          res.profile.track_names[std::size_t(t)], 100.0 * half, i.lo, i.hi));
  }
}

RoadInferenceResult run_inference(const Model& model, InferenceSetup setup, const RoadInferenceOptions& options,
                                  const GridSource& next) {
  const Grid& grid = setup.grid;  // the first stretch's: its x0, dx and source
  const RoadEstimatorOptions& eo = setup.estimator;
  RoadInferenceResult res = std::move(setup.result);
  const std::size_t nc = grid.y.size();
  const double dx = grid.dx, speed = res.speed;
  RoadEstimator est(model, eo);
  const int tracks = est.tracks();
  const int m = est.draws();
  res.draws = m;
  const std::int64_t first = est.first_exit_index();
  // Elevations by grid index from `first` (behind the start: the rear axles'
  // road) to points (one ahead of the last): the re-simulation reads them.
  std::vector<std::vector<double>> mean(static_cast<std::size_t>(tracks)), var(static_cast<std::size_t>(tracks));
  for (int t = 0; t < tracks; ++t) {
    mean[std::size_t(t)].reserve(grid.points + std::size_t(est.window()));  // grows past the first stretch
    var[std::size_t(t)].reserve(grid.points + std::size_t(est.window()));
  }
  // Per draw, the IRI of the draw and of its error alone (draw − mean): the
  // error's share of the draws' roughness is the part the record leaves to
  // the prior, whose level is itself an estimate.
  // The share is an average over draws: the first 16 give it to a few per
  // cent, which the widening it enters (a fraction of σ(ln Gd)) does not feel.
  const int me = std::min(m, 16);
  std::vector<IriStream> streams, errors;
  for (int t = 0; t < tracks * m; ++t) streams.emplace_back(dx, options.segment, grid.x0);
  for (int t = 0; t < tracks * me; ++t) errors.emplace_back(dx, options.segment, grid.x0);
  std::size_t res_points = 0;  // grid points stepped so far (the IRI reads those, not the one ahead)
  const auto sink = [&](const RoadEstimateExit& e) {
    for (int t = 0; t < tracks; ++t) {
      mean[std::size_t(t)].push_back(e.mean[std::size_t(t)]);
      var[std::size_t(t)].push_back(e.variance[std::size_t(t)]);
    }
    if (e.index < 0 || e.index >= std::int64_t(res_points)) return;
    for (int i = 0; i < tracks * m; ++i) streams[std::size_t(i)].push(e.draws[std::size_t(i)]);
    for (int t = 0; t < tracks; ++t)
      for (int d = 0; d < me; ++d)
        errors[std::size_t(t * me + d)].push(e.draws[std::size_t(t * m + d)] - e.mean[std::size_t(t)]);
  };
  // The re-simulation runs behind the estimator: grid point j is
  // re-simulated once the smoothed road at j + 1 has left the line (what
  // the front tyre and its rate read); the grid points in between wait in
  // `pending`.
  Resimulation resim(model, est, options, nc, dx, speed);
  // A ring of the grid points waiting, sized once (the wait is about one
  // delay line); its storage is reused, nothing allocated per point.
  std::vector<GridPoint> pending(std::size_t(est.window()) + 4);
  std::size_t pending_head = 0, pending_size = 0;
  auto pending_at = [&](std::size_t i) -> GridPoint& { return pending[(pending_head + i) % pending.size()]; };
  std::size_t points = 0;
  GridPoint cur, nxt;
  bool have = next(cur);
  auto resimulate_ready = [&](std::int64_t final_index, bool end) {
    while (pending_size > 0 && (end || std::int64_t(resim.done()) + 1 <= final_index)) {
      const GridPoint* after = pending_size > 1 ? &pending_at(1) : nullptr;
      resim.step(pending_at(0), after, mean, std::size_t(-first));
      pending_head = (pending_head + 1) % pending.size();
      --pending_size;
    }
  };
  while (have) {
    check_sample_count(double(points + 1), "the record's grid points", grid.source, 0, "dx");
    const bool more = next(nxt);
    const double h = more ? nxt.time - cur.time : 0.0;
    const RoadEstimateExit& e = est.step(cur.y, cur.speed, h);
    if (pending_size == pending.size()) throw NumericalError("the re-simulation fell behind the road estimator");
    GridPoint& slot = pending_at(pending_size++);
    slot.y.assign(cur.y.begin(), cur.y.end());
    slot.speed = cur.speed;
    slot.time = cur.time;
    ++points;
    res_points = points;
    sink(e);
    resimulate_ready(e.index, false);
    if (more) std::swap(cur, nxt);
    have = more;
  }
  if (points < 8)
    throw InputError(
        grid.source, 0, "record",
        fmt::format("the record covers {:g} m: too short for a road", double(points ? points - 1 : 0) * dx));
  est.finish(sink);
  resimulate_ready(0, true);
  res.length = double(points - 1) * dx;

  // The profile on [x0, x0 + (points − 1)·dx]; IRI per track from the draws.
  res.profile.source = grid.source + " (estimated)";
  res.profile.x0 = grid.x0;
  res.profile.dx = dx;
  res.profile.track_names = est.track_names();
  const std::size_t off = std::size_t(-first);
  // A level the record does not determine counts as known to a factor of 4
  // (two ISO 8608 classes).
  const double level_sd = std::isfinite(res.prior_sd_log) ? res.prior_sd_log : std::log(4.0);
  std::vector<std::vector<double>> draws_total(static_cast<std::size_t>(tracks));
  std::vector<double> whole_draw2s(std::size_t(tracks), 0.0), whole_error2s(std::size_t(tracks), 0.0);
  for (int t = 0; t < tracks; ++t) {
    std::vector<double> z(mean[std::size_t(t)].begin() + std::ptrdiff_t(off),
                          mean[std::size_t(t)].begin() + std::ptrdiff_t(off + points));
    std::vector<double> sd(points);
    for (std::size_t k = 0; k < points; ++k) sd[k] = std::sqrt(var[std::size_t(t)][off + k]);
    const double of_profile = iri(z, dx);
    const auto seg_profile = options.segment > 0 ? iri_segments(z, dx, options.segment, grid.x0)
                                                 : std::vector<IriSegment>{};
    std::vector<std::vector<IriSegment>> seg_draws, seg_errors;
    double& whole_draw2 = whole_draw2s[std::size_t(t)];
    double& whole_error2 = whole_error2s[std::size_t(t)];
    for (int d = 0; d < m; ++d) {
      IriStream& s = streams[std::size_t(t * m + d)];
      seg_draws.push_back(s.finish());
      draws_total[std::size_t(t)].push_back(s.total());
      if (d >= me) continue;
      IriStream& e = errors[std::size_t(t * me + d)];
      seg_errors.push_back(e.finish());
      whole_draw2 += s.total() * s.total();
      whole_error2 += e.total() * e.total();
    }
    res.iri.push_back(widened(interval_of(draws_total[std::size_t(t)], of_profile, grid.x0, grid.x0 + res.length),
                              whole_error2, whole_draw2, level_sd));
    std::vector<IriInterval> segs;
    for (std::size_t i = 0; i < seg_profile.size(); ++i) {
      std::vector<double> v;
      double draw2 = 0, error2 = 0;
      for (std::size_t d = 0; d < seg_draws.size(); ++d) {
        if (i >= seg_draws[d].size()) continue;
        v.push_back(seg_draws[d][i].iri);
        if (d < seg_errors.size() && i < seg_errors[d].size()) {
          draw2 += seg_draws[d][i].iri * seg_draws[d][i].iri;
          error2 += seg_errors[d][i].iri * seg_errors[d][i].iri;
        }
      }
      segs.push_back(widened(interval_of(v, seg_profile[i].iri, seg_profile[i].start_m, seg_profile[i].end_m), error2,
                             draw2, level_sd));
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
    res.mri = widened(interval_of(v, 0.5 * (res.iri[0].of_profile + res.iri[1].of_profile), grid.x0,
                                  grid.x0 + res.length),
                      whole_error2s[0] + whole_error2s[1], whole_draw2s[0] + whole_draw2s[1], level_sd);
  }

  // The fit (the re-simulation's R², run behind the estimator above) and
  // the innovations' statistics.
  resim.finish(res.fit, res.series);
  judge_fit(res, est, tracks);
  return res;
}

}  // namespace detail

namespace {

// The grid points of a record's rows, pulled one at a time (the estimator's
// source): the rows of `block`, then of each block `refill(block)` loads
// (false: there is no more), then the cursor's last points.
template <class Block, class Refill>
auto grid_points(detail::GridCursor& cursor, Block& block, Refill refill) {
  return [&cursor, &block, refill, i = std::size_t(0), ended = false](GridPoint& p) mutable {
    while (!cursor.pop(p)) {
      if (i < block.t.size()) {
        cursor.add(block, i++);
      } else if (refill(block)) {
        i = 0;
      } else if (!ended) {
        cursor.end();
        ended = true;
      } else {
        return false;
      }
    }
    return true;
  };
}

}  // namespace

RoadInferenceResult infer_road(const Model& model, const DriveRecord& record, const RoadInferenceOptions& options) {
  detail::InferenceSetup setup = detail::prepare_inference(model, detail::record_prefix(record), options);
  // The record's rows through the grid cursor one at a time, as a file read
  // in blocks feeds it.
  detail::GridCursor cursor(setup.grid.x0, setup.grid.dx, record.channels.size());
  return detail::run_inference(model, std::move(setup), options,
                               grid_points(cursor, record, [](const DriveRecord&) { return false; }));
}

RoadInferenceResult infer_road_file(const Model& model, const std::string& path, const DriveRecordOptions& record,
                                    const RoadInferenceOptions& options, std::size_t block_rows) {
  DriveRecordReader reader(path, model, record);
  // The first stretch, whole: the choices are made from it.
  DriveRecord block;
  DriveRecord first;
  bool more = true;
  while (more && (first.position.empty() || first.position.back() - first.position.front() <= detail::kPrefixLength)) {
    more = reader.next(block, block_rows);
    if (first.t.empty()) {
      first = block;
    } else {
      auto append = [](std::vector<double>& a, const std::vector<double>& b) { a.insert(a.end(), b.begin(), b.end()); };
      append(first.t, block.t);
      append(first.position, block.position);
      append(first.speed, block.speed);
      first.lines.insert(first.lines.end(), block.lines.begin(), block.lines.end());
      for (std::size_t c = 0; c < first.channels.size(); ++c) append(first.channels[c], block.channels[c]);
    }
  }
  if (first.t.size() < 8) throw InputError(path, 0, "record", fmt::format("{} rows: too short a record", first.t.size()));
  detail::InferenceSetup setup = detail::prepare_inference(model, detail::record_prefix(first), options);
  detail::GridCursor cursor(setup.grid.x0, setup.grid.dx, first.channels.size());
  // Rows from the first stretch, then from each block as it is read.
  std::swap(block, first);
  first = DriveRecord{};
  return detail::run_inference(model, std::move(setup), options, grid_points(cursor, block, [&](DriveRecord& b) {
                                 if (!more) return false;
                                 more = reader.next(b, block_rows);
                                 return true;
                               }));
}

}  // namespace roughride
