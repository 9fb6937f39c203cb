// Tyres that read the road surface at their own lateral position (`track:
// surface`): the line between two tracks against its closed form, through the
// time domain (a ramp on one track lifts a tyre by its share of it), the
// frequency domain (a tyre between two incoherent tracks sees the variance
// λ² + (1 − λ)² of one), and an OpenCRG grid sampled at every tyre.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "roughride/error.hpp"
#include "roughride/road/load.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/road/two_track.hpp"
#include "roughride/solve/forces.hpp"
#include "roughride/solve/simulate.hpp"
#include "roughride/solve/spectral.hpp"
#include "roughride/tire/enveloping.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {

// A body (vertical only) on one point tyre at lateral position y.
std::string wheel_at(double y, const std::string& track) {
  return R"(
name: wheel-at
bodies:
  body: {mass: 1000, position: [0, )" + std::to_string(y) + R"(, 0.5], dofs: [z]}
points:
  wheel: {body: body, position: [0, )" + std::to_string(y) + R"(, 0.5]}
tires:
  tire: {point: wheel, track: )" + track + R"(, stiffness: 200000, damping: 10000}
channels:
  z: {quantity: displacement, body: body, dof: z}
  az: {quantity: acceleration, body: body, dof: z}
)";
}

// Two tracks 1.8 m apart, 60 m at 0.1 m: the left rises 0.1 m over 10–20 m,
// the right stays flat.
RoadProfile ramp_on_the_left() {
  RoadProfile r;
  r.source = "ramp";
  r.dx = 0.1;
  r.track_names = {"left", "right"};
  r.track_offsets = {0.9, -0.9};
  r.tracks.assign(2, std::vector<double>(601, 0.0));
  for (std::size_t i = 0; i < 601; ++i) r.tracks[0][i] = 0.1 * std::clamp((double(i) * 0.1 - 10.0) / 10.0, 0.0, 1.0);
  return r;
}

double final_displacement(const Model& m, const RoadProfile& road) {
  SimulationOptions opt;
  opt.speed = 10;
  opt.channels = {m.find_channel("z")};
  double last = 0;
  simulate(m, &road, opt, [&](double, double, std::span<const double> v) { last = v[0]; });
  return last;
}

}  // namespace

TEST(SurfaceLine, InterpolatesBetweenTheTracksEitherSideAndHoldsTheOutermost) {
  RoadProfile r;
  r.source = "three";
  r.dx = 1;
  r.track_names = {"a", "b", "c"};
  r.track_offsets = {1.0, -1.0, 0.0};  // not in order
  r.tracks = {{1.0, 2.0}, {-1.0, -2.0}, {0.0, 10.0}};
  const std::vector<double> q = surface_line(r, 0.25);  // a quarter of the way from c (0) to a (1)
  EXPECT_DOUBLE_EQ(q[0], 0.25);
  EXPECT_DOUBLE_EQ(q[1], 0.75 * 10.0 + 0.25 * 2.0);
  EXPECT_EQ(surface_line(r, -0.5)[1], 0.5 * -2.0 + 0.5 * 10.0);
  EXPECT_EQ(surface_line(r, 1.0), r.tracks[0]);   // exactly on a track
  EXPECT_EQ(surface_line(r, 3.0), r.tracks[0]);   // beyond the left-most: that track
  EXPECT_EQ(surface_line(r, -7.0), r.tracks[1]);  // beyond the right-most
  RoadProfile one;
  one.dx = 1;
  one.tracks = {{3.0, 4.0}};
  EXPECT_EQ(surface_line(one, 12.0), one.tracks[0]);  // one line: the same everywhere across
}

TEST(SurfaceLine, TracksWithoutPositionsAreRefusedUntilPlaced) {
  RoadProfile r = ramp_on_the_left();
  r.track_offsets.clear();
  try {
    surface_line(r, 0.0);
    FAIL() << "no positions: must throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "tracks");
  }
  assume_track_offsets(r, 2.0);
  EXPECT_EQ(r.track_offsets, (std::vector<double>{1.0, -1.0}));
  EXPECT_DOUBLE_EQ(surface_line(r, 0.5)[300], 0.75 * r.tracks[0][300]);
}

