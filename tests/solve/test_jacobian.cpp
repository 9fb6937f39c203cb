// The analytic Jacobian (the laws' tangents) against central finite
// differences of the right-hand side, on models that use every law with a
// tangent: linear, series, curve, engaged bump stop, both frictions, tyres in
// contact, and the road slope's effect through the travelled distance.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "roughride/solve/forces.hpp"
#include "solve/rig_test_util.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {

void check_jacobian(const Model& m, const RoadContact& contact, const Eigen::VectorXd& y, double speed = 12) {
  Workspace ws(m);
  const int ns = m.state_size();
  Eigen::MatrixXd analytic(ns, ns);
  compute_jacobian(m, contact, speed, y.data(), ws, analytic.data());
  Eigen::MatrixXd numeric(ns, ns);
  Eigen::VectorXd fp(ns), fm(ns);
  for (int j = 0; j < ns; ++j) {
    const double h = 1e-7 * std::max(1.0, std::abs(y[j]));
    Eigen::VectorXd yp = y, ym = y;
    yp[j] += h, ym[j] -= h;
    compute_derivative(m, contact, speed, yp.data(), ws, fp.data());
    compute_derivative(m, contact, speed, ym.data(), ws, fm.data());
    numeric.col(j) = (fp - fm) / (2 * h);
  }
  for (int j = 0; j < ns; ++j)
    for (int i = 0; i < ns; ++i)
      EXPECT_NEAR(analytic(i, j), numeric(i, j), 1e-5 * (1 + numeric.col(j).cwiseAbs().maxCoeff()))
          << "d(rate " << i << ")/d(state " << j << ")";
}

void check_jacobian(const Model& m, const RoadProfile* road, const Eigen::VectorXd& y) {
  check_jacobian(m, make_road_contact(m, road), y);
}

}  // namespace

// On a rig whose clock moves a body post: the post's element enters the
// clock's column through its stiffness times the post's velocity.
TEST(Jacobian, ABodyPostOnARigMatchesFiniteDifferences) {
  // The shared post car with its actuator tilted (a non-unit share of the post's motion).
  std::string text = test::kQuarterCarWithPost;
  const std::string vertical = "to: body_mount, axis: z";
  text.replace(text.find(vertical), vertical.size(), "to: body_mount, axis: [0, 0.6, 0.8]");
  const Model m = test::model_from_yaml(text);

  RoadProfile histories = test::make_road(2, 0.01, [](double t) { return 0.01 * std::sin(3 * t); });
  histories.track_names = {"tire", "post"};
  histories.tracks.push_back(histories.tracks[0]);
  for (double& z : histories.tracks[0]) z *= -0.5;
  const RoadContact contact = make_rig_contact(m, histories);
  ASSERT_EQ(contact.element_bases.size(), 1u);
  EXPECT_DOUBLE_EQ(contact.element_bases[0].coefficient, 0.8);  // a `from` end: +axis_z
  Eigen::VectorXd y = Eigen::VectorXd::Zero(m.state_size());
  y << -0.002, 0.001, 0.03, -0.02, 0.755;  // the clock mid-interval
  check_jacobian(m, contact, y, 0.0);
  // The actuator as a Maxwell element: its internal state's rate moves with the clock too.
  const std::string linear = "type: spring_damper, from: post";
  text.replace(text.find(linear), linear.size(), "type: series_spring_damper, from: post");
  const Model maxwell = test::model_from_yaml(text);
  ASSERT_EQ(maxwell.internal_states, 1);
  const RoadContact maxwell_contact = make_rig_contact(maxwell, histories);
  Eigen::VectorXd ym = Eigen::VectorXd::Zero(maxwell.state_size());
  ym << -0.002, 0.001, 0.03, -0.02, 0.004, 0.755;
  check_jacobian(maxwell, maxwell_contact, ym, 0.0);
}

TEST(Jacobian, TatraWithStickSlipFrictionMatchesFiniteDifferences) {
  const Model m = load_model("tatra-815");
  ASSERT_GT(m.internal_states, 0);
  RoadProfile road = test::make_road(50, 0.1, [](double s) { return 0.02 * std::sin(s); });
  road.track_names = {"left", "right"};
  road.tracks.push_back(road.tracks[0]);
  for (double& z : road.tracks[1]) z *= 0.5;
  Eigen::VectorXd y = Eigen::VectorXd::Zero(m.state_size());
  const int n = m.dof();
  y.head(n) = m.static_state.z;
  for (int i = 0; i < n; ++i) y[n + i] = 0.05 * std::sin(1.0 + i);  // moving: friction sliding
  for (int i = 0; i < m.internal_states; ++i) y[2 * n + i] = 1e-4 * (i % 2 ? 1 : -1);
  y[m.state_size() - 1] = 10.05;  // mid-interval on the road
  check_jacobian(m, &road, y);
}

TEST(Jacobian, SeriesCurveBumpStopAndCoulombMatchFiniteDifferences) {
  const Model m = test::model_from_yaml(R"(
name: all-laws
bodies:
  body: {mass: 300, inertia: {pitch: 200}, position: [0, 0, 0.8], dofs: [z, pitch]}
  wheel: {mass: 30, position: [1, 0, 0.3], dofs: [z]}
points:
  top: {body: body, position: [1, 0, 0.8]}
  rear: {body: body, position: [-1, 0, 0.8]}
  hub: {body: wheel, position: [1, 0, 0.3]}
elements:
  s: {type: spring_damper, from: top, to: hub, axis: z, stiffness: 30000, damping: 1500}
  maxwell: {type: series_spring_damper, from: top, to: hub, axis: z, stiffness: 20000, damping: 800}
  curve: {type: curve, from: rear, to: ground, axis: z,
          force_deflection: [[-0.2, -9000], [0, 0], [0.2, 5000]], force_velocity: [[-1, -700], [0, 0], [1, 300]]}
  stop: {type: bump_stop, from: top, to: hub, axis: z, stiffness: 90000, gap: 0.0, damping: 400}
  dry: {type: friction, from: rear, to: ground, axis: z, force: 150, velocity_band: 0.02}
tires:
  t: {point: hub, stiffness: 150000, damping: 300}
)");
  const RoadProfile road = test::make_road(30, 0.05, [](double s) { return 0.03 * std::sin(2 * s); });
  Eigen::VectorXd y = Eigen::VectorXd::Zero(m.state_size());
  const int n = m.dof();
  y.head(n) = m.static_state.z;
  y[0] -= 0.05;  // body down: stop engaged (top − hub < −gap), tyre loaded
  y[n] = -0.03, y[n + 1] = 0.01, y[n + 2] = 0.02;
  y[2 * n] = 0.002;
  y[m.state_size() - 1] = 7.025;
  check_jacobian(m, &road, y);
}
