// The per-axis seat report of the impact study against a closed form: a
// rigid body (bounce z, roll, pitch) on four damped point tyres at
// (±a, ±T), driven over two sine tracks. With the CG in the middle of the
// tyres the stiffness and damping matrices are diagonal, so each DOF is a
// single-DOF system forced by the tyres' road phasors:
//   Z = Σ (k + jωc)·R_i / (4(k + jωc) − m·ω²)
//   Φ = Σ y_i·(k + jωc)·R_i / (4(k + jωc)·T² − I_roll·ω²)
//   Θ = Σ x_i·(k + jωc)·R_i / (4(k + jωc)·a² − I_pitch·ω²)
// A seat point h above the CG moves h·Θ fore-aft and h·Φ sideways (small
// angles; the signs do not matter for amplitudes). At f = 3.981 Hz, an
// ISO 8041-1 Annex B frequency, |Wk| = 0.9648, |Wd| = 0.5143,
// |We| = 0.2543; a sine of amplitude X has r.m.s.
// X/√2. Then a_v = √((1.4·a_wx)² + (1.4·a_wy)² + a_wz²) and
// A(8) = a_v·√(4 h / 8 h) for a 4 h exposure (the forestry-skidder study's forms).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "roughride/study/impact.hpp"
#include "study/rigid_body_model.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {
constexpr double m = 2000, Ir = 800, Ip = 3000, k = 100000, c = 3000, a = 1.0, T = 0.8, h = 0.5;

}  // namespace

TEST(ImpactSeatAxes, RigidBodyOnSineTracksMatchesClosedForms) {
  const double f = 3.981, wavelength = 5.0, A = 0.004, B = 0.003;  // left A·sin, right B·cos
  const double v = f * wavelength, w = 2 * M_PI * f;
  const double wk = 0.9648, wd = 0.5143, we = 0.2543;
  const Model model = test::model_from_yaml(test::kRigidBodyOnFourTyres);

  RoadProfile road;
  road.source = "two sine tracks";
  road.dx = 0.02;
  road.track_names = {"left", "right"};
  const std::size_t n = std::size_t(std::llround(700.0 / road.dx)) + 1;
  road.tracks.assign(2, std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const double x = double(i) * road.dx;
    road.tracks[0][i] = A * std::sin(2 * M_PI * x / wavelength);
    road.tracks[1][i] = B * std::cos(2 * M_PI * x / wavelength);
  }

  // Phasors (e^{jωt}) of the road under each tyre; the rear reads it 2a later.
  using C = std::complex<double>;
  const C j(0, 1), delay = std::exp(-j * w * (2 * a) / v), kc = k + j * w * c;
  const C r_fl = -j * A, r_rl = -j * A * delay, r_fr = B, r_rr = B * delay;
  const C Z = kc * (r_fl + r_fr + r_rl + r_rr) / (4.0 * kc - m * w * w);
  const C Phi = kc * T * (r_fl + r_rl - r_fr - r_rr) / (4.0 * kc * T * T - Ir * w * w);
  const C Theta = kc * a * (r_fl + r_fr - r_rl - r_rr) / (4.0 * kc * a * a - Ip * w * w);
  const double w2 = w * w / std::sqrt(2.0);  // amplitude → r.m.s. of the acceleration
  const double rms_z = w2 * std::abs(Z), rms_x = w2 * h * std::abs(Theta), rms_y = w2 * h * std::abs(Phi);
  const double rms_roll = w2 * std::abs(Phi), rms_pitch = w2 * std::abs(Theta);
  const double awz = wk * rms_z, awx = wd * rms_x, awy = wd * rms_y;
  const double av = std::sqrt(std::pow(1.4 * awx, 2) + std::pow(1.4 * awy, 2) + awz * awz);

  SimulationOptions sim;
  sim.speed = v;
  sim.rate = 1000;
  sim.rtol = 1e-8;
  sim.atol = 1e-10;
  ImpactOptions opt;
  opt.segment_length = 100;
  opt.exposure_s = 4 * 3600;
  const ImpactReport rep = assess_impact(model, road, sim, opt);
  ASSERT_EQ(rep.segments.size(), 7u);
  // The first segment holds the start transient (decay time ≤ 0.5 s, 5 s
  // per segment): left out, as is the last (the weighting's end effect).
  for (std::size_t s = 1; s + 1 < rep.segments.size(); ++s) {
    const ImpactFigures& fig = rep.segments[s];
    SCOPED_TRACE("segment " + std::to_string(s));
    ASSERT_EQ(fig.seat_axes.size(), 5u);
    const struct {
      const char* axis;
      const char* channel;
      Weighting weighting;
      double rms, aw;
    } expected[] = {{"x", "seat.ax", Weighting::Wd, rms_x, awx},
                    {"y", "seat.ay", Weighting::Wd, rms_y, awy},
                    {"z", "seat.az", Weighting::Wk, rms_z, awz},
                    {"roll", "seat.aroll", Weighting::We, rms_roll, we * rms_roll},
                    {"pitch", "seat.apitch", Weighting::We, rms_pitch, we * rms_pitch}};
    for (std::size_t i = 0; i < 5; ++i) {
      const SeatAxisFigures& got = fig.seat_axes[i];
      SCOPED_TRACE(got.axis);
      EXPECT_EQ(got.axis, expected[i].axis);
      EXPECT_EQ(got.channel, expected[i].channel);
      EXPECT_EQ(got.weighting, expected[i].weighting);
      // The table's factors carry 4 digits (rounding up to 2e-4 for We's
      // 0.2543); a 100 m segment holds 20 periods and ends on a sample
      // (2e-4). Measured: unweighted within 7e-5, weighted within 2.5e-4.
      EXPECT_NEAR(got.rms, expected[i].rms, 1e-3 * expected[i].rms);
      EXPECT_NEAR(got.aw, expected[i].aw, 1.5e-3 * expected[i].aw);
    }
    EXPECT_NEAR(fig.aw, awz, 1.5e-3 * awz);  // the z figure the report always had
    EXPECT_NEAR(fig.av_health, av, 1.5e-3 * av);
    EXPECT_NEAR(fig.av, av, 1.5e-3 * av);  // the key "av" keeps its meaning
    EXPECT_NEAR(fig.a8_av, av * std::sqrt(0.5), 1.5e-3 * av);
    // The EU A(8) stays the directive's highest-axis form.
    const double dominant = std::max({1.4 * awx, 1.4 * awy, awz});
    EXPECT_NEAR(fig.a8, dominant * std::sqrt(0.5), 1.5e-3 * dominant);
  }
}

TEST(ImpactSeatAxes, QuarterCarReportsZOnly) {
  const Model model = load_model("quarter-car");
  const RoadProfile road = test::make_road(200.0, 0.05, [](double x) { return 0.003 * std::sin(x); });
  SimulationOptions sim;
  sim.speed = 15;
  ImpactOptions opt;
  opt.segment_length = 0;
  const ImpactReport rep = assess_impact(model, road, sim, opt);
  ASSERT_EQ(rep.total.seat_axes.size(), 1u);
  EXPECT_EQ(rep.total.seat_axes[0].axis, "z");
  EXPECT_EQ(rep.total.seat_axes[0].channel, "body.az");
  EXPECT_EQ(rep.total.seat_axes[0].aw, rep.total.aw);
  // No x or y: a_v(health) is a_w z, and A(8) in both forms the same.
  EXPECT_EQ(rep.total.av_health, rep.total.aw);
  EXPECT_NEAR(rep.total.a8_av, rep.total.a8, 1e-12 * rep.total.a8);
}
