// Tyre kinds in the engine, against closed forms and second methods: the
// footprint tyre's statics and bounce frequency (2Kα), its convergence to a
// point tyre on long waves and filtering of short ones, its energy account;
// the slip force's relaxation against the closed-form solution of its ODE;
// the enveloping tyre against the tandem-cam effective road computed
// independently; and the model-file errors of the tyre keys.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "roughride/error.hpp"
#include "roughride/solve/linearize.hpp"
#include "roughride/solve/modal.hpp"
#include "roughride/solve/simulate.hpp"
#include "roughride/solve/spectral.hpp"
#include "roughride/tire/enveloping.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {

constexpr double kG = 9.81;

// A body (vertical, and lateral when `lateral`) on one tyre of the given
// kind; `extra` goes into the tyre's mapping.
std::string single_wheel(const std::string& kind_and_stiffness, const std::string& extra = "",
                         bool lateral = false, const std::string& elements = "") {
  return R"(
name: single-wheel
parameters: {m: 1000}
bodies:
  body: {mass: m, position: [0, 0, 0.5], dofs: )" + std::string(lateral ? "[z, y]" : "[z]") + R"(}
points:
  wheel: {body: body, position: [0, 0, 0.5]}
)" + elements + R"(
tires:
  tire: {point: wheel, )" + kind_and_stiffness + extra + R"(}
channels:
  az: {quantity: acceleration, body: body, dof: z}
  z: {quantity: displacement, body: body, dof: z}
  load: {quantity: force, tire: tire}
)" + std::string(lateral ? "  y: {quantity: displacement, body: body, dof: y}\n" : "");
}

