// The parts of the road-impact run (impact.cpp), private to study/impact:
// the seat axes, the per-sample record the simulation hands the
// assessments, the per-segment accumulators and the plan of pieces.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "impact_distributions.hpp"
#include "impact_shocks.hpp"
#include "roughride/assess/energy.hpp"
#include "roughride/assess/fatigue.hpp"
#include "roughride/assess/road_damage.hpp"
#include "roughride/assess/tire_loads.hpp"
#include "roughride/assess/vibration.hpp"
#include "roughride/assess/weighting.hpp"
#include "roughride/solve/simulate.hpp"
#include "roughride/study/features.hpp"
#include "roughride/study/impact.hpp"

namespace roughride::detail {

// --- The seat axes --------------------------------------------------------------

// The seat axes in report order, each with its ISO 2631-1 weighting (Wd for
// x and y, Wk for z, We for rotations).
constexpr std::size_t kSeatAxes = 5;
constexpr std::size_t kX = 0, kY = 1, kZ = 2, kRoll = 3, kPitch = 4;
constexpr const char* kSeatAxisName[kSeatAxes] = {"x", "y", "z", "roll", "pitch"};
constexpr Weighting kSeatAxisWeighting[kSeatAxes] = {Weighting::Wd, Weighting::Wd, Weighting::Wk, Weighting::We,
                                                     Weighting::We};
using SeatValues = std::array<double, kSeatAxes>;

// The seat channel for one axis: the one named (--seat-x …), else for z the
// automatic seat channel (model/channel_lookup.hpp), for x/y `seat.ax` /
// `seat.ay` and for roll/pitch `seat.aroll` / `seat.apitch` (an angular
// acceleration) when the model has them; −1: none.
int seat_axis_channel(const Model& model, const std::string& requested, std::size_t axis);

// The seat sums of a segment per axis: unweighted r.m.s. from `raw`, a_w
// and VDV from `weighted` (the accumulator whole-record evaluation uses).
// An axis the model lacks adds zeros.
struct SeatSums {
  std::array<WeightedSums, kSeatAxes> raw, weighted;
  std::size_t n = 0;
  void add(const SeatValues& raw_now, const SeatValues& weighted_now) {
    for (std::size_t a = 0; a < kSeatAxes; ++a) {
      raw[a].add(raw_now[a]);
      weighted[a].add(weighted_now[a]);
    }
    ++n;
  }
  void merge(const SeatSums& later) {
    for (std::size_t a = 0; a < kSeatAxes; ++a) {
      raw[a].merge(later.raw[a]);
      weighted[a].merge(later.weighted[a]);
    }
    n += later.n;
  }
};

// --- One output sample as the assessments read it -------------------------------

// A row of the block pipeline: the distance x (m), the seat accelerations
// per axis (m/s², rad/s²; 0 for an axis the model lacks), the dissipated
// power by where it goes and the drive power (W), the tyre loads (N) and
// the element forces (N or N·m), contiguous.
class ImpactRow {
 public:
  ImpactRow(std::size_t tires, std::size_t elements) : tires_(tires), elements_(elements) {}
  std::size_t stride() const { return kLoads + tires_ + elements_; }

  // The sample at output time into `row` (stride() doubles).
  void write(double* row, const Model& model, double x, std::span<const double> channel_values,
             const std::array<int, kSeatAxes>& column, const Workspace& ws) const;

  // Reading a row written by write().
  static double x(const double* row) { return row[0]; }
  static SeatValues seat(const double* row) {
    SeatValues s;
    for (std::size_t a = 0; a < kSeatAxes; ++a) s[a] = row[kSeat + a];
    return s;
  }
  static DissipationSplit heat(const double* row) {
    DissipationSplit h;
    h.dampers = row[kHeat];
    h.friction = row[kHeat + 1];
    h.tires = row[kHeat + 2];
    return h;
  }
  static double drive_power(const double* row) { return row[kDrivePower]; }
  std::span<const double> tire_loads(const double* row) const { return {row + kLoads, tires_}; }
  std::span<const double> element_forces(const double* row) const { return {row + kLoads + tires_, elements_}; }

 private:
  static constexpr std::size_t kSeat = 1, kHeat = kSeat + kSeatAxes, kDrivePower = kHeat + 3, kLoads = kDrivePower + 1;
  std::size_t tires_, elements_;
};

// --- What a segment accumulates ---------------------------------------------------

// Per-segment accumulators (streaming), or a piece of a segment's: the
// pieces of a segment cut by a parallel run merge in road order.
struct SegmentAccumulators {
  std::vector<TireLoadAccumulator> loads;
  std::vector<RoadDamageAccumulator> damage;
  DissipationAccumulator energy;
  SeatSums seat;
  std::size_t samples = 0;  // output samples in the segment
  double drive_energy = 0;  // J, cruise: the drive's work (sampled sum)
  DissipationSplit heat;    // J/s summed over samples: the split of `energy` by where it goes
  ShockSums shocks;         // ImpactOptions::shocks
  SegmentAccumulators(const Eigen::VectorXd& static_loads, double dt, double exponent);
  void merge(const SegmentAccumulators& later);
};

// --- The pieces of a long run ------------------------------------------------------

// A piece of the run: the output samples [first, end) of the whole run
// (global indices), simulated from sample `lead_from` on so that the start's
// transient has died out by `first`. A run that is not cut is one piece.
struct Piece {
  std::size_t lead_from = 0, first = 0, end = 0;
  double lead_in_s = 0;  // s, the lead-in's planned length
};

// What one piece accumulates: its segments' (from first_segment on, in road
// order) and the whole-run fatigue counts of its samples.
struct PieceAccumulators {
  std::size_t first_segment = 0;
  std::vector<SegmentAccumulators> segments;
  std::vector<FatigueAccumulator> tire_fatigue, element_fatigue;
  std::optional<DistributionAccumulators> distributions;  // ImpactOptions::distributions
  std::optional<FeaturePeakAccumulator> features;         // ImpactOptions::features
};

// The lead-in after which a run's start is forgotten (s): 27.6 decay times
// (e^-27.6 = 1e-12) of the slowest of the vehicle's modes and the seat
// weighting's; 0 for a vehicle with a mode that does not decay.
double lead_in_time(const Model& model, double speed);

// The pieces of a run (ImpactOptions::piece_length), as output sample
// ranges of the whole run: fixed by the road, model, speed and rate.
std::vector<Piece> plan_pieces(const Model& model, const SimulationOptions& opt, const ImpactOptions& options,
                               double length, double total_time);

// --- The figures ------------------------------------------------------------------

// What the figures of a segment (or of the whole run) are judged with.
struct FigureContext {
  const Model& model;
  const SimulationOptions& opt;
  const ImpactOptions& options;
  const std::array<int, kSeatAxes>& seat;  // channel per axis, −1 = none
  const ShockExposure& shock_life;
  double dt = 0;  // s between output samples
  bool cruising = false;
};
// The figures of one segment's accumulations (start_m and end_m set).
void fill_figures(ImpactFigures& f, const SegmentAccumulators& a, const FigureContext& c);
// The fuel of a drive's work over `metres` (L/100 km; 0 over no distance).
double fuel_per_100km(double drive_energy_J, double metres, const SimulationOptions& opt);
// No verdict from NaN: every reported figure must be finite.
void check_report_finite(const ImpactReport& r);

}  // namespace roughride::detail
