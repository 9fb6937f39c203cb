// Suspension kinematics from bodies and joints (model/kinematics.hpp)
// against the hand-solvable linkages: a trailing arm's motion ratio is the
// lever rule l/L and its wheel rate k·(l/L)²; a double wishbone's upright
// turns about the instant centre where the arms' lines meet, which gives its
// camber gain, the contact point's track change, the front-view roll centre
// and the coil's motion ratio in closed form; the Mini Baja's vertical
// corners have motion ratio 1 and wheel rate ks with the sprung body held.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "roughride/error.hpp"
#include "roughride/model/kinematics.hpp"
#include "roughride/solve/simulate.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {

double ratio_of(const CornerKinematics& c, const std::string& element) {
  for (const auto& [name, mr] : c.motion_ratios)
    if (name == element) return mr;
  return -1;
}

}  // namespace

TEST(SuspensionKinematics, TrailingArmFollowsTheLeverRule) {
  // Pivot at x = 0; wheel L = 0.5 m behind it; the spring l = 0.3 m behind it.
  const Model m = test::model_from_yaml(R"(
name: trailing-arm
bodies:
  arm: {mass: 20, inertia: {pitch: 0.5}, position: [-0.25, 0, 0.3], dofs: [z, pitch]}
points:
  pivot:  {body: arm, position: [0, 0, 0.3]}
  wheel:  {body: arm, position: [-0.5, 0, 0.3]}
  seat:   {body: arm, position: [-0.3, 0, 0.3]}
  anchor: {body: ground, position: [-0.3, 0, 0.6]}
joints:
  hinge: {type: custom, constrain: [z], bodies: [arm, ground], at: pivot}
elements:
  spring: {type: spring_damper, from: anchor, to: seat, axis: z, stiffness: 40000, damping: 500}
tires:
  tire: {point: wheel, stiffness: 150000}
channels:
  z: {quantity: displacement, point: wheel, axis: z}
)");
  const SuspensionKinematics k = suspension_kinematics(m, "ground");
  ASSERT_EQ(k.corners.size(), 1u);
  const CornerKinematics& c = k.corners[0];
  ASSERT_TRUE(c.moves);
  EXPECT_NEAR(ratio_of(c, "spring"), 0.3 / 0.5, 1e-12);
  EXPECT_NEAR(c.wheel_rate, 40000 * 0.36, 1e-8);
  EXPECT_NEAR(c.camber_gain, 0.0, 1e-12);
  // The same model by simulation: standing on a 1 cm step of its post the
  // wheel settles where wheel rate and tyre share the step in series.
  SimulationOptions o;
  o.rig = true;
  RoadProfile post;
  post.source = "post";
  post.dx = 0.01;
  post.track_names = {"tire"};
  post.tracks = {std::vector<double>(1001, 0.01)};
  post.tracks[0][0] = 0.0;
  o.channels = {m.find_channel("z")};
  double last = 0;
  simulate(m, &post, o, [&](double, double, std::span<const double> v) { last = v[0]; });
  EXPECT_NEAR(last, 0.01 * 150000 / (150000 + 40000 * 0.36), 1e-6);
}

TEST(SuspensionKinematics, DoubleWishboneTurnsAboutTheArmsInstantCentre) {
  // Front view (y outward, z up) of a left corner: lower arm A_l → B_l, upper
  // arm A_u → B_u, pinned to the ground (the chassis held); the upright
  // carries the ball joints and the wheel point W; a vertical coil on the
  // lower arm at 0.7 of its length.
  const Model m = test::model_from_yaml(R"(
name: double-wishbone
bodies:
  lower:   {mass: 3, inertia: {roll: 0.05}, position: [0, 0.40, 0.125], dofs: [y, z, roll]}
  upper:   {mass: 2, inertia: {roll: 0.03}, position: [0, 0.44, 0.44], dofs: [y, z, roll]}
  upright: {mass: 15, inertia: {roll: 0.5}, position: [0, 0.62, 0.30], dofs: [y, z, roll]}
points:
  a_l:    {body: lower, position: [0, 0.20, 0.15]}
  b_l:    {body: lower, position: [0, 0.60, 0.10]}
  coil:   {body: lower, position: [0, 0.48, 0.115]}
  a_u:    {body: upper, position: [0, 0.30, 0.45]}
  b_u:    {body: upper, position: [0, 0.58, 0.43]}
  bl_up:  {body: upright, position: [0, 0.60, 0.10]}
  bu_up:  {body: upright, position: [0, 0.58, 0.43]}
  wheel:  {body: upright, position: [0, 0.70, 0.30]}
  top:    {body: ground, position: [0, 0.48, 0.60]}
  pin_l:  {body: ground, position: [0, 0.20, 0.15]}
  pin_u:  {body: ground, position: [0, 0.30, 0.45]}
joints:
  inner_l: {type: custom, constrain: [y, z], bodies: [lower, ground], at: a_l}
  inner_u: {type: custom, constrain: [y, z], bodies: [upper, ground], at: a_u}
  outer_l: {type: custom, constrain: [y, z], bodies: [lower, upright], at: b_l}
  outer_u: {type: custom, constrain: [y, z], bodies: [upper, upright], at: b_u}
elements:
  spring: {type: spring, from: top, to: coil, axis: z, stiffness: 30000}
tires:
  tire: {point: wheel, stiffness: 150000}
)");
  EXPECT_EQ(m.dof(), 1);
  // The instant centre: the arms' lines meet.
  const double yl = 0.20, zl = 0.15, yb = 0.60, zb = 0.10, yu = 0.30, zu = 0.45, ybu = 0.58, zbu = 0.43;
  const double sl = (zb - zl) / (yb - yl), su = (zbu - zu) / (ybu - yu);
  const double y_ic = (zu - zl + sl * yl - su * yu) / (sl - su), z_ic = zl + sl * (y_ic - yl);
  const double yw = 0.70;
  const double omega = 1 / (yw - y_ic);  // the upright's roll per metre of wheel travel
  const SuspensionKinematics k = suspension_kinematics(m, "ground");
  const CornerKinematics& c = k.corners.at(0);
  ASSERT_TRUE(c.moves);
  ASSERT_TRUE(c.independent);
  EXPECT_NEAR(c.camber_gain, -omega * 180 / std::numbers::pi, 1e-9);
  EXPECT_NEAR(c.track_change, omega * z_ic, 1e-10);
  EXPECT_NEAR(c.roll_centre_height, yw * omega * z_ic, 1e-10);
  const double mr = 0.7 * omega * (yb - y_ic);
  EXPECT_NEAR(ratio_of(c, "spring"), mr, 1e-10);
  EXPECT_NEAR(c.wheel_rate, 30000 * mr * mr, 1e-6);
  EXPECT_GT(c.roll_centre_height, 0.0);  // the arms converge inboard and upward: a raised roll centre
}

