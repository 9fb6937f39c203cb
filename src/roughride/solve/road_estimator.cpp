#include "roughride/solve/road_estimator.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>
#include <algorithm>
#include <cmath>
#include <limits>

#include "roughride/error.hpp"
#include "roughride/random.hpp"
#include "roughride/solve/spectral.hpp"

namespace roughride {

// The draws' normals by Marsaglia's polar method on the portable uniforms:
// no sine and cosine per pair (a sixth of the estimator's time with Box–
// Muller's), the same numbers on every machine. The road generator keeps
// Box–Muller, whose sequence its fixed-seed roads are.
class RoadEstimator::Random : public detail::PortableRandom {
 public:
  using PortableRandom::PortableRandom;
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }

 private:
  bool has_spare_ = false;
  double spare_ = 0;
};

namespace {

constexpr double kTwoPi = 2.0 * M_PI;
constexpr int kMaxDraws = 10000;

void check_positive(double v, const char* field, const char* what) {
  if (!(v > 0) || !std::isfinite(v)) throw InputError("", 0, field, fmt::format("{} must be positive ({})", what, v));
}

// Linear interpolation between logical indices floor(p) and floor(p) + 1.
struct Interp {
  int j = 0;
  double lo = 1, hi = 0;  // weights on j and j + 1
};
Interp interp(double p) {
  const double f = std::floor(p);
  return {int(f), 1.0 - (p - f), p - f};
}

// The options' ranges, checked before any work; the bias σ and drift
// default to none per channel.
void check_estimator_options(const Model& model, RoadEstimatorOptions& o) {
  check_positive(o.speed, "speed", "the speed");
  check_positive(o.dx, "dx", "the grid interval");
  check_positive(o.prior_gd, "prior", "the prior's Gd(n0)");
  check_positive(o.leak_wavelength, "leak_wavelength", "the prior's long-wave corner");
  if (!(o.lag >= 0) || !std::isfinite(o.lag)) throw InputError("", 0, "lag", "the lag must be zero or positive");
  if (o.draws < 0 || o.draws > kMaxDraws)
    throw InputError("", 0, "draws", fmt::format("{} posterior draws: use 0 to {}", o.draws, kMaxDraws));
  const std::size_t nc = o.channels.size();
  if (nc == 0) throw InputError("", 0, "channels", "no measured channel");
  if (o.noise_sd.size() != nc) throw InputError("", 0, "noise", "one noise σ per channel is needed");
  if (o.bias_sd.empty()) o.bias_sd.assign(nc, 0.0);
  if (o.bias_drift.empty()) o.bias_drift.assign(nc, 0.0);
  if (o.bias_sd.size() != nc || o.bias_drift.size() != nc)
    throw InputError("", 0, "bias", "one bias σ and drift per channel are needed");
  for (std::size_t c = 0; c < nc; ++c) {
    const int ch = o.channels[c];
    if (ch < 0 || std::size_t(ch) >= model.channels.size())
      throw InputError("", 0, "channels", fmt::format("channel index {} is not in the model", ch));
    check_positive(o.noise_sd[c], "noise", "a sensor's noise σ");
    if (!(o.bias_sd[c] >= 0) || !(o.bias_drift[c] >= 0) || !std::isfinite(o.bias_sd[c]) ||
        !std::isfinite(o.bias_drift[c]))
      throw InputError("", 0, "bias", "a bias σ and drift must be zero or positive");
  }
}

}  // namespace

