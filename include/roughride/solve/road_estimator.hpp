// The road from the ride: a Kalman filter and fixed-lag smoother that
// estimates the road under each track from a vehicle's measured response.
//
// The model. The vehicle is its linearisation about the static state
// (solve/linearize.hpp, the one the frequency domain uses), discretised
// exactly over each step for a road that is linear in distance between grid
// points (Van Loan's block exponential). The run advances on a uniform
// distance grid of dx metres; step k takes h_k seconds (dx over the speed),
// so a varying speed changes the step's transition, not the grid.
//
// The road. Each track's elevations on the grid form a delay line in the
// state: index 0 lies one interval ahead of the front-most tyre, index j
// at j·dx behind that, every tyre reads its track (or, for a `surface` tyre,
// both tracks by its lateral place) at 1 + offset/dx by linear
// interpolation, so every axle of one track, tractor and trailer alike,
// reads the same road, delayed by its wheelbase. A step shifts the line by
// one; the point entering ahead is drawn from the prior: elevation as
// integrated white slope (ISO 8608, waviness 2) with a leak at a long
// wavelength that keeps it bounded,
//   dz/ds = −β·z + ξ,  E[ξ(s)ξ(s')] = q·δ(s − s'),  q = 2π²·n0²·Gd(n0),
// whose one-sided PSD is 2q/(β² + (2πn)²) → Gd(n0)·(n0/n)² for 2πn ≫ β.
//
// The sensors. Each measured channel is a row of the linearisation on the
// state and its rate, the road under the tyres and its rate (a centred
// difference on the grid), plus a bias that wanders as a random walk (a
// sensor offset, gravity on a tilted accelerometer, a static deflection),
// plus white noise of a known σ.
//
// The estimate. A forward Kalman filter with Joseph-form updates of one
// channel at a time, symmetrised after each, so the covariance stays
// symmetric and positive over any length. The delay line is kept `lag`
// metres longer than the vehicle: the road behind the rearmost tyre stays in
// the state and goes on being corrected by later measurements through its
// correlation with the vehicle, so an elevation leaving the line carries the
// fixed-lag smoothed estimate (the Rauch–Tung–Striebel estimate given the
// record up to `lag` metres beyond it; equal to it once the lag exceeds the
// filter's memory) and its variance. The line's points the tyres read are
// full states; those behind them (the lag) are read by nothing, so of their
// covariance only what an update and an exit need is kept: each one's
// covariance with the full states and its variance, not the lag's
// covariances among themselves. The line is a ring buffer (a shift is an
// index, not a copy), so a step costs O(n_a·n_v) plus O(n_a² + L·n_a) per
// channel for n_a full states and L lag points (the lag's block would
// have made it O((n_a + L)²)).
//
// Posterior draws. The filter's error e = X − X̂ evolves by the same gains
// and does not depend on the data (Durbin & Koopman's simulation smoother,
// Biometrika 89(3), 2002): each draw carries one error vector, driven by its
// own prior and sensor noise, and the estimate plus a draw's error is a draw
// of the road from its posterior. IRI intervals are taken over the draws.
//
// Streaming: the estimator holds the state and its covariance only; every
// step hands back the elevation leaving the line, so a record of any length runs in
// bounded memory, and the result does not depend on how the record is cut
// into calls. Units: SI throughout (m, s, m/s, the channels' own units).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "roughride/model/model.hpp"
#include "roughride/solve/linearize.hpp"

