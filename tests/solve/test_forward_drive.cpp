// The drive mode (--longitudinal drive): a history of the force, torque or
// power at the wheels against time or distance. Against closed forms (a
// constant force on a level smooth road without resistances, a force ramp
// in time), the power that balances the level road's resistance holding the
// speed with its work the losses, a torque history being its equivalent
// force, and the history's file errors naming file, line and column.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "roughride/error.hpp"
#include "roughride/model/model.hpp"
#include "roughride/solve/simulate.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {
constexpr double kG = 9.81;

// A two-axle body (bounce, pitch) of 10 t on point tyres, with a road load.
std::string two_axle(const std::string& road_load) {
  return R"(
name: two-axle
bodies:
  body: {mass: 10000, inertia: {pitch: 30000}, position: [0, 0, 1.0], dofs: [z, pitch]}
points:
  front: {body: body, position: [2, 0, 1.0]}
  rear: {body: body, position: [-2, 0, 1.0]}
tires:
  front: {point: front, stiffness: 1.0e6, damping: 8000}
  rear: {point: rear, stiffness: 1.0e6, damping: 8000}
road_load: {)" + road_load + R"(}
channels:
  az: {quantity: acceleration, body: body, dof: z}
)";
}

double cause(const LongitudinalSummary& l, const std::string& name) {
  for (const auto& [n, v] : l.causes)
    if (n == name) return v;
  ADD_FAILURE() << "no cause " << name;
  return 0;
}

DriveHistory history(DriveHistory::Abscissa a, DriveHistory::Quantity q, std::vector<double> at,
                     std::vector<double> value) {
  DriveHistory d;
  d.abscissa = a;
  d.quantity = q;
  d.at = std::move(at);
  d.value = std::move(value);
  d.source = "test";
  return d;
}

LongitudinalSummary drive(const Model& m, const RoadProfile& road, double v0, const DriveHistory& d,
                          double duration = 0) {
  SimulationOptions opt;
  opt.longitudinal = LongitudinalMode::drive;
  opt.speed = v0;
  opt.rate = 100;
  opt.rtol = 1e-9;
  opt.atol = 1e-10;
  opt.duration = duration;
  opt.drive = d;
  return simulate(m, &road, opt).longitudinal;
}

using A = DriveHistory::Abscissa;
using Q = DriveHistory::Quantity;
}  // namespace

TEST(ForwardDrive, AConstantForceFollowsTheClosedForm) {
  // No resistances, a level smooth road: M_eff·v·dv/ds = F, so
  // v² = v0² + 2F·s/M_eff, and the drive's work is F·s, all of it kinetic.
  const Model m = test::model_from_yaml(two_axle("rotating_mass: 600"));
  const RoadProfile flat = test::make_road(400, 0.1, [](double) { return 0.0; });
  const double v0 = 10, force = 2500, meff = 10600;
  for (const DriveHistory& d : {history(A::time, Q::force, {0.0}, {force}),  // one sample, held
                                history(A::distance, Q::force, {0, 100, 400}, {force, force, force})}) {
    const LongitudinalSummary l = drive(m, flat, v0, d);
    ASSERT_NEAR(l.distance, 400, 1e-6);
    const double v = std::sqrt(v0 * v0 + 2 * force * 400 / meff);
    EXPECT_NEAR(l.v_final, v, 1e-6 * v);
    EXPECT_NEAR(l.drive_energy, force * 400, 1e-6 * force * 400);
    EXPECT_NEAR(l.traction_energy, l.drive_energy, 1e-9 * l.drive_energy);
    EXPECT_NEAR(l.e_kg, -force * 400 / meff, 1e-6 * force * 400 / meff);  // energy gained: e_kg < 0
    EXPECT_NEAR(cause(l, "drive"), l.e_kg, 1e-6 * std::abs(l.e_kg));
    EXPECT_LT(std::abs(l.residual), 1e-8 * std::abs(l.e_kg));
  }
}

TEST(ForwardDrive, AForceRampInTimeIsInterpolatedLinearly) {
  // F(t) = F1·t/T for t < T, held at F1 after: v(T) = v0 + F1·T/(2·M_eff),
  // and at 2T another F1·T/M_eff.
  const Model m = test::model_from_yaml(two_axle(""));
  const RoadProfile flat = test::make_road(800, 0.1, [](double) { return 0.0; });
  const double v0 = 10, f1 = 4000, t1 = 8, mass = 10000;
  const DriveHistory ramp = history(A::time, Q::force, {0, t1}, {0, f1});
  EXPECT_NEAR(drive(m, flat, v0, ramp, t1).v_final, v0 + f1 * t1 / (2 * mass), 1e-8);
  EXPECT_NEAR(drive(m, flat, v0, ramp, 2 * t1).v_final, v0 + 1.5 * f1 * t1 / mass, 1e-8);
}