RoadEstimator::RoadEstimator(const Model& model, const RoadEstimatorOptions& options)
    : model_(model), o_(options), random_(std::make_unique<Random>(options.seed)) {
  check_estimator_options(model, o_);
  const std::size_t nc = o_.channels.size();
  if (model.tires.empty()) throw InputError(model.source, 0, "tires", "the model has no tyre: it does not feel a road");

  lin_ = linearize(model, o_.speed);
  nv_ = int(lin_.a.rows());
  // The filter's lead-in and the lag are sized by the slowest decay; a mode
  // that does not decay (a free body, an unstable linearisation) would make
  // the state unbounded under the road's drive.
  const Eigen::VectorXcd eig = lin_.a.eigenvalues();
  double slowest = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < eig.size(); ++i) slowest = std::max(slowest, eig[i].real());
  if (!(slowest < -1e-9))
    throw NumericalError(fmt::format(
        "the linearisation of '{}' at {:g} m/s has a mode that does not decay (eigenvalue real part {:.3g} 1/s): "
        "the road estimator needs a vehicle that rests on its tyres and is stable about its static state",
        model.name, o_.speed, slowest));
  slowest_decay_ = -1.0 / slowest;

  // Tracks and each tyre's share of them (a surface tyre by its place
  // between the tracks at ±width/2, as the frequency domain reads it).
  const int nt = int(model.tires.size());
  const double width = o_.track_width > 0 ? o_.track_width : model_track_width(model);
  std::vector<double> left(std::size_t(nt), 1.0);
  bool two = false;
  for (int i = 0; i < nt; ++i) {
    const Tire& t = model.tires[std::size_t(i)];
    if (t.track == TireTrack::right) left[std::size_t(i)] = 0.0;
    else if (t.track == TireTrack::surface)
      left[std::size_t(i)] = width > 0 ? std::clamp(0.5 + t.position.y() / width, 0.0, 1.0) : 1.0;
    if (t.track != TireTrack::only) two = true;
  }
  track_names_ = two ? std::vector<std::string>{"left", "right"} : std::vector<std::string>{"z"};
  shares_ = Eigen::MatrixXd::Zero(nt, tracks());
  for (int i = 0; i < nt; ++i) {
    shares_(i, 0) = two ? left[std::size_t(i)] : 1.0;
    if (two) shares_(i, 1) = 1.0 - left[std::size_t(i)];
  }

  double deepest = 1.0;
  position_.resize(std::size_t(nt));
  for (int i = 0; i < nt; ++i) {
    position_[std::size_t(i)] = 1.0 + std::max(0.0, model.tires[std::size_t(i)].offset) / o_.dx;
    deepest = std::max(deepest, position_[std::size_t(i)]);
  }
  const double lag_points = std::ceil(o_.lag / o_.dx - 1e-9);
  const double window = std::floor(deepest) + 3.0 + lag_points;
  if (window > 20000)
    throw InputError("", 0, "lag",
                     fmt::format("a delay line of {:g} points (vehicle and lag {:g} m at {:g} m): use a shorter lag "
                                 "or a coarser grid",
                                 window, o_.lag, o_.dx));
  window_ = int(window);
  active_ = int(std::floor(deepest) + 3.0);  // logical 0 … floor(deepest) + 2: what the tyres read
  lag_ = window_ - active_;
  lag_heads_.assign(std::size_t(tracks()), 0);

  for (int t = 0; t < tracks(); ++t)
    for (int i = 0; i < nt; ++i) {
      if (shares_(i, t) == 0) continue;
      const int j = interp(position_[std::size_t(i)]).j;
      for (int l = j - 1; l <= j + 1; ++l)
        if (std::find(columns_.begin(), columns_.end(), std::pair{t, l}) == columns_.end()) columns_.push_back({t, l});
    }

  for (std::size_t c = 0; c < nc; ++c) {
    const ChannelRow& r = lin_.channels[std::size_t(o_.channels[c])];
    MeasurementRow m;
    m.on_state = r.state + r.state_rate * lin_.a;
    m.on_road = r.road + r.state_rate * lin_.b_road;
    m.on_rate = r.road_rate + r.state_rate * lin_.b_rate;
    rows_.push_back(std::move(m));
    bias_slot_.push_back(o_.bias_sd[c] > 0 ? nv_ + nb_++ : -1);
  }
  base_ = nv_ + nb_;
  const int n = base_ + tracks() * active_, nl = tracks() * lag_;

  // The prior: an Ornstein–Uhlenbeck elevation in distance, exact over dx.
  const double n0 = 0.1;
  const double q = 2.0 * M_PI * M_PI * n0 * n0 * o_.prior_gd;  // m²/m
  const double beta = kTwoPi / o_.leak_wavelength;             // 1/m
  const double stationary = q / (2.0 * beta);                   // m²
  a_ = std::exp(-beta * o_.dx);
  q_step_ = stationary * (1.0 - a_ * a_);

  draws_ = o_.draws;
  x_ = Eigen::VectorXd::Zero(n);
  p_ = Eigen::MatrixXd::Zero(n, n);
  d_ = Eigen::MatrixXd::Zero(n, draws_);
  xl_ = Eigen::VectorXd::Zero(nl);
  vl_ = Eigen::VectorXd::Zero(nl);
  cl_ = Eigen::MatrixXd::Zero(nl, n);
  dl_ = Eigen::MatrixXd::Zero(nl, draws_);
  for (std::size_t c = 0; c < nc; ++c) {
    const int b = bias_slot_[c];
    if (b < 0) continue;
    p_(b, b) = o_.bias_sd[c] * o_.bias_sd[c];
    for (int m = 0; m < draws_; ++m) d_(b, m) = o_.bias_sd[c] * random_->normal();
  }
  for (int t = 0; t < tracks(); ++t) {
    for (int i = 0; i < active_; ++i) {
      for (int j = 0; j < active_; ++j) p_(slot(t, i), slot(t, j)) = stationary * std::pow(a_, std::abs(i - j));
      for (int j = active_; j < window_; ++j) cl_(lag_row(t, j), slot(t, i)) = stationary * std::pow(a_, j - i);
    }
    for (int j = active_; j < window_; ++j) vl_[lag_row(t, j)] = stationary;
    for (int m = 0; m < draws_; ++m) {
      double g = std::sqrt(stationary) * random_->normal();
      d_(slot(t, 0), m) = g;
      for (int j = 1; j < window_; ++j) {
        g = a_ * g + std::sqrt(q_step_) * random_->normal();
        if (j < active_) d_(slot(t, j), m) = g;
        else dl_(lag_row(t, j), m) = g;
      }
    }
  }
  y_rows_.resize(nv_, n);
  d_rows_.resize(nv_, draws_);
  pvv_.resize(nv_, nv_);
  xv_.resize(nv_);
  u_.resize(n);
  mh_.resize(n);
  k_.resize(n);
  ul_.resize(nl);
  vlag_.resize(nl);
  kl_.resize(nl);
  cl_rows_.resize(nl, nv_);
  noise_row_.resize(draws_);
  exit_mean_.resize(std::size_t(tracks()));
  exit_var_.resize(std::size_t(tracks()));
  exit_draws_.resize(std::size_t(tracks() * draws_));
  whiteness_.resize(nc);

  // Lead-in: the prior alone, until the vehicle's state has forgotten its
  // start and carries the stationary covariance with the road under it.
  lead_in(o_.dx / o_.speed);
}

