// Independent checks of the road estimator (solve/road_estimator.hpp).
//
// The estimator is a Kalman filter with a fixed-lag smoother on a state
// that carries the vehicle, the sensor biases and a delay line of road
// points. These tests do not follow its machinery (the ring buffer, the
// delay line's transition, the Joseph updates, the simulation smoother's
// error vectors). They rebuild the problem from its statement instead:
//
//   - the road points on the grid are one Gaussian vector whose covariance
//     is the stationary Ornstein–Uhlenbeck process the header states,
//     Cov(z_i, z_j) = s·a^|i−j|, s = q/(2β), a = exp(−β·dx);
//   - the vehicle starts at rest far in the past and is driven by the
//     road, one exact step per grid interval (transition(h)), with the road
//     under each tyre the linear interpolation of the grid at its offset and
//     linear in time over each step; every measurement is a linear function
//     of the road points (measurement_row(c) on the state, the road under
//     each tyre and its centred-difference rate), plus a bias and white noise;
//   - so the road and the record are jointly Gaussian, and the posterior of
//     every road point given any prefix of the record is dense linear
//     algebra (one LDLT of the measurements' covariance).
//
// A Kalman filter with fixed-lag smoothing on this model must reproduce
// that posterior exactly (up to the start the estimator assumes, quantified
// below), its posterior draws must be draws of it, and over joint draws of
// road and noise its reported variance must be the mean squared error.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <map>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "roughride/model/description.hpp"
#include "roughride/model/model.hpp"
#include "roughride/solve/road_estimator.hpp"

