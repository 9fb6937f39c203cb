#include "roughride/road/iri.hpp"

#include <fmt/format.h>

#include <iostream>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <algorithm>
#include <cmath>

#include "roughride/error.hpp"
#include "roughride/limits.hpp"
#include "roughride/warnings.hpp"

namespace roughride {
namespace {

std::size_t base_samples(double dx, const IriOptions& o) {
  // ASTM E1926: k = max(1, nint(base/dx)); with dx >= base there is no smoothing.
  return std::max<std::size_t>(1, std::size_t(std::llround(o.base_length / dx)));
}

// The interval and options any IRI needs, before a count is formed from
// them: the golden car responds to wavelengths of about 1.3 to 30 m, which
// a profile sampled more coarsely than kMaxIriInterval cannot show (ASTM
// E1926 asks for 300 mm or less; 1 m is the bound past which no verdict is
// given), and an interval so fine that the start spans more samples than an
// array may hold would overflow the counts below.
void check_interval(double dx, const IriOptions& o) {
  if (!(dx > 0)) throw InputError("", 0, "dx", "sample interval must be positive");
  if (!(o.speed > 0)) throw InputError("", 0, "speed", "IRI speed must be positive");
  if (!(dx <= kMaxIriInterval))
    throw InputError("", 0, "dx",
                     fmt::format("a sample interval of {:g} m is too coarse for the IRI: the golden car responds to "
                                 "wavelengths of 1.3 to 30 m, which need an interval of at most {:g} m (ASTM E1926 "
                                 "asks for 0.3 m or less)", dx, kMaxIriInterval));
  check_sample_count(std::max(o.init_length, o.base_length) / dx,
                     fmt::format("the IRI's {:g} m start at an interval of {:g} m", o.init_length, dx), "", 0, "dx");
}

void check_inputs(std::size_t n, double dx, const IriOptions& o) {
  check_interval(dx, o);
  const std::size_t k = base_samples(dx, o);
  if (n < k + 1)
    throw InputError("", 0, "profile",
                     fmt::format("{} samples at {:.6g} m are too few for the IRI (need at least {})", n, dx, k + 1));
}

// Runs the golden car over the slopes of elevation series y(i), i < n, and
// calls sink(i, rectified slope) for each slope interval i. The smoothed
// slope over the base k·dx is (y[i+k] − y[i])/(k·dx): the slope of the
// k-sample moving average, without forming it. Template so the elevation
// accessor (one track, or the mean of two) inlines into the hot loop.
template <class Y, class Sink>
void run_golden_car(std::size_t n, const Y& y, double dx, const IriOptions& o, Sink&& sink) {
  check_inputs(n, dx, o);
  const GoldenCarDiscrete m = golden_car_discrete(dx, o);
  const std::size_t k = base_samples(dx, o);
  const double inv_base = 1.0 / (double(k) * dx);
  // Both masses start at the mean slope of the first init_length m, at rest
  // relative to each other (ASTM E1926 §8).
  std::size_t i11 = std::size_t(std::llround(o.init_length / dx));
  i11 = std::clamp<std::size_t>(i11, 1, n - 1);
  const double init = (y(i11) - y(0)) / (double(i11) * dx);
  double z1 = init, z2 = 0.0, z3 = init, z4 = 0.0;
  const double s00 = m.st[0][0], s01 = m.st[0][1], s02 = m.st[0][2], s03 = m.st[0][3];
  const double s10 = m.st[1][0], s11 = m.st[1][1], s12 = m.st[1][2], s13 = m.st[1][3];
  const double s20 = m.st[2][0], s21 = m.st[2][1], s22 = m.st[2][2], s23 = m.st[2][3];
  const double s30 = m.st[3][0], s31 = m.st[3][1], s32 = m.st[3][2], s33 = m.st[3][3];
  const double p0 = m.pr[0], p1 = m.pr[1], p2 = m.pr[2], p3 = m.pr[3];
  const std::size_t slopes = n - k;
  for (std::size_t i = 0; i < slopes; ++i) {
    const double u = (y(i + k) - y(i)) * inv_base;
    const double n1 = s00 * z1 + s01 * z2 + s02 * z3 + s03 * z4 + p0 * u;
    const double n2 = s10 * z1 + s11 * z2 + s12 * z3 + s13 * z4 + p1 * u;
    const double n3 = s20 * z1 + s21 * z2 + s22 * z3 + s23 * z4 + p2 * u;
    const double n4 = s30 * z1 + s31 * z2 + s32 * z3 + s33 * z4 + p3 * u;
    z1 = n1;
    z2 = n2;
    z3 = n3;
    z4 = n4;
    sink(i, std::abs(z1 - z3));
  }
}

template <class Y>
double iri_of(std::size_t n, const Y& y, double dx, const IriOptions& o) {
  double sum = 0;
  std::size_t count = 0;
  run_golden_car(n, y, dx, o, [&](std::size_t, double rs) {
    sum += rs;
    ++count;
  });
  return 1000.0 * sum / double(count);  // m/m -> m/km
}

template <class Y>
std::vector<IriSegment> segments_of(std::size_t n, const Y& y, double dx, double segment_length, double x0,
                                    const IriOptions& o) {
  if (!(segment_length > 0)) throw InputError("", 0, "segment", "segment length must be positive");
  const std::size_t per = std::max<std::size_t>(1, std::size_t(std::llround(segment_length / dx)));
  std::vector<double> sums;
  std::vector<std::size_t> counts;
  run_golden_car(n, y, dx, o, [&](std::size_t i, double rs) {
    const std::size_t s = i / per;
    if (s >= sums.size()) {
      sums.resize(s + 1, 0.0);
      counts.resize(s + 1, 0);
    }
    sums[s] += rs;
    ++counts[s];
  });
  std::vector<IriSegment> out;
  for (std::size_t s = 0; s < sums.size(); ++s) {
    if (counts[s] == 0) continue;
    IriSegment seg;
    seg.start_m = x0 + double(s * per) * dx;
    seg.end_m = x0 + double(std::min((s + 1) * per, n - 1)) * dx;
    seg.iri = 1000.0 * sums[s] / double(counts[s]);
    out.push_back(seg);
  }
  return out;
}

void check_track(const RoadProfile& road, int track) {
  if (track < 0 || std::size_t(track) >= road.tracks.size())
    throw InputError(road.source, 0, "track", fmt::format("no track {} in the profile", track));
}

void check_pair(const RoadProfile& road) {
  if (road.tracks.size() != 2 || road.tracks[0].size() != road.tracks[1].size())
    throw InputError(road.source, 0, "tracks", "MRI and HRI need two tracks of equal length");
}

}  // namespace

GoldenCarDiscrete golden_car_discrete(double dx, const IriOptions& o) {
  const GoldenCar& c = o.car;
  // States [zs, zs_dot, zu, zu_dot] differentiated once in x (so they are
  // slopes), driven by the profile slope; time step dt = dx/v.
  Eigen::Matrix<double, 5, 5> a = Eigen::Matrix<double, 5, 5>::Zero();
  a(0, 1) = 1.0;
  a(1, 0) = -c.ks;
  a(1, 1) = -c.cs;
  a(1, 2) = c.ks;
  a(1, 3) = c.cs;
  a(2, 3) = 1.0;
  a(3, 0) = c.ks / c.mu;
  a(3, 1) = c.cs / c.mu;
  a(3, 2) = -(c.ks + c.kt) / c.mu;
  a(3, 3) = -c.cs / c.mu;
  a(3, 4) = c.kt / c.mu;  // input column B
  // exp of the augmented matrix [[A, B], [0, 0]]·dt gives the state
  // transition and the zero-order-hold input vector in one go, without A⁻¹.
  const Eigen::Matrix<double, 5, 5> e = (a * (dx / o.speed)).exp();
  GoldenCarDiscrete m{};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) m.st[i][j] = e(i, j);
    m.pr[i] = e(i, 4);
  }
  return m;
}

