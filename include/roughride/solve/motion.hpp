// The motion of a model during a run, for drawing and animating it: each
// sketch point's displacement (Model::sketch_points, the points mode shapes
// are drawn with), the road under each tyre and the reported channels,
// recorded at every n-th output sample so that a long run stays a few
// thousand frames. Implementation: src/roughride/solve/motion.cpp.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "roughride/model/model.hpp"
#include "roughride/solve/simulate.hpp"

namespace roughride {

struct SketchMotion {
  std::size_t points = 0, tires = 0, channels = 0;
  double frame_rate_hz = 0;      // frames per second of simulated time
  std::size_t decimation = 1;    // one frame every `decimation` output samples
  std::vector<double> t, x;      // s, m (front tyre's distance) per frame
  // frames × points × 3 (x, y, z), m: the small-motion displacement
  // sketch_rows · N · (z − z_static) of each point from its rest position.
  std::vector<double> displacement;
  std::vector<double> road;      // frames × tyres, m: the road under each tyre (its contact's elevation)
  std::vector<double> values;    // frames × channels: the reported channels (SI)
};

// Records SketchMotion from a run's detailed samples: at most `max_frames`
// frames for a run of about `expected_samples` output samples (the
// decimation fixed up front; a longer run gets more frames). Use `sink()`
// as the run's DetailedSampleSink; `next` (if any) still sees every sample.
class SketchMotionRecorder {
 public:
  SketchMotionRecorder(const Model& model, double rate_hz, std::size_t expected_samples, std::size_t max_frames);
  DetailedSampleSink sink(SampleSink next = {});
  // One output sample (a DetailedSampleSink's arguments).
  void record(double t, double x, std::span<const double> values, const Workspace& ws);
  const SketchMotion& motion() const { return motion_; }
  SketchMotion take() { return std::move(motion_); }

 private:
  const Model& model_;
  SketchMotion motion_;
  std::size_t sample_ = 0;
  Eigen::MatrixXd rows_;   // (3·points) × independent coordinates: sketch_rows · N
  Eigen::VectorXd dz_, d_;
};

}  // namespace roughride