TEST(ForwardDrive, TheLevelRoadsResistancePowerHoldsTheSpeed) {
  // P = (a + b·v0²)·v0 on a level smooth road: the force P/v balances the
  // resistances at v0, the speed stays, and the drive's work is the losses.
  const Model m = test::model_from_yaml(two_axle("CdA: 6.5, rho_air: 1.2, crr: 0.008, driveline_drag: 300"));
  const RoadProfile flat = test::make_road(1000, 0.1, [](double) { return 0.0; });
  const double v0 = 25;
  const double resistance = 0.5 * 1.2 * 6.5 * v0 * v0 + 0.008 * 10000 * kG + 300;
  const LongitudinalSummary l = drive(m, flat, v0, history(A::distance, Q::power, {0.0}, {resistance * v0}));
  EXPECT_NEAR(l.v_final, v0, 1e-6);
  const double losses = (cause(l, "aero") + cause(l, "rolling") + cause(l, "driveline")) * l.effective_mass;
  EXPECT_NEAR(l.drive_energy, losses, 1e-6 * losses);
  EXPECT_NEAR(l.drive_energy, resistance * 1000, 1e-6 * resistance * 1000);
  EXPECT_NEAR(l.drive_power_mean, resistance * v0, 1e-6 * resistance * v0);
  EXPECT_LT(std::abs(l.residual), 1e-6 * losses / l.effective_mass);
  EXPECT_GT(l.fuel_l_per_100km, 0.0);
}

TEST(ForwardDrive, ATorqueHistoryIsItsForceAtTheDriveRadius) {
  // torque / drive_radius: the same run as the equivalent force history,
  // over a rough road and through a history that changes sign (braking:
  // the traction counts only the positive work).
  const Model m = test::model_from_yaml(two_axle("CdA: 6.5, crr: 0.008, drive_radius: 0.5"));
  const RoadProfile road = test::make_road(300, 0.05, [](double x) { return 0.01 * std::sin(2 * M_PI * x / 3.0); });
  const LongitudinalSummary f = drive(m, road, 15, history(A::time, Q::force, {0, 5, 10}, {6000, -3000, 2000}));
  const LongitudinalSummary t = drive(m, road, 15, history(A::time, Q::torque, {0, 5, 10}, {3000, -1500, 1000}));
  EXPECT_NEAR(t.v_final, f.v_final, 1e-9 * f.v_final);
  EXPECT_NEAR(t.distance, f.distance, 1e-9);
  EXPECT_NEAR(t.drive_energy, f.drive_energy, 1e-9 * std::abs(f.drive_energy));
  EXPECT_GT(f.traction_energy, f.drive_energy + 1e4);  // it braked for a while
  EXPECT_GT(cause(f, "tires"), 0.01);  // the tyres' damping on the 3 m sine
  EXPECT_LT(std::abs(f.residual), 1e-6 * cause(f, "tires"));
}

TEST(ForwardDrive, ATorqueHistoryNeedsTheDriveRadius) {
  const Model m = test::model_from_yaml(two_axle("crr: 0.008"));
  const RoadProfile flat = test::make_road(100, 0.1, [](double) { return 0.0; });
  try {
    drive(m, flat, 10, history(A::time, Q::torque, {0.0}, {1000}));
    FAIL() << "must refuse";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "road_load.drive_radius");
  }
  try {
    test::model_from_yaml(two_axle("drive_radius: 0"));
    FAIL() << "must refuse";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field() + " @" + std::to_string(e.line()), "road_load.drive_radius @11");
  }
  // The mode without a history, and a history given as arrays that do not match.
  try {
    drive(m, flat, 10, DriveHistory{});
    FAIL() << "must refuse";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--drive");
  }
  DriveHistory bad = history(A::time, Q::force, {0, 1}, {1000});
  EXPECT_THROW(validate_drive_history(bad), InputError);
}

TEST(ForwardDrive, HistoryFilesAreReadAndCheckedWithLineAndColumn) {
  const DriveHistory d = parse_drive_history("# a drive\nx,power\n0,1000\n50,2000\n", "d.csv");
  EXPECT_EQ(d.abscissa, A::distance);
  EXPECT_EQ(d.quantity, Q::power);
  ASSERT_EQ(d.at.size(), 2u);
  EXPECT_DOUBLE_EQ(d.value[1], 2000);
  auto where = [](const std::string& text) {
    try {
      parse_drive_history(text, "d.csv");
    } catch (const InputError& e) {
      return e.file() + ":" + std::to_string(e.line()) + " " + e.field();
    }
    return std::string("no error");
  };
  EXPECT_EQ(where("t,force\n0,100\n2,200\n1,300\n"), "d.csv:4 t");       // t must increase
  EXPECT_EQ(where("t,force\n0,100\n1,abc\n"), "d.csv:3 force");           // not a number (the CSV reader)
  EXPECT_EQ(where("# c\nt,force,speed\n0,1,2\n"), "d.csv:2 speed");        // unknown column
  EXPECT_EQ(where("t,x,force\n0,0,1\n"), "d.csv:1 x");                     // two abscissae
  EXPECT_EQ(where("t,force,power\n0,1,2\n"), "d.csv:1 power");             // two quantities
  EXPECT_EQ(where("t\n0\n"), "d.csv:1 force");                             // no quantity
  EXPECT_EQ(where("force\n0\n"), "d.csv:1 t");                             // no abscissa
  // The CSV reader's own: a row of the wrong width (its line), no rows.
  EXPECT_EQ(where("t,force\n0,1\n1,2,3\n").rfind("d.csv:3", 0), 0u);
  EXPECT_EQ(where("t,force\n").rfind("d.csv:", 0), 0u);
  EXPECT_THROW(read_drive_history("/nonexistent/drive.csv"), InputError);
}
