// International Roughness Index per ASTM E1926: the golden
// quarter car driven at 80 km/h over the profile, smoothed by a
// 250 mm moving average where the sample interval is shorter, with the exact
// discrete state transition over one sample interval.
// Implementation: src/roughride/road/iri.cpp.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "roughride/road/profile.hpp"

namespace roughride {

// Golden car, per unit sprung mass (ASTM E1926).
struct GoldenCar {
  double kt = 653.0;  // tyre stiffness / ms, 1/s²
  double ks = 63.3;   // suspension stiffness / ms, 1/s²
  double cs = 6.0;    // suspension damping / ms, 1/s
  double mu = 0.15;   // unsprung / sprung mass ratio, -
};

// The coarsest sample interval an IRI is computed from, m.
constexpr double kMaxIriInterval = 1.0;

struct IriOptions {
  double speed = 80.0 / 3.6;     // m/s, the reference speed
  double base_length = 0.25;     // m, moving-average base (ASTM: 250 mm)
  double init_length = 11.0;     // m, distance whose mean slope initialises both masses
  GoldenCar car;
};

// IRI of one elevation series (m, uniform interval dx in m), in m/km (= mm/m).
// Works on the samples in place. The moving average spans
// k = max(1, round(base_length/dx)) samples, so it only acts when dx is
// shorter than the base (ASTM E1926's integer rule). Throws InputError when
// the series is shorter than k + 1 samples, or dx exceeds kMaxIriInterval:
// the golden car responds to wavelengths of about 1.3 to 30 m, which a
// coarser profile cannot show (ASTM E1926 asks for 300 mm or less).
double iri(std::span<const double> z, double dx, const IriOptions& options = {});

// IRI of track `track` (index into road.tracks), m/km.
double iri(const RoadProfile& road, int track, const IriOptions& options = {});

// Half-car Roughness Index: the IRI of the point-by-point mean of the two
// tracks, computed without forming the mean profile. m/km.
double hri(const RoadProfile& road, const IriOptions& options = {});

// Mean of the left and right IRI, m/km.
double mri(const RoadProfile& road, const IriOptions& options = {});

struct IriSegment {
  double start_m = 0;  // m, distance of the segment start (profile coordinates: x0 + ...)
  double end_m = 0;    // m
  double iri = 0;      // m/km
};

// IRI per consecutive segment of `segment_length` m: one continuous run of
// the golden car over the whole series (initialised once, as ASTM E1926
// reports intervals), the rectified slope averaged per segment. The last
// segment may be shorter; one shorter than a sample interval is dropped.
std::vector<IriSegment> iri_segments(std::span<const double> z, double dx, double segment_length,
                                     double x0 = 0.0, const IriOptions& options = {});
std::vector<IriSegment> iri_segments(const RoadProfile& road, int track, double segment_length,
                                     const IriOptions& options = {});
// Segments of the HRI (mean of two tracks).
std::vector<IriSegment> hri_segments(const RoadProfile& road, double segment_length,
                                     const IriOptions& options = {});

// Discrete golden-car model used by iri(): state [zs', zs_dot', zu', zu_dot']
// (x-derivatives of the displacements, driven by the profile slope), with
// state transition ST = exp(A·dx/v) and input vector PR over one interval of
// constant slope. Exposed for tests and for the simulator's cross-checks.
struct GoldenCarDiscrete {
  double st[4][4];
  double pr[4];
};
GoldenCarDiscrete golden_car_discrete(double dx, const IriOptions& options = {});

// The golden car over a stream of elevations, one sample at a time: the same
// numbers as iri_segments() and iri() on the whole series, in memory bounded
// by the initialisation length (the first init_length m are held back to
// start both masses at their mean slope) and the moving-average base. For
// profiles that are made as they are read (the road estimator's posterior
// draws) and never stored.
class IriStream {
 public:
  // segment_length ≤ 0: the whole-series IRI only.
  IriStream(double dx, double segment_length, double x0 = 0.0, const IriOptions& options = {});
  void push(double z);
  // Ends the series: the segments (as iri_segments) and, by total(), the
  // whole series' IRI. Throws InputError as iri() for too short a series.
  std::vector<IriSegment> finish();
  double total() const { return total_; }  // m/km, after finish()

 private:
  void start(std::size_t i11);
  void advance();
  double dx_, x0_;
  IriOptions o_;
  GoldenCarDiscrete m_;
  double at(std::size_t i) const { return pending_[i % pending_.size()]; }
  std::size_t k_ = 1, per_ = 0, i11_ = 1, n_ = 0, next_slope_ = 0;
  // The elevations still needed (the first i11 + 1 before the start, then
  // the moving-average base), element i at i mod size: a ring, sized once.
  std::vector<double> pending_;
  bool started_ = false;
  double z_[4] = {0, 0, 0, 0};
  double sum_ = 0, segment_sum_ = 0, total_ = 0;
  std::size_t count_ = 0, segment_count_ = 0, segment_ = 0;
  std::vector<IriSegment> segments_;
};

}  // namespace roughride