// The footprint tyre's static half-angle for a load W by bisection on
// 2KR(sin α − α cos α) = W: independent of the engine's statics.
double static_half_angle(double k, double r, double w) {
  double lo = 0, hi = M_PI / 2;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (2 * k * r * (std::sin(mid) - mid * std::cos(mid)) < w ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double rms_after(const std::vector<double>& v, std::size_t skip) {
  double s = 0;
  for (std::size_t i = skip; i < v.size(); ++i) s += v[i] * v[i];
  return std::sqrt(s / double(v.size() - skip));
}

std::vector<double> run_channel(const Model& m, const RoadProfile* road, SimulationOptions opt, const char* channel) {
  std::vector<double> out;
  opt.channels = {m.find_channel(channel)};
  simulate(m, road, opt, [&](double, double, std::span<const double> v) { out.push_back(v[0]); });
  return out;
}

const double kK = 327000, kR = 0.5;  // N/(m·rad), m: a car-sized wheel pressed in ~5 cm by 1 t

}  // namespace

TEST(TireKinds, FootprintStaticStateIsTheClosedForm) {
  const Model m = test::model_from_yaml(single_wheel("kind: footprint, radius: 0.5, stiffness: 327000"));
  const double alpha = static_half_angle(kK, kR, 1000 * kG);
  EXPECT_NEAR(m.static_state.tire_load[0], 1000 * kG, 1e-6);
  EXPECT_NEAR(-m.static_state.tire_deflection[0], kR * (1 - std::cos(alpha)), 1e-9);
}

TEST(TireKinds, SkidderTyresCarryTheLeverRuleLoadsAtThePublishedDeflection) {
  // The forestry-skidder study: K from each tyre's static load with δ_st = 0.20 m; the
  // rigid skidder's loads follow from WB1 = 1.23 m and WB2 = 1.90 m.
  const Model m = load_model("skidder");
  const double w = 9662 * kG;
  for (const char* t : {"tire_fl", "tire_fr"}) {
    const Eigen::Index i = m.find_tire(t);
    EXPECT_NEAR(m.static_state.tire_load[i], w * 1.90 / 3.13 / 2, 1e-6 * w) << t;
    EXPECT_NEAR(m.static_state.tire_deflection[i], -0.20, 1e-9) << t;
  }
  for (const char* t : {"tire_rl", "tire_rr"}) {
    const Eigen::Index i = m.find_tire(t);
    EXPECT_NEAR(m.static_state.tire_load[i], w * 1.23 / 3.13 / 2, 1e-6 * w) << t;
    EXPECT_NEAR(m.static_state.tire_deflection[i], -0.20, 1e-9) << t;
  }
}

TEST(TireKinds, FootprintBounceFrequencyIsTwoKAlphaInModesAndInTime) {
  // Small oscillations of a mass on a footprint tyre: stiffness dF/dδ = 2Kα
  // at the static half-angle. The linearisation (modes) and a free decay in
  // the time domain must both give √(2Kα/m).
  const Model m = test::model_from_yaml(single_wheel("kind: footprint, radius: 0.5, stiffness: 327000"));
  const double alpha = static_half_angle(kK, kR, 1000 * kG);
  const double f = std::sqrt(2 * kK * alpha / 1000) / (2 * M_PI);
  const ModalResult modes = modal_analysis(m);
  ASSERT_EQ(modes.modes.size(), 1u);
  EXPECT_NEAR(modes.modes[0].undamped_hz, f, 1e-6 * f);

  SimulationOptions opt;
  opt.speed = 1;
  opt.duration = 4;
  opt.rate = 20000;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  opt.initial_offset = Eigen::VectorXd::Constant(1, 1e-4);  // 0.1 mm: linear range
  const std::vector<double> z = run_channel(m, nullptr, opt, "z");
  std::vector<double> crossings;  // upward zero crossings, interpolated
  for (std::size_t i = 1; i < z.size(); ++i)
    if (z[i - 1] < 0 && z[i] >= 0) crossings.push_back((double(i - 1) + z[i - 1] / (z[i - 1] - z[i])) / opt.rate);
  ASSERT_GE(crossings.size(), 5u);
  const double period = (crossings.back() - crossings.front()) / double(crossings.size() - 1);
  EXPECT_NEAR(1 / period, f, 1e-3 * f);
}

TEST(TireKinds, FootprintTendsToThePointTyreOnLongWavesAndFiltersShortOnes) {
  // The same wheel as a point tyre of the footprint's tangent stiffness 2Kα,
  // on sines of 2 mm; the body's r.m.s. acceleration, footprint over point.
  const double alpha = static_half_angle(kK, kR, 1000 * kG);
  const double contact_length = 2 * kR * std::sin(alpha);  // 0.436 m
  const Model springs = test::model_from_yaml(single_wheel("kind: footprint, radius: 0.5, stiffness: 327000, damping: 3000"));
  const Model chord = test::model_from_yaml(
      single_wheel("kind: footprint, contact: chord, radius: 0.5, stiffness: 327000, damping: 3000"));
  const Model point = test::model_from_yaml(
      single_wheel("kind: point, stiffness: " + std::to_string(2 * kK * alpha) + ", damping: 3000"));
  SimulationOptions opt;
  opt.speed = 10;
  opt.rate = 1000;
  auto ratio = [&](const Model& foot, double wavelength) {
    const RoadProfile road = test::make_road(std::max(20 * wavelength, 10.0) + 10, 0.02,
                                             [&](double x) { return 0.002 * std::sin(2 * M_PI * x / wavelength); });
    const std::vector<double> a = run_channel(foot, &road, opt, "az"), b = run_channel(point, &road, opt, "az");
    const std::size_t skip = a.size() / 4;
    return rms_after(a, skip) / rms_after(b, skip);
  };
  // Long waves: the footprint is the point tyre it linearises to.
  EXPECT_NEAR(ratio(springs, 20.0), 1.0, 0.02);
  EXPECT_NEAR(ratio(chord, 20.0), 1.0, 0.02);
  // Radial springs average the road over the patch with a weight that falls
  // to zero at its ends (the springs' compression): its first zero is near
  // u = πL/λ = 4.49, λ = 0.305 m here. The chord samples the road at its two
  // ends only: its zero is at λ = 2L, and the radial patch passes 0.77 there.
  const double springs_short = ratio(springs, M_PI * contact_length / 4.49);
  const double chord_short = ratio(chord, 2 * contact_length);
  EXPECT_LT(springs_short, 0.15);
  EXPECT_LT(chord_short, 0.45);
  EXPECT_GT(ratio(chord, M_PI * contact_length / 4.49), 2 * springs_short);  // the chord does not average
  RecordProperty("springs_at_first_zero", std::to_string(springs_short));
  RecordProperty("chord_at_2L", std::to_string(chord_short));
}

TEST(TireKinds, FootprintEnergyBalanceIsExactOnStraightGradesAndMeasuredOnCurves) {
  // With the radial springs' energy E(α) and the terrain doing −F_x·U on them
  // (test_util's account), the balance closes where the terrain is straight
  // across the patch; on a curved road the idealised chord is not a
  // potential, and the residual measures by how much.
  const Model m = test::model_from_yaml(single_wheel("kind: footprint, radius: 0.5, stiffness: 327000, damping: 2000"));
  SimulationOptions opt;
  opt.speed = 5;
  opt.rate = 16000;
  opt.rtol = 1e-9;
  opt.atol = 1e-11;
  const RoadProfile grades = test::make_road(60, 0.05, [](double x) {
    return x < 10 ? 0.0 : x < 30 ? 0.05 * (x - 10) : x < 45 ? 1.0 - 0.04 * (x - 30) : 0.4;
  });
  const test::EnergyAccount a = test::energy_account(m, &grades, opt);
  // (the grade changes are short curves: the patch spans each for 0.4 m)
  EXPECT_LT(std::abs(a.residual()), 5e-3 * a.scale()) << a.residual() << " of " << a.scale();
  RecordProperty("grades_residual_share", std::to_string(a.residual() / a.scale()));
  const RoadProfile wave = test::make_road(60, 0.05, [](double x) { return 0.05 * std::sin(2 * M_PI * x / 8); });
  const test::EnergyAccount b = test::energy_account(m, &wave, opt);
  EXPECT_LT(std::abs(b.residual()), 0.1 * b.scale()) << b.residual() << " of " << b.scale();
  RecordProperty("curved_residual_share", std::to_string(b.residual() / b.scale()));
}

TEST(TireKinds, LateralSlipForceFollowsTheClosedFormOfItsRelaxation) {
  // A body on a lateral spring k_g to ground, displaced by y0, on a tyre with
  // relaxation: m·y'' = −k_g·y + F, F' = −(C/σ)·y' − (U/σ)·F. Its exact
  // solution (eigen-decomposition of the 3 × 3 system) against the run.
  const double m = 1000, kg = 20000, c_alpha = 60000, sigma = 0.4, speed = 8, y0 = 0.01;
  const std::string ground_spring =
      "elements:\n  lateral_spring: {type: spring, from: wheel, to: ground, axis: y, stiffness: 20000}\n";
  const Model model = test::model_from_yaml(
      single_wheel("kind: point, stiffness: 200000", ", lateral: {stiffness: 60000, relaxation_length: 0.4}", true,
                   ground_spring));
  Eigen::Matrix3d a;
  a << 0, 1, 0, -kg / m, 0, 1 / m, 0, -c_alpha / sigma, -speed / sigma;
  Eigen::EigenSolver<Eigen::Matrix3d> eig(a);
  const Eigen::Matrix3cd v = eig.eigenvectors();
  const Eigen::Vector3cd coeff = v.partialPivLu().solve(Eigen::Vector3cd(y0, 0, 0));
  SimulationOptions opt;
  opt.speed = speed;
  opt.duration = 2;
  opt.rate = 100;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  opt.initial_offset = Eigen::VectorXd::Zero(model.dof());
  opt.initial_offset[1] = y0;
  const std::vector<double> y = run_channel(model, nullptr, opt, "y");
  double worst = 0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double t = double(k) / opt.rate;
    std::complex<double> exact = 0;
    for (int j = 0; j < 3; ++j) exact += v(0, j) * coeff[j] * std::exp(eig.eigenvalues()[j] * t);
    worst = std::max(worst, std::abs(y[k] - exact.real()));
  }
  EXPECT_LT(worst, 1e-4 * y0);
  // The time constant itself: on a body that cannot move, the force decays
  // as e^(−t·U/σ): the linearisation's eigenvalue.
  const Model heavy = test::model_from_yaml(
      single_wheel("kind: point, stiffness: 200000", ", lateral: {stiffness: 60000, relaxation_length: 0.4}", true,
                   ground_spring), {{"m", 1e12}});
  const LinearModel lin = linearize(heavy, speed);
  const Eigen::VectorXcd l = lin.a.eigenvalues();
  double closest = 1e300;
  for (Eigen::Index i = 0; i < l.size(); ++i) closest = std::min(closest, std::abs(l[i] + speed / sigma));
  EXPECT_LT(closest, 1e-6 * speed / sigma);
}

