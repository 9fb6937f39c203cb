// The impact report against closed forms (a quarter car on a long sine road:
// DLC, seat a_w, damper power and A(8) from the hand-derived 2-DOF frequency
// response), against an independent IRI, and against its parts: per-segment
// figures recombine into the totals, and the streaming seat weighting agrees
// with the exact one.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "roughride/assess/shocks.hpp"
#include "roughride/study/impact.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/road/iri.hpp"
#include "roughride/road/psd.hpp"
#include "iri_reference.hpp"
#include "test_util.hpp"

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
}

// Quarter car (quarter-car) at v over a long sine road of amplitude A and
// wavelength λ = 5 m, so f = v/λ = 3.981 Hz, an ISO 8041-1 Annex B frequency
// (|Wk| = 0.9648). The steady-state response follows
// from the two equations of motion solved here with complex arithmetic:
//   (−ms·ω² + jω·cs + ks)·Zs − (jω·cs + ks)·Zu = 0
//   −(jω·cs + ks)·Zs + (−mu·ω² + jω·cs + ks + kt)·Zu = kt·A
// Then per segment (100 m = 20 wavelengths, after the first segment has
// taken the start transient and the weighting's settling; the last one is
// left out too):
//   DLC  = kt·|Zu − A| / (√2·(ms + mu)·g)
//   a_w  = 0.9648·ω²·|Zs| / √2
//   P    = ½·cs·ω²·|Zs − Zu|²   (the only damper; no tyre damping)
//   A(8) = a_w·√(2 h / 8 h) = a_w / 2 for a 2 h exposure.
// Tolerances: the table value carries 4 digits (5e-5), a segment holds
// 20 periods but ends on a sample (1 of ~5000 samples: 2e-4), the road is
// sampled every 2 cm (interpolation loss ~5e-5); 1e-3 covers them
// (measured: a_w and DLC 1.6e-4, energy 4.8e-4 at worst). The streaming IIR
// weighting is within 0.8 % of the analog one at 1 kHz over the band, but
// at 4 Hz it measured 1.5e-4 as well: 2e-3. The first segment is 1.8 % off
// in DLC (the transient), which is why it is left out.
TEST(Impact, QuarterCarOnSineRoadMatchesClosedForms) {
  const double ms = 250, mu = 35, ks = 16000, cs = 1000, kt = 160000;  // quarter-car.yaml
  const double wk = 0.9648, f = 3.981, wavelength = 5.0, amp = 0.005;
  const double v = f * wavelength, w = 2 * M_PI * f;
  const Model m = load_model("quarter-car");
  const RoadProfile road = test::make_road(1500.0, 0.02, [&](double x) { return amp * std::sin(2 * M_PI * x / wavelength); });
  const std::complex<double> jw(0, w);
  const auto a11 = -ms * w * w + jw * cs + ks, a12 = -(jw * cs + ks), a22 = -mu * w * w + jw * cs + ks + kt;
  const auto det = a11 * a22 - a12 * a12;
  const auto zs = -a12 * kt * amp / det, zu = a11 * kt * amp / det;
  const double dlc = kt * std::abs(zu - amp) / (std::sqrt(2.0) * (ms + mu) * m.gravity);
  const double aw = wk * w * w * std::abs(zs) / std::sqrt(2.0);
  const double power = 0.5 * cs * w * w * std::norm(zs - zu);
  const double energy_per_km = power * 1000.0 / v;  // J/km
  ASSERT_LT(dlc, 0.5);  // no lift-off: the linear closed form holds

  SimulationOptions sim;
  sim.speed = v;
  sim.rate = 1000;
  sim.rtol = 1e-8;
  sim.atol = 1e-10;
  for (auto weighting : {ImpactOptions::SeatWeighting::record, ImpactOptions::SeatWeighting::streaming}) {
    const bool exact = weighting == ImpactOptions::SeatWeighting::record;
    SCOPED_TRACE(exact ? "record (FFT) weighting" : "streaming (IIR) weighting");
    ImpactOptions opt;
    opt.segment_length = 100;
    opt.exposure_s = 2 * 3600;
    opt.seat_weighting = weighting;
    opt.shocks = true;
    const ImpactReport rep = assess_impact(m, road, sim, opt);
    EXPECT_EQ(rep.seat_channel, "body.az");
    // ISO 2631-5:2018: the spine's response to the seat's sine is a sine of
    // |H(f)|·ω²|Zs|; each positive half-wave peaks there, one per period.
    const auto h = spinal_transfer_2018(f);
    const double spine_peak = std::hypot(h[0], h[1]) * w * w * std::abs(zs);
    ASSERT_EQ(rep.segments.size(), 15u);
    for (std::size_t k = 1; k + 1 < rep.segments.size(); ++k) {
      const ImpactFigures& s = rep.segments[k];
      SCOPED_TRACE("segment " + std::to_string(k));
      EXPECT_NEAR(s.dlc, dlc, 1e-3 * dlc);
      EXPECT_NEAR(s.aw, aw, (exact ? 1e-3 : 2e-3) * aw);
      EXPECT_NEAR(s.a8, 0.5 * aw, (exact ? 1e-3 : 2e-3) * 0.5 * aw);
      EXPECT_NEAR(s.energy_per_km, energy_per_km, 1e-3 * energy_per_km);
      EXPECT_EQ(s.lift_off_share, 0.0);
      ASSERT_TRUE(s.shocks);
      const ShockDose2018& d = s.shocks->iso2018;
      EXPECT_NEAR(double(d.peaks), 20, 1);  // 100 m of 5 m waves
      EXPECT_NEAR(d.dose / (1.07 * std::pow(double(d.peaks), 1.0 / 6.0)), spine_peak, 5e-3 * spine_peak);
      EXPECT_NEAR(d.largest_peak, spine_peak, 5e-3 * spine_peak);
    }
    // The road's IRI: the independent ASTM E1926 implementation.
    const double ref = test::reference_iri(road.tracks[0], road.dx);
    ASSERT_EQ(rep.total.iri.size(), 1u);
    EXPECT_NEAR(rep.total.iri[0], ref, 1e-9 * ref);
    EXPECT_EQ(rep.total.hri, -1.0);  // one track
  }
}

