// The rigid-ring parameter sets of docs/tires.md "Rigid-ring parameter
// sets", in the engine: a quarter car on the passenger-car ring derived from
// the TNO 205/60 R15 MF-Swift 6.2 sample property file, and the truck ring
// of the tractor-semitrailer study. Checked against closed forms computed
// here, not by the engine: the static deflection (sidewall and residual
// stiffness in series, the ring's own weight on the residual spring only),
// the tyre's total vertical stiffness against its published value, and the
// five modes (three vertical from a 3×3 eigenproblem, fore-aft and spin
// from a 2×2 one with the standing tyre's slip spring C/σ at r_e below the
// ring centre).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "roughride/solve/modal.hpp"
#include "roughride/solve/simulate.hpp"
#include "roughride/tire/enveloping.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {

constexpr double kG = 9.81;

// One rigid-ring set as the model file takes it (docs/tires.md).
struct RingSet {
  const char* name;
  double mass, inertia;                   // kg, kg·m² (about the axle)
  double k_vertical, k_longitudinal;      // sidewall, N/m
  double k_rotational;                    // sidewall, N·m/rad
  double zeta;                            // sidewall damping ratio
  double r_e;                             // effective rolling radius, m
  double k_residual, c_residual;          // contact (residual) stiffness N/m and damping N·s/m
  double slip_stiffness, relaxation;      // C_κ (N per unit slip), σ (m)
  double a_e, b_e, c_e, l_s;              // tandem cams, m (c_e −)
  double r0;                              // unloaded radius, m
  double published_total_vertical;        // N/m, the set's published total vertical stiffness
};

// Passenger car, 205/60 R15: TNO_car205_60R15.tir (MF-Tyre/MF-Swift 6.2,
// Delft-Tyre/TNO 2013), values and derivations in docs/tires.md.
constexpr double kTwoPi = 2 * M_PI;
const double kCarBelt = 7.698, kCarBeltIyy = 0.4889, kCarKz = 209651.5;
const double kCarSidewall = kCarBelt * (kTwoPi * 76.63) * (kTwoPi * 76.63);       // FREQ_LONG
const double kCarRotational = kCarBeltIyy * (kTwoPi * 67.73) * (kTwoPi * 67.73);  // FREQ_WINDUP
const double kCarResidual = kCarKz * kCarSidewall / (kCarSidewall - kCarKz);

RingSet car_set() {
  const double r0 = 0.3135, fz0 = 4000, rho = fz0 / kCarKz;
  const double r_e = r0 * 0.9974 - rho * (0.2587 * std::atan(8.39) + 0.07355);    // BREFF, DREFF, FREFF
  const double c_kappa = 21.69 * fz0;                                            // PKX1·Fz0
  // σ: the standing tyre's slip spring C/σ in series with the sidewalls
  // (translation and, at r_e, rotation) gives LONGITUDINAL_STIFFNESS.
  const double contact = 1 / (1 / 381913.4 - 1 / kCarSidewall - r_e * r_e / kCarRotational);
  const TandemCamParameters cams = tandem_cam_tno_car205();  // ELLIPS_* (docs/tires.md, section 3)
  return {"car 205/60 R15", kCarBelt, kCarBeltIyy, kCarSidewall, kCarSidewall, kCarRotational, 0.04881, r_e,
          kCarResidual, 0.002 * kCarResidual, c_kappa, c_kappa / contact,
          cams.half_length, cams.height, cams.exponent, cams.spacing, r0, kCarKz};
}

// Truck (the tractor-semitrailer study, representative; docs/model-files.md).
RingSet truck_set() {
  return {"truck (tractor-semitrailer)", 45, 10.8, 5.7e6, 0.93e6, 2.4e5, 0.06, 0.49, 1.0e6, 0, 190000, 0.3,
          0.51, 0.51, 1.8, 0.286, 0.51, 0.86e6};
}

// A quarter car on one rigid-ring tyre: a sprung body on a suspension to an
// axle that carries the ring's hub (vertical DOFs only; the ring adds x, z, spin).
std::string quarter_car(const RingSet& s, double body, double axle, double k_susp, double c_susp,
                        double gravity = kG) {
  auto num = [](double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return std::string(buf);
  };
  const std::string hub_z = num(s.r0), top_z = num(s.r0 + 0.3);
  return "name: ring-quarter-car\ngravity: " + num(gravity) + R"(
bodies:
  body: {mass: )" + num(body) + ", position: [0, 0, " + num(s.r0 + 0.4) + R"(], dofs: [z]}
  axle: {mass: )" + num(axle) + ", position: [0, 0, " + hub_z + R"(], dofs: [z]}
points:
  top: {body: body, position: [0, 0, )" + top_z + R"(]}
  hub: {body: axle, position: [0, 0, )" + hub_z + R"(]}
elements:
  suspension: {type: spring_damper, from: top, to: hub, axis: z, stiffness: )" + num(k_susp) +
         ", damping: " + num(c_susp) + R"(}
tires:
  tire: {kind: rigid_ring, point: hub, stiffness: )" + num(s.k_residual) + ", damping: " + num(s.c_residual) +
         R"(,
         longitudinal: {stiffness: )" + num(s.slip_stiffness) + ", relaxation_length: " + num(s.relaxation) + R"(},
         cams: {half_length: )" + num(s.a_e) + ", height: " + num(s.b_e) + ", exponent: " + num(s.c_e) +
         ", spacing: " + num(s.l_s) + R"(},
         ring: {mass: )" + num(s.mass) + ", inertia: " + num(s.inertia) + ", sidewall_vertical: " + num(s.k_vertical) +
         ", sidewall_longitudinal: " + num(s.k_longitudinal) + ", sidewall_rotational: " + num(s.k_rotational) +
         ", damping_ratio: " + num(s.zeta) + ", effective_radius: " + num(s.r_e) + R"(}}
channels:
  body_az: {quantity: acceleration, body: body, dof: z}
  load: {quantity: force, tire: tire}
)";
}