TEST(TireKinds, EnvelopingTyreRidesTheTandemCamEffectiveRoad) {
  // Over a 50 mm step, the enveloping tyre's force is k·(w_eff − z) on the
  // effective road of tire/enveloping.hpp evaluated directly at the tyre's
  // position (the engine reads a precomputed grid); its peak load change is
  // below the point tyre's, which feels the step's corner.
  const std::string cams = ", cams: {half_length: 0.3, height: 0.3, exponent: 1.8, spacing: 0.15}";
  const Model env = test::model_from_yaml(single_wheel("kind: enveloping, stiffness: 200000, damping: 1000", cams));
  const Model point = test::model_from_yaml(single_wheel("kind: point, stiffness: 200000, damping: 1000"));
  const RoadProfile road = test::make_road(10, 0.01, [](double x) { return x >= 5 ? 0.05 : 0.0; });
  const TrackView view{road.tracks[0].data(), road.tracks[0].size(), road.dx, 0.0};
  const TandemCamParameters p{0.3, 0.3, 1.8, 0.15};
  SimulationOptions opt;
  opt.speed = 2;
  opt.rate = 2000;
  opt.rtol = 1e-9;
  opt.atol = 1e-12;
  double worst = 0, peak_env = 0, peak_point = 0;
  const double w0 = env.static_state.tire_load[0];
  std::size_t sample = 0;
  simulate_detailed(env, &road, opt, [&](double t, double, std::span<const double>, const Workspace& ws) {
    const double s = opt.speed * t;
    peak_env = std::max(peak_env, std::abs(ws.tire_load[0] - w0));
    if (sample++ % 10 != 0) return;  // on the profile's knots (every 10th sample at 2 m/s, 2 kHz, dx 1 cm)
    const EffectiveRoadPoint e = tandem_cam_effective_point(view, s, p);
    const double h = env.tire_rows.row(0).dot(ws.state.head(env.dof())) - e.height;
    const double hdot = env.tire_rows.row(0).dot(ws.state.segment(env.dof(), env.dof())) - ws.road_rate[0];
    const double expected = std::max(0.0, -(200000 * h + 1000 * hdot));
    worst = std::max(worst, std::abs(ws.tire_load[0] - expected));
  });
  simulate_detailed(point, &road, opt, [&](double, double, std::span<const double>, const Workspace& ws) {
    peak_point = std::max(peak_point, std::abs(ws.tire_load[0] - w0));
  });
  EXPECT_LT(worst, 1e-6 * w0);  // the grid holds the cams' heights at its knots
  EXPECT_LT(peak_env, 0.8 * peak_point);
}

