// The drawing geometry of a compiled model (Model::sketch_points/rows): the
// displacement of a point on a rigid body under small heave and pitch is the
// closed form z + θ × r, independent of how the compiler builds its rows.
#include <gtest/gtest.h>

#include <algorithm>

#include "roughride/model/model.hpp"

using namespace roughride;

namespace {

const char* kHalfCar = R"(name: half-car
bodies:
  body:  {mass: 1000, inertia: {pitch: 1500}, position: [-1.2, 0, 0.6], dofs: [z, pitch]}
  front: {mass: 40, position: [0, 0, 0.3], dofs: [z]}
  rear:  {mass: 40, position: [-2.6, 0, 0.3], dofs: [z]}
points:
  body.f: {body: body, position: [0, 0, 0.6]}
  body.r: {body: body, position: [-2.6, 0, 0.6]}
  front.c: {body: front, position: [0, 0, 0.3]}
  rear.c: {body: rear, position: [-2.6, 0, 0.3]}
elements:
  sf: {type: spring_damper, from: body.f, to: front.c, axis: z, stiffness: 20000, damping: 1500}
  sr: {type: spring_damper, from: body.r, to: rear.c, axis: z, stiffness: 20000, damping: 1500}
tires:
  tf: {point: front.c, stiffness: 200000}
  tr: {point: rear.c, stiffness: 200000}
)";

int point_index(const Model& m, const std::string& name) {
  const auto it = std::find_if(m.sketch_points.begin(), m.sketch_points.end(),
                               [&](const Model::SketchPoint& p) { return p.name == name; });
  return it == m.sketch_points.end() ? -1 : int(it - m.sketch_points.begin());
}

}  // namespace

TEST(ModelSketch, PointsOfBodiesAndTyresMoveAsRigidBodies) {
  const Model m = compile_model(parse_model(kHalfCar, "half-car.yaml"));
  for (const char* name : {"body.cg", "front.cg", "rear.cg", "body.f", "body.r", "front.c", "rear.c", "tire:tf", "tire:tr"})
    EXPECT_GE(point_index(m, name), 0) << name;
  EXPECT_EQ(m.sketch_rows.rows(), Eigen::Index(3 * m.sketch_points.size()));
  EXPECT_EQ(m.sketch_rows.cols(), Eigen::Index(m.full_dof_names.size()));

  // Full coordinates in order: body.z, body.pitch, front.z, rear.z.
  Eigen::VectorXd q(4);
  const double heave = 0.01, pitch = 0.002, zf = -0.003, zr = 0.004;
  q << heave, pitch, zf, zr;
  const auto displacement = [&](const std::string& name) {
    const int i = point_index(m, name);
    return Eigen::Vector3d(m.sketch_rows.middleRows(3 * i, 3) * q);
  };
  // Pitch is positive nose-up (docs/model-files.md): a point a distance d
  // ahead of the CG rises by pitch·d.
  const Eigen::Vector3d front_mount = displacement("body.f");
  EXPECT_NEAR(front_mount.z(), heave + pitch * (0 - -1.2), 1e-15);
  EXPECT_NEAR(front_mount.x(), pitch * (0.6 - 0.6), 1e-15);
  const Eigen::Vector3d rear_mount = displacement("body.r");
  EXPECT_NEAR(rear_mount.z(), heave + pitch * (-2.6 - -1.2), 1e-15);
  EXPECT_NEAR(displacement("body.cg").z(), heave, 1e-15);
  EXPECT_NEAR(displacement("tire:tf").z(), zf, 1e-15);
  EXPECT_NEAR(displacement("tire:tr").z(), zr, 1e-15);
  EXPECT_NEAR(displacement("rear.cg").x(), 0.0, 1e-15);
  // Positions are the file's.
  EXPECT_DOUBLE_EQ(m.sketch_points[std::size_t(point_index(m, "tire:tr"))].position.x(), -2.6);
}
