// The impact report's wear indicators (the dissipated energy split by where
// the heat goes) against the closed form of a quarter car with a damped
// tyre on a long sine road: damper heat ½·cs·ω²·|Zs − Zu|² and tyre heat
// ½·ct·ω²·|Zu − A|², from the 2-DOF steady-state response (see
// test_impact.cpp for the undamped-tyre version and its tolerances).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "roughride/study/impact.hpp"
#include "test_util.hpp"

using namespace roughride;

TEST(ImpactWear, DamperAndTyreHeatMatchTheClosedForms) {
  const double ms = 250, mu = 35, ks = 16000, cs = 1000, kt = 160000, ct = 300;
  const double f = 3.981, wavelength = 5.0, amp = 0.005;
  const double v = f * wavelength, w = 2 * M_PI * f;
  const Model m = load_model("quarter-car", {{"ct", ct}});
  const RoadProfile road = test::make_road(500.0, 0.02, [&](double x) { return amp * std::sin(2 * M_PI * x / wavelength); });
  const std::complex<double> jw(0, w);
  const auto a11 = -ms * w * w + jw * cs + ks, a12 = -(jw * cs + ks), a22 = -mu * w * w + jw * (cs + ct) + ks + kt;
  const auto rhs = (kt + jw * ct) * amp;
  const auto det = a11 * a22 - a12 * a12;
  const auto zs = -a12 * rhs / det, zu = a11 * rhs / det;
  const double per_km = 1000.0 / v;  // s per km
  const double dampers = 0.5 * cs * w * w * std::norm(zs - zu) * per_km;
  const double tires = 0.5 * ct * w * w * std::norm(zu - amp) * per_km;

  SimulationOptions sim;
  sim.speed = v;
  sim.rate = 1000;
  sim.rtol = 1e-8;
  sim.atol = 1e-10;
  ImpactOptions opt;
  opt.segment_length = 100;
  const ImpactReport rep = assess_impact(m, road, sim, opt);
  ASSERT_EQ(rep.segments.size(), 5u);
  for (std::size_t k = 1; k + 1 < rep.segments.size(); ++k) {
    const ImpactFigures& s = rep.segments[k];
    SCOPED_TRACE("segment " + std::to_string(k));
    EXPECT_NEAR(s.dampers_per_km, dampers, 2e-3 * dampers);
    EXPECT_NEAR(s.tires_per_km, tires, 2e-3 * tires);
    EXPECT_EQ(s.friction_per_km, 0.0);
    EXPECT_NEAR(s.dampers_per_km + s.tires_per_km + s.friction_per_km, s.energy_per_km, 1e-9 * s.energy_per_km);
  }
}