// The accumulations on a second thread see the same samples in the same
// order: every figure equals the single-threaded run's exactly, streaming
// seat weighting and fatigue included, on a run long enough for many blocks.
TEST(Impact, ThreadCountDoesNotChangeTheFigures) {
  TruckRun r;
  ImpactOptions one, two;
  one.segment_length = two.segment_length = 250;
  one.seat_weighting = two.seat_weighting = ImpactOptions::SeatWeighting::streaming;
  one.jobs = 1;
  two.jobs = 2;
  const ImpactReport a = assess_impact(r.model, r.road, r.sim, one);
  const ImpactReport b = assess_impact(r.model, r.road, r.sim, two);
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (std::size_t k = 0; k <= a.segments.size(); ++k) {
    const ImpactFigures& x = k < a.segments.size() ? a.segments[k] : a.total;
    const ImpactFigures& y = k < b.segments.size() ? b.segments[k] : b.total;
    EXPECT_EQ(x.aw, y.aw);
    EXPECT_EQ(x.vdv, y.vdv);
    EXPECT_EQ(x.dlc, y.dlc);
    EXPECT_EQ(x.min_tire_load, y.min_tire_load);
    EXPECT_EQ(x.road_damage_factor, y.road_damage_factor);
    EXPECT_EQ(x.energy_per_km, y.energy_per_km);
    EXPECT_EQ(x.duration_s, y.duration_s);
  }
  ASSERT_EQ(a.fatigue.size(), b.fatigue.size());
  for (std::size_t i = 0; i < a.fatigue.size(); ++i) {
    EXPECT_EQ(a.fatigue[i].result.pseudo_damage, b.fatigue[i].result.pseudo_damage);
    EXPECT_EQ(a.fatigue[i].result.cycles, b.fatigue[i].result.cycles);
  }
}

TEST(Impact, TheDamageExponentIsTheOneUsed) {
  // With n = 2 the damage factor is E[(P/P_s)²] = (mean² + σ²)/P_s², which
  // is 1 + DLC² where the mean load is the static one (no lift-off on class
  // C at 80 km/h): an exponent other than the default 4 is not ignored.
  TruckRun r;
  ImpactOptions opt;
  opt.damage_exponent = 2;
  const ImpactReport rep = assess_impact(r.model, r.road, r.sim, opt);
  ASSERT_FALSE(rep.tire_dlc.empty());
  for (std::size_t i = 0; i < rep.tire_dlc.size(); ++i)
    EXPECT_NEAR(rep.tire_damage_factor[i], 1 + rep.tire_dlc[i] * rep.tire_dlc[i], 2e-3) << "tyre " << i;
}
