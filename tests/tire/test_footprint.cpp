// The adaptive-footprint radial-spring tyre against closed forms and against
// an independent numerical integration of radial springs over the wheel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "roughride/error.hpp"
#include "roughride/tire/footprint.hpp"

using namespace roughride;

namespace {

// Samples of a function at s = i·dx, i = 0…n−1.
std::vector<double> samples(double length, double dx, const std::function<double(double)>& f) {
  std::vector<double> z(std::size_t(std::llround(length / dx)) + 1);
  for (std::size_t i = 0; i < z.size(); ++i) z[i] = f(double(i) * dx);
  return z;
}

TrackView view(const std::vector<double>& z, double dx, double reference = 0) {
  return {z.data(), z.size(), dx, reference};
}

// Skidder tyre (the forestry-skidder study): R = 0.80 m, δ_st = 0.20 m; a representative
// 23.7 kN static load (9 662 kg on four tyres).
constexpr double kR = 0.80, kDelta = 0.20, kLoad = 9662 * 9.81 / 4;

// The second implementation: the wheel as N radial springs at angles θ from
// straight down (θ > 0 forward), each compressed by R − ρ(θ), ρ the distance
// along its ray to the first crossing of the terrain polyline. Returns the
// force on the wheel (s and z components), K per radian of arc.
struct Vec {
  double s, z;
};
Vec radial_springs(const std::vector<double>& z, double dx, double s_c, double z_c, double r, double k, int rays) {
  Vec f{0, 0};
  const double dth = 2 * M_PI / rays;
  const long long lo = (long long)std::floor((s_c - r) / dx) - 1, hi = (long long)std::ceil((s_c + r) / dx) + 1;
  auto at = [&](long long i) { return z[std::size_t(std::clamp(i, 0LL, (long long)z.size() - 1))]; };
  for (int j = 0; j < rays; ++j) {
    const double th = -M_PI + (j + 0.5) * dth;
    const double es = std::sin(th), ez = -std::cos(th);
    double rho = r;
    for (long long i = lo; i < hi; ++i) {
      const double ps = double(i) * dx - s_c, pz = at(i) - z_c;
      const double ws = dx, wz = at(i + 1) - at(i);
      const double det = -es * wz + ws * ez;
      if (std::abs(det) < 1e-300) continue;
      const double t = (-ps * wz + ws * pz) / det;    // along the ray
      const double tau = (es * pz - ez * ps) / det;   // along the segment
      if (tau >= 0 && tau <= 1 && t >= 0) rho = std::min(rho, t);
    }
    const double push = k * (r - rho) * dth;
    f.s -= push * es;
    f.z -= push * ez;
  }
  return f;
}

// The chord model's normal force on a profile.
double chord_force(const std::vector<double>& z, double dx, double s_c, double z_c, double k) {
  const FootprintGeometry g = footprint_geometry(view(z, dx), s_c, z_c, kR);
  return g.in_contact ? footprint_spring_force(k, kR, g.half_angle) : 0.0;
}

}  // namespace

TEST(Footprint, FlatGroundReproducesStaticLoad) {
  // Closed form: cos α = (R − δ)/R = 0.75, K = W / (2R(sin α − α cos α)).
  const double alpha = std::acos((kR - kDelta) / kR);
  const double k_closed = kLoad / (2 * kR * (std::sin(alpha) - alpha * std::cos(alpha)));
  const double k = footprint_stiffness_from_static(kLoad, kR, kDelta);
  EXPECT_NEAR(k, k_closed, 1e-12 * k_closed);
  EXPECT_NEAR(k, 124.0e3, 0.5e3);  // N/(m·rad) for 23.7 kN (the paper lists 94.5 kN per unit)
  const double ground = 0.35, reference = 0.1;
  const std::vector<double> z(301, ground);
  for (double s_c : {1.5, 1.503, 0.0, -0.4, 3.0, 3.9}) {  // on and off samples, over both ends
    const FootprintGeometry g = footprint_geometry(view(z, 0.01, reference), s_c, ground - reference + kR - kDelta, kR);
    ASSERT_TRUE(g.in_contact) << s_c;
    EXPECT_NEAR(g.half_angle, alpha, 1e-12) << s_c;
    EXPECT_NEAR(g.gamma, 0.0, 1e-14);
    EXPECT_NEAR(g.normal_distance, kR - kDelta, 1e-12);
    EXPECT_NEAR(g.ground_height, ground - reference, 1e-14);
    EXPECT_NEAR(g.s1, s_c - kR * std::sin(alpha), 1e-12);
    EXPECT_NEAR(g.s2, s_c + kR * std::sin(alpha), 1e-12);
    EXPECT_NEAR(footprint_spring_force(k, kR, g.half_angle), kLoad, 1e-9 * kLoad);
  }
  EXPECT_THROW(footprint_stiffness_from_static(kLoad, kR, 0.0), InputError);
  EXPECT_THROW(footprint_stiffness_from_static(kLoad, kR, 2.1 * kR), InputError);
  EXPECT_THROW(footprint_stiffness_from_static(-1.0, kR, kDelta), InputError);
}

