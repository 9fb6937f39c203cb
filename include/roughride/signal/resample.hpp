// Changing a signal's base: linear interpolation onto new abscissae,
// resampling to another rate, conversion from time to distance through a
// polynomial fitted to timing marks, and the average of several aligned runs.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace roughride {

// Values of the piecewise-linear interpolant of (t, x) at t_new; t strictly
// increasing, t_new in any order; outside [t.front(), t.back()] the end
// values are held.
std::vector<double> interpolate_linear(std::span<const double> t, std::span<const double> x,
                                       std::span<const double> t_new);

// Resamples a uniformly sampled signal (fs Hz) to fs_new Hz over the same
// time span, first sample at the same time. Downsampling first low-passes at
// 0.45·fs_new (zero-phase 8th-order Butterworth, 16th after both passes:
// −60 dB by 0.7·fs_new) so nothing above the new Nyquist folds back; then
// linear interpolation between the samples.
std::vector<double> resample(std::span<const double> x, double fs, double fs_new, bool antialias = true);

// Distance along the road as a polynomial in time, least-squares through
// timing marks (distance known at given times). Time is centred and scaled
// internally so high degrees stay well conditioned.
struct DistanceFit {
  int degree = 0;
  std::vector<double> coefficients;  // in u = (t − t_mid)/t_scale, ascending powers
  double t_mid = 0, t_scale = 1;     // s
  double rms_residual = 0;           // m, at the marks
  double max_residual = 0;           // m
  double distance(double t) const;   // m
  double speed(double t) const;      // m/s
};
// Needs more marks than `degree`. Throws InputError otherwise.
DistanceFit fit_distance_polynomial(std::span<const double> t_marks, std::span<const double> x_marks,
                                    int degree = 2);

// A signal on a uniform distance grid.
struct DistanceSeries {
  std::vector<double> x;      // m, uniform, step dx
  std::vector<double> value;  // the signal at x
  double dx = 0;
};
// Maps each sample time to distance with the fit, then interpolates linearly
// onto a uniform grid of step dx (m; 0 = the mean distance per sample). The
// fitted distance must increase over the record (InputError where the vehicle
// appears to stop or reverse).
DistanceSeries time_to_distance(std::span<const double> t, std::span<const double> values,
                                const DistanceFit& fit, double dx = 0.0);

// Rows of a table whose abscissa (time in s or distance in m, strictly
// increasing) lies in [from, to]: rows first .. last − 1. InputError (field
// "axis", the 1-based row in the message) where the abscissa does not
// increase; an empty range (first == last) where nothing lies inside.
struct RowRange {
  std::size_t first = 0, last = 0;
  std::size_t size() const { return last - first; }
};
RowRange crop_rows(std::span<const double> axis, double from, double to);

// Columns sampled at `axis` interpolated linearly onto `onto` (another
// file's abscissa, time in s or distance in m), both strictly increasing.
// Where `onto` leaves [axis.front(), axis.back()] InputError, field "range"
// (no extrapolation: held end values would pass for data), unless crop: then
// only the rows of `onto` inside are kept. InputError field "axis" or "onto"
// (the 1-based row in the message) where one does not increase.
struct ResampledColumns {
  RowRange rows;                             // the rows of `onto` kept
  std::vector<std::vector<double>> columns;  // each column at onto[rows.first .. rows.last − 1]
};
ResampledColumns resample_onto(std::span<const double> axis, const std::vector<std::span<const double>>& columns,
                               std::span<const double> onto, bool crop = false);

// Mean and spread of several runs of the same test.
struct RunAverage {
  std::vector<double> axis;  // common abscissa (t or x)
  std::vector<double> mean;
  std::vector<double> std;   // sample standard deviation across runs (0 for one run)
  std::size_t runs = 0;
};
// Runs given as (abscissa, values) pairs, abscissa increasing (time or
// distance, already aligned: the same event at the same abscissa). Each run
// is interpolated onto a common grid of `step` over the range all runs cover.
RunAverage average_runs(const std::vector<std::vector<double>>& axes,
                        const std::vector<std::vector<double>>& values, double step);

}  // namespace roughride