namespace roughride {

struct RoadEstimatorOptions {
  double speed = 0;               // m/s, the speed the model is linearised at (> 0)
  double dx = 0.25;               // m, the distance grid (> 0)
  std::vector<int> channels;      // measured channels: indices into Model::channels
  std::vector<double> noise_sd;   // per channel: the sensor's white noise σ, channel unit (> 0)
  std::vector<double> bias_sd;    // per channel: the bias's initial σ, channel unit (≥ 0; 0: no bias state)
  std::vector<double> bias_drift; // per channel: the bias's random walk, channel unit per √s (≥ 0)
  double prior_gd = 256e-6;       // m³, the prior's Gd(n0) at n0 = 0.1 cycles/m (ISO 8608 class C: 256e-6)
  double leak_wavelength = 91.0;  // m, 2π/β: the prior's long-wave corner
  double lag = 30.0;              // m of road kept behind the rearmost tyre
  double track_width = 0;         // m, between the tracks, for `surface` tyres (0: model_track_width)
  int draws = 0;                  // posterior draws carried (≥ 0)
  std::uint64_t seed = 1;         // of the draws
};

// What leaves the delay line at one step: the elevation `lag` metres
// behind the rearmost tyre, final. Spans are valid during the callback.
struct RoadEstimateExit {
  std::int64_t index = 0;              // grid index: the elevation lies at x0 + index·dx (may be negative)
  std::span<const double> mean;        // per track, m
  std::span<const double> variance;    // per track, m²
  std::span<const double> draws;       // per track, `draws` values each (track-major): posterior draws, m
};

// Per channel, the innovations' quality (Kalman innovations normalised by
// their predicted σ: white with unit variance when the model explains the
// record).
struct InnovationStatistics {
  std::int64_t count = 0;
  double normalised_variance = 0;      // mean of ν²/S: 1 for a consistent filter
  std::vector<double> autocorrelation; // at lags 1 .. max_lag, of ν/√S
  double whiteness = 0;                // max |autocorrelation|
  // Σ −½·(ln 2πS + ν²/S) over the same innovations: the record's Gaussian
  // log-likelihood under the estimator's model (the prediction-error
  // decomposition), for choosing the prior's level.
  double log_likelihood = 0;
};

class RoadEstimator {
 public:
  static constexpr int kWhitenessLags = 10;

  // Throws InputError for options out of range and NumericalError for a
  // linearisation with a mode that does not decay (the estimator needs a
  // vehicle that rests on its tyres).
  RoadEstimator(const Model& model, const RoadEstimatorOptions& options);
  ~RoadEstimator();

  const std::vector<std::string>& track_names() const { return track_names_; }
  int tracks() const { return int(track_names_.size()); }
  int window() const { return window_; }       // grid points per track in the delay line
  int active() const { return active_; }       // of which the tyres read the first (the rest is the lag)
  int states() const { return int(p_.rows()); }  // active states: vehicle, biases, tracks × active()
  int draws() const { return draws_; }
  // The slowest decay time of the linearised vehicle, s.
  double slowest_decay() const { return slowest_decay_; }
  // Index (grid) of the first elevation that leaves: 2 − window().
  std::int64_t first_exit_index() const { return 2 - window_; }

  // One grid point: `y` the channels measured where the front-most tyre is
  // (options' order, channel units), `speed` the speed there (m/s, for the
  // road rate the channels see), `h` the seconds to the next grid point.
  // Update with y, predict to the next (h = 0 at the last grid point:
  // nothing to predict); returns the elevation that left the line, valid
  // until the next call.
  const RoadEstimateExit& step(std::span<const double> y, double speed, double h);
  // After the last grid point's step (h = 0): the elevations still in the
  // line (those ahead of the front tyre included), oldest first, one per
  // call to `sink`.
  using Sink = std::function<void(const RoadEstimateExit&)>;
  void finish(const Sink& sink);

  InnovationStatistics innovations(int channel) const;
  // The covariance of the active states (vehicle, biases, the ring of road
  // points the tyres read) in its storage order: for checks of symmetry and
  // definiteness. The lag's points carry only their variance and their
  // covariance with these.
  const Eigen::MatrixXd& covariance() const { return p_; }

