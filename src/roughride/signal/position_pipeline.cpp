// Measured runs to position along a section (position_pipeline.hpp).
#include "roughride/signal/position_pipeline.hpp"

#include "roughride/error.hpp"
#include "roughride/signal/filter.hpp"

namespace roughride {

PositionSeries measured_to_position(const TimeRun& run, const TimingMarks& marks, const PositionOptions& o,
                                    const DistanceSeries* reference) {
  if (run.t.size() != run.value.size()) throw InputError("", 0, "run", "times and values differ in length");
  if (!(o.dx >= 0)) throw InputError("", 0, "dx", "distance step must be positive (0: mean per sample)");
  if (!(o.lowpass_wavenumber >= 0))
    throw InputError("", 0, "lowpass_wavenumber", "cut-off wavenumber must be positive (0: no low-pass)");
  PositionSeries out;
  out.fit = fit_distance_polynomial(marks.t, marks.x, o.degree);
  out.series = time_to_distance(run.t, run.value, out.fit, o.dx);
  if (o.lowpass_wavenumber > 0) {
    out.series.value = lowpass_wavenumber(out.series.value, out.series.dx, o.lowpass_wavenumber, o.lowpass_order);
    out.lowpass_wavenumber = o.lowpass_wavenumber;
    out.lowpass_order = o.lowpass_order;
  }
  if (reference) {
    PositionRefinement r = refine_position(out.series, *reference, o.refine);
    out.series = std::move(r.series);
    r.series = {};
    out.refinement = std::move(r);
  }
  return out;
}

RunAverage average_runs(const std::vector<PositionSeries>& runs, double step) {
  if (runs.empty()) throw InputError("", 0, "runs", "no runs to average");
  std::vector<std::vector<double>> axes, values;
  for (const auto& r : runs) {
    axes.push_back(r.series.x);
    values.push_back(r.series.value);
  }
  return average_runs(axes, values, step > 0 ? step : runs.front().series.dx);
}

}  // namespace roughride
