// Tandem-cam enveloping: cams resting on a polyline profile and the
// effective road they give (include/roughride/tire/enveloping.hpp).
#include "roughride/tire/enveloping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "roughride/error.hpp"

namespace roughride {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The cam's lower contour as its rise g(u) above its lowest point at a
// horizontal offset u from its centre line, |u| ≤ a:
//   g(u) = b·(1 − (1 − t^c)^(1/c)),  t = |u|/a,
// its slope g'(u) = sign(u)·(b/a)·(t/(1 − t^c)^(1/c))^(c−1) (infinite at the
// cam's ends), and the inverse of the slope: with q = (|m|·a/b)^(1/(c−1)),
// t = q/(1 + q^c)^(1/c). For c > 1, g is convex.
struct CamShape {
  double a, b, c;

  double rise(double u) const {
    const double t = std::min(std::abs(u) / a, 1.0);
    const double p = std::pow(t, c);
    return -b * std::expm1(std::log1p(-p) / c);  // b·(1 − (1 − p)^(1/c)) without cancellation
  }
  double rise_slope(double u) const {
    const double t = std::abs(u) / a;
    if (t >= 1) return u > 0 ? kInf : -kInf;
    const double v = (b / a) * std::pow(t / std::pow(1 - std::pow(t, c), 1 / c), c - 1);
    return u < 0 ? -v : v;
  }
  double where_slope(double m) const {
    const double q = std::pow(std::abs(m) * a / b, 1 / (c - 1));
    double t;
    if (!std::isfinite(q)) t = 1;
    else if (q <= 1) t = q / std::pow(1 + std::pow(q, c), 1 / c);
    else t = 1 / std::pow(1 + std::pow(q, -c), 1 / c);
    return m < 0 ? -a * t : a * t;
  }
};

CamShape shape_of(const TandemCamParameters& p) { return {p.half_length, p.height, p.exponent}; }

inline double elevation(const TrackView& t, long long i) {
  const long long last = (long long)t.n - 1;
  return t.z[std::size_t(std::clamp(i, 0LL, last))] - t.reference;
}

struct Vertex {
  double u, g, gp;  // offset from the cam centre, rise and its slope there (g, gp unused outside)
  bool inside;      // under the cam (|u| ≤ a)
};

// The lowest point's height of a cam resting on the polyline: the maximum
// over the profile under the cam (|u| ≤ a) of z − g(u). On each segment
// z − g is concave, so its maximum is at an end (a vertex, or where the cam's
// end cuts the segment) or where the segment is tangent to the cam,
// g'(u) = m. Vertices i_lo..i_hi lie under the cam; vertex(i) gives them
// (and the outer neighbours i_lo − 1, i_hi + 1, whose u only is used).
template <class VertexAt>
double rest_height(const TrackView& t, const CamShape& s, long long i_lo, long long i_hi, VertexAt vertex) {
  double best = -kInf;
  Vertex v0 = vertex(i_lo - 1);
  for (long long i = i_lo - 1; i <= i_hi; ++i) {
    const Vertex v1 = vertex(i + 1);
    const double z0 = elevation(t, i), z1 = elevation(t, i + 1);
    const double m = (z1 - z0) / t.dx;
    const bool in0 = v0.inside, in1 = v1.inside;
    const double left = in0 ? z0 - v0.g : z0 + m * (-s.a - v0.u) - s.b;
    const double right = in1 ? z1 - v1.g : z0 + m * (s.a - v0.u) - s.b;
    best = std::max({best, left, right});
    const double gp_lo = in0 ? v0.gp : -kInf, gp_hi = in1 ? v1.gp : kInf;
    if (gp_lo < m && m < gp_hi) {
      const double u = std::clamp(s.where_slope(m), std::max(v0.u, -s.a), std::min(v1.u, s.a));
      best = std::max(best, z0 + m * (u - v0.u) - s.rise(u));
    }
    v0 = v1;
  }
  return best;
}

}  // namespace

void validate_tandem_cam(const TandemCamParameters& p) {
  auto bad = [](const std::string& what) { throw InputError("tandem cam: " + what); };
  if (!(p.half_length > 0) || !std::isfinite(p.half_length)) bad("the half-length a_e must be positive");
  if (!(p.height > 0) || !std::isfinite(p.height)) bad("the height b_e must be positive");
  if (!(p.exponent > 1) || !std::isfinite(p.exponent)) bad("the exponent c_e must be above 1 (a convex cam)");
  if (!(p.spacing > 0) || !std::isfinite(p.spacing)) bad("the spacing l_s must be positive");
}