double iri(std::span<const double> z, double dx, const IriOptions& options) {
  const double* p = z.data();
  return iri_of(z.size(), [p](std::size_t i) { return p[i]; }, dx, options);
}

double iri(const RoadProfile& road, int track, const IriOptions& options) {
  check_track(road, track);
  // Once per profile (track 0): the verdict of a profile shorter than the
  // initialisation length depends on how its first metres are taken.
  if (track == 0 && road.samples() > 1 && road.length() < options.init_length)
    warn(fmt::format(
        "{}: the profile is {:g} m long, shorter than the IRI initialisation length {:g} m; "
        "its IRI depends on how the golden car is started",
        road.source, road.length(), options.init_length));
  try {
    return iri(road.tracks[std::size_t(track)], road.dx, options);
  } catch (const InputError& e) {
    // Name the profile: the span overload does not know where it came from.
    if (!e.file().empty()) throw;
    throw InputError(road.source, e.line(), e.field(), e.detail());
  }
}

double hri(const RoadProfile& road, const IriOptions& options) {
  check_pair(road);
  const double* l = road.tracks[0].data();
  const double* r = road.tracks[1].data();
  return iri_of(road.samples(), [l, r](std::size_t i) { return 0.5 * (l[i] + r[i]); }, road.dx, options);
}

double mri(const RoadProfile& road, const IriOptions& options) {
  check_pair(road);
  return 0.5 * (iri(road, 0, options) + iri(road, 1, options));
}

