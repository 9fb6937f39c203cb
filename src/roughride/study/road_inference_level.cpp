// The road from the ride: the choices made from the record before the
// estimate runs (detail of road_inference.cpp): the prior's level and the
// sensors' noise from the record's spectrum, then by the filter's
// likelihood, and the default grid.
#include <fmt/format.h>
#include <nlopt.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <memory>

#include "road_inference_detail.hpp"
#include "roughride/error.hpp"
#include "roughride/signal/spectrum.hpp"
#include "roughride/solve/road_estimator.hpp"

namespace roughride::detail {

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
      const double rhs =
          p[std::size_t(b)] - (fit_g ? 0 : g0 * u[std::size_t(b)]) - (fit_n ? 0 : n0 * w[std::size_t(b)]);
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

// The default grid: the record's own step dx0 (every grid point a sample),
// unless a channel reads the road directly under an axle behind the front
// one (a wheel acceleration, a tyre force: k_tyre/m_wheel ≈ 6000 s⁻² on a
// car). Off the grid such an axle reads a linear interpolation between
// points, which misses the road's curvature there, and the channel turns
// that into errors well above a phone's noise (a class B road under a small
// car's rear wheels: 4 times the predicted innovation variance off the
// grid, 2 on it). Then the step within ±15 % of dx0 that is a whole
// fraction of those axles' distances behind the front, where one puts them
// within a tenth of a step of a grid point. Elsewhere the record's own step
// is better: interpolating the record onto another grid costs more (on the
// truck with trailer, its suspension travel, 3 % of IRI against 9 %).
double axle_aligned_step(const Model& model, const std::vector<int>& channels, double speed, double dx0) {
  const LinearModel lin = linearize(model, speed);
  std::vector<double> offsets;
  for (std::size_t i = 0; i < model.tires.size(); ++i) {
    const double off = model.tires[i].offset;
    bool direct = false;
    for (int ch : channels) {
      const ChannelRow& r = lin.channels[std::size_t(ch)];
      const double on_road = r.road[Eigen::Index(i)] + (r.state_rate * lin.b_road.col(Eigen::Index(i)))(0);
      const double on_rate = r.road_rate[Eigen::Index(i)] + (r.state_rate * lin.b_rate.col(Eigen::Index(i)))(0);
      direct = direct || on_road != 0.0 || on_rate != 0.0;
    }
    if (direct && off > 1e-6 &&
        std::none_of(offsets.begin(), offsets.end(), [&](double o) { return std::abs(o - off) < 1e-6; }))
      offsets.push_back(off);
  }
  if (offsets.empty() || !(dx0 > 0)) return dx0;
  auto misfit = [&](double dx) {
    double worst = 0;
    for (double o : offsets) worst = std::max(worst, std::abs(o / dx - std::round(o / dx)));
    return worst;
  };
  double best = dx0, best_misfit = misfit(dx0);
  for (double o : offsets)
    for (double n = std::ceil(o / (1.15 * dx0)); n <= std::floor(o / (0.85 * dx0)); n += 1.0) {
      const double dx = o / n, m = misfit(dx);
      if (m < best_misfit - 1e-9 || (std::abs(m - best_misfit) <= 1e-9 && std::abs(dx - dx0) < std::abs(best - dx0))) {
        best = dx;
        best_misfit = m;
      }
    }
  return best_misfit <= 0.1 ? best : dx0;
}


// The prior's level and each channel's noise by maximum likelihood, and
// with a model family the vehicle's parameters with them: the filter's
// prediction-error log-likelihood of the record's first stretch, maximised
// by NLopt from the spectral estimates; its curvature in ln Gd gives the
// level's standard error (the Fisher information of ln Gd).
// The spectral fit alone is biased where a channel sees the road through a
// narrow band (a suspended seat) or through several axles whose delays
// interfere; the likelihood weighs every frequency as the filter does. A
// channel's noise may only grow from a σ the user gave: what grows is the
// model's own error (the road's content finer than the grid, a vehicle not
// quite its model), which the filter must count as noise to stay honest.
LikelihoodFit fit_by_likelihood(const Model& model, RoadEstimatorOptions probe, const Grid& grid, bool fit_gd,
                                const std::vector<bool>& noise_given, const ModelFamily* family,
                                std::size_t max_points, bool hold_given) {
  probe.draws = 0;
  probe.lag = 0;
  const std::size_t nc = grid.y.size();
  const double gd0 = probe.prior_gd;
  const std::vector<double> sd0 = probe.noise_sd;
  const std::size_t n = std::min(grid.points, max_points);
  const std::size_t np = family ? family->lower.size() : 0;
  std::vector<double> y(nc), theta(np), built_for;
  Model built;
  bool judged = true;
  const std::size_t off = np + (fit_gd ? 1 : 0);
  int evaluations = 0;
  auto apply = [&](const double* u) {
    for (std::size_t i = 0; i < np; ++i)
      theta[i] = family->lower[i] + std::clamp(u[i], 0.0, 1.0) * (family->upper[i] - family->lower[i]);
    probe.prior_gd = fit_gd ? std::exp(u[np]) : gd0;
    for (std::size_t c = 0; c < nc; ++c) probe.noise_sd[c] = sd0[c] * std::exp(0.5 * u[off + c]);
  };
  auto loglik = [&](const double* u) {
    apply(u);
    ++evaluations;
    if (np > 0 && theta != built_for) {  // subplex moves a few coordinates at a time: rebuild only when θ moves
      built = family->build(theta);
      built_for = theta;
    }
    RoadEstimator est(np > 0 ? built : model, probe);
    for (std::size_t k = 0; k < n; ++k) {
      for (std::size_t c = 0; c < nc; ++c) y[c] = grid.y[c][k];
      est.step(y, grid.speed[k], k + 1 < n ? grid.time[k + 1] - grid.time[k] : 0.0);
    }
    double ll = 0;
    for (std::size_t c = 0; c < nc; ++c) {
      const InnovationStatistics st = est.innovations(int(c));
      if (st.count < 200) judged = false;
      ll += st.log_likelihood;
    }
    return ll;
  };
  auto guarded = [&](const double* u) {
    try {
      return loglik(u);
    } catch (const NumericalError&) {  // a parameter set whose vehicle does not rest on its tyres
      return -std::numeric_limits<double>::max();
    }
  };
  using Loglik = decltype(guarded);
  const unsigned dims = unsigned(off + nc);
  std::vector<double> u(dims, 0.0), lo(dims, 0.0), hi(dims, 1.0), step(dims, 0.5);
  for (std::size_t i = 0; i < np; ++i) {
    u[i] = (family->initial[i] - family->lower[i]) / (family->upper[i] - family->lower[i]);
    step[i] = 0.1;
  }
  if (fit_gd) {
    u[np] = std::log(gd0);
    lo[np] = u[np] - std::log(30.0);
    hi[np] = u[np] + std::log(30.0);
  }
  for (std::size_t c = 0; c < nc; ++c) {
    // ln of the noise variance's factor: a given σ may grow tenfold, an
    // estimated one move tenfold either way.
    lo[off + c] = noise_given[c] ? 0.0 : -std::log(100.0);
    hi[off + c] = noise_given[c] && hold_given ? 0.0 : std::log(100.0);
  }
  LikelihoodFit out;
  double best = 0;
  {
    std::unique_ptr<std::remove_pointer_t<nlopt_opt>, decltype(&nlopt_destroy)> opt(
        nlopt_create(NLOPT_LN_SBPLX, dims), &nlopt_destroy);
    nlopt_set_lower_bounds(opt.get(), lo.data());
    nlopt_set_upper_bounds(opt.get(), hi.data());
    nlopt_set_max_objective(
        opt.get(), [](unsigned, const double* x, double*, void* data) { return (*static_cast<Loglik*>(data))(x); },
        &guarded);
    nlopt_set_xtol_abs1(opt.get(), 0.01);  // 1 % in a variance: 0.5 % in an IRI that scales as √Gd
    if (np > 0) {
      std::vector<double> xtol(dims, 0.01);
      for (std::size_t i = 0; i < np; ++i) xtol[i] = 1e-3;
      nlopt_set_xtol_abs(opt.get(), xtol.data());
    }
    nlopt_set_maxeval(opt.get(), 30 * int(dims));
    nlopt_set_initial_step(opt.get(), step.data());
    out.log_likelihood_before = guarded(u.data());
    const nlopt_result r = nlopt_optimize(opt.get(), u.data(), &best);
    if (r < 0) {
      out.gd = gd0;
      out.sd_log = std::numeric_limits<double>::infinity();
      out.noise_sd = sd0;
      out.theta = family ? family->initial : std::vector<double>{};
      out.log_likelihood = out.log_likelihood_before;
      out.evaluations = evaluations;
      return out;
    }
  }
  out.log_likelihood = best;
  out.sd_log = 0;
  if (fit_gd) {
    out.sd_log = std::numeric_limits<double>::infinity();
    const double d = 0.15;
    std::vector<double> w = u;
    w[np] = u[np] + d;
    const double up = guarded(w.data());
    w[np] = u[np] - d;
    const double down = guarded(w.data());
    const double curvature = (up + down - 2.0 * best) / (d * d);
    // A step the estimator could not run (a likelihood of −max) leaves the
    // curvature infinite: the level then counts as not determined.
    if (judged && curvature < 0 && std::isfinite(curvature)) out.sd_log = 1.0 / std::sqrt(-curvature);
  }
  out.evaluations = evaluations;
  if (!judged) {
    out.gd = gd0;
    out.sd_log = fit_gd ? std::numeric_limits<double>::infinity() : 0.0;
    out.noise_sd = sd0;
    out.theta = family ? family->initial : std::vector<double>{};
    return out;
  }
  apply(u.data());
  out.gd = probe.prior_gd;
  out.noise_sd = probe.noise_sd;
  out.theta = theta;
  return out;
}

}  // namespace roughride::detail