int dof_index(const Model& m, const std::string& name) {
  const auto it = std::find(m.dof_names.begin(), m.dof_names.end(), name);
  return it == m.dof_names.end() ? -1 : int(it - m.dof_names.begin());
}

}  // namespace

TEST(RigidRingSets, CarSetIsTheTnoFileDerivedAsDocumented) {
  // The derived figures quoted in docs/tires.md.
  const RingSet s = car_set();
  EXPECT_NEAR(s.k_vertical, 1.7846e6, 0.0001e6);
  EXPECT_NEAR(s.k_rotational, 8.854e4, 0.001e4);
  EXPECT_NEAR(s.k_residual, 2.3756e5, 0.0001e5);
  EXPECT_NEAR(s.r_e, 0.3041, 1e-4);
  EXPECT_NEAR(s.relaxation, 0.0879, 1e-4);
  EXPECT_NEAR(s.a_e, 0.4588, 1e-4);
  EXPECT_NEAR(s.b_e, 0.2994, 1e-4);
  EXPECT_NEAR(s.l_s, 0.1097, 1e-4);  // 0.8328 × the 0.1318 m contact length
  // Sidewall and residual in series are the file's VERTICAL_STIFFNESS (by construction).
  EXPECT_NEAR(s.k_vertical * s.k_residual / (s.k_vertical + s.k_residual), kCarKz, 1e-6 * kCarKz);
}

TEST(RigidRingSets, StaticDeflectionIsTheSidewallAndResidualInSeries) {
  // Hub height drop under the static load: the sidewall carries the body and
  // the axle (W_a), the residual spring carries those and the ring (W_t):
  //   δ_hub = W_a/k_sw + W_t/k_res,
  // which is W_t/k_total with k_total = k_sw·k_res/(k_sw + k_res), less
  // m_ring·g/k_sw. The engine's statics must give the exact form; the series
  // stiffness must match the set's published total vertical stiffness.
  struct Case {
    RingSet set;
    double body, axle;
    double published_tolerance;  // relative: series stiffness against the published total
  };
  for (const Case& c : {Case{car_set(), 350, 35, 1e-9}, Case{truck_set(), 3500, 350, 0.012}}) {
    const RingSet& s = c.set;
    const Model m = test::model_from_yaml(quarter_car(s, c.body, c.axle, 30000 * c.body / 350, 1500));
    ASSERT_EQ(m.dof(), 5) << s.name;  // body z, axle z, ring x, z, spin
    const double w_a = (c.body + c.axle) * kG, w_t = w_a + s.mass * kG;
    EXPECT_NEAR(m.static_state.tire_load[0], w_t, 1e-6 * w_t) << s.name;
    const int axle = dof_index(m, "axle.z"), ring = dof_index(m, "tire.ring.z");
    ASSERT_GE(axle, 0);
    ASSERT_GE(ring, 0);
    const double hub_drop = -m.static_state.z[axle], ring_drop = -m.static_state.z[ring];
    const double expected_hub = w_a / s.k_vertical + w_t / s.k_residual;
    EXPECT_NEAR(hub_drop, expected_hub, 1e-6 * expected_hub) << s.name;
    EXPECT_NEAR(ring_drop, w_t / s.k_residual, 1e-6 * w_t / s.k_residual) << s.name;
    const double k_series = s.k_vertical * s.k_residual / (s.k_vertical + s.k_residual);
    // The series form differs by the ring's weight on the sidewall: m_ring·g/k_sw.
    EXPECT_NEAR(hub_drop, w_t / k_series - s.mass * kG / s.k_vertical, 1e-6 * hub_drop) << s.name;
    EXPECT_NEAR(k_series, s.published_total_vertical, c.published_tolerance * s.published_total_vertical) << s.name;
  }
}

