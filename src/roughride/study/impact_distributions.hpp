// The distributions behind an impact report's figures, accumulated beside
// the run's figures (assess_impact): the seat's Welch spectra per axis, the
// tyre-load histograms, the road's PSD and the worst segment's excerpt.
// Private to study/impact.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "roughride/model/model.hpp"
#include "roughride/road/profile.hpp"
#include "roughride/signal/spectrum.hpp"
#include "roughride/solve/simulate.hpp"
#include "roughride/study/impact.hpp"
#include "roughride/solve/forces.hpp"

namespace roughride::detail {

// One piece's accumulations (or the whole run's, after merging in road
// order): a Welch PSD per seat axis and a histogram of P/P_static per tyre.
class DistributionAccumulators {
 public:
  // axes: how many seat axes are accumulated; segment: the Welch segment
  // length in samples (0: no spectra, the run is too short).
  DistributionAccumulators(std::size_t axes, double rate_hz, std::size_t segment, std::span<const double> static_loads);
  // One output sample: the seat axes' accelerations (in the order given to
  // add, one per axis) and the tyre loads (N).
  void add(std::span<const double> seat, std::span<const double> loads);
  void merge(const DistributionAccumulators& later);

  std::vector<WelchAccumulator> seat;
  std::vector<double> static_loads;
  std::vector<std::vector<double>> counts;  // per tyre, kLoadBins + 1 (the last: above the last edge)
};

// The Welch segment for a run whose shortest piece has `samples` output
// samples at `rate_hz`: the power of two nearest below 16 s and the piece
// (0 when fewer than 64 samples).
std::size_t seat_psd_segment(std::size_t samples, double rate_hz);

// The histograms' edges of P/P_static: 0 to 3 in steps of 0.02.
std::vector<double> load_ratio_edges();

// The spectra and histograms of the whole run into `out`: per seat axis in
// `axes` (axis name, channel name, weighting), the road's PSD per track.
struct SeatAxisInfo {
  std::string axis, channel;
  Weighting weighting;
};
void finish_distributions(ImpactDistributions& out, const DistributionAccumulators& acc,
                          std::span<const SeatAxisInfo> axes, const Model& model, const RoadProfile& road);

// The worst segment's excerpt (ImpactDistributions::worst_segment …):
// simulated again from `lead_in_s` before the segment's start at constant
// speed (from the run's start otherwise), its first ≤ 10 s kept. seat_z:
// the model channel of the seat's vertical acceleration; tire: the tyre
// whose load and road are drawn. A rig run gets none.
void worst_segment_excerpt(ImpactDistributions& out, const Model& model, const RoadContact& contact,
                           const RoadProfile& road, const SimulationOptions& opt, double segment_start_m,
                           double segment_end_m, double lead_in_s, int seat_z, std::size_t tire);

}  // namespace roughride::detail
