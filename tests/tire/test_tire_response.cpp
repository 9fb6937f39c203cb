// tire_response: every kind's contact force and partials. The tangents are
// checked against central differences of the force itself (a second
// method: the point law's tangents are analytic), and the kind table
// against what the laws do.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "roughride/tire/kinds.hpp"
#include "roughride/tire/response.hpp"

namespace roughride {
namespace {

Tire tire_of(TireKind kind) {
  Tire t;
  t.kind = kind;
  t.stiffness = kind == TireKind::footprint ? 4e5 : 8e5;  // footprint: N/m per rad of arc
  t.damping = 600;
  t.radius = 0.5;
  return t;
}

struct Partials {
  double dfz_dw, dfx_dw, dfz_dv, dfx_dv, dfz_ds, dfx_ds;
};

// Central differences of tire_response<false> in w, w' and s (for s, the
// point and enveloping kinds move the road height under them with the
// road's slope, as the engine does).
Partials differences(const Tire& t, double w, double v, TireRoadInput in) {
  const auto force = [&](double dw, double dv, double ds) {
    TireRoadInput moved = in;
    moved.distance += ds;
    moved.elevation += in.road_slope * ds;
    return tire_response<false>(t, w + dw, v + dv, moved).contact;
  };
  const double hw = 1e-6, hv = 1e-4, hs = 1e-5;
  const ContactForce wp = force(hw, 0, 0), wm = force(-hw, 0, 0), vp = force(0, hv, 0), vm = force(0, -hv, 0);
  const ContactForce sp = force(0, 0, hs), sm = force(0, 0, -hs);
  return {(wp.fz - wm.fz) / (2 * hw), (wp.fx - wm.fx) / (2 * hw), (vp.fz - vm.fz) / (2 * hv),
          (vp.fx - vm.fx) / (2 * hv), (sp.fz - sm.fz) / (2 * hs), (sp.fx - sm.fx) / (2 * hs)};
}

void expect_tangents_match(const Tire& t, double w, double v, const TireRoadInput& in) {
  const TireContactResponse r = tire_response<true>(t, w, v, in);
  ASSERT_TRUE(r.contact.in_contact);
  const Partials d = differences(t, w, v, in);
  const double scale_w = std::abs(d.dfz_dw) + 1.0, scale_v = std::abs(d.dfz_dv) + 1.0;
  EXPECT_NEAR(r.dfz_dw, d.dfz_dw, 1e-4 * scale_w) << tire_kind_name(t.kind);
  EXPECT_NEAR(r.dfx_dw, d.dfx_dw, 1e-4 * scale_w) << tire_kind_name(t.kind);
  EXPECT_NEAR(r.dfz_dv, d.dfz_dv, 1e-4 * scale_v) << tire_kind_name(t.kind);
  EXPECT_NEAR(r.dfx_dv, d.dfx_dv, 1e-4 * scale_v) << tire_kind_name(t.kind);
  EXPECT_NEAR(r.dfz_ds, d.dfz_ds, 1e-3 * scale_w) << tire_kind_name(t.kind);
  EXPECT_NEAR(r.dfx_ds, d.dfx_ds, 1e-3 * scale_w) << tire_kind_name(t.kind);
}

TEST(TireResponse, PointAndEnvelopingTangentsAreTheirForcesDerivatives) {
  TireRoadInput in;
  in.elevation = 0.01;
  in.rate = 0.05;
  in.road_slope = in.contact_slope = 0.03;
  in.speed = 20;
  for (TireKind kind : {TireKind::point, TireKind::enveloping}) expect_tangents_match(tire_of(kind), -0.005, 0.02, in);
}

TEST(TireResponse, FootprintTangentsAreItsForcesDerivatives) {
  // A sloped, wavy terrain sampled every 2 cm under a wheel 0.5 m in radius.
  std::vector<double> z(400);
  for (std::size_t i = 0; i < z.size(); ++i) {
    const double s = 0.02 * double(i);
    z[i] = 0.02 * s + 0.01 * std::sin(2 * M_PI * s / 1.3);
  }
  const TrackView view{z.data(), z.size(), 0.02, 0.0};
  TireRoadInput in;
  in.terrain = &view;
  in.distance = 4.0;
  in.distance_step = 0.02;
  in.speed = 5;
  const double ground = 0.02 * 4.0 + 0.01 * std::sin(2 * M_PI * 4.0 / 1.3);
  expect_tangents_match(tire_of(TireKind::footprint), ground - 0.03, 0.01, in);
}

TEST(TireResponse, TheKindTableSaysWhatTheLawsDo) {
  TireRoadInput in;
  in.elevation = 0.0;
  in.contact_slope = in.road_slope = 0.1;
  std::vector<double> z(200, 0.0);
  for (std::size_t i = 0; i < z.size(); ++i) z[i] = 0.1 * 0.02 * double(i);  // the same slope
  const TrackView view{z.data(), z.size(), 0.02, 0.0};
  in.terrain = &view;
  in.distance = 2.0;
  in.distance_step = 0.02;
  for (const TireKindTraits& k : kTireKinds) {
    EXPECT_STREQ(tire_kind_name(k.kind), k.name);
    const double w = k.reads_terrain ? 0.2 - 0.02 : -0.01;  // pressed into the road
    const ContactForce c = tire_response<false>(tire_of(k.kind), w, 0.0, in).contact;
    ASSERT_TRUE(c.in_contact) << k.name;
    // A kind with a horizontal contact force pushes back on the slope.
    if (k.horizontal_contact) EXPECT_LT(c.fx, -0.01 * c.fz) << k.name;
    else EXPECT_EQ(c.fx, 0.0) << k.name;
    // Exact stepping and rigs only for a law that is linear in contact.
    if (k.exact_stepping || k.rig) EXPECT_FALSE(k.reads_terrain || k.effective_road) << k.name;
  }
}

}  // namespace
}  // namespace roughride