TEST(RigidRingSets, QuarterCarModesAreThoseOfTheSetsParameters) {
  // Without gravity (no static preload to linearise about), the five modes of
  // the quarter car: vertical from M = diag(body, axle, ring) on
  //   K = [[k_s, −k_s, 0], [−k_s, k_s + k_sw, −k_sw], [0, −k_sw, k_sw + k_res]],
  // fore-aft and spin from M = diag(m, I) on
  //   K = [[k_x + k_c, k_c·r_e], [k_c·r_e, k_θ + k_c·r_e²]],  k_c = C/σ,
  // the standing tyre's slip spring at the contact r_e below the ring centre.
  for (const RingSet& s : {car_set(), truck_set()}) {
    const bool car = s.mass < 10;
    const double body = car ? 350 : 3500, axle = car ? 35 : 350, k_susp = car ? 30000 : 300000;
    const Model m = test::model_from_yaml(quarter_car(s, body, axle, k_susp, 0, 0.0));
    const ModalResult modes = modal_analysis(m);
    ASSERT_EQ(modes.modes.size(), 5u) << s.name;
    std::vector<double> f;
    for (const Mode& mode : modes.modes) f.push_back(mode.undamped_hz);

    Eigen::Matrix3d kv, mv;
    kv << k_susp, -k_susp, 0, -k_susp, k_susp + s.k_vertical, -s.k_vertical, 0, -s.k_vertical,
        s.k_vertical + s.k_residual;
    mv = Eigen::Vector3d(body, axle, s.mass).asDiagonal();
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix3d> vertical(kv, mv);
    const double kc = s.slip_stiffness / s.relaxation;
    Eigen::Matrix2d kp, mp;
    kp << s.k_longitudinal + kc, kc * s.r_e, kc * s.r_e, s.k_rotational + kc * s.r_e * s.r_e;
    mp << s.mass, 0, 0, s.inertia;
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> in_plane(kp, mp);
    std::vector<double> expected;
    for (int i = 0; i < 3; ++i) expected.push_back(std::sqrt(vertical.eigenvalues()[i]) / kTwoPi);
    for (int i = 0; i < 2; ++i) expected.push_back(std::sqrt(in_plane.eigenvalues()[i]) / kTwoPi);
    std::sort(expected.begin(), expected.end());
    for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(f[i], expected[i], 2e-3 * expected[i]) << s.name << " mode " << i;

    // The ring's vertical mode is in the region of √((k_sw + k_res)/m_ring),
    // the ring on a held axle: it is the top eigenvalue of the vertical
    // problem, so it lies between that Rayleigh quotient (the ring's unit
    // vector) and the trace of M⁻¹K (the axle moves with the ring).
    const double ring_alone = std::sqrt((s.k_vertical + s.k_residual) / s.mass) / kTwoPi;
    const double trace = k_susp / body + (k_susp + s.k_vertical) / axle + (s.k_vertical + s.k_residual) / s.mass;
    const double ring_vertical = std::sqrt(vertical.eigenvalues()[2]) / kTwoPi;
    EXPECT_GE(ring_vertical, ring_alone) << s.name;
    EXPECT_LE(ring_vertical, std::sqrt(trace) / kTwoPi) << s.name;
    EXPECT_TRUE(std::any_of(f.begin(), f.end(), [&](double x) { return std::abs(x - ring_vertical) < 2e-3 * x; }));
    if (car) {
      // Car: 81.6 Hz on a held axle, 88.4 Hz on the 35 kg axle (FREQ_LONG,
      // 76.63 Hz, is the belt on a fixed rim without the contact).
      EXPECT_NEAR(ring_alone, 81.6, 0.1);
      EXPECT_NEAR(ring_vertical, 88.4, 0.1);
      EXPECT_LT(expected.front(), 2.0);  // body bounce
    }
  }
}

TEST(RigidRingSets, CarQuarterCarRollsOverACleatWithoutPulling) {
  // Time domain with gravity: a 10 mm × 20 mm cleat (shorter than the
  // 0.13 m contact) at 10 m/s; the contact never pulls, the run stays bounded
  // and the cleat loads the tyre, but less than a point tyre of the same
  // total stiffness would (the cams envelop the cleat).
  const RingSet s = car_set();
  const Model m = test::model_from_yaml(quarter_car(s, 350, 35, 30000, 1500));
  const RoadProfile road = test::make_road(12, 0.002, [](double x) { return x >= 6 && x < 6.02 ? 0.01 : 0.0; });
  SimulationOptions opt;
  opt.speed = 10;
  opt.rate = 5000;
  const SimulationSummary run = simulate(m, &road, opt);
  const double w = m.static_state.tire_load[0];
  EXPECT_GE(run.tires[0].min_load, 0.0);
  const int load = m.find_channel("load");
  ASSERT_GE(load, 0);
  EXPECT_GT(run.channel_stats[std::size_t(load)].max, 1.02 * w);
  EXPECT_LT(run.channel_stats[std::size_t(load)].max, w + kCarKz * 0.01);  // below the cleat pressed fully into k_total
}
