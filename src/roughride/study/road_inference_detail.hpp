// Inside the road inference: the record on the estimate's grid and the
// estimator's options chosen from it, shared by infer_road and the
// calibration that runs the estimator for many parameter sets.
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "roughride/error.hpp"
#include "roughride/limits.hpp"

#include "roughride/solve/road_estimator.hpp"
#include "roughride/study/road_inference.hpp"

namespace roughride::detail {

inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// The record on the estimate's grid: each channel, the speed and the step
// durations at x0 + k·dx, linear between the record's rows.
struct Grid {
  std::string source;  // the record's, for messages
  double x0 = 0, dx = 0;
  std::size_t points = 0;
  std::vector<std::vector<double>> y;  // per channel
  std::vector<double> speed, time;     // m/s, s
};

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
                   std::optional<double> known_noise);

// The default grid step (m) for a record of step dx0 (road_inference_level.cpp).
double axle_aligned_step(const Model& model, const std::vector<int>& channels, double speed, double dx0);

// One grid point of a record read as it comes: the channels, the speed
// and the time where the front tyre is at x0 + k·dx.
struct GridPoint {
  std::vector<double> y;  // per channel
  double speed = 0, time = 0;
};

// Record rows in (in order), grid points out: linear between the rows
// around each point, a point exactly on a row taken from that row on (so
// the last bit does not depend on how the rows arrive). Pull-based: add a
// row only once pop() has nothing more; storage is reused, nothing is
// allocated per row or point.
class GridCursor {
 public:
  GridCursor(double x0, double dx, std::size_t channels) : x0_(x0), dx_(dx), nc_(channels) {
    a_.y.resize(channels);
    b_.y.resize(channels);
  }
  // Row i of `r`.
  void add(const DriveRecord& r, std::size_t i) {
    if (rows_ >= 2) std::swap(a_, b_);
    Row& to = rows_ == 0 ? a_ : b_;
    to.x = r.position[i];
    to.t = r.t[i];
    to.speed = r.speed[i];
    for (std::size_t c = 0; c < nc_; ++c) to.y[c] = r.channels[c][i];
    ++rows_;
  }
  // No more rows: the points up to the last row become ready.
  void end() {
    ended_ = true;
    last_points_ = rows_ >= 2 ? std::size_t(std::floor((b_.x - x0_) / dx_ + 1e-9) + 1.0) : 0;
  }
  // The next point into `p` (its storage reused); false until another row
  // (or, after end(), once every point is out).
  bool pop(GridPoint& p) {
    if (rows_ < 2) return false;
    double s = x0_ + double(k_) * dx_;
    if (!ended_) {
      if (!(s < b_.x)) return false;
    } else {
      if (k_ >= last_points_) return false;
      s = std::min(s, b_.x);
    }
    const double f = std::clamp((s - a_.x) / (b_.x - a_.x), 0.0, 1.0);
    p.time = a_.t + f * (b_.t - a_.t);
    p.speed = a_.speed + f * (b_.speed - a_.speed);
    p.y.resize(nc_);
    for (std::size_t c = 0; c < nc_; ++c) p.y[c] = a_.y[c] + f * (b_.y[c] - a_.y[c]);
    ++k_;
    return true;
  }

 private:
  struct Row {
    double x = 0, t = 0, speed = 0;
    std::vector<double> y;
  };
  double x0_, dx_;
  std::size_t nc_;
  Row a_, b_;
  std::size_t rows_ = 0, k_ = 0, last_points_ = 0;
  bool ended_ = false;
};

// The record on the estimate's grid (the cursor over all its rows).
inline Grid make_grid(const DriveRecord& r, double dx) {
  Grid g;
  g.source = r.source;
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
  GridCursor cursor(g.x0, dx, r.channels.size());
  GridPoint p;
  std::size_t k = 0;
  auto take = [&] {
    while (cursor.pop(p)) {
      g.time[k] = p.time;
      g.speed[k] = p.speed;
      for (std::size_t c = 0; c < p.y.size(); ++c) g.y[c][k] = p.y[c];
      ++k;
    }
  };
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    cursor.add(r, i);
    take();
  }
  cursor.end();
  take();
  return g;
}

// The grid, the estimator's options (noise, bias, level, lag fitted to the
// record) and the result's header filled in; no estimate yet.
struct InferenceSetup {
  Grid grid;
  RoadEstimatorOptions estimator;
  RoadInferenceResult result;
  std::vector<bool> noise_given;  // per channel: σ given by the user (it may only grow)
  double spectral_gd = 0;         // m³, the level from the record's spectrum (before the likelihood's)
  std::vector<double> spectral_noise_sd;  // per channel, likewise
};

// Vehicles that differ in a few parameters: build(θ) loads one, θ within
// [lower, upper], starting at initial.
struct ModelFamily {
  std::function<Model(const std::vector<double>&)> build;
  std::vector<double> lower, upper, initial;
};

struct LikelihoodFit {
  double gd = 0;
  double sd_log = 0;              // of ln Gd; +∞ where the record does not determine it; 0: not fitted
  std::vector<double> noise_sd;   // per channel, what the filter uses
  std::vector<double> theta;      // the family's parameters (empty without one)
  double log_likelihood = 0, log_likelihood_before = 0;  // at the fit, and at the start
  int evaluations = 0;
};
// Maximum likelihood of the record's first max_points grid points under
// the estimator's model: the prior's level (fit_gd), each channel's noise
// (from probe.noise_sd; one the user gave may only grow, or with
// hold_given is held) and, with a family, the vehicle's parameters.
LikelihoodFit fit_by_likelihood(const Model& model, RoadEstimatorOptions probe, const Grid& grid, bool fit_gd,
                                const std::vector<bool>& noise_given, const ModelFamily* family,
                                std::size_t max_points, bool hold_given = false);
InferenceSetup prepare_inference(const Model& model, const DriveRecord& record, const RoadInferenceOptions& options);
// The estimate, the IRI intervals and the fit, over the grid points that
// `next` hands out in order (false: no more), from x0 = setup.grid.x0.
using GridSource = std::function<bool(GridPoint&)>;
RoadInferenceResult run_inference(const Model& model, InferenceSetup setup, const RoadInferenceOptions& options,
                                  const GridSource& next);
// The record's first stretch, from which the choices are made (the whole
// record when shorter): rows up to kPrefixLength m past the first.
constexpr double kPrefixLength = 5000.0;  // m
DriveRecord record_prefix(const DriveRecord& record);

}  // namespace roughride::detail
