// What the solvers' loops share (simulate.cpp for constant speed,
// simulate_forward.cpp for runs whose speed is a state): the recorder of
// output samples, the divergence guard and the road-knot times. Private to
// src/roughride/solve/.
#pragma once

#include <fmt/format.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "roughride/error.hpp"
#include "roughride/solve/forces.hpp"
#include "roughride/solve/simulate.hpp"

namespace roughride::detail {

// Evaluates the reported channels at an output instant and feeds the sink
// and the running statistics (MuJoCo's engine_sensor).
class Recorder {
 public:
  // derivative: the run's dy/dt (it fills the workspace the channels read).
  using Derivative = std::function<void(double t, const double* y, Workspace& ws, double* dydt)>;
  Recorder(const Model& model, const RoadProfile* road, Derivative derivative, int state_size,
           const StaticState& st, const DetailedSampleSink& sink, SimulationSummary& summary)
      : model_(model), road_(road), derivative_(std::move(derivative)), st_(st), sink_(sink), summary_(summary),
        ws_(model), dydt_(state_size) {
    values_.resize(summary_.channels.size());
    stats_.resize(summary_.channels.size());
    in_lift_off_.assign(model.tires.size(), false);
    lift_samples_.assign(model.tires.size(), 0);
    summary_.tires.resize(model.tires.size());
    for (std::size_t i = 0; i < model.tires.size(); ++i) {
      summary_.tires[i].static_load = st.tire_load[Eigen::Index(i)];
      summary_.tires[i].min_load = st.tire_load[Eigen::Index(i)];
    }
  }

  void record(double t, const double* y) {
    derivative_(t, y, ws_, dydt_.data());
    std::copy(y, y + model_.state_size(), ws_.state.data());
    const int n = model_.dof();
    Eigen::Map<const Eigen::VectorXd> z(y, n), zd(y + n, n);
    const double distance = y[2 * n + model_.internal_states];
    for (std::size_t k = 0; k < summary_.channels.size(); ++k) {
      const Channel& ch = model_.channels[std::size_t(summary_.channels[k])];
      double v = 0;
      const Eigen::Index i = ch.index;
      switch (ch.source) {
        case ChannelSource::kinematic: {
          const auto row = model_.kinematic_rows.row(i);
          if (ch.quantity == ChannelQuantity::displacement) v = row.dot(z - st_.z);
          else if (ch.quantity == ChannelQuantity::velocity) v = row.dot(zd);
          else v = row.dot(ws_.acceleration) + (ch.rotational ? 0.0 : ch.axis.x() * ws_.forward_acceleration);
          break;
        }
        case ChannelSource::element:
          if (ch.quantity == ChannelQuantity::deflection) v = ws_.element_deflection[i] - st_.element_deflection[i];
          else if (ch.quantity == ChannelQuantity::deflection_rate) v = ws_.element_rate[i];
          else if (ch.quantity == ChannelQuantity::force) v = ws_.element_force[i];
          else v = ws_.element_force[i] - st_.element_force[i];
          break;
        case ChannelSource::tire:
          if (ch.quantity == ChannelQuantity::deflection) v = ws_.tire_deflection[i] - st_.tire_deflection[i];
          else if (ch.quantity == ChannelQuantity::force) v = ws_.tire_load[i];
          else v = st_.tire_load[i] - ws_.tire_load[i];  // = k·h + c·h' while in contact
          break;
        case ChannelSource::total_tire:
          v = ws_.tire_load.sum();
          break;
      }
      values_[k] = v;
    }
    account(t, distance, ws_.tire_load.data());
  }

  // A sample whose channel values (in the order of summary.channels) and
  // tyre loads come from elsewhere: the exact stepper's linear outputs. The
  // workspace is not updated, so only for sinks that do not read it.
  void record_outputs(double t, double distance, const double* values, const double* tire_loads) {
    std::copy(values, values + values_.size(), values_.begin());
    account(t, distance, tire_loads);
  }

  // A vehicle on a rig: its position is 0 (the distance state is the clock).
  bool standing = false;

  // The latest sample's channel values and tyre loads.
  const std::vector<double>& values() const { return values_; }
  const Eigen::VectorXd& tire_loads() const { return ws_.tire_load; }

  void finish() {
    summary_.samples = samples_;
    for (auto& s : stats_) summary_.channel_stats.push_back(s.result());
    for (std::size_t i = 0; i < model_.tires.size(); ++i)
      summary_.tires[i].lift_off_share = samples_ ? double(lift_samples_[i]) / double(samples_) : 0.0;
  }