RoadEstimator::~RoadEstimator() = default;

void RoadEstimator::lead_in(double h) {
  const double steps = std::ceil(8.0 * slowest_decay_ * o_.speed / o_.dx) + window_;
  settle_steps_ = steps;
  // The biases do not wander during the lead-in: their σ at the first
  // sample is the one given.
  leading_in_ = true;
  for (long long s = 0; s < (long long)std::min(steps, 2e5); ++s) predict(h);
  leading_in_ = false;
}

const RoadEstimator::Cached& RoadEstimator::cached(double h) {
  const long long key = std::llround(h * 1e12);  // ps
  auto it = cache_.find(key);
  if (it != cache_.end()) return it->second;
  if (cache_.size() > 4096) cache_.clear();  // a speed that varies at every step: bounded memory
  const int nt = int(model_.tires.size());
  // Van Loan: exp([[A, B_road, B_rate], [0, 0, I], [0, 0, 0]]·h) carries
  // [x; r; r'] with r linear in time, r' constant.
  Eigen::MatrixXd block = Eigen::MatrixXd::Zero(nv_ + 2 * nt, nv_ + 2 * nt);
  block.topLeftCorner(nv_, nv_) = lin_.a;
  block.block(0, nv_, nv_, nt) = lin_.b_road;
  block.block(0, nv_ + nt, nv_, nt) = lin_.b_rate;
  block.block(nv_, nv_ + nt, nt, nt).setIdentity();
  const Eigen::MatrixXd e = (block * h).exp();
  Cached c;
  c.t.phi = e.topLeftCorner(nv_, nv_);
  c.t.g_road = e.block(0, nv_, nv_, nt);
  c.t.g_rate = e.block(0, nv_ + nt, nv_, nt);
  if (!c.t.phi.allFinite()) throw NumericalError(fmt::format("the vehicle's transition over {:g} s is not finite", h));
  // The vehicle reads r = interp(p) at the step's start and interp(p − 1)
  // at its end (the line shifts by one), so r' = (r_end − r)/h.
  c.gamma = Eigen::MatrixXd::Zero(nv_, Eigen::Index(columns_.size()));
  auto column = [&](int t, int l) {
    return Eigen::Index(std::find(columns_.begin(), columns_.end(), std::pair{t, l}) - columns_.begin());
  };
  for (int t = 0; t < tracks(); ++t)
    for (int i = 0; i < nt; ++i) {
      const double w = shares_(i, t);
      if (w == 0) continue;
      const Interp at = interp(position_[std::size_t(i)]);
      const Eigen::VectorXd road = c.t.g_road.col(i), rate = c.t.g_rate.col(i) / h;
      c.gamma.col(column(t, at.j)) += w * at.lo * (road - rate) + w * at.hi * rate;
      c.gamma.col(column(t, at.j + 1)) += w * at.hi * (road - rate);
      c.gamma.col(column(t, at.j - 1)) += w * at.lo * rate;
    }
  return cache_.emplace(key, std::move(c)).first->second;
}

