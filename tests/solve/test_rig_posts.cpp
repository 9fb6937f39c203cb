// Body posts on a rig (a seven-post rig's displacement-
// controlled actuators) and the quasi-static load case's rates
// (solve/rig_rates.hpp). A post is a point on `ground` that the rig moves;
// the elements attached to it are the actuator. Checked against closed
// forms: the quarter car shaken through a body post is (K − ω²M + iωC)⁻¹
// times the post's force; a post held up at t = 0 starts the run in the
// linear statics' equilibrium; the Mini Baja held by three stiff posts
// answers a slow ramp under one wheel with the corner's ride rate
// k_s·k_t/(k_s + k_t), its posts carrying the load change, and the ramp's
// wheel rate is model check's, body held or free.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <fstream>
#include <sstream>

#include "roughride/error.hpp"
#include "roughride/model/kinematics.hpp"
#include "roughride/model/statics.hpp"
#include "roughride/solve/rig.hpp"
#include "roughride/solve/rig_rates.hpp"
#include "roughride/solve/simulate.hpp"
#include "solve/rig_test_util.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {


double parameter(const Model& m, const std::string& name) {
  for (const auto& [key, value] : m.parameters)
    if (key == name) return value;
  ADD_FAILURE() << "no parameter " << name;
  return 0;
}

// The Mini Baja on a seven-post rig: its four tyres on pads, and three
// stiff posts (two under the front corners' mounts, one under the rear
// axle's centre) holding the body, each with its load cell.
Model mini_baja_on_seven_posts(double post_stiffness) {
  std::ifstream in(std::string(ROUGHRIDE_SOURCE_DIR) + "/models/mini-baja.yaml");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const auto insert_after = [&](const std::string& key, const std::string& lines) {
    const auto at = text.find("\n" + key + ":\n");
    EXPECT_NE(at, std::string::npos) << key;
    text.insert(at + key.size() + 3, lines);
  };
  insert_after("points", "  post_fl: {body: ground, position: [x_front, y_left, h_sprung]}\n"
                         "  post_fr: {body: ground, position: [x_front, y_right, h_sprung]}\n"
                         "  post_r:  {body: ground, position: [x_rear, 0, h_sprung]}\n"
                         "  lift_fl: {body: body, position: [x_front, y_left, h_sprung]}\n"
                         "  lift_fr: {body: body, position: [x_front, y_right, h_sprung]}\n"
                         "  lift_r:  {body: body, position: [x_rear, 0, h_sprung]}\n");
  const std::string k = fmt::format("{:g}", post_stiffness), c = fmt::format("{:g}", 2 * std::sqrt(post_stiffness * 60));
  insert_after("elements",
               fmt::format("  act_fl: {{type: spring_damper, from: lift_fl, to: post_fl, axis: z, stiffness: {0}, damping: {1}}}\n"
                           "  act_fr: {{type: spring_damper, from: lift_fr, to: post_fr, axis: z, stiffness: {0}, damping: {1}}}\n"
                           "  act_r:  {{type: spring_damper, from: lift_r, to: post_r, axis: z, stiffness: {0}, damping: {1}}}\n",
                           k, c));
  insert_after("channels", "  act_fl.force: {quantity: force, element: act_fl}\n"
                           "  act_fr.force: {quantity: force, element: act_fr}\n"
                           "  act_r.force:  {quantity: force, element: act_r}\n");
  return test::model_from_yaml(text);
}

// The run's first and last equilibria on the rig: state, tyre loads, pads.
struct RigRun {
  RigEquilibrium first, last;
  Eigen::VectorXd first_forces, last_forces;  // element forces, N
  std::string solver;
};