TEST(TireKinds, TyreKeysAreCheckedWithFileLineAndField) {
  auto field_of = [](const std::string& tire) {
    try {
      test::model_from_yaml(single_wheel(tire));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(field_of("kind: ring, stiffness: 1").find("tires.tire.kind"), std::string::npos);
  EXPECT_NE(field_of("kind: footprint, stiffness: 1").find("tires.tire.radius"), std::string::npos);
  EXPECT_NE(field_of("kind: enveloping, stiffness: 1").find("tires.tire.cams"), std::string::npos);
  EXPECT_NE(field_of("stiffness: 1, lateral: {stiffness: 1}").find("tires.tire.lateral"), std::string::npos);
  EXPECT_NE(field_of("stiffness: 1, lateral: {stiffness: 1, relaxation_length: 0}").find("relaxation_length"),
            std::string::npos);
  EXPECT_NE(field_of("stiffness: 1, cams: {half_length: 1, height: 1, spacing: 0}").find("tires.tire.cams"),
            std::string::npos);
  EXPECT_NE(field_of("stiffness: 1, lateral: {stiffness: 1, relaxation_length: 1}").find("cannot move"),
            std::string::npos);  // a body without a lateral DOF has no lateral slip
}

TEST(TireKinds, RigidRingModesAreWhereItsParametersPutThem) {
  // The tractor-semitrailer study's truck ring (45 kg; sidewalls 5.7 MN/m vertical,
  // 0.93 MN/m longitudinal, 2.4e5 N·m/rad; residual 1.0 MN/m; slip
  // stiffness 190 kN, σ = 0.3 m; r_e = 0.49 m) on an axle too heavy to move
  // at its frequencies, without gravity. The ring's vertical mode is
  // √((k_z + k_res)/m); its fore-aft and spin modes are those of
  // M = diag(m, I) on K = [[k_x + k_s, k_s·r_e], [k_s·r_e, k_θ + k_s·r_e²]]
  // with k_s = C/σ the standing tyre's slip spring at the contact r_e below.
  const std::string yaml = R"(
name: ring-on-axle
gravity: 0
bodies:
  axle: {mass: 1.0e6, position: [0, 0, 0.51], dofs: [z]}
points:
  hub: {body: axle, position: [0, 0, 0.51]}
elements:
  ground_spring: {type: spring, from: hub, to: ground, axis: z, stiffness: 1.0e6}
tires:
  tire: {kind: rigid_ring, point: hub, stiffness: 1.0e6,
         longitudinal: {stiffness: 190000, relaxation_length: 0.3},
         ring: {mass: 45, inertia: 10.8, sidewall_vertical: 5.7e6, sidewall_longitudinal: 0.93e6,
                sidewall_rotational: 2.4e5, damping_ratio: 0.06, effective_radius: 0.49}}
)";
  const Model m = test::model_from_yaml(yaml);
  EXPECT_EQ(m.dof(), 4);  // axle z; ring x, z, spin
  const ModalResult modes = modal_analysis(m);
  std::vector<double> f;
  for (const Mode& mode : modes.modes) f.push_back(mode.undamped_hz);
  const double vertical = std::sqrt((5.7e6 + 1.0e6) / 45) / (2 * M_PI);
  const double ks = 190000 / 0.3, re = 0.49;
  Eigen::Matrix2d k, mass;
  k << 0.93e6 + ks, ks * re, ks * re, 2.4e5 + ks * re * re;
  mass << 45, 0, 0, 10.8;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> eig(k, mass);
  std::vector<double> expected = {std::sqrt(eig.eigenvalues()[0]) / (2 * M_PI), std::sqrt(eig.eigenvalues()[1]) / (2 * M_PI),
                                  vertical};
  std::sort(expected.begin(), expected.end());
  ASSERT_EQ(f.size(), 4u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(f[i + 1], expected[i], 2e-3 * expected[i]) << i;
  // The ring is valid to ~100 Hz: its modes lie in the band a point tyre has none.
  EXPECT_GT(expected[2], 50.0);
  EXPECT_LT(expected[0], 100.0);
}

TEST(TireKinds, RigidRingRollsOverABumpWithItsSidewallsCarryingTheLoad) {
  // In the time domain, with gravity: the ring's static load passes through
  // its sidewall to the axle, and the run over a bump stays bounded with the
  // contact force never pulling.
  const std::string yaml = R"(
name: ring-quarter
bodies:
  body: {mass: 2000, position: [0, 0, 1.0], dofs: [z]}
  axle: {mass: 100, position: [0, 0, 0.51], dofs: [z]}
points:
  top: {body: body, position: [0, 0, 0.8]}
  hub: {body: axle, position: [0, 0, 0.51]}
elements:
  suspension: {type: spring_damper, from: top, to: hub, axis: z, stiffness: 300000, damping: 10000}
tires:
  tire: {kind: rigid_ring, point: hub, stiffness: 1.0e6,
         longitudinal: {stiffness: 190000, relaxation_length: 0.3},
         cams: {half_length: 0.51, height: 0.51, exponent: 1.8, spacing: 0.286},
         ring: {mass: 45, inertia: 10.8, sidewall_vertical: 5.7e6, sidewall_longitudinal: 0.93e6,
                sidewall_rotational: 2.4e5, effective_radius: 0.49}}
channels:
  load: {quantity: force, tire: tire}
  sidewall: {quantity: force, element: tire.sidewall_vertical}
)";
  const Model m = test::model_from_yaml(yaml);
  EXPECT_NEAR(m.static_state.tire_load[0], (2000 + 100 + 45) * kG, 1e-6 * 2145 * kG);
  // The sidewall carries the body and the axle (2100 kg) from the ring to the hub.
  EXPECT_NEAR(std::abs(m.static_state.element_force[m.find_element("tire.sidewall_vertical")]), 2100 * kG, 1e-6 * 2100 * kG);
  const RoadProfile road = test::make_road(20, 0.01, [](double x) {
    return x > 8 && x < 8.5 ? 0.03 * std::sin(M_PI * (x - 8) / 0.5) : 0.0;
  });
  SimulationOptions opt;
  opt.speed = 10;
  opt.rate = 2000;
  const SimulationSummary s = simulate(m, &road, opt);
  EXPECT_GE(s.tires[0].min_load, 0.0);
  EXPECT_GT(s.channel_stats[0].max, m.static_state.tire_load[0] * 1.05);  // the bump loads the tyre
}

TEST(TireKinds, LinearisedFootprintAgreesWithSmallAmplitudeRuns) {
  // The frequency domain takes the footprint at its static tangent 2Kα and
  // filters each tyre's road input by its patch (contact_patch_gain). On
  // 0.5 mm sines the time-domain r.m.s. of the body acceleration must equal
  // |H(f)|·A/√2 from the FRF, short waves included, for both contact models.
  for (const char* contact : {"radial_springs", "chord"}) {
    const Model m = test::model_from_yaml(single_wheel(
        std::string("kind: footprint, contact: ") + contact + ", radius: 0.5, stiffness: 327000, damping: 3000"));
    SimulationOptions opt;
    opt.speed = 10;
    opt.rate = 2000;
    opt.rtol = 1e-9;
    opt.atol = 1e-12;
    for (double wavelength : {0.6, 1.5, 6.0}) {
      const double amplitude = 5e-4, f = opt.speed / wavelength;
      const RoadProfile road = test::make_road(std::max(30 * wavelength, 20.0) + 10, 0.005, [&](double x) {
        return amplitude * std::sin(2 * M_PI * x / wavelength);
      });
      const std::vector<double> a = run_channel(m, &road, opt, "az");
      const double simulated = rms_after(a, a.size() / 3);
      const std::vector<double> freq = {f};
      const FrfCurve h = channel_frf(m, m.find_channel("az"), 0, opt.speed, freq);
      const double predicted = std::abs(h.response[0]) * amplitude / std::sqrt(2.0);
      EXPECT_NEAR(simulated / predicted, 1.0, 0.03) << contact << " at " << wavelength << " m";
    }
  }
}