TEST(SuspensionKinematics, MiniBajaCornersHaveMotionRatioOneAndWheelRateKs) {
  const Model m = load_model("mini-baja");
  const SuspensionKinematics k = suspension_kinematics(m);
  EXPECT_EQ(k.sprung_body, "body");
  double ks_front = 0;
  for (const auto& [name, value] : m.parameters)
    if (name == "ks_front") ks_front = value;
  ASSERT_GT(ks_front, 0);
  const CornerKinematics& fl = k.corners.at(std::size_t(m.find_tire("tire_fl")));
  EXPECT_NEAR(ratio_of(fl, "susp_fl"), 1.0, 1e-12);
  EXPECT_EQ(fl.motion_ratios.size(), 1u);  // only its own spring moves
  EXPECT_NEAR(fl.wheel_rate, ks_front, 1e-6 * ks_front);
  EXPECT_NEAR(fl.roll_centre_height, 0.0, 1e-12);
  EXPECT_THROW(suspension_kinematics(m, "chassis"), InputError);
}

TEST(SuspensionKinematics, MiniBajaLinkageHasMiniBajasWheelRatesFromItsGeometry) {
  // The linkage variant's coils are the wheel rates over MR²: the geometry
  // gives back mini-baja's wheel rates and static loads; the front corner's
  // motion ratio, camber gain and roll centre are the instant-centre closed
  // form of its parameters; the rear arm's ratio is its coil share.
  const Model linkage = load_model("mini-baja-linkage"), plain = load_model("mini-baja");
  const auto parameter = [](const Model& m, const char* name) {
    for (const auto& [n, v] : m.parameters)
      if (n == name) return v;
    ADD_FAILURE() << name;
    return 0.0;
  };
  EXPECT_EQ(linkage.dof(), 7);
  const SuspensionKinematics k = suspension_kinematics(linkage);
  EXPECT_EQ(k.sprung_body, "body");
  const double y_ic = parameter(linkage, "y_ic"), z_ic = parameter(linkage, "z_ic"), yw = 0.65;
  const double omega = 1 / (yw - y_ic);
  for (const char* t : {"tire_fl", "tire_fr", "tire_rl", "tire_rr"}) {
    const std::size_t i = std::size_t(linkage.find_tire(t));
    const bool front = t[5] == 'f';
    const CornerKinematics& c = k.corners.at(i);
    EXPECT_NEAR(c.wheel_rate, parameter(plain, front ? "ks_front" : "ks_rear"), 1e-6) << t;
    EXPECT_NEAR(linkage.static_state.tire_load[Eigen::Index(i)], plain.static_state.tire_load[Eigen::Index(i)], 1e-6) << t;
    ASSERT_EQ(c.motion_ratios.size(), 1u) << t;
    if (front) {
      EXPECT_NEAR(c.motion_ratios[0].second, 0.75 * omega * (0.58 - y_ic), 1e-10) << t;
      EXPECT_NEAR(c.camber_gain, -omega * 180 / std::numbers::pi, 1e-9) << t;
      EXPECT_NEAR(c.roll_centre_height, yw * omega * z_ic, 1e-10) << t;
    } else {
      EXPECT_NEAR(c.motion_ratios[0].second, 0.8, 1e-12) << t;
      EXPECT_NEAR(c.roll_centre_height, 0.0, 1e-12) << t;
    }
  }
}
