// Forward motion as a state (--longitudinal coastdown, cruise): against the
// closed form of M_eff·v·dv/ds = −(a + b·v²) on a flat smooth road, the
// grade's m·g·Δh, the energy account (the causes sum to e_kg) on a rough
// road, and a cruise whose drive work is the losses.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "roughride/error.hpp"
#include "roughride/model/model.hpp"
#include "roughride/road/load.hpp"
#include "roughride/solve/simulate.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {
constexpr double kG = 9.81;

// A two-axle body (bounce, pitch) on point tyres, with a road load.
std::string two_axle(const std::string& road_load, const std::string& tyre_extra = "") {
  return R"(
name: two-axle
bodies:
  body: {mass: 10000, inertia: {pitch: 30000}, position: [0, 0, 1.0], dofs: [z, pitch]}
points:
  front: {body: body, position: [2, 0, 1.0]}
  rear: {body: body, position: [-2, 0, 1.0]}
tires:
  front: {point: front, stiffness: 1.0e6, damping: 8000)" + tyre_extra + R"(}
  rear: {point: rear, stiffness: 1.0e6, damping: 8000)" + tyre_extra + R"(}
road_load: {)" + road_load + R"(}
channels:
  az: {quantity: acceleration, body: body, dof: z}
  ax: {quantity: acceleration, point: front, axis: x}
)";
}

double cause(const LongitudinalSummary& l, const std::string& name) {
  for (const auto& [n, v] : l.causes)
    if (n == name) return v;
  ADD_FAILURE() << "no cause " << name;
  return 0;
}

SimulationSummary run(LongitudinalMode mode, const Model& m, const RoadProfile& road, double v0, double rtol) {
  SimulationOptions opt;
  opt.longitudinal = mode;
  opt.speed = v0;
  opt.rate = 100;
  opt.rtol = rtol;
  opt.atol = 1e-10;
  return simulate(m, &road, opt);
}

SimulationSummary coast(const Model& m, const RoadProfile& road, double v0, double rtol = 1e-9) {
  return run(LongitudinalMode::coastdown, m, road, v0, rtol);
}
}  // namespace

TEST(ForwardMotion, CoastdownOnAFlatRoadFollowsTheClosedForm) {
  // a = c_rr·M·g + f0, b = ½ρ·CdA, M_eff = M + m_rot:
  // v(s)² = (v0² + a/b)·exp(−2b·s/M_eff) − a/b.
  const Model m = test::model_from_yaml(
      two_axle("CdA: 6.5, rho_air: 1.2, crr: 0.008, driveline_drag: 300, rotating_mass: 600"));
  const RoadProfile road = test::make_road(714, 0.1, [](double) { return 0.0; });
  const double v0 = 77 / 3.6, mass = 10000, meff = 10600;
  const double a = 0.008 * mass * kG + 300, b = 0.5 * 1.2 * 6.5;
  const SimulationSummary s = coast(m, road, v0);
  const LongitudinalSummary& l = s.longitudinal;
  EXPECT_NEAR(l.distance, 714, 1e-6);
  const double v_end = std::sqrt((v0 * v0 + a / b) * std::exp(-2 * b * 714 / meff) - a / b);
  EXPECT_NEAR(l.v_final, v_end, 1e-4 * v_end);
  EXPECT_NEAR(l.e_kg, 0.5 * (v0 * v0 - v_end * v_end), 1e-4 * l.e_kg);
  // The split: drag, rolling and driveline, each its own closed form over
  // the run: ∫(a_i + b_i·v²) ds / M_eff.
  EXPECT_NEAR(cause(l, "rolling"), 0.008 * mass * kG * 714 / meff, 1e-4 * cause(l, "rolling"));
  EXPECT_NEAR(cause(l, "driveline"), 300 * 714 / meff, 1e-6 * cause(l, "driveline"));
  EXPECT_NEAR(cause(l, "aero") + cause(l, "rolling") + cause(l, "driveline"), l.e_kg, 1e-4 * l.e_kg);
  EXPECT_NEAR(l.residual, 0.0, 1e-6 * l.e_kg);
  EXPECT_FALSE(l.stopped);
}