TEST(Footprint, InclinedPlane) {
  // z = s·tan θ: the chord lies in the plane, γ = θ, and with the centre at a
  // normal distance d the force is the closed form at cos α = d/R.
  const double theta = 0.12, dx = 0.02;
  const auto z = samples(10, dx, [&](double s) { return 0.3 + s * std::tan(theta); });
  const double k = footprint_stiffness_from_static(kLoad, kR, kDelta);
  for (double d : {0.79, 0.6, 0.4, 0.05}) {
    const double s_c = 4.237;
    const double z_c = 0.3 + s_c * std::tan(theta) + d / std::cos(theta);
    const FootprintGeometry g = footprint_geometry(view(z, dx), s_c, z_c, kR);
    ASSERT_TRUE(g.in_contact);
    EXPECT_NEAR(g.gamma, theta, 1e-12);
    EXPECT_NEAR(g.normal_distance, d, 1e-12);
    EXPECT_NEAR(g.ground_height, 0.3 + s_c * std::tan(theta), 1e-12);
    const double a = std::acos(d / kR);
    EXPECT_NEAR(footprint_spring_force(k, kR, g.half_angle), 2 * k * kR * (std::sin(a) - a * std::cos(a)),
                1e-9 * kLoad);
  }
}

TEST(Footprint, AgreesWithRadialSpringIntegrationOnFlatGround) {
  // The chord model is exact on a straight terrain: check the integrator.
  const auto z = samples(4, 0.01, [](double) { return 0.0; });
  const double k = footprint_stiffness_from_static(kLoad, kR, kDelta);
  const Vec f = radial_springs(z, 0.01, 2.0, kR - kDelta, kR, k, 40000);
  EXPECT_NEAR(f.z, kLoad, 1e-5 * kLoad);
  EXPECT_NEAR(f.s, 0.0, 1e-6 * kLoad);
}

// Largest |F_chord − F_springs·n| / W over centres in [s0, s1], F_springs
// projected on the chord normal; also reports the worst centre.
static double worst_deviation(const std::vector<double>& z, double dx, double s0, double s1, double z_c,
                              double* where, double* sign = nullptr) {
  const double k = footprint_stiffness_from_static(kLoad, kR, kDelta);
  double worst = 0;
  for (double s_c = s0; s_c <= s1 + 1e-9; s_c += 0.04) {
    const FootprintGeometry g = footprint_geometry(view(z, dx), s_c, z_c, kR);
    const double fc = g.in_contact ? footprint_spring_force(k, kR, g.half_angle) : 0.0;
    const Vec f = radial_springs(z, dx, s_c, z_c, kR, k, 4000);
    const double fn = -f.s * std::sin(g.gamma) + f.z * std::cos(g.gamma);
    if (std::abs(fc - fn) / kLoad > worst) {
      worst = std::abs(fc - fn) / kLoad;
      if (where) *where = s_c;
      if (sign) *sign = fc > fn ? 1.0 : -1.0;
    }
  }
  return worst;
}

TEST(Footprint, SmoothBumpAgreesWithRadialSprings) {
  // Half-sine bumps, centre at the static height: the chord is close to the
  // terrain across the patch when the bump is long against it (contact
  // length 2R·sin α = 1.06 m).
  const double dx = 0.01, z_c = kR - kDelta;
  // Measured (signed worst, % of W): 4 m: 4.3 at the bump's foot (a kink);
  // 2 m: 10.9, 1 m: 25.6, both at the crest (the terrain bulges above the
  // chord there, so the chord model gives less force than the springs).
  for (auto [length, height, bound] : {std::tuple{4.0, 0.05, 0.05}, std::tuple{2.0, 0.05, 0.12}, std::tuple{1.0, 0.05, 0.28}}) {
    const auto z = samples(8, dx, [&](double s) {
      const double u = (s - 3.0) / length;
      return u > 0 && u < 1 ? height * std::sin(M_PI * u) : 0.0;
    });
    double where = 0, sign = 0;
    const double dev = worst_deviation(z, dx, 1.5, 4.5 + length, z_c, &where, &sign);
    std::printf("half-sine %.1f m x %.2f m: worst F_chord - F_springs = %+.2f %% of W at s = %.2f\n", length, height,
                100 * sign * dev, where);
    EXPECT_LT(dev, bound) << length;
  }
}

