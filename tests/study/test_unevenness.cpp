// The unevenness's cost of a coastdown (study/unevenness.hpp): on a long
// grade with 5 m waves on it, the smoothed profile keeps the grade and drops
// the waves, so the smooth run equals an independent run on the bare grade,
// and what the waves cost is the difference; on the bare grade the cost is
// zero.
#include <gtest/gtest.h>

#include <cmath>

#include "roughride/study/unevenness.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {
const char* kCart = R"(
name: cart
bodies:
  body: {mass: 1200, position: [0, 0, 0.5], dofs: [z]}
points:
  p: {body: body, position: [0, 0, 0.5]}
tires:
  t: {point: p, stiffness: 2.0e5, damping: 1500}
road_load: {CdA: 0.7, crr: 0.01}
channels:
  body.az: {quantity: acceleration, body: body, dof: z}
)";
}  // namespace

TEST(Unevenness, SmoothedRunIsTheBareGradeAndTheWavesCostTheRest) {
  const Model m = test::model_from_yaml(kCart);
  const double grade = 0.01, amp = 0.01, wavelength = 5.0;
  const RoadProfile bare = test::make_road(400.0, 0.05, [&](double x) { return grade * x; });
  const RoadProfile wavy = test::make_road(400.0, 0.05, [&](double x) {
    return grade * x + amp * std::sin(2 * M_PI * x / wavelength);
  });
  SimulationOptions o;
  o.longitudinal = LongitudinalMode::coastdown;
  o.speed = 60 / 3.6;
  o.distance = 300;
  o.channels = {0};
  const LongitudinalSummary on_wavy = simulate(m, &wavy, o).longitudinal;
  const LongitudinalSummary on_bare = simulate(m, &bare, o).longitudinal;
  const UnevennessCost c = unevenness_cost(m, wavy, o, on_wavy);
  // A centred 30 m average of a 5 m sine leaves 0 (six whole waves), of a
  // grade the grade; in the first 15 m the window narrows and keeps some of
  // the waves, a small part of the run.
  EXPECT_NEAR(c.smooth.e_kg, on_bare.e_kg, 0.01 * on_bare.e_kg);
  EXPECT_GT(c.e_kg, 0.0);  // the waves slow it down
  EXPECT_NEAR(c.e_kg, on_wavy.e_kg - c.smooth.e_kg, 1e-12);
  EXPECT_NEAR(c.share, c.e_kg / on_wavy.e_kg, 1e-12);
  // On the bare grade the smoothing changes nothing: no cost.
  const UnevennessCost none = unevenness_cost(m, bare, o, on_bare);
  EXPECT_NEAR(none.e_kg, 0.0, 1e-6 * on_bare.e_kg);
}