const RoadEstimator::Transition& RoadEstimator::transition(double h) {
  check_positive(h, "h", "the step");
  return cached(h).t;
}

void RoadEstimator::predict(double h) {
  const Cached& c = cached(h);
  const Eigen::Index nv = nv_;
  // Vehicle rows of F·P, F = [Φ, 0, Γ; 0, I, 0; 0, 0, shift].
  y_rows_.noalias() = c.t.phi * p_.topRows(nv);
  for (std::size_t k = 0; k < columns_.size(); ++k)
    y_rows_.noalias() += c.gamma.col(Eigen::Index(k)) * p_.row(slot(columns_[k].first, columns_[k].second));
  pvv_.noalias() = y_rows_.leftCols(nv) * c.t.phi.transpose();
  for (std::size_t k = 0; k < columns_.size(); ++k)
    pvv_.noalias() += y_rows_.col(slot(columns_[k].first, columns_[k].second)) * c.gamma.col(Eigen::Index(k)).transpose();
  p_.topRows(nv) = y_rows_;
  p_.leftCols(nv) = y_rows_.transpose();
  for (Eigen::Index j = 0; j < nv; ++j)
    for (Eigen::Index i = 0; i < nv; ++i) p_(i, j) = 0.5 * (pvv_(i, j) + pvv_(j, i));
  // The lag's cross-covariance with the vehicle by the same transition (the
  // lag's points are road: they do not move).
  if (lag_ > 0) {
    cl_rows_.noalias() = cl_.leftCols(nv) * c.t.phi.transpose();
    for (std::size_t k = 0; k < columns_.size(); ++k)
      cl_rows_.noalias() +=
          cl_.col(slot(columns_[k].first, columns_[k].second)) * c.gamma.col(Eigen::Index(k)).transpose();
    cl_.leftCols(nv) = cl_rows_;
  }
  // The mean and the draws' errors by the same transition.
  xv_.noalias() = c.t.phi * x_.head(nv);
  d_rows_.noalias() = c.t.phi * d_.topRows(nv);
  for (std::size_t k = 0; k < columns_.size(); ++k) {
    const int s = slot(columns_[k].first, columns_[k].second);
    xv_.noalias() += c.gamma.col(Eigen::Index(k)) * x_[s];
    d_rows_.noalias() += c.gamma.col(Eigen::Index(k)) * d_.row(s);
  }
  x_.head(nv) = xv_;
  d_.topRows(nv) = d_rows_;
  for (std::size_t ch = 0; ch < bias_slot_.size() && !leading_in_; ++ch) {
    const int b = bias_slot_[ch];
    if (b < 0) continue;
    const double sd = o_.bias_drift[ch] * std::sqrt(h);
    p_(b, b) += sd * sd;
    for (int m = 0; m < draws_; ++m) d_(b, m) += sd * random_->normal();
  }
  // The delay line shifts by one. The oldest active point (the road just
  // behind the rearmost tyre's reach) moves into the lag, taking the row the
  // lag's oldest left (it was handed out before this prediction): its
  // mean, variance, draws and its covariance with the active states; the
  // lag's covariances among themselves are never read (nothing measures a
  // lag point, and a smoothed exit needs only its variance), so they are
  // not kept. Its active slot becomes the new point ahead, drawn from the
  // prior given the point before it.
  const double sq = std::sqrt(q_step_);
  for (int t = 0; t < tracks(); ++t) {
    const int oldest = slot(t, active_ - 1), front = slot(t, 0);
    if (lag_ > 0) {
      lag_heads_[std::size_t(t)] = (lag_heads_[std::size_t(t)] + lag_ - 1) % lag_;
      const int row = lag_row(t, active_);
      xl_[row] = x_[oldest];
      vl_[row] = p_(oldest, oldest);
      cl_.row(row) = p_.row(oldest);
      dl_.row(row) = d_.row(oldest);
    }
    const int to = oldest;
    p_.row(to) = a_ * p_.row(front);
    p_.col(to) = a_ * p_.col(front);
    p_(to, to) += q_step_;
    if (lag_ > 0) cl_.col(to) = a_ * cl_.col(front);
    x_[to] = a_ * x_[front];
    for (int m = 0; m < draws_; ++m) d_(to, m) = a_ * d_(front, m) + sq * random_->normal();
  }
  head_ = (head_ + active_ - 1) % active_;
}