TEST(Footprint, StepDeviatesFromRadialSpringsNearTheCorner) {
  const double dx = 0.01, h = 0.05, z_c = kR - kDelta + h / 2;
  const auto z = samples(8, dx, [&](double s) { return s >= 4.0 - 1e-9 ? h : 0.0; });
  double where = 0, sign = 0;
  const double dev = worst_deviation(z, dx, 2.5, 5.5, z_c, &where, &sign);
  std::printf("step %.2f m: worst F_chord - F_springs = %+.2f %% of W at s = %.2f\n", h, 100 * sign * dev, where);
  // Measured: 19 % of W within a contact length of the corner.
  EXPECT_LT(dev, 0.25);
  // Far from the step both are the flat-ground value.
  EXPECT_LT(worst_deviation(z, dx, 2.5, 3.1, z_c, nullptr), 1e-3);
  EXPECT_LT(worst_deviation(z, dx, 4.9, 5.5, z_c, nullptr), 1e-3);
}

TEST(Footprint, TangentMatchesFiniteDifference) {
  const double k = footprint_stiffness_from_static(kLoad, kR, kDelta);
  const std::vector<double> z(201, 0.0);
  for (double z_c : {0.79, 0.7, 0.6, 0.3}) {
    const double e = 1e-6;
    const double fd = (chord_force(z, 0.01, 1.0, z_c + e, k) - chord_force(z, 0.01, 1.0, z_c - e, k)) / (2 * e);
    const FootprintGeometry g = footprint_geometry(view(z, 0.01), 1.0, z_c, kR);
    EXPECT_NEAR(footprint_spring_tangent(k, g.half_angle), fd, 1e-6 * std::abs(fd)) << z_c;
  }
}

TEST(Footprint, ContinuityOverAStep) {
  // Rolling at a constant centre height onto a 50 mm step (sampled as a
  // 1 cm ramp), centres 1 mm apart. The chord model's one jump: the circle
  // bulges forward above the ground, so the step's top corner enters it
  // while the ground crossing P2 is still short of the step, and P2 jumps
  // from the ground crossing to the corner (measured 4.4 kN, 18.6 % of W).
  // Predicted from the geometry at that instant; every other change is small.
  const double dx = 0.01, h = 0.05, s_step = 4.0, z_c = kR - kDelta + 0.01;
  const auto z = samples(8, dx, [&](double s) { return s >= s_step - 1e-9 ? h : 0.0; });
  const double k = footprint_stiffness_from_static(kLoad, kR, kDelta);
  const double s_enter = s_step - std::sqrt(kR * kR - (z_c - h) * (z_c - h));
  // Before: flat chord. After: P1 on the ground behind, P2 at the corner.
  const double a_before = std::acos(z_c / kR);
  const double p1 = s_enter - std::sqrt(kR * kR - z_c * z_c);
  const double half_chord = 0.5 * std::hypot(s_step - p1, h);
  const double a_after = std::asin(half_chord / kR);
  const double jump = footprint_spring_force(k, kR, a_after) - footprint_spring_force(k, kR, a_before);
  double prev = chord_force(z, dx, 2.5, z_c, k), largest_other = 0, largest = 0, at = 0;
  for (double s_c = 2.501; s_c <= 5.5; s_c += 0.001) {
    const double f = chord_force(z, dx, s_c, z_c, k);
    const double d = std::abs(f - prev);
    if (d > largest) {
      largest_other = std::max(largest_other, largest);
      largest = d;
      at = s_c;
    } else {
      largest_other = std::max(largest_other, d);
    }
    prev = f;
  }
  std::printf("step: jump %.0f N (%.1f %% of W) at s = %.3f (predicted %.0f N at %.3f); largest other change %.0f N\n",
              largest, 100 * largest / kLoad, at, jump, s_enter, largest_other);
  EXPECT_NEAR(at, s_enter, 0.002);
  EXPECT_NEAR(largest, jump, 0.02 * jump);
  // Elsewhere the force is Lipschitz: 1 mm moves it by under 0.5 % of W.
  EXPECT_LT(largest_other, 0.005 * kLoad);
}