RigRun run_to_rest(const Model& m, const RoadProfile& inputs, double rate) {
  SimulationOptions o;
  o.rig = true;
  o.rate = rate;
  o.rtol = 1e-9;
  o.atol = 1e-12;
  RigRun e;
  bool first = true;
  const SimulationSummary s =
      simulate_detailed(m, &inputs, o, [&](double, double, std::span<const double>, const Workspace& ws) {
        RigEquilibrium& q = first ? e.first : e.last;
        q.z = ws.state.head(m.dof());
        q.tire_load = ws.tire_load;
        q.pad = ws.road_elevation;
        (first ? e.first_forces : e.last_forces) = ws.element_force;
        first = false;
      });
  e.solver = s.solver;
  return e;
}

}  // namespace

// Shaking the body through the post, the tyre's pad held: the steady state
// is X = (K − ω²M + iωC)⁻¹·[kp + iω·cp, 0]ᵀ·A, the body's acceleration
// amplitude ω²|X_b| and the load cell's (kp + iω·cp)·(A − X_b), by dopri5
// (what --solver auto gives a run with posts) and CVODE.
TEST(RigPosts, QuarterCarShakenThroughABodyPostIsItsFrequencyResponse) {
  const double ms = 250, mu = 35, ks = 16000, cs = 1000, kt = 160000, kp = 200000, cp = 3000, amp = 0.004;
  const Model m = test::model_from_yaml(test::kQuarterCarWithPost);
  ASSERT_EQ(m.ground_points, std::vector<std::string>{"post"});
  ASSERT_EQ(m.ground_ends.size(), 1u);
  EXPECT_DOUBLE_EQ(m.ground_ends[0].coefficient, 1.0);  // d = u_post − z_body
  for (const double f : {3.0, 12.0}) {
    const double w = 2 * M_PI * f;
    const std::complex<double> jw(0, w);
    Eigen::Matrix2cd a;
    a << -ms * w * w + jw * (cs + cp) + ks + kp, -(jw * cs + ks), -(jw * cs + ks), -mu * w * w + jw * cs + ks + kt;
    const Eigen::Vector2cd x = a.inverse() * Eigen::Vector2cd((kp + jw * cp) * amp, 0.0);
    const double body = w * w * std::abs(x[0]), cell = std::abs((kp + jw * cp) * (amp - x[0]));
    const RoadProfile inputs =
        load_rig_inputs(fmt::format("sine:f={},amplitude={},duration=6,tyres=,posts=post", f, amp), m, 10000);
    ASSERT_EQ(inputs.track_names, (std::vector<std::string>{"tire", "post"}));
    for (const SolverKind solver : {SolverKind::automatic, SolverKind::implicit}) {
      SimulationOptions o;
      o.rig = true;
      o.solver = solver;
      o.rate = 1000;
      o.rtol = 1e-9;
      o.atol = 1e-12;
      std::vector<std::vector<double>> v;
      const SimulationSummary s =
          simulate(m, &inputs, o, [&](double, double, std::span<const double> c) { v.emplace_back(c.begin(), c.end()); });
      if (solver == SolverKind::automatic) {
        EXPECT_EQ(s.solver, "dopri5");
      }
      double peak_body = 0, peak_cell = 0;
      for (std::size_t i = v.size() / 2; i < v.size(); ++i) {
        peak_body = std::max(peak_body, std::abs(v[i][0]));
        peak_cell = std::max(peak_cell, std::abs(v[i][1]));
      }
      // The post's damper passes the input's velocity straight into the
      // body's acceleration, and a history linear between samples has a
      // velocity that steps every sample: a staircase about the sine whose
      // steps are ω·Δt/2 of c_p·ωA. Sampled at 10 kHz that, the output's
      // 1 kHz sampling of the peak and the interpolation stay within 2.5e-3
      // (at 2 kHz, 12 Hz is 0.7 % off).
      EXPECT_NEAR(peak_body, body, 2.5e-3 * body) << f << " Hz, " << s.solver;
      EXPECT_NEAR(peak_cell, cell, 2.5e-3 * cell) << f << " Hz, " << s.solver;
    }
  }
}

