// The impact report against its parts: per-segment figures recombine into
// the totals, and the streaming seat weighting agrees with the exact one.
#include <gtest/gtest.h>

#include <cmath>

#include "roughride/assess/impact.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/road/iri.hpp"
#include "roughride/road/psd.hpp"

using namespace roughride;

namespace {
struct TruckRun {
  Model model = load_model("truck-trailer-9dof");
  RoadProfile road;
  SimulationOptions sim;
  TruckRun() {
    GenerateOptions g;
    g.length = 1500;
    g.seed = 5;
    road = generate_profile(parse_psd_spec("iso8608:C"), g);
    sim.speed = 80 / 3.6;
  }
};
}  // namespace

TEST(Impact, SegmentsRecombineIntoTotals) {
  TruckRun r;
  ImpactOptions opt;
  opt.segment_length = 500;
  const ImpactReport rep = assess_impact(r.model, r.road, r.sim, opt);
  ASSERT_EQ(rep.segments.size(), 3u);
  double t = 0, aw2t = 0, vdv4 = 0, energy = 0;
  for (const auto& s : rep.segments) {
    t += s.duration_s;
    aw2t += s.aw * s.aw * s.duration_s;
    vdv4 += std::pow(s.vdv, 4);
    energy += s.energy_per_km * (s.end_m - s.start_m);
  }
  EXPECT_NEAR(t, rep.total.duration_s, 1e-9);
  EXPECT_NEAR(std::sqrt(aw2t / t), rep.total.aw, 1e-9 * rep.total.aw);   // a_w² is time-additive
  EXPECT_NEAR(std::pow(vdv4, 0.25), rep.total.vdv, 1e-9 * rep.total.vdv);  // VDV⁴ is additive
  EXPECT_NEAR(energy / 1500.0, rep.total.energy_per_km, 2e-3 * rep.total.energy_per_km);
  // The road's IRI is the road module's.
  EXPECT_NEAR(rep.total.iri[0], iri(r.road, 0), 1e-12);
  // 8 h of exposure: A(8) equals a_w (z dominates, no x/y channels).
  EXPECT_NEAR(rep.total.a8, rep.total.aw, 1e-12);
}

TEST(Impact, StreamingSeatWeightingAgreesWithTheExactOne) {
  TruckRun r;
  ImpactOptions exact, streaming;
  exact.segment_length = streaming.segment_length = 0;
  exact.seat_weighting = ImpactOptions::SeatWeighting::record;
  streaming.seat_weighting = ImpactOptions::SeatWeighting::streaming;
  const ImpactReport a = assess_impact(r.model, r.road, r.sim, exact);
  const ImpactReport b = assess_impact(r.model, r.road, r.sim, streaming);
  // The IIR realisation is within 0.8 % of the analog weighting at 1 kHz.
  EXPECT_NEAR(b.total.aw, a.total.aw, 0.01 * a.total.aw);
  EXPECT_NEAR(b.total.vdv, a.total.vdv, 0.02 * a.total.vdv);
  EXPECT_DOUBLE_EQ(b.total.dlc, a.total.dlc);
}
