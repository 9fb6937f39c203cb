#include "roughride/solve/motion.hpp"

#include <algorithm>
#include <cmath>

#include "roughride/solve/forces.hpp"

namespace roughride {

SketchMotionRecorder::SketchMotionRecorder(const Model& model, double rate_hz, std::size_t expected_samples,
                                           std::size_t max_frames)
    : model_(model) {
  motion_.points = model.sketch_points.size();
  motion_.tires = model.tires.size();
  motion_.decimation = std::max<std::size_t>(1, (expected_samples + std::max<std::size_t>(1, max_frames) - 1) /
                                                    std::max<std::size_t>(1, max_frames));
  motion_.frame_rate_hz = rate_hz / double(motion_.decimation);
  rows_ = model.sketch_rows * model.coordinate_map;
  // The frames the run will give, reserved once: nothing grows per sample.
  const std::size_t frames = expected_samples / motion_.decimation + 2;
  motion_.t.reserve(frames);
  motion_.x.reserve(frames);
  motion_.displacement.reserve(frames * 3 * motion_.points);
  motion_.road.reserve(frames * motion_.tires);
  dz_.resize(model.dof());
  d_.resize(rows_.rows());
}

DetailedSampleSink SketchMotionRecorder::sink(SampleSink next) {
  return [this, next = std::move(next)](double t, double x, std::span<const double> v, const Workspace& ws) {
    if (next) next(t, x, v);
    record(t, x, v, ws);
  };
}

void SketchMotionRecorder::record(double t, double x, std::span<const double> values, const Workspace& ws) {
  if (sample_++ % motion_.decimation != 0) return;
  motion_.channels = values.size();
  motion_.t.push_back(t);
  motion_.x.push_back(x);
  dz_ = ws.state.head(model_.dof()) - model_.static_state.z;
  d_.noalias() = rows_ * dz_;
  motion_.displacement.insert(motion_.displacement.end(), d_.data(), d_.data() + d_.size());
  for (std::size_t i = 0; i < motion_.tires; ++i) motion_.road.push_back(ws.road_elevation[Eigen::Index(i)]);
  motion_.values.insert(motion_.values.end(), values.begin(), values.end());
}

}  // namespace roughride
