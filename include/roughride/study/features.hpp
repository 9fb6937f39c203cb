// The response to each road feature added to a road (--add bump:…,
// pothole:…, step:…, ramp:…, markers:…): the window of the run in which the
// vehicle meets it — from the front tyre reaching its start until the last
// tyre has left its end, plus a settling time — and the peak responses in
// that window. One accumulator for `simulate` and `impact`, fed the run's
// samples in order (or pieces of it, merged).
#pragma once

#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "roughride/model/model.hpp"

namespace roughride {

struct FeatureWindow {
  std::string spec;                 // as given to --add
  double start_m = 0, end_m = 0;    // m, the feature on the profile (x column)
  double from_m = 0, to_m = 0;      // m, the front tyre's position over the window
};

// Windows of the features among `specs` that have an extent (leadin and
// leadout have none): to_m = end_m + the model's longest tyre offset +
// settle_s·speed (speed in m/s; 0 for a standing run gives no settling).
std::vector<FeatureWindow> feature_windows(const Model& model, std::span<const std::string> specs, double speed,
                                           double settle_s = 1.0);

// Peak values of some signals (channels, tyre loads) inside each window.
struct FeaturePeaks {
  FeatureWindow window;
  double t_from = std::numeric_limits<double>::infinity(), t_to = -std::numeric_limits<double>::infinity();  // s
  std::vector<double> max, min;  // per signal; ±inf where no sample fell in the window
  std::size_t samples = 0;
};

class FeaturePeakAccumulator {
 public:
  FeaturePeakAccumulator(std::vector<FeatureWindow> windows, std::size_t signals);
  // One sample at time t (s) with the front tyre at x (m, profile).
  void add(double t, double x, std::span<const double> values);
  void merge(const FeaturePeakAccumulator& later);
  const std::vector<FeaturePeaks>& peaks() const { return peaks_; }
  bool empty() const { return peaks_.empty(); }

 private:
  std::vector<FeaturePeaks> peaks_;
};

}  // namespace roughride