void RoadEstimator::update_channel(int c, double y, double speed) {
  const MeasurementRow& r = rows_[std::size_t(c)];
  const Eigen::Index nv = nv_;
  // The channel's row: dense on the vehicle, a few delay-line points for the
  // road under each tyre (r) and its centred rate r' = v·(z(p−1) − z(p+1))/(2dx).
  struct Term {
    int slot;
    double coef;
  };
  Term terms[64];
  int nterms = 0;
  auto add = [&](int s, double coef) {
    if (coef == 0) return;
    for (int i = 0; i < nterms; ++i)
      if (terms[i].slot == s) {
        terms[i].coef += coef;
        return;
      }
    if (nterms == 64) throw NumericalError("a channel reads more than 64 road points");
    terms[nterms++] = {s, coef};
  };
  const int nt = int(model_.tires.size());
  const double rate_scale = speed / (2.0 * o_.dx);
  for (int t = 0; t < tracks(); ++t)
    for (int i = 0; i < nt; ++i) {
      const double w = shares_(i, t);
      if (w == 0) continue;
      const Interp at = interp(position_[std::size_t(i)]);
      const double cr = w * r.on_road[i], cd = w * r.on_rate[i] * rate_scale;
      add(slot(t, at.j), cr * at.lo);
      add(slot(t, at.j + 1), cr * at.hi);
      add(slot(t, at.j - 1), cd * at.lo);
      add(slot(t, at.j), cd * at.hi);  // z(p−1) − z(p+1) over j−1, j, j+1, j+2
      add(slot(t, at.j + 1), -cd * at.lo);
      add(slot(t, at.j + 2), -cd * at.hi);
    }
  const int b = bias_slot_[std::size_t(c)];
  if (b >= 0) add(b, 1.0);

  u_.noalias() = p_.leftCols(nv) * r.on_state.transpose();
  double hx = r.on_state.dot(x_.head(nv));
  for (int i = 0; i < nterms; ++i) {
    u_.noalias() += terms[i].coef * p_.col(terms[i].slot);
    hx += terms[i].coef * x_[terms[i].slot];
  }
  double hph = r.on_state.dot(u_.head(nv));
  for (int i = 0; i < nterms; ++i) hph += terms[i].coef * u_[terms[i].slot];
  const double noise = o_.noise_sd[std::size_t(c)] * o_.noise_sd[std::size_t(c)];
  const double s = hph + noise;
  if (!(s > 0) || !std::isfinite(s))
    throw NumericalError(fmt::format("the road estimator's innovation variance for channel '{}' is {} after {} steps",
                                     model_.channels[std::size_t(o_.channels[std::size_t(c)])].name, s, steps_));
  const double nu = y - hx;
  k_ = u_ / s;
  x_.noalias() += k_ * nu;
  // The lag: its cross-covariance with what the channel reads.
  if (lag_ > 0) {
    ul_.noalias() = cl_.leftCols(nv) * r.on_state.transpose();
    for (int i = 0; i < nterms; ++i) ul_.noalias() += terms[i].coef * cl_.col(terms[i].slot);
    kl_ = ul_ / s;
    xl_.noalias() += kl_ * nu;
  }
  // Joseph form, (I − K·h)·P·(I − K·h)ᵀ + K·R·Kᵀ, expanded for the
  // computed gain: P − K·uᵀ − u·Kᵀ + S·K·Kᵀ (u = P·hᵀ, S = h·P·hᵀ + R),
  // first-order insensitive to the gain's rounding as the Joseph form is.
  // Written P − K·vᵀ − v·Kᵀ with v = u − S·K/2, element (i, j) and (j, i)
  // are the same two products summed: symmetric by construction, in one
  // pass over the matrix.
  mh_.noalias() = u_ - (0.5 * s) * k_;
  const Eigen::Index n = p_.rows();
  for (Eigen::Index j = 0; j < n; ++j) p_.col(j) -= k_ * mh_[j] + mh_ * k_[j];
  // The same on the lag's rows of P (its block with the active states and
  // its diagonal).
  if (lag_ > 0) {
    vlag_.noalias() = ul_ - (0.5 * s) * kl_;
    for (Eigen::Index j = 0; j < n; ++j) cl_.col(j) -= kl_ * mh_[j] + vlag_ * k_[j];
    vl_.array() -= 2.0 * kl_.array() * vlag_.array();
  }
  // The draws' errors: e ← e − K·(h·e + v).
  if (draws_ > 0) {
    noise_row_.noalias() = r.on_state * d_.topRows(nv);
    for (int i = 0; i < nterms; ++i) noise_row_.noalias() += terms[i].coef * d_.row(terms[i].slot);
    const double sd = o_.noise_sd[std::size_t(c)];
    for (int m = 0; m < draws_; ++m) noise_row_[m] += sd * random_->normal();
    d_.noalias() -= k_ * noise_row_;
    if (lag_ > 0) dl_.noalias() -= kl_ * noise_row_;
  }
  // Whiteness of the normalised innovations, once the start's uncertainty
  // (the vehicle's state at the first sample) has been resolved.
  if (double(steps_) < settle_steps_) return;
  Whiteness& w = whiteness_[std::size_t(c)];
  const double z = nu / std::sqrt(s);
  for (int l = 0; l < kWhitenessLags; ++l)
    if (w.n > l) w.lagged[l] += z * w.recent[(w.n - 1 - l) % kWhitenessLags];
  w.recent[w.n % kWhitenessLags] = z;
  w.sum0 += z * z;
  w.sum_log_s += std::log(2.0 * M_PI * s);
  ++w.n;
}