std::vector<IriSegment> iri_segments(std::span<const double> z, double dx, double segment_length, double x0,
                                     const IriOptions& options) {
  const double* p = z.data();
  return segments_of(z.size(), [p](std::size_t i) { return p[i]; }, dx, segment_length, x0, options);
}

std::vector<IriSegment> iri_segments(const RoadProfile& road, int track, double segment_length,
                                     const IriOptions& options) {
  check_track(road, track);
  if (track == 0 && segment_length > 0 && segment_length < options.init_length)
    warn(fmt::format(
        "{}: IRI segments of {:g} m are shorter than the initialisation length {:g} m",
        road.source, segment_length, options.init_length));
  auto segs = iri_segments(road.tracks[std::size_t(track)], road.dx, segment_length, road.x0, options);
  if (track == 0 && segs.size() > 1 && segment_length >= options.init_length &&
      segs.back().end_m - segs.back().start_m < options.init_length)
    warn(fmt::format(
        "{}: the last IRI segment ({:g}..{:g} m) is shorter than the initialisation length "
        "{:g} m",
        road.source, segs.back().start_m, segs.back().end_m, options.init_length));
  return segs;
}

std::vector<IriSegment> hri_segments(const RoadProfile& road, double segment_length, const IriOptions& options) {
  check_pair(road);
  const double* l = road.tracks[0].data();
  const double* r = road.tracks[1].data();
  return segments_of(road.samples(), [l, r](std::size_t i) { return 0.5 * (l[i] + r[i]); }, road.dx,
                     segment_length, road.x0, options);
}

IriStream::IriStream(double dx, double segment_length, double x0, const IriOptions& options)
    : dx_(dx), x0_(x0), o_(options) {
  // The ring holds the samples of the 11 m start (or of the moving-average
  // base): sized by the interval, so bounded before it is made.
  check_interval(dx, o_);
  if (segment_length > 0)
    check_sample_count(segment_length / dx, fmt::format("IRI segments of {:g} m at {:g} m", segment_length, dx), "", 0,
                       "segment");
  m_ = golden_car_discrete(dx, o_);
  k_ = base_samples(dx, o_);
  per_ = segment_length > 0 ? std::max<std::size_t>(1, std::size_t(std::llround(segment_length / dx))) : 0;
  i11_ = std::max<std::size_t>(1, std::size_t(std::llround(o_.init_length / dx)));
  pending_.assign(std::max(i11_, k_) + 1, 0.0);
}

void IriStream::start(std::size_t i11) {
  const double init = (at(i11) - at(0)) / (double(i11) * dx_);
  z_[0] = init;
  z_[1] = 0.0;
  z_[2] = init;
  z_[3] = 0.0;
  started_ = true;
}

// The slopes whose far end has arrived, as run_golden_car steps them.
void IriStream::advance() {
  const double inv_base = 1.0 / (double(k_) * dx_);
  while (next_slope_ + k_ < n_) {
    const double u = (at(next_slope_ + k_) - at(next_slope_)) * inv_base;
    double n[4];
    for (int r = 0; r < 4; ++r)
      n[r] = m_.st[r][0] * z_[0] + m_.st[r][1] * z_[1] + m_.st[r][2] * z_[2] + m_.st[r][3] * z_[3] + m_.pr[r] * u;
    for (int r = 0; r < 4; ++r) z_[r] = n[r];
    const double rs = std::abs(z_[0] - z_[2]);
    if (per_ > 0 && next_slope_ / per_ != segment_ && segment_count_ > 0) {
      segments_.push_back({x0_ + double(segment_ * per_) * dx_, x0_ + double((segment_ + 1) * per_) * dx_,
                           1000.0 * segment_sum_ / double(segment_count_)});
      segment_sum_ = 0;
      segment_count_ = 0;
    }
    if (per_ > 0) segment_ = next_slope_ / per_;
    segment_sum_ += rs;
    ++segment_count_;
    sum_ += rs;
    ++count_;
    ++next_slope_;
  }
}

void IriStream::push(double z) {
  pending_[n_ % pending_.size()] = z;
  ++n_;
  if (!started_) {
    if (n_ < i11_ + 1) return;
    start(i11_);
  }
  advance();
}

std::vector<IriSegment> IriStream::finish() {
  check_inputs(n_, dx_, o_);
  if (!started_) {
    start(std::clamp<std::size_t>(i11_, 1, n_ - 1));
    advance();
  }
  total_ = 1000.0 * sum_ / double(count_);
  if (per_ > 0 && segment_count_ > 0)
    segments_.push_back({x0_ + double(segment_ * per_) * dx_,
                         x0_ + double(std::min((segment_ + 1) * per_, n_ - 1)) * dx_,
                         1000.0 * segment_sum_ / double(segment_count_)});
  return segments_;
}

}  // namespace roughride
