// Measured accelerometer runs to position along a road section, the
// pipeline of the tractor-semitrailer coastdown study:
//
//   1. t → x: a least-squares polynomial (degree `degree`) of distance in
//      time through the timing marks (photodetector at the cones), the run
//      interpolated onto a uniform distance grid of step dx
//      (fit_distance_polynomial, time_to_distance in resample.hpp);
//   2. spatial low-pass: zero-phase Butterworth at lowpass_wavenumber
//      cycles/m (the study: 2 m⁻¹), lowpass_wavenumber(...) in filter.hpp;
//   3. peak-alignment refinement against a reference on the same section
//      (another run, or a simulated response on the measured road), when one
//      is given: refine_position(...) in position_refine.hpp;
//   4. several runs averaged on a common grid: average_runs(runs).
//
// The low-pass comes before the refinement so that content above the
// cut-off does not set the correlation peaks; the refinement is a smooth
// resampling of sub-decimetre size (slope ~1e-4), which commutes with the
// filter to that order, so the result is the study's "refine, then
// low-pass". The reference is used as given (filter it the same way with
// lowpass_wavenumber when it is not already).
//
// Example (one section, five runs, refined onto the simulated response):
//
//   PositionOptions o;                      // degree 2, dx 1 cm, 2 cycles/m
//   o.refine.window = 20; o.refine.max_lag = 0.5; o.refine.degree = 5;
//   DistanceSeries sim{x_sim, seat_az_sim, 0};  // any increasing x
//   std::vector<PositionSeries> runs;
//   for (const auto& [run, marks] : measured)
//     runs.push_back(measured_to_position(run, marks, o, &sim));
//   const RunAverage mean = average_runs(runs);  // on the first run's dx
//   // runs[k].refinement->windows, ->rms_residual: per-run diagnostics
//
// Units: t in s, x and dx in m, wavenumbers in cycles/m, values in the
// signal's own unit (m/s² for accelerations). Pure functions: arrays in,
// numbers out; bad input throws InputError.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "roughride/signal/position_refine.hpp"
#include "roughride/signal/resample.hpp"

namespace roughride {

// One measured channel of one run on its time base.
struct TimeRun {
  std::vector<double> t;      // s, increasing
  std::vector<double> value;  // the channel at t
};

// Timing marks of the run: distance x (m) known at time t (s).
struct TimingMarks {
  std::vector<double> t;  // s
  std::vector<double> x;  // m
};

struct PositionOptions {
  int degree = 2;                   // t → x polynomial; needs more marks than this
  double dx = 0.01;                 // m, output grid step (0: mean distance per sample)
  double lowpass_wavenumber = 2.0;  // cycles/m (0: no low-pass)
  int lowpass_order = 4;            // Butterworth order per pass (twice that in magnitude)
  RefineOptions refine;             // used only when a reference is given
};

struct PositionSeries {
  DistanceSeries series;        // the run at position: uniform x (m), value, dx
  DistanceFit fit;              // the t → x polynomial and its residuals at the marks
  double lowpass_wavenumber = 0;  // cycles/m applied (0: none)
  int lowpass_order = 0;
  // Diagnostics of the refinement (per-window lags, correlations, shift
  // polynomial, residuals) when a reference was given; its `series` is
  // moved into `series` above and left empty here.
  std::optional<PositionRefinement> refinement;
};

// The whole pipeline for one run of one section. reference: null for no
// refinement (steps 1–2 only). Throws InputError for too few marks, a fit
// whose distance stops increasing, a cut-off at or above the Nyquist
// wavenumber 1/(2 dx), and (options.refine.require) a run that does not
// correlate with the reference.
PositionSeries measured_to_position(const TimeRun& run, const TimingMarks& marks,
                                    const PositionOptions& options = {},
                                    const DistanceSeries* reference = nullptr);

// Mean and sample standard deviation of several runs of the same section on
// a common distance grid of `step` m (0: the first run's dx) over the span all
// runs cover (average_runs in resample.hpp). Throws InputError for no runs or
// runs that do not overlap.
RunAverage average_runs(const std::vector<PositionSeries>& runs, double step = 0);

}  // namespace roughride