TEST(ForwardMotion, SpeedDependentRollingResistanceFollowsItsClosedForm) {
  // c_rr(v) = c_rr·(1 + k·v) alone (no drag, no driveline): M·v·dv/ds =
  // −c_rr·M·g·(1 + k·v), so s(v) = [(v0 − v)/k − ln((1 + k·v0)/(1 + k·v))/k²]/(c_rr·g);
  // v at 500 m is its root, found here by bisection. Without the speed term
  // the speed would be √(v0² − 2·c_rr·g·s): 17.4 against 14.7 m/s.
  const double crr = 0.01, k = 0.05, v0 = 20.0, s_end = 500;
  const Model m = test::model_from_yaml(two_axle("crr: 0.01, crr_speed: 0.05"));
  const RoadProfile road = test::make_road(s_end, 0.1, [](double) { return 0.0; });
  const auto distance_to = [&](double v) {
    return ((v0 - v) / k - std::log((1 + k * v0) / (1 + k * v)) / (k * k)) / (crr * kG);
  };
  double lo = 0, hi = v0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (distance_to(mid) > s_end ? lo : hi) = mid;
  }
  const double v_end = 0.5 * (lo + hi);
  const LongitudinalSummary l = coast(m, road, v0).longitudinal;
  EXPECT_NEAR(l.v_final, v_end, 1e-4 * v_end);
  EXPECT_GT(std::abs(v_end - std::sqrt(v0 * v0 - 2 * crr * kG * s_end)), 1.0);  // the term matters here
  EXPECT_NEAR(cause(l, "rolling"), l.e_kg, 1e-4 * l.e_kg);
}

TEST(ForwardMotion, ViscousDrivelineLossSlowsLinearlyWithDistance) {
  // driveline_viscous c alone: M·v·dv/ds = −c·v, so v(s) = v0 − c·s/M: from
  // 20 m/s, 100 N·s/m on 10 t over 500 m leave 15 m/s, all of it "driveline".
  const Model m = test::model_from_yaml(two_axle("driveline_viscous: 100"));
  const RoadProfile road = test::make_road(500, 0.1, [](double) { return 0.0; });
  const LongitudinalSummary l = coast(m, road, 20.0).longitudinal;
  EXPECT_NEAR(l.v_final, 20.0 - 100 * 500 / 10000.0, 1e-4);
  EXPECT_NEAR(cause(l, "driveline"), l.e_kg, 1e-4 * l.e_kg);
}

TEST(ForwardMotion, AGradeCostsExactlyTheWeightTimesTheRise) {
  // Only a constant driveline drag: on the flat e_kg = f0·s/M; a 3 % climb of
  // 6 m adds g·Δh (the potential energy of the whole vehicle, which the
  // tyres' normals on the slope take from the forward motion).
  const Model m = test::model_from_yaml(two_axle("driveline_drag: 500"));
  const RoadProfile flat = test::make_road(400, 0.1, [](double) { return 0.0; });
  const RoadProfile climb = test::make_road(400, 0.1, [](double x) {
    return x < 100 ? 0.0 : x < 300 ? 0.03 * (x - 100) : 6.0;
  });
  const double v0 = 20;
  const LongitudinalSummary lf = coast(m, flat, v0).longitudinal;
  const LongitudinalSummary lc = coast(m, climb, v0).longitudinal;
  EXPECT_NEAR(lf.e_kg, 500 * 400 / 10000.0, 1e-6);
  EXPECT_NEAR(cause(lc, "grade"), kG * 6.0, 1e-3 * kG * 6.0);
  EXPECT_NEAR(lc.e_kg - lf.e_kg, kG * 6.0, 0.01 * kG * 6.0);  // plus the ride's damper heat at the grade's kinks
  EXPECT_NEAR(lc.residual, 0.0, 1e-4 * lc.e_kg);
}

TEST(ForwardMotion, RoughRoadSlowsTheTruckAndTheAccountCloses) {
  // The 9-DOF truck (point tyres, dampers) on class C, and the same on a
  // smooth road: the unevenness costs energy, all of it in the dampers,
  // the tyres and the vibration; the causes sum to e_kg.
  const Model m = load_model("truck-trailer-9dof");
  RoadLoadOptions lo;
  lo.length = 300;
  lo.seed = 2;
  const RoadProfile rough = load_road("iso8608:C", lo);
  const RoadProfile smooth = test::make_road(300, 0.05, [](double) { return 0.0; });
  const LongitudinalSummary r = coast(m, rough, 60 / 3.6, 1e-7).longitudinal;
  const LongitudinalSummary f = coast(m, smooth, 60 / 3.6, 1e-7).longitudinal;
  EXPECT_GT(r.e_kg, f.e_kg + 1.0);  // J/kg
  EXPECT_NEAR(r.e_kg, f.e_kg + cause(r, "dampers") + cause(r, "tires") + cause(r, "vibration") + cause(r, "grade"),
              0.01 * r.e_kg);
  EXPECT_LT(std::abs(r.residual), 1e-3 * r.e_kg);
}

TEST(ForwardMotion, ModelsWhoseBodyIsFreeForeAftAreRefused) {
  const Model m = load_model("skidder");
  const RoadProfile flat = test::make_road(50, 0.1, [](double) { return 0.0; });
  SimulationOptions opt;
  opt.longitudinal = LongitudinalMode::coastdown;
  opt.speed = 2;
  try {
    simulate(m, &flat, opt);
    FAIL() << "must refuse";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--longitudinal");
    EXPECT_NE(std::string(e.what()).find("chassis.x"), std::string::npos) << e.what();
  }
}