TEST(SurfaceTyres, ATyreBetweenTheTracksRisesByItsShareOfARampOnOne) {
  const RoadProfile road = ramp_on_the_left();
  // share of the left track (y + 0.9)/1.8, and 1 or 0 outside the tracks
  for (auto [y, share] : {std::pair{0.45, 0.75}, std::pair{0.0, 0.5}, std::pair{-0.9, 0.0}, std::pair{1.25, 1.0}}) {
    const Model m = test::model_from_yaml(wheel_at(y, "surface"));
    EXPECT_NEAR(final_displacement(m, road), 0.1 * share, 2e-4) << "y = " << y;
  }
  // On the tracks' own positions, a surface tyre and a left/right tyre are the same run.
  const Model left = test::model_from_yaml(wheel_at(0.9, "left"));
  const Model surface = test::model_from_yaml(wheel_at(0.9, "surface"));
  EXPECT_DOUBLE_EQ(final_displacement(left, road), final_displacement(surface, road));
}

TEST(SurfaceTyres, BetweenIncoherentTracksTheInputVarianceIsTheSumOfSquaredShares) {
  RoadInput one;
  one.psd = parse_psd_spec("iso8608:Gd=256e-6");
  RoadInput two = one;
  two.coherence = parse_coherence("none", 1.8);
  two.track_width = 1.8;
  SpectralOptions o;
  o.speed = 20;
  o.f_min = 0.1;
  o.f_max = 100;
  o.points = 400;
  const SpectralResult ref = spectral_analysis(test::model_from_yaml(wheel_at(0.0, "left")), one, o);
  for (auto [y, share] : {std::pair{0.0, 0.5}, std::pair{0.45, 0.75}, std::pair{2.0, 1.0}}) {
    const SpectralResult r = spectral_analysis(test::model_from_yaml(wheel_at(y, "surface")), two, o);
    const double factor = std::sqrt(share * share + (1 - share) * (1 - share));
    for (std::size_t c = 0; c < r.channels.size(); ++c)
      EXPECT_NEAR(r.channels[c].rms, factor * ref.channels[c].rms, 1e-9 * ref.channels[c].rms)
          << r.channels[c].name << " at y = " << y;
  }
  // Fully coherent tracks are one road: the same response anywhere across.
  two.coherence = parse_coherence("full", 1.8);
  const SpectralResult full = spectral_analysis(test::model_from_yaml(wheel_at(0.3, "surface")), two, o);
  EXPECT_NEAR(full.channels[0].rms, ref.channels[0].rms, 1e-9 * ref.channels[0].rms);
}

TEST(SurfaceTyres, AnOpenCrgGridIsReadAtEveryTyresOwnPosition) {
  // A grid of three long sections (v = −1.5, 0, +1.5) whose elevation is
  // z = 0.01·i·(1 + v): linear across, so every v has a closed form.
  std::string text =
      "$CT\nsurface test grid\n$\n$ROAD_CRG\nREFERENCE_LINE_START_U = 0.0\nREFERENCE_LINE_END_U = 20.0\n"
      "REFERENCE_LINE_INCREMENT = 1.0\n$\n$KD_Definition\n#:LRFI\nD:long section at v = -1.500,m\n"
      "D:long section at v = 0.000,m\nD:long section at v = 1.500,m\n$\n$$$$\n";
  for (int i = 0; i <= 20; ++i) {
    char line[64];
    std::snprintf(line, sizeof line, "%10.7f%10.7f%10.7f\n", 0.01 * i * (1 - 1.5), 0.01 * i, 0.01 * i * (1 + 1.5));
    text += line;
  }
  const std::filesystem::path p = std::filesystem::temp_directory_path() / "roughride_surface_grid.crg";
  std::ofstream(p) << text;
  const Model m = test::model_from_yaml(R"(
name: duals
bodies:
  axle: {mass: 2000, inertia: {roll: 800}, position: [0, 0, 0.5], dofs: [z, roll]}
points:
  lo: {body: axle, position: [0, 1.07, 0.5]}
  li: {body: axle, position: [0, 0.73, 0.5]}
  ri: {body: axle, position: [0, -0.73, 0.5]}
  ro: {body: axle, position: [0, -1.07, 0.5]}
tires:
  a2lo: {point: lo, track: surface, stiffness: 800000}
  a2li: {point: li, track: surface, stiffness: 800000}
  a2ri: {point: ri, track: surface, stiffness: 800000}
  a2ro: {point: ro, track: surface, stiffness: 800000}
channels:
  az: {quantity: acceleration, body: axle, dof: z}
)");
  RoadLoadOptions lo;
  lo.lateral_offsets = {1.07, 0.73, -0.73, -1.07};
  const RoadProfile road = load_road(p.string(), lo);
  ASSERT_EQ(road.tracks.size(), 4u);
  const RoadContact c = make_road_contact(m, &road);
  for (std::size_t t = 0; t < 4; ++t) {
    const double v = m.tires[t].position.y();
    for (std::size_t i = 0; i <= 20; ++i)
      EXPECT_NEAR((*c.tire_line[t])[i], 0.01 * double(i) * (1 + v), 1e-7) << m.tire_names[t] << " at " << i;
  }
  // A copy outlives the contact it was made from: its lines are shared, not dangling.
  RoadContact copy;
  {
    const RoadContact original = make_road_contact(m, &road);
    copy = original;
  }
  EXPECT_NEAR((*copy.tire_line[2])[20], 0.01 * 20 * (1 + m.tires[2].position.y()), 1e-7);
  std::filesystem::remove(p);
}

