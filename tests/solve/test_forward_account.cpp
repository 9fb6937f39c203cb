// The energy account of runs whose speed is a state (--longitudinal
// coastdown): the causes sum to e_kg = (v0² − v²)/2 for every element and
// tyre kind of the built-in models at the default tolerance, and the
// tandem-cam enveloping law's non-conservative slope is booked as its own
// cause, `enveloping`, which vanishes where the cams' plane and the slope
// of their mean height agree (a straight grade).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "roughride/model/model.hpp"
#include "roughride/road/load.hpp"
#include "roughride/solve/simulate.hpp"
#include "roughride/solve/spectral.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {
constexpr double kG = 9.81;

double cause(const LongitudinalSummary& l, const std::string& name) {
  for (const auto& [n, v] : l.causes)
    if (n == name) return v;
  ADD_FAILURE() << "no cause " << name;
  return 0;
}

// A coastdown at the default tolerances (rtol 1e-3, atol 1e-6).
LongitudinalSummary coast(const Model& m, const RoadProfile& road, double v0) {
  SimulationOptions opt;
  opt.longitudinal = LongitudinalMode::coastdown;
  opt.speed = v0;
  opt.rate = 100;
  return simulate(m, &road, opt).longitudinal;
}

// A generated road as `simulate` makes it for the model (cli_common's
// load_road_for): two coherent tracks for tyres that name theirs, at the
// model's own track width for `surface` tyres.
RoadProfile generated(const Model& m, const std::string& spec, double length, unsigned seed) {
  RoadLoadOptions lo;
  lo.length = length;
  lo.seed = seed;
  bool named = false, surface = false;
  for (const Tire& t : m.tires) named |= t.track != TireTrack::only, surface |= t.track == TireTrack::surface;
  if (named) lo.tracks = 2, lo.coherence = "parametric:class=C";
  if (surface) lo.track_width = model_track_width(m);
  return load_road(spec, lo);
}
}  // namespace

TEST(ForwardAccount, EveryBuiltInKindClosesAtTheDefaultTolerance) {
  // Point tyres and dampers (quarter-car, truck), stick–slip friction and
  // damped tyres (tatra-815), undamped tyres that lift off (mini-baja), on
  // 300 m of class C at 60 km/h. Before the steps that end on a knot (within
  // its tolerance, shortened to it or not) restarted from the knot's far
  // side, the mini-baja's residual was 4 % and the tatra-815's 1.5 %; before
  // a rear tyre reaching the profile's start read its first slope there,
  // the truck's was 7e-5 of e_kg. Limits: 10× above what each closes to.
  struct Case {
    const char* model;
    double share;  // |residual| / e_kg
  };
  for (const Case c : {Case{"quarter-car", 1e-7}, Case{"truck-trailer-9dof", 1e-7}, Case{"tatra-815", 2e-6},
                       Case{"mini-baja", 1e-4}}) {
    const Model m = load_model(c.model);
    const RoadProfile road = generated(m, "iso8608:C", 300, 1);
    const LongitudinalSummary l = coast(m, road, 60 / 3.6);
    EXPECT_GT(l.e_kg, 1.0) << c.model;
    EXPECT_LT(std::abs(l.residual), c.share * l.e_kg) << c.model << ": residual " << l.residual << " of " << l.e_kg;
    EXPECT_EQ(cause(l, "enveloping"), 0.0) << c.model;  // point tyres: their law is conservative
    RecordProperty(std::string(c.model) + "_residual_share", std::to_string(l.residual / l.e_kg));
  }
}

TEST(ForwardAccount, TractorOnClassBClosesWithTheEnvelopingLawsWork) {
  // Rigid-ring tyres (belt, sidewalls, slip with relaxation) on tandem cams,
  // `track: surface`, 120 m of class B from 75.5 km/h. The cams' plane
  // (slope (f − r)/l_s) and their mean height (f + r)/2 differ on short
  // waves: the work that makes is `enveloping`, 2 % of e_kg on class B
  // (the account's whole residual before it was booked). The slip forces
  // are not part of the forward motion's equation (their law takes the
  // slip relative to the rolling frame); with them in it the account was
  // ±0.03 % open within a run.
  const Model m = load_model("tractor-semitrailer");
  const RoadProfile road = generated(m, "iso8608:B", 120, 1);
  const LongitudinalSummary l = coast(m, road, 75.5 / 3.6);
  const double envelope = cause(l, "enveloping");
  EXPECT_GT(envelope, 0.005 * l.e_kg);  // the vehicle loses it to the road
  EXPECT_LT(std::abs(l.residual), 1e-5 * l.e_kg) << "residual " << l.residual << " of " << l.e_kg;
  EXPECT_LT(std::abs(l.residual), 1e-3 * envelope);
  RecordProperty("enveloping_share", std::to_string(envelope / l.e_kg));
  RecordProperty("residual_share", std::to_string(l.residual / l.e_kg));
}

TEST(ForwardAccount, TheEnvelopingWorkVanishesOnAStraightGrade) {
  // On a straight grade both cams rest on the same line: f − r = slope·l_s
  // and the mean height's slope is the grade itself, so the law is
  // conservative there. Over a 2 % climb of 4 m the tractor's enveloping
  // work is what the grade's two kinks leave (the cams' 0.3 m spacing
  // straddling them), far below g·Δh, and the grade costs g·Δh.
  const Model m = load_model("tractor-semitrailer");
  const RoadProfile climb = test::make_road(300, 0.05, [](double x) {
    return x < 50 ? 0.0 : x < 250 ? 0.02 * (x - 50) : 4.0;
  });
  const LongitudinalSummary l = coast(m, climb, 75.5 / 3.6);
  // Per kilogram of M_eff: the rotating parts' equivalent mass does not climb.
  EXPECT_NEAR(cause(l, "grade"), kG * 4.0 * m.total_mass / l.effective_mass, 1e-3 * kG * 4.0);
  EXPECT_LT(std::abs(cause(l, "enveloping")), 1e-4 * kG * 4.0) << cause(l, "enveloping");
  EXPECT_LT(std::abs(l.residual), 1e-5 * l.e_kg);
}