const RoadEstimateExit& RoadEstimator::exit_at(int logical, std::int64_t index) {
  for (int t = 0; t < tracks(); ++t) {
    if (logical < active_) {
      const int s = slot(t, logical);
      exit_mean_[std::size_t(t)] = x_[s];
      exit_var_[std::size_t(t)] = std::max(0.0, p_(s, s));
      for (int m = 0; m < draws_; ++m) exit_draws_[std::size_t(t * draws_ + m)] = x_[s] + d_(s, m);
    } else {
      const int row = lag_row(t, logical);
      exit_mean_[std::size_t(t)] = xl_[row];
      exit_var_[std::size_t(t)] = std::max(0.0, vl_[row]);
      for (int m = 0; m < draws_; ++m) exit_draws_[std::size_t(t * draws_ + m)] = xl_[row] + dl_(row, m);
    }
  }
  exit_.index = index;
  exit_.mean = exit_mean_;
  exit_.variance = exit_var_;
  exit_.draws = exit_draws_;
  return exit_;
}

const RoadEstimateExit& RoadEstimator::step(std::span<const double> y, double speed, double h) {
  if (y.size() != o_.channels.size())
    throw InputError("", 0, "channels", fmt::format("{} values for {} channels", y.size(), o_.channels.size()));
  check_positive(speed, "speed", "the speed");
  for (std::size_t c = 0; c < y.size(); ++c) {
    if (!std::isfinite(y[c])) throw InputError("", 0, "record", "a measurement is not finite");
    update_channel(int(c), y[c], speed);
  }
  // The oldest elevation is final now; the prediction overwrites its slot,
  // so it is copied out first.
  const RoadEstimateExit& out = exit_at(window_ - 1, steps_ + 2 - window_);
  if (h > 0) predict(h);
  ++steps_;
  return out;
}

void RoadEstimator::finish(const Sink& sink) {
  for (int j = window_ - 2; j >= 0; --j) sink(exit_at(j, steps_ - j));
}

InnovationStatistics RoadEstimator::innovations(int channel) const {
  const Whiteness& w = whiteness_.at(std::size_t(channel));
  InnovationStatistics s;
  s.count = w.n;
  if (w.n == 0) return s;
  s.normalised_variance = w.sum0 / double(w.n);
  s.log_likelihood = -0.5 * (w.sum_log_s + w.sum0);
  for (int l = 0; l < kWhitenessLags; ++l) {
    const double rho = w.n > l + 1 ? (w.lagged[l] / double(w.n - l - 1)) / s.normalised_variance : 0.0;
    s.autocorrelation.push_back(rho);
    s.whiteness = std::max(s.whiteness, std::abs(rho));
  }
  return s;
}

}  // namespace roughride