namespace roughride {
namespace {

// A standard normal by Box–Muller on a fixed engine, so that the records do
// not depend on the standard library's normal_distribution.
class Normal {
 public:
  explicit Normal(std::uint64_t seed) : engine_(seed) {}
  double operator()() {
    if (spare_) {
      spare_ = false;
      return keep_;
    }
    const double u1 = (double(engine_() >> 11) + 1.0) * 0x1.0p-53;
    const double u2 = double(engine_() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    keep_ = r * std::sin(2.0 * M_PI * u2);
    spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::mt19937_64 engine_;
  bool spare_ = false;
  double keep_ = 0;
};

// The prior from its definition: dz/ds = −β·z + ξ, E[ξ(s)ξ(s')] = q·δ(s − s'),
// q = 2π²·n0²·Gd(n0) at n0 = 0.1 cycles/m, β = 2π/leak. Its stationary
// variance is q/(2β) and its correlation over one grid interval exp(−β·dx).
struct Prior {
  double s = 0, a = 0;
};
Prior prior_of(const RoadEstimatorOptions& o) {
  const double q = 2.0 * M_PI * M_PI * 0.1 * 0.1 * o.prior_gd;
  const double beta = 2.0 * M_PI / o.leak_wavelength;
  return {q / (2.0 * beta), std::exp(-beta * o.dx)};
}

// The record's timing: speed at each grid point and the seconds from each
// grid point to the next (the last unused).
struct Timing {
  std::vector<double> speed, h;
};
Timing constant_speed(double v, double dx, int steps) {
  Timing t;
  t.speed.assign(std::size_t(steps), v);
  t.h.assign(std::size_t(steps), dx / v);
  return t;
}

// The joint Gaussian of all road points and all measurements, built from
// the problem's statement. Road points: per track, grid indices imin..imax
// (index i at x0 + i·dx, index k under the front tyre at grid point k).
// Measurements: row k·channels + c for grid point k = 0 .. steps − 1.
struct Batch {
  int tracks = 1, channels = 1, steps = 0;
  long imin = 0, imax = 0;
  int count = 0;            // road points per track
  double s = 0, a = 0;      // the prior
  Eigen::MatrixXd on_road;  // measurements' noise-free part: (steps·channels) × (tracks·count)
  Eigen::MatrixXd noise;    // bias + white noise covariance of the measurements
  int col(int track, long index) const { return track * count + int(index - imin); }
  // Prior covariance of the road points, one track's block.
  Eigen::MatrixXd prior_block() const {
    Eigen::MatrixXd p(count, count);
    for (int i = 0; i < count; ++i)
      for (int j = 0; j < count; ++j) p(i, j) = s * std::pow(a, std::abs(i - j));
    return p;
  }
};

// `history`: grid points before the record's first at which the vehicle is
// at rest (zero state). The vehicle's state at the record's start then
// differs from its stationary distribution by Φ^history, which decays as
// exp(−history·h/τ) in amplitude (τ the slowest decay).
// `extra_bias_var`: added to every bias's initial variance (see the test
// of a drifting bias).
Batch build_batch(RoadEstimator& est, const Model& model, const RoadEstimatorOptions& o, const Timing& timing,
                  int history, long imin_wanted, const std::vector<double>& extra_bias_var = {}) {
  Batch b;
  const int nt = int(model.tires.size());
  const int nc = int(o.channels.size());
  const int steps = int(timing.speed.size());
  // Tracks: one ("z") unless a tyre names left, right or surface; then
  // left is track 0, right track 1, at ±width/2, and a surface tyre reads the
  // surface between them at its lateral place y: the linear interpolation
  // across, (1/2 + y/width) of the left track.
  bool two = false;
  for (const Tire& t : model.tires) two = two || t.track != TireTrack::only;
  b.tracks = two ? 2 : 1;
  std::vector<std::vector<double>> share(std::size_t(nt), std::vector<double>(std::size_t(b.tracks), 0.0));
  for (int i = 0; i < nt; ++i) {
    const Tire& t = model.tires[std::size_t(i)];
    double left = 1.0;
    if (t.track == TireTrack::right) left = 0.0;
    if (t.track == TireTrack::surface) {
      EXPECT_GT(o.track_width, 0) << "give the track width for a surface tyre";
      left = std::clamp(0.5 + t.position.y() / o.track_width, 0.0, 1.0);
    }
    share[std::size_t(i)][0] = left;
    if (two) share[std::size_t(i)][1] = 1.0 - left;
  }
  b.channels = nc;
  b.steps = steps;
  const Prior pr = prior_of(o);
  b.s = pr.s;
  b.a = pr.a;
  // Tyre i at grid point k lies offset_i behind the front tyre: at grid
  // position u = k − offset_i/dx (written as k + 1 − p with p = 1 + offset/dx,
  // the logical place the header gives), read by linear interpolation.
  std::vector<double> place(static_cast<std::size_t>(nt));
  double deepest = 0;
  for (int i = 0; i < nt; ++i) {
    place[std::size_t(i)] = 1.0 + std::max(0.0, model.tires[std::size_t(i)].offset) / o.dx;
    deepest = std::max(deepest, place[std::size_t(i)]);
  }
  const long k0 = -long(history);
  b.imin = std::min(imin_wanted, k0 - long(std::ceil(deepest)) - 3);
  b.imax = steps;  // the road rate at the last grid point reads one point ahead
  b.count = int(b.imax - b.imin + 1);
  const int nz = b.tracks * b.count;
  // Adds w·z(u) (linear interpolation of track t at grid position u) to `row`.
  auto add_road = [&](auto&& row, int t, double u, double w) {
    const double f = std::floor(u);
    const double frac = u - f;
    row[b.col(t, long(f))] += w * (1.0 - frac);
    if (frac != 0) row[b.col(t, long(f) + 1)] += w * frac;
  };
  const int nv = int(est.linear_model().a.rows());
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(nv, nz);  // the vehicle's state as a map of the road
  b.on_road = Eigen::MatrixXd::Zero(steps * nc, nz);
  std::map<long long, RoadEstimator::Transition> transitions;
  auto transition = [&](double h) -> const RoadEstimator::Transition& {
    const long long key = std::llround(h * 1e12);
    auto it = transitions.find(key);
    if (it == transitions.end()) it = transitions.emplace(key, est.transition(h)).first;
    return it->second;
  };
  const double h_before = o.dx / o.speed;  // before the record: its nominal speed
  Eigen::MatrixXd next(nv, nz);
  Eigen::RowVectorXd start(nz), end(nz);
  for (long k = k0; k < steps; ++k) {
    if (k >= 0) {
      const double v = timing.speed[std::size_t(k)];
      for (int c = 0; c < nc; ++c) {
        const auto& m = est.measurement_row(c);
        auto row = b.on_road.row(k * nc + c);
        row = m.on_state * x;
        for (int i = 0; i < nt; ++i)
          for (int t = 0; t < b.tracks; ++t) {
            const double u = double(k) + 1.0 - place[std::size_t(i)], w = share[std::size_t(i)][std::size_t(t)];
            if (w == 0) continue;
            add_road(row, t, u, w * m.on_road[i]);
            // The road's rate: v·(z(u + 1) − z(u − 1))/(2·dx), centred on the grid.
            add_road(row, t, u + 1.0, w * m.on_rate[i] * v / (2.0 * o.dx));
            add_road(row, t, u - 1.0, -w * m.on_rate[i] * v / (2.0 * o.dx));
          }
      }
    }
    if (k + 1 >= steps) break;
    const double h = k < 0 ? h_before : timing.h[std::size_t(k)];
    const auto& tr = transition(h);
    // x(k+1) = Φ·x + G_road·r + G_rate·r', r the road at the step's start,
    // r' = (r at the end − r)/h: the road under each tyre, linear in time.
    next.noalias() = tr.phi * x;
    for (int i = 0; i < nt; ++i) {
      const double u = double(k) + 1.0 - place[std::size_t(i)];
      start.setZero();
      end.setZero();
      for (int t = 0; t < b.tracks; ++t) {
        const double w = share[std::size_t(i)][std::size_t(t)];
        if (w == 0) continue;
        add_road(start, t, u, w);
        add_road(end, t, u + 1.0, w);
      }
      next.noalias() += tr.g_road.col(i) * start + tr.g_rate.col(i) * ((end - start) / h);
    }
    x.swap(next);
  }
  // Bias: an initial σ at the record's first point, then a random walk of
  // drift per √s over each step's seconds; white noise on the diagonal.
  b.noise = Eigen::MatrixXd::Zero(steps * nc, steps * nc);
  std::vector<double> elapsed(std::size_t(steps), 0.0);
  for (int k = 1; k < steps; ++k) elapsed[std::size_t(k)] = elapsed[std::size_t(k - 1)] + timing.h[std::size_t(k - 1)];
  for (int c = 0; c < nc; ++c) {
    const double sd = o.bias_sd.empty() ? 0.0 : o.bias_sd[std::size_t(c)];
    const double drift = o.bias_drift.empty() ? 0.0 : o.bias_drift[std::size_t(c)];
    const double extra = extra_bias_var.empty() ? 0.0 : extra_bias_var[std::size_t(c)];
    for (int k = 0; k < steps; ++k) {
      if (sd > 0)
        for (int m = 0; m < steps; ++m)
          b.noise(k * nc + c, m * nc + c) = sd * sd + extra + drift * drift * elapsed[std::size_t(std::min(k, m))];
      b.noise(k * nc + c, k * nc + c) += o.noise_sd[std::size_t(c)] * o.noise_sd[std::size_t(c)];
    }
  }
  return b;
}

// Σ_z·Hᵀ (road points × measurements) and H·Σ_z·Hᵀ + noise, the track blocks
// of Σ_z being independent.
struct Joint {
  Eigen::MatrixXd zy, yy;
};
Joint joint_of(const Batch& b) {
  Joint j;
  const Eigen::MatrixXd p = b.prior_block();
  const int m = int(b.on_road.rows());
  j.zy = Eigen::MatrixXd::Zero(b.tracks * b.count, m);
  for (int t = 0; t < b.tracks; ++t)
    j.zy.middleRows(t * b.count, b.count).noalias() = p * b.on_road.middleCols(t * b.count, b.count).transpose();
  j.yy = b.on_road * j.zy + b.noise;
  return j;
}

// A joint draw of the road points and the record from the batch's model.
struct Draw {
  Eigen::VectorXd z, y;
};
Draw draw_of(const Batch& b, Normal& n01) {
  Draw d;
  d.z.resize(b.tracks * b.count);
  for (int t = 0; t < b.tracks; ++t) {
    double g = std::sqrt(b.s) * n01();
    d.z[b.col(t, b.imin)] = g;
    for (long i = b.imin + 1; i <= b.imax; ++i)
      d.z[b.col(t, i)] = g = b.a * g + std::sqrt(b.s * (1 - b.a * b.a)) * n01();
  }
  // Bias and noise: a draw of N(0, noise) by its Cholesky factor.
  const Eigen::LLT<Eigen::MatrixXd> llt(b.noise);
  Eigen::VectorXd w(b.noise.rows());
  for (Eigen::Index i = 0; i < w.size(); ++i) w[i] = n01();
  d.y = b.on_road * d.z + llt.matrixL() * w;
  return d;
}

// What the estimator hands back, by grid index, with the number of grid
// points measured when it was handed back (the prefix it is conditioned on).
struct Out {
  int measured = 0;
  std::vector<double> mean, var, draws;  // per track; draws track-major
};
std::map<long, Out> run_estimator(RoadEstimator& est, const Batch& b, const Timing& timing, const Eigen::VectorXd& y) {
  std::map<long, Out> out;
  int measured = 0;
  auto keep = [&](const RoadEstimateExit& e) {
    Out o;
    o.measured = measured;
    o.mean.assign(e.mean.begin(), e.mean.end());
    o.var.assign(e.variance.begin(), e.variance.end());
    o.draws.assign(e.draws.begin(), e.draws.end());
    EXPECT_TRUE(out.emplace(long(e.index), o).second) << "grid index " << e.index << " handed back twice";
  };
  std::vector<double> yk(std::size_t(b.channels));
  for (int k = 0; k < b.steps; ++k) {
    for (int c = 0; c < b.channels; ++c) yk[std::size_t(c)] = y[k * b.channels + c];
    const bool last = k + 1 == b.steps;
    measured = k + 1;
    keep(est.step(yk, timing.speed[std::size_t(k)], last ? 0.0 : timing.h[std::size_t(k)]));
  }
  est.finish(keep);
  return out;
}

// The exact posterior of road point `col` given the first `rows` measurements.
struct Exact {
  double mean = 0, var = 0;
};
class Posterior {
 public:
  Posterior(const Batch& b, const Joint& j, const Eigen::VectorXd& y) : b_(b), j_(j), y_(y) {}
  Exact at(int col, int rows) {
    auto it = solved_.find(rows);
    if (it == solved_.end()) {
      Solved s;
      s.ldlt.compute(j_.yy.topLeftCorner(rows, rows));
      s.alpha = s.ldlt.solve(y_.head(rows));
      it = solved_.emplace(rows, std::move(s)).first;
    }
    const Eigen::VectorXd g = j_.zy.row(col).head(rows).transpose();
    return {g.dot(it->second.alpha), b_.s - g.dot(it->second.ldlt.solve(g))};
  }
  // The full posterior covariance of the road points `cols` given all
  // measurements.
  Eigen::MatrixXd covariance(const std::vector<int>& cols) {
    const int m = int(y_.size());
    at(cols.front(), m);
    const auto& ldlt = solved_.at(m).ldlt;
    Eigen::MatrixXd g(m, Eigen::Index(cols.size()));
    Eigen::MatrixXd c(Eigen::Index(cols.size()), Eigen::Index(cols.size()));
    for (std::size_t i = 0; i < cols.size(); ++i) g.col(Eigen::Index(i)) = j_.zy.row(cols[i]).transpose();
    const Eigen::MatrixXd sg = ldlt.solve(g);
    for (std::size_t i = 0; i < cols.size(); ++i)
      for (std::size_t k = 0; k < cols.size(); ++k) {
        const long ti = cols[i] / b_.count, tk = cols[k] / b_.count;
        const long di = cols[i] % b_.count, dk = cols[k] % b_.count;
        const double prior = ti == tk ? b_.s * std::pow(b_.a, std::abs(di - dk)) : 0.0;
        c(Eigen::Index(i), Eigen::Index(k)) = prior - g.col(Eigen::Index(i)).dot(sg.col(Eigen::Index(k)));
      }
    return c;
  }

 private:
  struct Solved {
    Eigen::LDLT<Eigen::MatrixXd> ldlt;
    Eigen::VectorXd alpha;
  };
  const Batch& b_;
  const Joint& j_;
  const Eigen::VectorXd& y_;
  std::map<int, Solved> solved_;
};

// The grid points of vehicle history the batch starts from: ten slowest
// decay times (the state's memory of its zero start is then e^−10 in
// amplitude, e^−20 ≈ 2e−9 in covariance), at least the delay line.
int history_for(const RoadEstimator& est, const RoadEstimatorOptions& o) {
  return std::max(int(std::ceil(10.0 * est.slowest_decay() * o.speed / o.dx)), est.window() + 4);
}

struct Agreement {
  double mean = 0, var = 0;  // the worst, relative to the prior's σ and variance
  double var_rel = 0;        // the worst relative to the posterior variance itself
  int compared = 0, in_record = 0, fixed_lag = 0;
  // With posterior draws, over the points handed back given the whole
  // record, all tracks: the worst entry of the draws' sample covariance
  // about the smoothed mean, and the worst draws' mean, in standard errors.
  double draws_cov = 0, draws_mean = 0;
  int draws_points = 0;
};

// The draws' joint sample covariance against the exact posterior covariance.
// Each entry of a sample covariance of n Gaussian draws about the known
// mean has variance (C_ii·C_jj + C_ij²)/n; each draws' mean has variance
// C_ii/n.
void compare_draws(const Batch& b, Posterior& post, const std::map<long, Out>& out, int n, Agreement& ag) {
  std::vector<int> cols;
  std::vector<std::pair<const Out*, int>> at;  // (exit, track)
  for (const auto& [index, e] : out)
    if (e.measured == b.steps)
      for (int t = 0; t < b.tracks; ++t) {
        cols.push_back(b.col(t, index));
        at.push_back({&e, t});
      }
  const Eigen::MatrixXd exact = post.covariance(cols);
  const int m = int(cols.size());
  Eigen::MatrixXd dev(m, n);
  for (int i = 0; i < m; ++i) {
    const auto [e, t] = at[std::size_t(i)];
    for (int k = 0; k < n; ++k) dev(i, k) = e->draws[std::size_t(t * n + k)] - e->mean[std::size_t(t)];  // track-major
  }
  const Eigen::MatrixXd sample = dev * dev.transpose() / double(n);
  for (int i = 0; i < m; ++i) {
    ag.draws_mean = std::max(ag.draws_mean, std::abs(dev.row(i).mean()) / std::sqrt(exact(i, i) / n));
    for (int k = 0; k <= i; ++k) {
      const double se = std::sqrt((exact(i, i) * exact(k, k) + exact(i, k) * exact(i, k)) / n);
      ag.draws_cov = std::max(ag.draws_cov, std::abs(sample(i, k) - exact(i, k)) / se);
    }
  }
  ag.draws_points = m;
}

// Runs the estimator on one record of the batch's model and compares every
// elevation handed back with the exact posterior given the same prefix.
Agreement compare(const Model& model, const RoadEstimatorOptions& o, const Timing& timing, std::uint64_t seed,
                  const std::vector<double>& extra_bias_var = {}) {
  RoadEstimator est(model, o);
  const Batch b = build_batch(est, model, o, timing, history_for(est, o), est.first_exit_index() - 2, extra_bias_var);
  const Joint j = joint_of(b);
  Normal n01(seed);
  const Draw d = draw_of(b, n01);
  const auto out = run_estimator(est, b, timing, d.y);
  Posterior post(b, j, d.y);
  Agreement ag;
  // Every grid index from the first exit to one past the last grid point
  // comes back exactly once.
  EXPECT_EQ(long(out.size()), long(b.steps) - est.first_exit_index() + 1);
  EXPECT_EQ(out.begin()->first, est.first_exit_index());
  EXPECT_EQ(out.rbegin()->first, long(b.steps));
  for (const auto& [index, e] : out) {
    for (int t = 0; t < b.tracks; ++t) {
      const Exact x = post.at(b.col(t, index), e.measured * b.channels);
      ag.mean = std::max(ag.mean, std::abs(e.mean[std::size_t(t)] - x.mean) / std::sqrt(b.s));
      ag.var = std::max(ag.var, std::abs(e.var[std::size_t(t)] - x.var) / b.s);
      ag.var_rel = std::max(ag.var_rel, std::abs(e.var[std::size_t(t)] - x.var) / x.var);
    }
    ++ag.compared;
    if (index >= 0 && index < b.steps) {
      ++ag.in_record;
      if (e.measured < b.steps) ++ag.fixed_lag;
    }
  }
  if (o.draws > 0) compare_draws(b, post, out, o.draws, ag);
  return ag;
}

// Agreement with the exact posterior. The one approximation between the two
// is the start. The batch's vehicle is in its stationary state at the first
// grid point (at rest ten decay times before: stationary to e^−20 in
// covariance). The estimator starts its vehicle at rest and runs the prior
// alone for a lead-in of about eight decay times before the first grid
// point, so its start lacks ~e^−16 of the slowest mode's stationary
// covariance; the posterior's sensitivity to the start's covariance turns
// that into 1e−7 (quarter car) to 4e−6 (the two-track car) of the prior's
// σ in the mean and up to 2e−6 of the prior's variance (measured; a batch
// started at rest exactly as long before as the lead-in agrees to 1e−11 or
// better: rounding). The bounds, 2e−5 of σ and 1e−5 of the variance, leave
// a factor of five over that; a
// wrong modelling detail fails them by far (measured on a batch with a
// deliberate error: the rate term a forward difference, 0.35 σ; a surface
// tyre's share off by 2 %, 0.04 σ; tyre positions off by 1/100 of the grid,
// 3e−3 σ; the transition's road rate off by 0.1 %, 2e−4 σ to 0.02 σ).
constexpr double kExactMean = 2e-5, kExactVar = 1e-5;

TEST(RoadEstimatorBatch, QuarterCarSmootherIsTheExactPosterior) {
  // One body accelerometer, no bias, a lag longer than the record: every
  // point of the record leaves through finish(), given the whole record,
  // i.e. the full (Rauch–Tung–Striebel) smoothed posterior.
  const Model model = load_model("quarter-car");
  RoadEstimatorOptions o;
  o.speed = 20;
  o.dx = 0.2;
  o.channels = {model.find_channel("body.az")};
  o.noise_sd = {0.03};
  o.prior_gd = 256e-6;
  o.leak_wavelength = 91;
  const int steps = 60;
  o.lag = (steps + 4) * o.dx;
  const Agreement ag = compare(model, o, constant_speed(o.speed, o.dx, steps), 101);
  std::cerr << "quarter car, full smoothing: mean " << ag.mean << " σ, variance " << ag.var << " s (" << ag.var_rel
            << " of itself), " << ag.compared << " points\n";
  EXPECT_EQ(ag.fixed_lag, 0);
  EXPECT_LT(ag.mean, kExactMean);
  EXPECT_LT(ag.var, kExactVar);
}

TEST(RoadEstimatorBatch, FixedLagIsTheExactPosteriorGivenTheRecordSoFar) {
  // Two channels, one reading the road directly and its rate (the wheel's
  // acceleration with tyre damping) and carrying a constant unknown bias; a
  // speed that varies at every grid point; a 3 m lag, so most points leave
  // through step() conditioned on the record up to 3 m beyond the rearmost
  // tyre: each must be the exact posterior given that prefix.
  const Model model = load_model("quarter-car", {{"ct", 300.0}});
  RoadEstimatorOptions o;
  o.speed = 20;
  o.dx = 0.2;
  o.channels = {model.find_channel("body.az"), model.find_channel("wheel.az")};
  o.noise_sd = {0.03, 0.1};
  o.bias_sd = {0.0, 0.2};
  o.bias_drift = {0.0, 0.0};
  o.prior_gd = 1024e-6;
  o.leak_wavelength = 40;
  o.lag = 3.0;
  const int steps = 80;
  Timing t;
  Normal n01(7);
  for (int k = 0; k < steps; ++k) {
    t.speed.push_back(20.0 + 4.0 * std::sin(0.3 * k) + 0.5 * n01());
    t.h.push_back(o.dx / t.speed.back());
  }
  const Agreement ag = compare(model, o, t, 102);
  std::cerr << "quarter car, fixed lag, varying speed, bias: mean " << ag.mean << " σ, variance " << ag.var << " s ("
            << ag.var_rel << " of itself), " << ag.fixed_lag << " of " << ag.in_record << " record points fixed-lag\n";
  EXPECT_GT(ag.fixed_lag, steps / 2);
  EXPECT_LT(ag.mean, kExactMean);
  EXPECT_LT(ag.var, kExactVar);
}

TEST(RoadEstimatorBatch, TruckAxlesBetweenGridPointsReadTheInterpolatedRoad) {
  // Four axles of one track at 3.0, 6.65 and 9.65 m behind the first: on a
  // 0.2 m grid the trailer's axles lie a quarter of an interval past a grid
  // point, read by linear interpolation, in the transition and in the
  // measurement (tyre damping: the road's rate too).
  const Model model = load_model("truck-trailer-9dof");
  RoadEstimatorOptions o;
  o.speed = 20;
  o.dx = 0.2;
  o.channels = {model.find_channel("susp1.travel"), model.find_channel("susp4.travel"), model.find_channel("seat.az")};
  o.noise_sd = {0.0005, 0.0005, 0.03};
  o.lag = 2.0;
  const Agreement ag = compare(model, o, constant_speed(o.speed, o.dx, 40), 103);
  std::cerr << "truck-trailer: mean " << ag.mean << " σ, variance " << ag.var << " s (" << ag.var_rel << " of itself), "
            << ag.compared << " points\n";
  EXPECT_LT(ag.mean, kExactMean);
  EXPECT_LT(ag.var, kExactVar);
}

TEST(RoadEstimatorBatch, DriftingBiasIsARandomWalk) {
  // A bias with an initial σ0 and a random walk: Cov(b_k, b_m) = σ0² +
  // drift²·t_min(k,m), t the seconds from the first grid point. The
  // estimator's lead-in (the prior alone before the first grid point) must
  // not let the walk run: the variance it holds at the first point is the
  // σ0² the options call the bias's initial σ (it held σ0² plus drift²
  // times the lead-in's 5 s before that was fixed), and the estimator is
  // then the exact posterior against σ0².
  const Model model = load_model("quarter-car", {{"ct", 300.0}});
  RoadEstimatorOptions o;
  o.speed = 20;
  o.dx = 0.2;
  o.channels = {model.find_channel("body.az"), model.find_channel("wheel.az")};
  o.noise_sd = {0.03, 0.1};
  o.bias_sd = {0.1, 0.0};
  o.bias_drift = {0.05, 0.0};
  o.lag = 4.0;
  const int steps = 60;
  const Timing timing = constant_speed(o.speed, o.dx, steps);
  // The bias's variance the estimator holds before the first grid point
  // (the covariance's storage order: vehicle states, then biases).
  RoadEstimator probe(model, o);
  const int nv = int(probe.linear_model().a.rows());
  const double held = probe.covariance()(nv, nv);
  const double stated = o.bias_sd[0] * o.bias_sd[0];
  const Agreement as_stated = compare(model, o, timing, 107);
  const Agreement as_held = compare(model, o, timing, 107, {held - stated, 0.0});
  std::cerr << "drifting bias: initial variance held " << held << " for σ0² = " << stated << " (the walk over "
            << (held - stated) / (o.bias_drift[0] * o.bias_drift[0]) << " s before the record); road against σ0²: mean "
            << as_stated.mean << " σ, variance " << as_stated.var << " s; against the held variance: mean "
            << as_held.mean << " σ, variance " << as_held.var << " s\n";
  EXPECT_NEAR(held, stated, 1e-12 * stated);
  EXPECT_LT(as_stated.mean, kExactMean);
  EXPECT_LT(as_stated.var, kExactVar);
  EXPECT_LT(as_held.mean, kExactMean);
}

// The draws' check: over m points, m(m+1)/2 covariance entries (strongly
// correlated); 5 standard errors is passed by chance with probability < 1e−3
// even if they were independent, while an error of a tenth in a variance or
// a correlation is 4 to 10 standard errors at a few thousand draws and
// shows in the worst entry.
constexpr double kDrawsSe = 5.0;

TEST(RoadEstimatorBatch, PosteriorDrawsHaveTheExactPosteriorCovariance) {
  // The simulation smoother's draws of the record's points, all handed back
  // by finish() given the whole record, against the exact posterior: their
  // joint sample covariance about the smoothed mean and their mean.
  const Model model = load_model("quarter-car");
  RoadEstimatorOptions o;
  o.speed = 20;
  o.dx = 0.2;
  o.channels = {model.find_channel("body.az")};
  o.noise_sd = {0.03};
  const int steps = 40;
  o.lag = (steps + 4) * o.dx;
  o.draws = 4000;
  o.seed = 11;
  const Agreement ag = compare(model, o, constant_speed(o.speed, o.dx, steps), 104);
  std::cerr << "quarter car draws: " << ag.draws_points << " points, worst covariance entry " << ag.draws_cov
            << " SE, worst mean " << ag.draws_mean << " SE; smoother mean " << ag.mean << " σ, variance " << ag.var
            << " s\n";
  EXPECT_GE(ag.draws_points, steps);
  EXPECT_LT(ag.draws_cov, kDrawsSe);
  EXPECT_LT(ag.draws_mean, kDrawsSe);
  EXPECT_LT(ag.mean, kExactMean);
  EXPECT_LT(ag.var, kExactVar);
}

// A car of two tracks, written here: a body in heave, pitch and roll on four
// wheels; the front wheels on the left and right tracks, the rear right on
// the right track, the rear left a `surface` tyre 0.6 m left of the centre
// line (with the tracks 1.5 m apart: 0.9 of the left track, 0.1 of the
// right); the rear axle 2.5 m behind the front (12.5 grid intervals of
// 0.2 m: read half-way between grid points).
const char* const kTwoTrackCar = R"(name: two-track-car
parameters:
  ms: 1200
  mu: 40
  ks: 20000
  cs: 1500
  kt: 200000
  ct: 200
bodies:
  body: {mass: ms, inertia: {pitch: 1800, roll: 450}, position: [0, 0, 0.6], dofs: [z, pitch, roll]}
  wfl: {mass: mu, position: [1.2, 0.75, 0.3], dofs: [z]}
  wfr: {mass: mu, position: [1.2, -0.75, 0.3], dofs: [z]}
  wrl: {mass: mu, position: [-1.3, 0.6, 0.3], dofs: [z]}
  wrr: {mass: mu, position: [-1.3, -0.75, 0.3], dofs: [z]}
points:
  mfl: {body: body, position: [1.2, 0.75, 0.6]}
  mfr: {body: body, position: [1.2, -0.75, 0.6]}
  mrl: {body: body, position: [-1.3, 0.6, 0.6]}
  mrr: {body: body, position: [-1.3, -0.75, 0.6]}
  cfl: {body: wfl, position: [1.2, 0.75, 0.3]}
  cfr: {body: wfr, position: [1.2, -0.75, 0.3]}
  crl: {body: wrl, position: [-1.3, 0.6, 0.3]}
  crr: {body: wrr, position: [-1.3, -0.75, 0.3]}
elements:
  sfl: {type: spring_damper, from: mfl, to: cfl, axis: z, stiffness: ks, damping: cs}
  sfr: {type: spring_damper, from: mfr, to: cfr, axis: z, stiffness: ks, damping: cs}
  srl: {type: spring_damper, from: mrl, to: crl, axis: z, stiffness: ks, damping: cs}
  srr: {type: spring_damper, from: mrr, to: crr, axis: z, stiffness: ks, damping: cs}
tires:
  tfl: {point: cfl, track: left, stiffness: kt, damping: ct}
  tfr: {point: cfr, track: right, stiffness: kt, damping: ct}
  trl: {point: crl, track: surface, stiffness: kt, damping: ct}
  trr: {point: crr, track: right, stiffness: kt, damping: ct}
channels:
  mfl.az: {quantity: acceleration, point: mfl, axis: z}
  sfr.travel: {quantity: deflection, element: sfr}
  srl.travel: {quantity: deflection, element: srl}
)";

TEST(RoadEstimatorBatch, TwoTracksAndASurfaceTyre) {
  // Both tracks, their shares under each tyre, the rear axle between grid
  // points, and the draws' track-major layout with the posterior's
  // correlation between the tracks.
  const Model model = compile_model(parse_model(kTwoTrackCar, "two-track-car.yaml"));
  RoadEstimatorOptions o;
  o.speed = 20;
  o.dx = 0.2;
  o.channels = {model.find_channel("mfl.az"), model.find_channel("sfr.travel"), model.find_channel("srl.travel")};
  o.noise_sd = {0.03, 0.0005, 0.0005};
  o.track_width = 1.5;
  const int steps = 40;
  o.lag = (steps + 4) * o.dx;
  o.draws = 3000;
  o.seed = 12;
  {
    RoadEstimator est(model, o);
    ASSERT_EQ(est.tracks(), 2);
    EXPECT_EQ(est.track_names(), (std::vector<std::string>{"left", "right"}));
  }
  const Agreement ag = compare(model, o, constant_speed(o.speed, o.dx, steps), 108);
  std::cerr << "two tracks: mean " << ag.mean << " σ, variance " << ag.var << " s (" << ag.var_rel << " of itself), "
            << ag.compared << " points; draws: " << ag.draws_points << " points, worst covariance " << ag.draws_cov
            << " SE, mean " << ag.draws_mean << " SE\n";
  EXPECT_LT(ag.mean, kExactMean);
  EXPECT_LT(ag.var, kExactVar);
  EXPECT_GE(ag.draws_points, 2 * steps);
  EXPECT_LT(ag.draws_cov, kDrawsSe);
  EXPECT_LT(ag.draws_mean, kDrawsSe);
}

// Bounds of χ²_k/k by Wilson–Hilferty at z standard normal deviates.
double chi2_over_k(double k, double z) {
  const double c = 2.0 / (9.0 * k);
  return std::pow(1.0 - c + z * std::sqrt(c), 3);
}

TEST(RoadEstimatorCoverage, MeanSquaredErrorOverJointDrawsIsTheReportedVariance) {
  // What the reported variance means. It is the posterior variance
  // Var(z_i | y), the road's uncertainty given the record under the prior.
  // With one road held fixed and only the noise drawn afresh, the spread of
  // the estimate about that road is not it: the posterior mean shrinks to
  // the prior, so for a fixed road the error has a bias that depends on the
  // road and a spread smaller than the posterior variance. Averaged over the
  // road as well, E[(E[z|y] − z)²] = E[Var(z|y)], and the Kalman variance
  // does not depend on y, so it equals the mean squared error over joint
  // draws of road and noise, point by point. This test draws both afresh
  // for each of 1000 seeds (the next test shows the fixed road's spread).
  //
  // The same for the posterior draws: each draw d and the truth z are, given
  // y, independent draws of the same posterior, so E[(d − E[z|y])²] = Var
  // and E[(d − z)²] = 2·Var.
  const Model model = load_model("quarter-car", {{"ct", 300.0}});
  RoadEstimatorOptions o;
  o.speed = 20;
  o.dx = 0.2;
  o.channels = {model.find_channel("body.az"), model.find_channel("wheel.az")};
  o.noise_sd = {0.03, 0.1};
  o.bias_sd = {0.0, 0.2};
  o.bias_drift = {0.0, 0.0};
  o.lag = 5.0;
  o.draws = 40;
  const int steps = 100, seeds = 1000;
  const Timing timing = constant_speed(o.speed, o.dx, steps);
  RoadEstimator first(model, o);
  const Batch b = build_batch(first, model, o, timing, history_for(first, o), first.first_exit_index() - 2);
  const long i0 = first.first_exit_index();
  const int points = int(steps - i0 + 1);
  std::vector<double> var(std::size_t(points), -1), mse(std::size_t(points), 0), dvar(std::size_t(points), 0),
      dcross(std::size_t(points), 0);
  std::vector<double> per_seed, per_seed1, per_seed2;
  double worst_var_change = 0;
  Normal n01(2024);
  for (int seed = 0; seed < seeds; ++seed) {
    RoadEstimatorOptions os = o;
    os.seed = 1000 + std::uint64_t(seed);
    RoadEstimator est(model, os);
    const Draw d = draw_of(b, n01);
    const auto out = run_estimator(est, b, timing, d.y);
    EXPECT_EQ(int(out.size()), points);
    double sum = 0, in1 = 0, in2 = 0;
    for (const auto& [index, e] : out) {
      const std::size_t p = std::size_t(index - i0);
      if (var[p] < 0) var[p] = e.var[0];
      // The Kalman variance does not depend on the data.
      worst_var_change = std::max(worst_var_change, std::abs(e.var[0] - var[p]) / var[p]);
      const double truth = d.z[b.col(0, index)];
      const double err2 = (e.mean[0] - truth) * (e.mean[0] - truth);
      mse[p] += err2;
      sum += err2 / var[p];
      in1 += err2 < var[p];
      in2 += err2 < 4 * var[p];
      for (int m = 0; m < o.draws; ++m) {
        const double dm = e.draws[std::size_t(m)];
        dvar[p] += (dm - e.mean[0]) * (dm - e.mean[0]);
        dcross[p] += (dm - truth) * (dm - truth);
      }
    }
    per_seed.push_back(sum / points);
    per_seed1.push_back(in1 / points);
    per_seed2.push_back(in2 / points);
  }
  EXPECT_LT(worst_var_change, 1e-9);  // rounding over a few hundred steps
  // Per point: 1000 squared standardised errors average to χ²_1000/1000;
  // its bounds at ±4.5 deviates (0.81 .. 1.21) are passed by chance with
  // probability ~1e−5 per point (~1e−3 over the 145 points). A variance
  // wrong by 25 % fails.
  const double lo = chi2_over_k(seeds, -4.5), hi = chi2_over_k(seeds, 4.5);
  // The draws: 1000·40 draws per point (χ²_40000/40000, ±4.5 deviates: ±3 %).
  const double dn = double(seeds) * o.draws;
  const double dlo = chi2_over_k(dn, -4.5), dhi = chi2_over_k(dn, 4.5);
  double lo_seen = 1e9, hi_seen = 0, dlo_seen = 1e9, dhi_seen = 0, clo_seen = 1e9, chi_seen = 0;
  for (int p = 0; p < points; ++p) {
    const double r = mse[std::size_t(p)] / seeds / var[std::size_t(p)];
    const double rd = dvar[std::size_t(p)] / dn / var[std::size_t(p)];
    // (d − z)²/(2·Var) is χ²_1 for each draw, but the draws of one seed
    // share z: 1000 seeds of 40 correlated terms; the bounds for 1000
    // independent χ²_1 terms are conservative (averaging the 40 draws of a
    // seed only reduces its spread).
    const double rc = dcross[std::size_t(p)] / dn / (2 * var[std::size_t(p)]);
    lo_seen = std::min(lo_seen, r);
    hi_seen = std::max(hi_seen, r);
    dlo_seen = std::min(dlo_seen, rd);
    dhi_seen = std::max(dhi_seen, rd);
    clo_seen = std::min(clo_seen, rc);
    chi_seen = std::max(chi_seen, rc);
    EXPECT_GT(r, lo) << "grid index " << i0 + p;
    EXPECT_LT(r, hi) << "grid index " << i0 + p;
    EXPECT_GT(rd, dlo) << "grid index " << i0 + p;
    EXPECT_LT(rd, dhi) << "grid index " << i0 + p;
    EXPECT_GT(rc, lo) << "grid index " << i0 + p;
    EXPECT_LT(rc, hi) << "grid index " << i0 + p;
  }
  // Pooled over points: the seeds are independent, so the mean over seeds
  // of each seed's average over its points has a standard error estimated
  // from their own spread (the points of one seed are correlated along the
  // road, so the spread is what counts, not the number of points); 4 of
  // them. The same for the shares within 1σ and 2σ (Gaussian: 68.27 % and
  // 95.45 %).
  auto mean_se = [&](const std::vector<double>& v) {
    double m = 0, sq = 0;
    for (double x : v) m += x / double(v.size());
    for (double x : v) sq += (x - m) * (x - m) / double(v.size() - 1);
    return std::pair{m, std::sqrt(sq / double(v.size()))};
  };
  const auto [mean, se] = mean_se(per_seed);
  const auto [in1, se1] = mean_se(per_seed1);
  const auto [in2, se2] = mean_se(per_seed2);
  std::cerr << "coverage over joint draws: E[err²/var] " << mean << " ± " << se << ", per point " << lo_seen << " .. "
            << hi_seen << " (bounds " << lo << " .. " << hi << "); within 1σ " << in1 << " ± " << se1 << ", 2σ " << in2
            << " ± " << se2 << "; draws' spread " << dlo_seen << " .. " << dhi_seen << " (bounds " << dlo << " .. "
            << dhi << "), (d − z)²/2var " << clo_seen << " .. " << chi_seen << "\n";
  EXPECT_LT(std::abs(mean - 1.0), 4 * se);
  EXPECT_LT(std::abs(in1 - 0.6827), 4 * se1);
  EXPECT_LT(std::abs(in2 - 0.9545), 4 * se2);
}

TEST(RoadEstimatorCoverage, FixedRoadSpreadIsTheNoisePartOnly) {
  // The contrast to the test above. With the road z held fixed and only the
  // noise v drawn afresh, the estimate is linear in y = H·z + v: its spread
  // about its own mean is K·R·Kᵀ, the noise part of the posterior variance
  // (I − K·H)·Σ·(I − K·H)ᵀ + K·R·Kᵀ, with K = Σ_zy·Σ_yy⁻¹ the batch's gain
  // for the prefix each point was given. So this spread is smaller than the
  // reported variance, and a coverage check on one road would be wrong; it
  // must equal K·R·Kᵀ, point by point, computed from the batch.
  const Model model = load_model("quarter-car", {{"ct", 300.0}});
  RoadEstimatorOptions o;
  o.speed = 20;
  o.dx = 0.2;
  o.channels = {model.find_channel("body.az"), model.find_channel("wheel.az")};
  o.noise_sd = {0.03, 0.1};
  o.bias_sd = {0.0, 0.2};
  o.bias_drift = {0.0, 0.0};
  o.lag = 5.0;
  const int steps = 100, seeds = 300;
  const Timing timing = constant_speed(o.speed, o.dx, steps);
  RoadEstimator first(model, o);
  const Batch b = build_batch(first, model, o, timing, history_for(first, o), first.first_exit_index() - 2);
  const Joint j = joint_of(b);
  Normal n01(2025);
  const Eigen::VectorXd z = draw_of(b, n01).z;  // the one road
  const Eigen::LLT<Eigen::MatrixXd> noise(b.noise);
  std::map<long, std::vector<double>> estimates;
  std::map<long, Out> shape;
  for (int seed = 0; seed < seeds; ++seed) {
    RoadEstimator est(model, o);
    Eigen::VectorXd w(b.noise.rows());
    for (Eigen::Index i = 0; i < w.size(); ++i) w[i] = n01();
    const Eigen::VectorXd y = b.on_road * z + noise.matrixL() * w;
    const auto out = run_estimator(est, b, timing, y);
    for (const auto& [index, e] : out) estimates[index].push_back(e.mean[0]);
    if (seed == 0) shape = out;
  }
  // K·R·Kᵀ per point from the batch: a = Σ_yy⁻¹·Σ_yz over the prefix.
  std::map<int, Eigen::LDLT<Eigen::MatrixXd>> ldlt;
  // Per point, the sample variance over 300 seeds (299 degrees of freedom)
  // over K·R·Kᵀ is χ²_299/299: ±4.5 deviates (0.68 .. 1.40).
  const double lo = chi2_over_k(seeds - 1, -4.5), hi = chi2_over_k(seeds - 1, 4.5);
  double lo_seen = 1e9, hi_seen = 0, share = 0;
  for (const auto& [index, e] : shape) {
    const int rows = e.measured * b.channels;
    if (!ldlt.count(rows)) ldlt.emplace(rows, Eigen::LDLT<Eigen::MatrixXd>(j.yy.topLeftCorner(rows, rows)));
    const Eigen::VectorXd g = j.zy.row(b.col(0, index)).head(rows).transpose();
    const Eigen::VectorXd a = ldlt.at(rows).solve(g);
    const double noise_part = a.dot(b.noise.topLeftCorner(rows, rows) * a);
    const auto& v = estimates.at(index);
    double m = 0, sq = 0;
    for (double x : v) m += x / double(v.size());
    for (double x : v) sq += (x - m) * (x - m) / double(v.size() - 1);
    const double r = sq / noise_part;
    lo_seen = std::min(lo_seen, r);
    hi_seen = std::max(hi_seen, r);
    share += noise_part / e.var[0] / double(shape.size());
    EXPECT_GT(r, lo) << "grid index " << index;
    EXPECT_LT(r, hi) << "grid index " << index;
    EXPECT_LT(noise_part, e.var[0]) << "grid index " << index;
  }
  std::cerr << "fixed road: spread over noise seeds / K·R·Kᵀ " << lo_seen << " .. " << hi_seen << " (bounds " << lo
            << " .. " << hi << "); K·R·Kᵀ is on average " << share << " of the reported variance\n";
}

TEST(RoadEstimatorBatch, TransitionSolvesTheLinearModelForARoadLinearInTime) {
  // Φ, G_road, G_rate against a fine RK4 integration of x' = A·x +
  // B_road·r(t) + B_rate·r' with r(t) = r0 + r'·t, from a random state and
  // road, over steps of 5 to 20 ms. The truck's fastest mode has |λ| ≈ 38
  // s⁻¹, so |λ|·h ≤ 0.75 and RK4 on 4000 substeps errs by about
  // (|λ|·h/4000)⁴/120 ≈ 1e−17 relative: rounding dominates (measured
  // 6e−15); 1e−10 leaves room for the matrix exponential's own rounding.
  const Model model = load_model("truck-trailer-9dof");
  RoadEstimatorOptions o;
  o.speed = 20;
  o.dx = 0.2;
  o.channels = {model.find_channel("seat.az")};
  o.noise_sd = {0.03};
  RoadEstimator est(model, o);
  const LinearModel& lin = est.linear_model();
  const int nv = int(lin.a.rows()), nt = int(lin.b_road.cols());
  Normal n01(105);
  double worst = 0;
  for (double h : {0.005, 0.01, 0.02}) {
    const RoadEstimator::Transition tr = est.transition(h);
    Eigen::VectorXd x0(nv), r0(nt), rate(nt);
    for (int i = 0; i < nv; ++i) x0[i] = 0.01 * n01();
    for (int i = 0; i < nt; ++i) {
      r0[i] = 0.01 * n01();
      rate[i] = 0.2 * n01();
    }
    auto f = [&](double t, const Eigen::VectorXd& x) -> Eigen::VectorXd {
      return lin.a * x + lin.b_road * (r0 + rate * t) + lin.b_rate * rate;
    };
    const int sub = 4000;
    const double dt = h / sub;
    Eigen::VectorXd x = x0;
    for (int s = 0; s < sub; ++s) {
      const double t = s * dt;
      const Eigen::VectorXd k1 = f(t, x), k2 = f(t + dt / 2, x + dt / 2 * k1), k3 = f(t + dt / 2, x + dt / 2 * k2),
                            k4 = f(t + dt, x + dt * k3);
      x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    const Eigen::VectorXd exact = tr.phi * x0 + tr.g_road * r0 + tr.g_rate * rate;
    worst = std::max(worst, (exact - x).norm() / x.norm());
  }
  std::cerr << "transition against RK4: " << worst << "\n";
  EXPECT_LT(worst, 1e-10);
}

TEST(RoadEstimatorLongRun, CovarianceStaysSymmetricPositiveAndBelowThePrior) {
  // 50 000 grid points (10 km) at a speed that changes at every point (each
  // step its own transition, the transition cache refilled a dozen times),
  // two channels, one with a drifting bias; the record from the estimator's
  // own model. Checked every 5 000 points: the covariance is symmetric (to
  // rounding: the header promises it over any length), positive
  // semidefinite to rounding with the road points' block strictly positive
  // definite, its diagonal positive, and no road point's variance above the
  // prior's (conditioning cannot add uncertainty); at the end the
  // normalised innovations have unit variance and are white.
  const Model model = load_model("quarter-car", {{"ct", 300.0}});
  RoadEstimatorOptions o;
  o.speed = 20;
  o.dx = 0.2;
  o.channels = {model.find_channel("body.az"), model.find_channel("wheel.az")};
  o.noise_sd = {0.03, 0.1};
  o.bias_sd = {0.0, 0.2};
  o.bias_drift = {0.0, 0.01};
  o.lag = 10.0;
  RoadEstimator est(model, o);
  const Prior pr = prior_of(o);
  const LinearModel& lin = est.linear_model();
  const int nv = int(lin.a.rows());
  Normal n01(106);
  const long steps = 50000;
  // The truth on the fly: the road ahead by the prior's recursion, the
  // vehicle by its exact step (front tyre at grid point k reads z[k]).
  std::vector<double> z;
  z.push_back(std::sqrt(pr.s) * n01());
  auto road = [&](long i) {
    while (long(z.size()) <= i + 1) z.push_back(pr.a * z.back() + std::sqrt(pr.s * (1 - pr.a * pr.a)) * n01());
    return z[std::size_t(i)];
  };
  // Settle the vehicle on 2 000 points before the record (the prior alone).
  Eigen::VectorXd x = Eigen::VectorXd::Zero(nv), r(1), rr(1);
  double bias = 0.2 * n01();
  const long settle = 2000;
  double speed = o.speed;
  long nonpositive = 0;
  double min_line_rel = 1e9;
  double worst_asym = 0, min_eig_rel = 1e9, max_over_prior = 0;
  long checks = 0;
  std::vector<double> y(2);
  for (long k = -settle; k < steps; ++k) {
    const double next_speed = o.speed * (1.0 + 0.1 * std::sin(0.001 * double(k))) * (1.0 + 0.01 * n01());
    const double h = o.dx / speed;
    if (k >= 0) {
      const auto& m0 = est.measurement_row(0);
      const auto& m1 = est.measurement_row(1);
      r[0] = road(k + settle);
      rr[0] = speed * (road(k + settle + 1) - road(k + settle - 1)) / (2 * o.dx);
      y[0] = m0.on_state.dot(x) + m0.on_road.dot(r) + m0.on_rate.dot(rr) + 0.03 * n01();
      y[1] = m1.on_state.dot(x) + m1.on_road.dot(r) + m1.on_rate.dot(rr) + bias + 0.1 * n01();
      const RoadEstimateExit& e = est.step(y, speed, k + 1 < steps ? h : 0.0);
      max_over_prior = std::max(max_over_prior, e.variance[0] / pr.s);
      EXPECT_TRUE(std::isfinite(e.mean[0]));
      bias += 0.01 * std::sqrt(h) * n01();
      if ((k + 1) % 5000 == 0) {
        const Eigen::MatrixXd& p = est.covariance();
        worst_asym = std::max(worst_asym, (p - p.transpose()).cwiseAbs().maxCoeff() / p.cwiseAbs().maxCoeff());
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(p, Eigen::EigenvaluesOnly);
        min_eig_rel = std::min(min_eig_rel, eig.eigenvalues().minCoeff() / eig.eigenvalues().maxCoeff());
        // The road points' own block (the trailing rows: vehicle, bias, then
        // the line's points the tyres read) is well conditioned: strictly
        // positive definite.
        const Eigen::MatrixXd line = p.bottomRightCorner(est.active(), est.active());
        const Eigen::LLT<Eigen::MatrixXd> llt(line);
        EXPECT_EQ(llt.info(), Eigen::Success) << "the line's covariance is not positive definite after " << k + 1;
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> leig(line, Eigen::EigenvaluesOnly);
        min_line_rel = std::min(min_line_rel, leig.eigenvalues().minCoeff() / leig.eigenvalues().maxCoeff());
        for (int i = 0; i < p.rows(); ++i) nonpositive += p(i, i) > 0 ? 0 : 1;
        ++checks;
      }
    }
    // Advance the truth (road under the tyre linear in time over the step).
    if (k + 1 < steps) {
      const RoadEstimator::Transition tr = est.transition(h);
      r[0] = road(k + settle);
      x = tr.phi * x + tr.g_road * r + tr.g_rate * ((road(k + settle + 1) - road(k + settle)) / h);
    }
    speed = next_speed;
  }
  const InnovationStatistics s0 = est.innovations(0), s1 = est.innovations(1);
  std::cerr << "long run: " << checks << " checks, asymmetry " << worst_asym << ", smallest/largest eigenvalue "
            << min_eig_rel << " (the line's " << min_line_rel << "), largest variance/prior " << max_over_prior
            << ", innovations " << s0.normalised_variance << " " << s1.normalised_variance << ", whiteness "
            << s0.whiteness << " " << s1.whiteness << "\n";
  EXPECT_EQ(checks, 10);
  EXPECT_LT(worst_asym, 1e-14);  // rounding only (measured: exactly 0)
  // Positive semidefinite to rounding. The joint covariance of the vehicle
  // and the delay line is nearly singular in truth: the wheel-hop mode
  // (decay 0.054 s, period 9 grid points) has forgotten the road older than
  // the line (0.54 s: ten decays), so its two states are a function of the
  // line's points to e^−10 in amplitude (the null vector, measured: the
  // wheel's state against an oscillation of period 9 points along the
  // line), and those two eigenvalues are at the rounding level (measured:
  // ±1e−16 of the largest). An eigen solver resolves eigenvalues to a few
  // ε·‖P‖, so the bound is −1e−14 of the largest.
  EXPECT_GT(min_eig_rel, -1e-14);
  // The line alone is strictly positive definite: its smallest eigenvalue
  // is a road point read directly through the wheel's acceleration
  // (kt/mu = 5000 s⁻² on the road: σ ≈ 0.1/5000 m, a variance of 4e−10 m²)
  // against a largest of ~2e−2 m² (the line's long waves): 2e−8 of it
  // (measured 1.5e−8). 1e−12 is far above rounding (1e−16) and far below that.
  EXPECT_GT(min_line_rel, 1e-12);
  EXPECT_EQ(nonpositive, 0);  // every diagonal entry positive
  EXPECT_LE(max_over_prior, 1.0);
  // Normalised innovations over 50 000 points: the mean of ν²/S has a
  // standard error of √(2/50 000) = 0.6 %, an autocorrelation 1/√50 000 =
  // 0.45 %; 5 % is 8 and 11 of them (measured: 0.4 % to 1 % off, 0.01).
  EXPECT_NEAR(s0.normalised_variance, 1.0, 0.05);
  EXPECT_NEAR(s1.normalised_variance, 1.0, 0.05);
  EXPECT_LT(s0.whiteness, 0.05);
  EXPECT_LT(s1.whiteness, 0.05);
}

}  // namespace
}  // namespace roughride