TEST(Footprint, LiftOffAndEdgeCases) {
  const double k = footprint_stiffness_from_static(kLoad, kR, kDelta);
  const std::vector<double> z(101, 0.0);
  const TrackView t = view(z, 0.01);
  EXPECT_FALSE(footprint_geometry(t, 0.5, kR + 1e-3, kR).in_contact);
  EXPECT_EQ(chord_force(z, 0.01, 0.5, kR + 1e-3, k), 0.0);
  // A light touch: α small, F = 2KR·α³/3 to leading order.
  const FootprintGeometry touch = footprint_geometry(t, 0.503, kR - 1e-8, kR);
  ASSERT_TRUE(touch.in_contact);
  EXPECT_NEAR(touch.half_angle, std::sqrt(2e-8 / kR), 1e-6);
  const double a = touch.half_angle;
  EXPECT_NEAR(footprint_spring_force(k, kR, a), 2 * k * kR * a * a * a / 3, 1e-6 * 2 * k * kR * a * a * a / 3);
  // Deep penetration: the centre 0.3 m below the ground (α > π/2), and
  // buried by more than R (α = π): finite, the spring force at its maximum.
  const FootprintGeometry deep = footprint_geometry(t, 0.5, -0.3, kR);
  ASSERT_TRUE(deep.in_contact);
  EXPECT_NEAR(deep.normal_distance, -0.3, 1e-12);
  EXPECT_NEAR(deep.half_angle, std::acos(-0.3 / kR), 1e-12);
  const FootprintGeometry buried = footprint_geometry(t, 0.5, -2.0, kR);
  ASSERT_TRUE(buried.in_contact);
  EXPECT_DOUBLE_EQ(buried.half_angle, M_PI);
  EXPECT_NEAR(footprint_spring_force(k, kR, buried.half_angle), 2 * k * kR * M_PI, 1e-6);
  // dx larger than R: one segment spans the circle, no sample inside.
  const std::vector<double> coarse = {0.0, 0.0, 0.0, 0.0};
  const FootprintGeometry g = footprint_geometry(view(coarse, 2.0), 3.1, kR - kDelta, kR);
  ASSERT_TRUE(g.in_contact);
  EXPECT_NEAR(g.half_angle, std::acos((kR - kDelta) / kR), 1e-12);
  // A tilted coarse segment: γ is its slope.
  const std::vector<double> ramp = {0.0, 0.2};
  const FootprintGeometry gr = footprint_geometry(view(ramp, 2.0), 1.0, 0.1 + 0.5, kR);
  ASSERT_TRUE(gr.in_contact);
  EXPECT_NEAR(gr.gamma, std::atan(0.1), 1e-12);
  EXPECT_NEAR(gr.ground_height, 0.1, 1e-12);
  // Not finite: no contact, no NaN.
  EXPECT_FALSE(footprint_geometry(t, std::nan(""), 0.5, kR).in_contact);
  EXPECT_FALSE(footprint_geometry(t, 1e300, 1e300, kR).in_contact);
  const FootprintGeometry far = footprint_geometry(t, 1e300, kR - kDelta, kR);
  EXPECT_TRUE(far.in_contact);
  EXPECT_FALSE(std::isnan(far.half_angle));
  EXPECT_EQ(footprint_spring_force(k, kR, 0.0), 0.0);
  EXPECT_EQ(footprint_spring_tangent(k, 0.0), 0.0);
}

TEST(Footprint, RadialSpringPatchIntegralAgreesWithTheRayIntegration) {
  // footprint_radial_springs integrates each straight piece of terrain in
  // closed form; the ray integration above is the second
  // implementation (40 000 rays). Flat, a step and a 1 m half-sine, along the pass.
  const double dx = 0.01, z_c = kR - kDelta;
  const double k = footprint_stiffness_from_static(kLoad, kR, kDelta);
  const std::vector<std::vector<double>> roads = {
      samples(8, dx, [](double) { return 0.0; }),
      samples(8, dx, [](double s) { return s >= 4.0 - 1e-9 ? 0.05 : 0.0; }),
      samples(8, dx, [](double s) { const double u = s - 3.0; return u > 0 && u < 1 ? 0.05 * std::sin(M_PI * u) : 0.0; })};
  for (std::size_t r = 0; r < roads.size(); ++r) {
    double worst = 0;
    for (double s_c = 2.5; s_c <= 5.5; s_c += 0.1) {
      const RadialSpringForce f = footprint_radial_springs(view(roads[r], dx), s_c, z_c, kR, k);
      const Vec g = radial_springs(roads[r], dx, s_c, z_c, kR, k, 40000);
      worst = std::max({worst, std::abs(f.fs - g.s), std::abs(f.fz - g.z)});
    }
    // (the step's 1 cm riser lies almost along the rays near its corner: the
    // rays resolve it to about 0.5 % of W)
    EXPECT_LT(worst, (r == 1 ? 6e-3 : 2e-3) * kLoad) << "road " << r;
  }
  // On flat ground it is the closed form 2KR(sin α − α cos α) exactly.
  const RadialSpringForce flat = footprint_radial_springs(view(roads[0], dx), 4.0, z_c, kR, k);
  EXPECT_NEAR(flat.fz, kLoad, 1e-9 * kLoad);
  EXPECT_NEAR(flat.fs, 0.0, 1e-9 * kLoad);
}