  // The discrete transition of the vehicle over h seconds with the road
  // linear in time over it: x(h) = Φ·x(0) + G_road·r(0) + G_rate·r', per
  // tyre. Exposed for tests and for re-simulating on an estimated road;
  // the reference is valid until the next call that steps or asks for
  // another h (the cache is bounded).
  struct Transition {
    Eigen::MatrixXd phi, g_road, g_rate;
  };
  const Transition& transition(double h);
  // A channel as an affine row on [x; r; r'] at one instant: y = c·x + d·r + e·r'.
  struct MeasurementRow {
    Eigen::RowVectorXd on_state, on_road, on_rate;
  };
  const MeasurementRow& measurement_row(int channel) const { return rows_[std::size_t(channel)]; }
  // Each tyre's share of each track (tyres × tracks).
  const Eigen::MatrixXd& track_shares() const { return shares_; }
  const LinearModel& linear_model() const { return lin_; }

 private:
  struct Cached {
    Transition t;
    Eigen::MatrixXd gamma;  // n_v × columns_: the vehicle's input from the delay line
  };
  const Cached& cached(double h);
  // The active states' index of a road point the tyres read (logical <
  // active_), and the lag's row of one behind them.
  int slot(int track, int logical) const { return base_ + track * active_ + (head_ + logical) % active_; }
  int lag_row(int track, int logical) const {
    return track * lag_ + (lag_heads_[std::size_t(track)] + (logical - active_)) % lag_;
  }
  void update_channel(int c, double y, double speed);
  void predict(double h);
  // Fills exit_ with the elevation at `logical` in the line, grid `index`.
  const RoadEstimateExit& exit_at(int logical, std::int64_t index);
  void lead_in(double h);

  const Model& model_;
  RoadEstimatorOptions o_;
  LinearModel lin_;
  std::vector<std::string> track_names_;
  Eigen::MatrixXd shares_;          // tyres × tracks
  std::vector<double> position_;    // per tyre: 1 + offset/dx, the logical index it reads
  std::vector<MeasurementRow> rows_;
  std::vector<std::pair<int, int>> columns_;  // (track, logical) the vehicle's transition reads
  int nv_ = 0, nb_ = 0, base_ = 0, window_ = 0, head_ = 0, draws_ = 0;
  int active_ = 0, lag_ = 0;        // points per track the tyres read, and behind them
  std::vector<int> lag_heads_;      // per track, the lag ring's head
  std::vector<int> bias_slot_;      // per channel, −1 without a bias state
  double a_ = 0, q_step_ = 0, slowest_decay_ = 0, settle_steps_ = 0;
  std::map<long long, Cached> cache_;
  // The active states: vehicle, biases, the road the tyres read.
  Eigen::VectorXd x_;               // mean
  Eigen::MatrixXd p_;               // covariance
  Eigen::MatrixXd d_;               // states × draws: the draws' errors
  // The lag (track-major rings of lag_ rows): the road behind the tyres,
  // still corrected through its covariance with the active states.
  Eigen::VectorXd xl_, vl_;         // mean, variance
  Eigen::MatrixXd cl_;              // lag points × active states: their covariance
  Eigen::MatrixXd dl_;              // lag points × draws
  // Scratch, sized once.
  Eigen::MatrixXd y_rows_, d_rows_, pvv_;
  Eigen::VectorXd u_, mh_, k_, xv_, ul_, vlag_, kl_;
  Eigen::MatrixXd cl_rows_;
  Eigen::RowVectorXd noise_row_;
  std::vector<double> exit_mean_, exit_var_, exit_draws_;
  RoadEstimateExit exit_;
  std::int64_t steps_ = 0;
  bool leading_in_ = false;
  // Innovation statistics per channel.
  struct Whiteness {
    std::int64_t n = 0;
    double sum0 = 0, sum_log_s = 0;
    double lagged[kWhitenessLags] = {};
    double recent[kWhitenessLags] = {};
  };
  std::vector<Whiteness> whiteness_;
  class Random;
  std::unique_ptr<Random> random_;
};

}  // namespace roughride