double cam_rest_height(const TrackView& track, double centre, const TandemCamParameters& p) {
  if (track.z == nullptr || track.n == 0 || !(track.dx > 0)) throw InputError("tandem cam: empty track");
  validate_tandem_cam(p);
  const CamShape s = shape_of(p);
  const double dx = track.dx;
  const long long lo = (long long)std::ceil((centre - s.a) / dx), hi = (long long)std::floor((centre + s.a) / dx);
  return rest_height(track, s, lo, hi, [&](long long i) {
    const double u = double(i) * dx - centre;
    return i >= lo && i <= hi ? Vertex{u, s.rise(u), s.rise_slope(u), true} : Vertex{u, 0, 0, false};
  });
}

EffectiveRoadPoint tandem_cam_effective_point(const TrackView& track, double s, const TandemCamParameters& p) {
  const double front = cam_rest_height(track, s + 0.5 * p.spacing, p);
  const double rear = cam_rest_height(track, s - 0.5 * p.spacing, p);
  return {0.5 * (front + rear), std::atan((front - rear) / p.spacing)};
}

EffectiveRoad tandem_cam_effective_road(const TrackView& track, const TandemCamParameters& p) {
  if (track.z == nullptr || track.n == 0 || !(track.dx > 0)) throw InputError("tandem cam: empty track");
  validate_tandem_cam(p);
  const CamShape s = shape_of(p);
  const double dx = track.dx;
  // The cams sit at the same offsets ±l_s/2 from every grid point, so each
  // cam's contour is tabulated once at the vertex offsets k·dx ∓ l_s/2.
  struct Table {
    long long kmin, kmax;
    std::vector<Vertex> v;  // k = kmin − 1 … kmax + 1
  };
  auto tabulate = [&](double offset) {
    Table tab;
    tab.kmin = (long long)std::ceil((offset - s.a) / dx);
    tab.kmax = (long long)std::floor((offset + s.a) / dx);
    for (long long k = tab.kmin - 1; k <= tab.kmax + 1; ++k) {
      const double u = double(k) * dx - offset;
      const bool in = k >= tab.kmin && k <= tab.kmax;
      tab.v.push_back(in ? Vertex{u, s.rise(u), s.rise_slope(u), true} : Vertex{u, 0, 0, false});
    }
    return tab;
  };
  const Table front = tabulate(0.5 * p.spacing), rear = tabulate(-0.5 * p.spacing);
  auto rest = [&](const Table& tab, long long j) {
    return rest_height(track, s, j + tab.kmin, j + tab.kmax,
                       [&](long long i) { return tab.v[std::size_t(i - j - tab.kmin + 1)]; });
  };
  EffectiveRoad out;
  out.dx = dx;
  out.height.resize(track.n);
  out.slope.resize(track.n);
  out.rolling_radius_variation.assign(track.n, 0.0);
  for (std::size_t j = 0; j < track.n; ++j) {
    const double wf = rest(front, (long long)j), wr = rest(rear, (long long)j);
    out.height[j] = 0.5 * (wf + wr);
    out.slope[j] = std::atan((wf - wr) / p.spacing);
  }
  return out;
}

TandemCamParameters tandem_cam_representative_truck() {
  // the tractor-semitrailer study (representative): unloaded radius 0.51 m, contact
  // half-length 0.13 m, cams of order 1.8 spaced 1.1 × the contact length.
  const double r0 = 0.51, contact_length = 2 * 0.13;
  return {r0, r0, 1.8, 1.1 * contact_length};
}

TandemCamParameters tandem_cam_representative_car() {
  // 205/60 R15: r0 = (15·0.0254 + 2·0.6·0.205)/2 = 0.3135 m. Order 1.8 and
  // spacing 0.8 × the contact length: the MF-Swift property-file defaults
  // ELLIPS_ORDER = 1.8, ELLIPS_SHIFT = 0.8. Contact length ≈ 0.14 m at the
  // nominal 4 kN (representative). docs/tires.md.
  const double r0 = 0.3135, contact_length = 0.14;
  return {r0, r0, 1.8, 0.8 * contact_length};
}

TandemCamParameters tandem_cam_tno_car205() {
  // TNO_car205_60R15.tir: r0 = 0.3135 m, F_z0 = 4000 N, C_z = 209651.5 N/m;
  // contact half-length a = r0·(Q_RA2·ρ/r0 + Q_RA1·√(ρ/r0)), ρ = F_z0/C_z.
  const double r0 = 0.3135, rho = 4000 / 209651.5;
  const double a = r0 * (0.7308 * rho / r0 + 0.6715 * std::sqrt(rho / r0));
  return {1.4634 * r0, 0.9551 * r0, 1.5257, 0.8328 * 2 * a};
}

}  // namespace roughride
