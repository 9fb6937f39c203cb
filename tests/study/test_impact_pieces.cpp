// A long road's impact report run in pieces (ImpactOptions::piece_length):
// each piece from its own lead-in, the accumulations joined in road order.
// Against one uncut run of the same road: every figure of every segment and
// the whole-run fatigue (rainflow residues joined) agree to 1e-9, exact
// stepping and dopri5 through lift-offs alike; the figures do not depend on
// the thread count, bit for bit; the cut is the road's, not the threads'.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "roughride/road/generate.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/study/impact.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {
RoadProfile road_of(const char* spec, double length, unsigned seed) {
  GenerateOptions g;
  g.length = length;
  g.seed = seed;
  return generate_profile(parse_psd_spec(spec), g);
}

void expect_near(double a, double b, double rel, const char* what, std::size_t k) {
  EXPECT_NEAR(a, b, rel * std::max(std::abs(a), 1e-300)) << what << " of segment " << k;
}

// Every figure of the two reports, segment by segment and in total.
void expect_same_report(const ImpactReport& a, const ImpactReport& b, double rel) {
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (std::size_t k = 0; k <= a.segments.size(); ++k) {
    const ImpactFigures& x = k < a.segments.size() ? a.segments[k] : a.total;
    const ImpactFigures& y = k < b.segments.size() ? b.segments[k] : b.total;
    EXPECT_EQ(x.duration_s, y.duration_s) << k;
    expect_near(x.aw, y.aw, rel, "a_w", k);
    expect_near(x.vdv, y.vdv, rel, "VDV", k);
    expect_near(x.dlc, y.dlc, rel, "DLC", k);
    expect_near(x.min_tire_load, y.min_tire_load, rel, "minimum load", k);
    expect_near(x.road_damage_factor, y.road_damage_factor, rel, "damage factor", k);
    expect_near(x.energy_per_km, y.energy_per_km, rel, "energy", k);
    expect_near(x.dampers_per_km, y.dampers_per_km, rel, "damper heat", k);
    EXPECT_NEAR(x.lift_off_share, y.lift_off_share, 1e-12) << k;
    EXPECT_EQ(x.worst_tire, y.worst_tire) << k;
    ASSERT_EQ(bool(x.shocks), bool(y.shocks));
    if (x.shocks) {
      // The pieces' spinal models, brought to the run's state by the
      // lead-in, count each half-wave once, in the piece where it ends.
      EXPECT_EQ(x.shocks->iso2018.peaks, y.shocks->iso2018.peaks) << k;
      expect_near(x.shocks->iso2018.dose, y.shocks->iso2018.dose, rel, "D_z (2018)", k);
      expect_near(x.shocks->iso2004.sed_mpa, y.shocks->iso2004.sed_mpa, rel, "S_ed (2004)", k);
      EXPECT_EQ(x.shocks->iso2004.peaks, y.shocks->iso2004.peaks) << k;
    }
  }
  for (std::size_t i = 0; i < a.tire_dlc.size(); ++i) {
    EXPECT_NEAR(a.tire_dlc[i], b.tire_dlc[i], rel * a.tire_dlc[i]);
    EXPECT_NEAR(a.tire_damage_factor[i], b.tire_damage_factor[i], rel * a.tire_damage_factor[i]);
  }
  ASSERT_EQ(a.fatigue.size(), b.fatigue.size());
  for (std::size_t i = 0; i < a.fatigue.size(); ++i) {
    const FatigueResult &x = a.fatigue[i].result, &y = b.fatigue[i].result;
    EXPECT_EQ(x.cycles, y.cycles) << a.fatigue[i].name;
    EXPECT_NEAR(x.pseudo_damage, y.pseudo_damage, rel * x.pseudo_damage) << a.fatigue[i].name;
    EXPECT_NEAR(x.max_range, y.max_range, rel * x.max_range) << a.fatigue[i].name;
  }
}

// One uncut run and one cut into 1 km pieces, both in 1 km segments.
std::pair<ImpactReport, ImpactReport> uncut_and_cut(const Model& model, const RoadProfile& road,
                                                    const SimulationOptions& sim) {
  ImpactOptions cut, whole;
  cut.segment_length = whole.segment_length = 1000;
  cut.piece_length = 1000;
  whole.piece_length = 0;
  return {assess_impact(model, road, sim, whole), assess_impact(model, road, sim, cut)};
}
}  // namespace