 private:
  // The sample's statistics, lift-off bookkeeping and the sink.
  void account(double t, double distance, const double* tire_loads) {
    for (std::size_t k = 0; k < values_.size(); ++k) {
      const double v = values_[k];
      if (!std::isfinite(v))
        throw NumericalError(fmt::format("channel '{}' is not finite at t = {:.6g} s: the integration diverged",
                                         model_.channels[std::size_t(summary_.channels[k])].name, t));
      stats_[k].add(v);
    }
    for (std::size_t i = 0; i < model_.tires.size(); ++i) {
      const double load = tire_loads[i];
      TireContactSummary& s = summary_.tires[i];
      s.min_load = std::min(s.min_load, load);
      const bool lifted = load <= 0.0;
      if (lifted) ++lift_samples_[i];
      if (lifted && !in_lift_off_[i]) ++s.lift_off_events;
      in_lift_off_[i] = lifted;
    }
    ++samples_;
    if (sink_) sink_(t, standing ? 0.0 : (road_ ? road_->x0 : 0.0) + distance, values_, ws_);
  }

  const Model& model_;
  const RoadProfile* road_;
  Derivative derivative_;
  const StaticState& st_;
  const DetailedSampleSink& sink_;
  SimulationSummary& summary_;
  Workspace ws_;
  Eigen::VectorXd dydt_;
  std::vector<double> values_;
  std::vector<RunningStatistics> stats_;
  std::vector<bool> in_lift_off_;
  std::vector<std::size_t> lift_samples_;
  std::size_t samples_ = 0;
};

// Divergence guard: displacements are small motions about a road taken
// relative to its start elevation, so anything beyond the road's own
// elevation span plus 1 km (or not finite) has diverged.
inline void check_state(const Eigen::VectorXd& y, int n, double t, double bound) {
  if (!y.allFinite() || (n > 0 && y.head(n).cwiseAbs().maxCoeff() > bound))
    throw NumericalError(fmt::format(
        "the integration diverged at t = {:.6g} s (displacements beyond {:.4g} m, or not finite); the model may be "
        "unstable or too stiff for the step size", t, bound));
}

// The next instant after t at which a tyre reaches a knot of its road
// profile (where the piecewise-linear input's slope jumps), at constant
// speed, from the travelled distance x at t (tyre i is at x − offset_i).
// Knots closer than 1e-6 of an interval count as reached: tyres whose
// offsets differ from a whole number of intervals only by rounding share
// their knots instead of forcing vanishing steps.
inline double next_road_knot(const Model& model, const RoadContact& contact, double speed, double t, double x) {
  if (!contact.road) return std::numeric_limits<double>::infinity();
  const double dx = contact.road->dx, length = contact.road->length();
  double next = std::numeric_limits<double>::infinity();
  // On a rig x is the clock and every actuator (tyre plates and body posts
  // alike) reads it unshifted: one knot sequence.
  if (contact.rig) speed = 1.0;
  const std::size_t readers = contact.rig ? 1 : model.tires.size();
  for (std::size_t r = 0; r < readers; ++r) {
    const double s = x - (contact.rig ? 0.0 : model.tires[r].offset);
    double knot;
    if (s < -1e-6 * dx) knot = 0.0;
    else if (s >= length - 1e-6 * dx) continue;
    else {
      // The knot rule of sample_line, evaluated the same way (a tyre within
      // 1e-6 of an interval short of a knot is on it and reads the interval
      // after): the step ends on the knot the road sample read at its start
      // says comes next, never on the one after it.
      const double u = s > 0 ? s / dx : 0.0;
      double i = std::floor(u);
      if (i + 1.0 - u < 1e-6) i += 1.0;
      knot = (i + 1.0) * dx;
    }
    next = std::min(next, t + (knot - s) / speed);
  }
  return next;
}

// Whether some tyre is on a knot of its profile (within next_road_knot's
// 1e-6 of an interval) at travelled distance x.
inline bool on_road_knot(const Model& model, const RoadContact& contact, double x) {
  if (!contact.road) return false;
  const double dx = contact.road->dx, last = std::round(contact.road->length() / dx);
  const std::size_t readers = contact.rig ? 1 : model.tires.size();
  for (std::size_t r = 0; r < readers; ++r) {
    const double u = (x - (contact.rig ? 0.0 : model.tires[r].offset)) / dx, knot = std::round(u);
    if (knot >= 0 && knot <= last && std::abs(u - knot) < 1e-6) return true;
  }
  return false;
}

inline double divergence_bound(const RoadContact& contact) {
  double span = 0;
  if (contact.road)
    for (const auto& track : contact.road->tracks)
      for (double z : track) span = std::max(span, std::abs(z - contact.reference_elevation));
  return 1e3 + span;
}


// A run whose speed is a state: simulate_forward.cpp.
void simulate_forward(const Model& model, const RoadContact& contact, const RoadProfile* road,
                      const SimulationOptions& opt, const Eigen::VectorXd& y_static, double bound,
                      const DetailedSampleSink& sink, SimulationSummary& summary);

}  // namespace roughride::detail