// A post held 2 cm up from t = 0: the run starts in the equilibrium of the
// linear statics K·Δz = [kp·0.02, 0] above the design one, and stays there.
TEST(RigPosts, APostHeldUpStartsTheRunInItsStaticEquilibrium) {
  const double ks = 16000, kt = 160000, kp = 200000, lift = 0.02;
  const Model m = test::model_from_yaml(test::kQuarterCarWithPost);
  const RoadProfile inputs = load_rig_inputs(fmt::format("step:height={},at=0,duration=2,tyres=,posts=post", lift), m, 500);
  Eigen::Matrix2d k;
  k << ks + kp, -ks, -ks, ks + kt;
  const Eigen::Vector2d expected = m.static_state.z + k.inverse() * Eigen::Vector2d(kp * lift, 0.0);
  const RigRun e = run_to_rest(m, inputs, 100);
  EXPECT_LT((e.first.z - expected).cwiseAbs().maxCoeff(), 1e-12) << e.first.z.transpose();
  EXPECT_LT((e.last.z - expected).cwiseAbs().maxCoeff(), 1e-9) << e.last.z.transpose();
  // The tyre carries the car's weight less what the post now holds up.
  const double post_share = kp * (lift - (expected[0] - m.static_state.z[0]));
  EXPECT_NEAR(e.first.tire_load[0], m.static_state.tire_load[0] - post_share, 1e-6);
}

// The Mini Baja held by three posts of 10⁸ N/m, 1 cm ramped under the
// front-left tyre over 10 s: that tyre gains k_s·k_t/(k_s + k_t)·1 cm (the
// body does not move: the posts' compliance leaves 1e-4 of it), the others
// keep their loads, and the posts take the load change. The ramp's wheel
// rate is k_s (model check's), and so it is on a four-post rig with the
// body free, where the ride rate is lower (the body rolls and pitches away).
TEST(RigPosts, SevenPostRampGivesTheCornersRideAndWheelRates) {
  const Model m = mini_baja_on_seven_posts(1e8);
  const double ks = parameter(m, "ks_front"), kt = parameter(m, "kt_front"), h = 0.01;
  const RoadProfile ramp = load_rig_inputs("ramp:height=0.01,time=10,duration=15,tyres=tire_fl", m, 200);
  const RigRun held = run_to_rest(m, ramp, 50);
  EXPECT_EQ(held.solver, "exact");  // the posts are not driven: an ordinary rig run
  const double ride = ks * kt / (ks + kt);
  const Eigen::VectorXd dn = held.last.tire_load - held.first.tire_load;
  EXPECT_NEAR(dn[0], ride * h, 1e-3 * ride * h) << dn.transpose();
  for (int t = 1; t < 4; ++t) EXPECT_LT(std::abs(dn[t]), 1e-3 * ride * h) << t;
  // Force balance on the body: the posts' load change is the tyre's.
  double posts = 0;
  for (const char* name : {"act_fl", "act_fr", "act_r"}) {
    const int e = m.find_element(name);
    posts += held.last_forces[e] - held.first_forces[e];
  }
  EXPECT_NEAR(posts, dn.sum(), 1e-6 * ride * h);  // tension: the posts hold the body down

  const RigRates rates = rig_rates(m, held.first, held.last);
  EXPECT_EQ(rates.sprung_body, "body");
  EXPECT_NEAR(rates.corners[0].pad_travel, h, 1e-12);
  EXPECT_NEAR(rates.corners[0].ride_rate, ride, 1e-3 * ride);
  EXPECT_NEAR(rates.corners[0].wheel_rate, ks, 1e-3 * ks);
  EXPECT_TRUE(std::isnan(rates.corners[1].ride_rate));  // its pad did not move

  const Model free_body = load_model("mini-baja");
  const RigRun four_post = run_to_rest(free_body, ramp, 50);
  const RigRates free_rates = rig_rates(free_body, four_post.first, four_post.last);
  const double geometric = suspension_kinematics(free_body).corners[0].wheel_rate;
  EXPECT_NEAR(geometric, ks, 1e-9 * ks);
  EXPECT_NEAR(free_rates.corners[0].wheel_rate, geometric, 1e-3 * ks);
  EXPECT_LT(free_rates.corners[0].ride_rate, 0.9 * ride);
  EXPECT_GT(free_rates.corners[0].ride_rate, 0.0);
}