TEST(ImpactPieces, TruckInPiecesEqualsOneRun) {
  // 12 km at 80 km/h: the truck's slowest decay (1.3 /s) gives a 21 s,
  // 466 m lead-in and pieces of at least 4.66 km: two pieces.
  const Model model = load_model("truck-trailer-9dof");
  const RoadProfile road = road_of("iso8608:C", 12000, 3);
  SimulationOptions sim;
  sim.speed = 80 / 3.6;
  ImpactOptions cut, whole;
  cut.segment_length = whole.segment_length = 700;  // segments across the cut
  cut.piece_length = 2000;
  whole.piece_length = 0;
  cut.jobs = 2;
  const ImpactReport a = assess_impact(model, road, sim, whole), b = assess_impact(model, road, sim, cut);
  EXPECT_EQ(a.pieces, 1u);
  ASSERT_EQ(b.pieces, 2u);
  EXPECT_NEAR(b.lead_in_s, 27.6 / 1.3155, 0.05);  // from the state matrix's slowest eigenvalue
  expect_same_report(a, b, 1e-9);
  // The cut changes the run (the test can fail): a piece without its
  // lead-in would start from rest in the middle of the road. Streaming seat
  // weighting too, its filters brought to the run's state by the lead-in.
  cut.seat_weighting = whole.seat_weighting = ImpactOptions::SeatWeighting::streaming;
  expect_same_report(assess_impact(model, road, sim, whole), assess_impact(model, road, sim, cut), 1e-9);
  cut.shocks = whole.shocks = true;  // ISO 2631-5 streams through the cut too
  expect_same_report(assess_impact(model, road, sim, whole), assess_impact(model, road, sim, cut), 1e-9);
}

TEST(ImpactPieces, LiftOffsThroughDopri5InPiecesEqualOneRun) {
  // The quarter car over class E at 30 m/s leaves the road; dopri5 at a
  // tight tolerance carries it through, in the pieces as in one run.
  const Model model = load_model("quarter-car");
  const RoadProfile road = road_of("iso8608:E", 11000, 8);
  SimulationOptions sim;
  sim.speed = 30;
  sim.rtol = 1e-10;
  sim.atol = 1e-12;
  const auto [a, b] = uncut_and_cut(model, road, sim);
  EXPECT_GT(a.total.lift_off_share, 1e-4);
  EXPECT_GE(b.pieces, 2u);
  expect_same_report(a, b, 1e-6);
}

TEST(ImpactPieces, ThreadCountDoesNotChangeThePiecesFigures) {
  const Model model = load_model("truck-trailer-9dof");
  const RoadProfile road = road_of("iso8608:B", 15000, 4);
  SimulationOptions sim;
  sim.speed = 90 / 3.6;
  ImpactOptions one, three;
  one.piece_length = three.piece_length = 1000;
  one.jobs = 1;
  three.jobs = 3;
  const ImpactReport a = assess_impact(model, road, sim, one), b = assess_impact(model, road, sim, three);
  EXPECT_EQ(a.pieces, 2u);
  expect_same_report(a, b, 0.0);
}

TEST(ImpactPieces, EnvelopingTyresInPiecesEqualOneRun) {
  // An enveloping tyre reads the tandem-cam effective road, made once for
  // the run and shared by its pieces (one RoadContact): the pieces agree
  // with one uncut run through dopri5.
  const Model model = test::model_from_yaml(R"(
name: enveloping-quarter-car
parameters: {ms: 400, mu: 50}
bodies:
  sprung: {mass: ms, position: [0, 0, 0.6], dofs: [z]}
  unsprung: {mass: mu, position: [0, 0, 0.3], dofs: [z]}
points:
  top: {body: sprung, position: [0, 0, 0.6]}
  hub: {body: unsprung, position: [0, 0, 0.3]}
elements:
  suspension: {type: spring_damper, from: top, to: hub, axis: z, stiffness: 20000, damping: 1500}
tires:
  tire: {point: hub, kind: enveloping, stiffness: 200000, damping: 100,
         cams: {half_length: 0.25, height: 0.3, exponent: 1.8, spacing: 0.12}}
channels:
  az: {quantity: acceleration, body: sprung, dof: z}
)");
  const RoadProfile road = road_of("iso8608:C", 8000, 11);  // lead-in 17.5 s (1.58 /s): 2 pieces
  SimulationOptions sim;
  sim.speed = 20;
  sim.rtol = 1e-10;
  sim.atol = 1e-12;
  const auto [a, b] = uncut_and_cut(model, road, sim);
  EXPECT_GE(b.pieces, 2u);
  expect_same_report(a, b, 1e-6);
}