TEST(SurfaceTyres, ARunOnAContactMadeBeforehandRisesAsOneThatMakesItsOwn) {
  // Runs over one road can share a contact (impact's pieces do): the
  // surface line is then interpolated once. The tyre at y = 0.45 rises by
  // its 0.75 share of the ramp from the shared line too; a rig's contact is
  // refused by a road run.
  const RoadProfile road = ramp_on_the_left();
  const Model m = test::model_from_yaml(wheel_at(0.45, "surface"));
  const RoadContact contact = make_road_contact(m, &road);
  SimulationOptions opt;
  opt.speed = 10;
  opt.channels = {m.find_channel("z")};
  double last = 0;
  simulate_detailed(m, contact, opt, [&](double, double, std::span<const double> v, const Workspace&) { last = v[0]; });
  EXPECT_NEAR(last, 0.1 * 0.75, 2e-4);
  EXPECT_DOUBLE_EQ(last, final_displacement(m, road));
  EXPECT_EQ(initial_static_state(m, contact, opt).z, initial_static_state(m, &road, opt).z);
  RoadContact rig = contact;
  rig.rig = true;
  EXPECT_THROW(simulate_detailed(m, rig, opt, {}), InputError);
}

TEST(SurfaceTyres, ALongRoadsContactIsMadeOnAllCoresAsOneCoreMakesIt) {
  // Over a long road the surface lines and the enveloping tyres' effective
  // roads are made in parallel: each equals the one made directly, bit for
  // bit, and tyres on the same line with the same cams share one.
  RoadProfile road;
  road.source = "long";
  road.dx = 0.05;
  road.track_names = {"left", "right"};
  road.track_offsets = {0.9, -0.9};
  road.tracks.assign(2, std::vector<double>(60001, 0.0));
  for (std::size_t i = 0; i < road.tracks[0].size(); ++i) {
    road.tracks[0][i] = 0.01 * std::sin(0.37 * double(i)) + 0.002 * std::sin(0.011 * double(i));
    road.tracks[1][i] = 0.01 * std::cos(0.29 * double(i));
  }
  const Model m = test::model_from_yaml(R"(
name: three-wheels
bodies:
  body: {mass: 3000, inertia: {roll: 800}, position: [0, 0, 0.5], dofs: [z, roll]}
points:
  a: {body: body, position: [0, 0.45, 0.5]}
  b: {body: body, position: [0, -0.2, 0.5]}
  c: {body: body, position: [0, 0.45, 0.5]}
tires:
  ta: {point: a, track: surface, kind: enveloping, stiffness: 400000, cams: {half_length: 0.3, height: 0.3, exponent: 1.8, spacing: 0.15}}
  tb: {point: b, track: surface, kind: enveloping, stiffness: 400000, cams: {half_length: 0.3, height: 0.3, exponent: 1.8, spacing: 0.15}}
  tc: {point: c, track: surface, kind: enveloping, stiffness: 400000, cams: {half_length: 0.3, height: 0.3, exponent: 1.8, spacing: 0.15}}
channels:
  z: {quantity: displacement, body: body, dof: z}
)");
  const RoadContact c = make_road_contact(m, &road);
  ASSERT_EQ(c.surface_lines->size(), 2u);  // a and c share their line
  ASSERT_EQ(c.effective_roads.size(), 2u);
  EXPECT_EQ(c.tire_effective[0], c.tire_effective[2]);
  for (std::size_t t : {0u, 1u}) {
    const std::vector<double> line = surface_line(road, m.tires[t].position.y());
    EXPECT_EQ(*c.tire_line[t], line);
    const TrackView view{line.data(), line.size(), road.dx, c.reference_elevation};
    const EffectiveRoad direct = tandem_cam_effective_road(view, {0.3, 0.3, 1.8, 0.15});
    const EffectiveRoad& made = c.effective_roads[std::size_t(c.tire_effective[t])];
    EXPECT_EQ(made.height, direct.height);
    EXPECT_EQ(made.slope, direct.slope);
  }
}