namespace {
SimulationSummary cruise(const Model& m, const RoadProfile& road, double v) {
  return run(LongitudinalMode::cruise, m, road, v, 1e-8);
}
}  // namespace

TEST(ForwardMotion, CruiseHoldsItsSpeedAndItsDriveWorkIsTheLosses) {
  // On a level smooth road the controller starts in balance: the speed stays
  // put and the drive's power is the resistances' a + b·v² times v.
  const Model m = test::model_from_yaml(two_axle("CdA: 6.5, rho_air: 1.2, crr: 0.008, driveline_drag: 300"));
  const RoadProfile flat = test::make_road(1000, 0.1, [](double) { return 0.0; });
  const double v = 25;
  const LongitudinalSummary l = cruise(m, flat, v).longitudinal;
  const double force = 0.5 * 1.2 * 6.5 * v * v + 0.008 * 10000 * kG + 300;
  EXPECT_LT(l.speed_deviation_max, 1e-6);
  EXPECT_NEAR(l.drive_force_mean, force, 1e-6 * force);
  EXPECT_NEAR(l.drive_energy, force * 1000, 1e-6 * force * 1000);
  EXPECT_NEAR(l.drive_power_mean, force * v, 1e-6 * force * v);
  // Fuel: J → kWh × 200 g/kWh → kg / 0.835 kg/L, per 100 km.
  EXPECT_NEAR(l.fuel_l_per_100km, force * 1e5 / 3.6e6 * 0.2 / 0.835, 1e-6 * l.fuel_l_per_100km);

  // A 2 % climb of 6 m within the run: the drive adds m·g·Δh, the speed dips
  // and recovers, and the account closes.
  const RoadProfile climb = test::make_road(1000, 0.1, [](double x) {
    return x < 200 ? 0.0 : x < 500 ? 0.02 * (x - 200) : 6.0;
  });
  const LongitudinalSummary c = cruise(m, climb, v).longitudinal;
  EXPECT_GT(c.speed_deviation_max, 0.01);
  EXPECT_LT(c.speed_deviation_max, 0.5);
  EXPECT_NEAR(cause(c, "grade"), kG * 6.0, 1e-3 * kG * 6.0);
  // The drive's extra work is the climb, give or take the drag of the
  // controller's dip and overshoot: within 3 %.
  EXPECT_NEAR(c.drive_energy - l.drive_energy, 10000 * kG * 6.0, 0.03 * 10000 * kG * 6.0);
  EXPECT_LT(std::abs(c.residual), 1e-4 * std::abs(cause(c, "drive")));
}

TEST(ForwardMotion, CruisingARoughRoadTakesMoreFuelThanASmoothOne) {
  // The roughness's fuel is what its dampers and tyres turn into heat.
  const Model m = load_model("truck-trailer-9dof");
  RoadLoadOptions lo;
  lo.length = 300;
  lo.seed = 5;
  const RoadProfile rough = load_road("iso8608:C", lo);
  const RoadProfile smooth = test::make_road(300, 0.05, [](double) { return 0.0; });
  const LongitudinalSummary r = cruise(m, rough, 60 / 3.6).longitudinal;
  const LongitudinalSummary s = cruise(m, smooth, 60 / 3.6).longitudinal;
  EXPECT_GT(r.fuel_l_per_100km, s.fuel_l_per_100km);
  // The excess is the heat of the ride and the profile's net rise, less the
  // drag saved where the controller lets the speed dip: within 15 %.
  const double heat = (cause(r, "dampers") + cause(r, "tires") + cause(r, "grade")) * r.effective_mass;
  EXPECT_NEAR(r.drive_energy - s.drive_energy, heat, 0.15 * heat);
  EXPECT_LT(std::abs(r.residual), 1e-3 * std::abs(cause(r, "drive")));
}

TEST(ForwardMotion, RoadLoadKeysAreCheckedWithFileLineAndField) {
  auto field_of = [](const std::string& road_load, const std::string& tyre_extra = "") {
    try {
      test::model_from_yaml(two_axle(road_load, tyre_extra));
    } catch (const InputError& e) {
      return e.field() + " @" + std::to_string(e.line());
    }
    return std::string("no error");
  };
  EXPECT_EQ(field_of("CdA: -1"), "road_load.CdA @11");
  EXPECT_EQ(field_of("Cd: 0.6"), "road_load.Cd @11");
  EXPECT_EQ(field_of("crr: 0.01", ", rolling_resistance: -0.01"), "tires.front.rolling_resistance @9");
  // A tyre's own coefficient wins over the model's.
  const Model m = test::model_from_yaml(two_axle("crr: 0.01", ", rolling_resistance: 0.005"));
  EXPECT_DOUBLE_EQ(m.tires[0].rolling_resistance, 0.005);
  EXPECT_DOUBLE_EQ(test::model_from_yaml(two_axle("crr: 0.01")).tires[0].rolling_resistance, 0.01);
}