// The three posts driven up by 1 cm together, the pads held: the run ends
// in the statics solver's equilibrium for those post heights (a second
// route to it), and as the posts are stiff the body rises by nearly the
// whole centimetre, so each tyre loses its corner's ride rate
// k_s·k_t/(k_s + k_t) times 1 cm (the wheel hangs on its spring).
TEST(RigPosts, PostsDrivenInHeaveEndInTheStaticsOfThoseHeights) {
  const Model m = mini_baja_on_seven_posts(1e8);
  const RoadProfile lift = load_rig_inputs("ramp:height=0.01,time=4,duration=8,tyres=,posts=post_fl;post_fr;post_r", m, 200);
  const RigRun e = run_to_rest(m, lift, 50);
  EXPECT_EQ(e.solver, "dopri5");
  Eigen::VectorXd base = Eigen::VectorXd::Zero(Eigen::Index(m.elements.size()));
  for (const Model::GroundEnd& end : m.ground_ends) base[end.element] += end.coefficient * 0.01;
  const StaticState expected = solve_static(m, Eigen::VectorXd::Zero(4), base);
  EXPECT_LT((e.last.z - expected.z).cwiseAbs().maxCoeff(), 1e-6) << e.last.z.transpose() << "\n" << expected.z.transpose();
  EXPECT_LT((e.last.tire_load - expected.tire_load).cwiseAbs().maxCoeff(), 1e-3);
  for (int t = 0; t < 4; ++t) {
    const bool front = t < 2;
    const double ks = parameter(m, front ? "ks_front" : "ks_rear"), kt = parameter(m, front ? "kt_front" : "kt_rear");
    EXPECT_NEAR(e.first.tire_load[t] - e.last.tire_load[t], ks * kt / (ks + kt) * 0.01, 2e-3 * ks * 0.01) << t;
  }
}

TEST(RigPosts, BadPostsAreNamed) {
  const Model m = test::model_from_yaml(test::kQuarterCarWithPost);
  const auto message = [&](const std::string& spec, SolverKind solver = SolverKind::automatic) {
    return test::rig_run_error(m, spec, solver);
  };
  EXPECT_NE(message("sine:f=2,amplitude=0.01,posts=pillar").find("no ground point 'pillar' (ground points: post)"),
            std::string::npos);
  EXPECT_NE(message("sine:f=2,amplitude=0.01,posts=post", SolverKind::exact).find("driven ground points"),
            std::string::npos);
  // A column that names neither a tyre nor a ground point; a ground point
  // nothing is attached to, which would drive nothing.
  RoadProfile p;
  p.source = "posts.csv";
  p.dx = 0.01;
  p.track_names = {"tire", "spare"};
  p.tracks = {{0, 0, 0}, {0, 0, 0}};
  try {
    make_rig_contact(m, p);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("names no tyre and no ground point"), std::string::npos) << e.what();
  }
  const Model loose = test::model_from_yaml(R"(
name: loose-post
bodies: {body: {mass: 10, position: [0, 0, 0.3], dofs: [z]}}
points:
  hub:  {body: body, position: [0, 0, 0.3]}
  mast: {body: ground, position: [0, 0, 1]}
tires: {tire: {point: hub, stiffness: 10000}}
)");
  p.track_names = {"tire", "mast"};
  try {
    make_rig_contact(loose, p);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("would drive nothing"), std::string::npos) << e.what();
  }
}
