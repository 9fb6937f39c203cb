// Every model-file error: each must be an InputError that names
// the file, the line and the field of the mistake. The YAML texts are written
// so that the expected line can be read off the literal (line 1 is the line
// after the opening R"( ).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "roughride/error.hpp"
#include "roughride/model/description.hpp"
#include "roughride/model/model.hpp"
#include "roughride/model/statics.hpp"
#include "input_error_util.hpp"

using namespace roughride;

namespace {

const char* kFile = "bad.yaml";

// Drops the newline that follows R"( so the first YAML line is line 1.
std::string yaml(const char* text) {
  std::string s(text);
  if (!s.empty() && s.front() == '\n') s.erase(0, 1);
  return s;
}

Model compile_text(const std::string& text, const ParameterOverrides& sets = {}) {
  return compile_model(parse_model(text, kFile, sets));
}

using test::expect_input_error;

void expect_location(const InputError& e, int line, const std::string& field, const std::string& detail_part) {
  test::expect_location(e, kFile, line, field, detail_part);
}

// A valid two-mass model; the error tests below each change one thing in a
// copy of it, so a failure is caused by that one change.
const char* kGood = R"(
name: good
parameters:
  ms: 250
  mu: ms / 10
bodies:
  body:  {mass: ms, position: [0, 0, 0.6], dofs: [z]}
  wheel: {mass: mu, position: [0, 0, 0.3], dofs: [z]}
points:
  top: {body: body, offset: [0, 0, 0]}
  hub: {body: wheel, offset: [0, 0, 0]}
elements:
  susp: {type: spring_damper, from: top, to: hub, stiffness: 16000, damping: 1000}
tires:
  tire: {point: hub, stiffness: 160000}
channels:
  body.az: {quantity: acceleration, point: top, axis: z}
)";

}  // namespace

TEST(ModelErrors, GoodModelCompiles) {
  const Model m = compile_text(yaml(kGood));
  EXPECT_EQ(m.dof(), 2);
  EXPECT_DOUBLE_EQ(m.total_mass, 275.0);
}

TEST(ModelErrors, UnknownTopLevelKey) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
bodys: {}
)"), kFile); });
  expect_location(e, 2, "bodys", "unknown key 'bodys'");
}

TEST(ModelErrors, UnknownKeyInABody) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
bodies:
  body:
    mass: 10
    dofs: [z]
    positon: [0, 0, 1]
)"), kFile); });
  expect_location(e, 6, "bodies.body.positon", "unknown key 'positon'");
}

TEST(ModelErrors, UnknownKeyInAnElement) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
bodies:
  b: {mass: 10, dofs: [z]}
points:
  p: {body: b, position: [0, 0, 0]}
elements:
  s: {type: spring, from: p, to: ground, stiffnes: 100}
)"), kFile); });
  expect_location(e, 7, "elements.s.stiffnes", "unknown key 'stiffnes'");
}

TEST(ModelErrors, MissingBodyMass) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
bodies:
  b:
    dofs: [z]
)"), kFile); });
  expect_location(e, 4, "bodies.b.mass", "missing required field");
}

TEST(ModelErrors, MissingTireStiffness) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
bodies:
  b: {mass: 10, dofs: [z]}
points:
  p: {body: b, position: [0, 0, 0]}
tires:
  t: {point: p}
)"), kFile); });
  expect_location(e, 7, "tires.t.stiffness", "missing required field");
}

TEST(ModelErrors, MissingBodiesSection) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
parameters: {a: 1}
)"), kFile); });
  expect_location(e, 1, "bodies", "missing required field");
}

TEST(ModelErrors, MissingName) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
bodies:
  b: {mass: 10, dofs: [z]}
)"), kFile); });
  expect_location(e, 1, "name", "missing required field");
}

TEST(ModelErrors, UndefinedBodyOfAPoint) {
  const InputError e = expect_input_error([] { compile_text(yaml(R"(
name: x
bodies:
  b: {mass: 10, dofs: [z]}
points:
  p: {body: b, position: [0, 0, 0]}
  q: {body: chassis, position: [1, 0, 0]}
elements:
  s: {type: spring, from: p, to: ground, stiffness: 100}
)")); });
  expect_location(e, 6, "points.q.body", "undefined body 'chassis'");
}

TEST(ModelErrors, UndefinedBodyOfAPointGivenByOffset) {
  // With `offset` the parser needs the body's CG, so it reports the body value itself.
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
bodies:
  b: {mass: 10, dofs: [z]}
points:
  q:
    body: chassis
    offset: [1, 0, 0]
)"), kFile); });
  expect_location(e, 6, "points.q.body", "undefined body 'chassis'");
}

TEST(ModelErrors, UndefinedBodyOfAJoint) {
  const InputError e = expect_input_error([] { compile_text(yaml(R"(
name: x
bodies:
  b: {mass: 10, dofs: [z]}
points:
  p: {body: b, position: [0, 0, 0]}
elements:
  s: {type: spring, from: p, to: ground, stiffness: 100}
joints:
  j: {type: spherical, bodies: [b, trailer], position: [0, 0, 0]}
)")); });
  expect_location(e, 9, "joints.j.bodies", "undefined body 'trailer'");
}

TEST(ModelErrors, UndefinedBodyOfABodyChannel) {
  const InputError e = expect_input_error([] { compile_text(yaml(R"(
name: x
bodies:
  b: {mass: 10, dofs: [z]}
points:
  p: {body: b, position: [0, 0, 0]}
elements:
  s: {type: spring, from: p, to: ground, stiffness: 100}
channels:
  c: {quantity: displacement, body: cab, dof: z}
)")); });
  expect_location(e, 9, "channels.c.body", "undefined body 'cab'");
}

TEST(ModelErrors, UndefinedPointOfAnElement) {
  const InputError e = expect_input_error([] { compile_text(yaml(R"(
name: x
bodies:
  b: {mass: 10, dofs: [z]}
points:
  p: {body: b, position: [0, 0, 0]}
elements:
  s: {type: spring, from: p, to: ground, stiffness: 100}
  d: {type: damper, from: p, to: hub, damping: 10}
)")); });
  expect_location(e, 8, "elements.d.to", "undefined point 'hub'");
}

TEST(ModelErrors, UndefinedPointOfATire) {
  const InputError e = expect_input_error([] { compile_text(yaml(R"(
name: x
bodies:
  b: {mass: 10, dofs: [z]}
points:
  p: {body: b, position: [0, 0, 0]}
tires:
  t: {point: wheel, stiffness: 1000}
)")); });
  expect_location(e, 7, "tires.t.point", "undefined point 'wheel'");
}

TEST(ModelErrors, UndefinedPointOfAChannel) {
  const InputError e = expect_input_error([] { compile_text(yaml(R"(
name: x
bodies:
  b: {mass: 10, dofs: [z]}
points:
  p: {body: b, position: [0, 0, 0]}
tires:
  t: {point: p, stiffness: 1000}
channels:
  seat.az: {quantity: acceleration, point: seat, axis: z}
)")); });
  expect_location(e, 9, "channels.seat.az.point", "undefined point 'seat'");
}

TEST(ModelErrors, UndefinedPointOfAJoint) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
bodies:
  a: {mass: 10, dofs: [z]}
  b: {mass: 10, dofs: [z]}
joints:
  j: {type: custom, constrain: [z], bodies: [a, b], at: hitch}
)"), kFile); });
  expect_location(e, 6, "joints.j.at", "undefined point 'hitch'");
}

TEST(ModelErrors, NegativeMass) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
bodies:
  b:
    dofs: [z]
    mass: -5
)"), kFile); });
  expect_location(e, 5, "bodies.b.mass", "mass must be positive (got -5)");
}

TEST(ModelErrors, ZeroMass) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
bodies:
  b: {dofs: [z],
      mass: 0}
)"), kFile); });
  expect_location(e, 4, "bodies.b.mass", "mass must be positive (got 0)");
}

// Known parser bug (reported to the lead): number() replaces an evaluated
// expression by its value in the YAML tree, which drops the node's mark, so
// every check made after evaluation reports line 0. Enable once fixed.
TEST(ModelErrors, ZeroMassFromAnExpressionKeepsItsLine) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
parameters:
  m: 10
bodies:
  b: {dofs: [z],
      mass: m - 10}
)"), kFile); });
  expect_location(e, 6, "bodies.b.mass", "mass must be positive (got 0)");
}

TEST(ModelErrors, ZeroMassFromAnExpressionNamesTheField) {
  // What holds today despite the bug above: file, field and message.
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
parameters:
  m: 10
bodies:
  b: {dofs: [z], mass: m - 10}
)"), kFile); });
  EXPECT_EQ(e.file(), kFile);
  EXPECT_EQ(e.field(), "bodies.b.mass");
  EXPECT_NE(e.detail().find("mass must be positive (got 0)"), std::string::npos) << e.what();
}

// Known parser bug (reported to the lead): a section written as a list is
// iterated as a map before its type is checked, and yaml-cpp's InvalidNode
// escapes instead of an InputError. Enable once fixed.
TEST(ModelErrors, SectionGivenAsAListIsAnInputError) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
bodies:
  b: {mass: 10, dofs: [z]}
points: [p, q]
)"), kFile); });
  expect_location(e, 4, "points", "must be a mapping");
}

TEST(ModelErrors, RotationalDofWithoutInertia) {
  // A pitch DOF with no pitch inertia is a zero on the diagonal of M.
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
bodies:
  b:
    mass: 10
    inertia: {roll: 3}
    dofs: [z,
           pitch]
)"), kFile); });
  expect_location(e, 7, "bodies.b.inertia", "singular mass matrix");
}

TEST(ModelErrors, NegativeInertia) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
bodies:
  b:
    mass: 10
    inertia: [-1, 2, 3]
    dofs: [z]
)"), kFile); });
  expect_location(e, 5, "bodies.b.inertia", "must not be negative");
}

TEST(ModelErrors, NumericallySingularMassMatrix) {
  // Masses 12 orders of magnitude apart: M is singular to working precision.
  const InputError e = expect_input_error([] { compile_text(yaml(R"(
name: x
bodies:
  heavy: {mass: 1000, dofs: [z]}
  dust:  {mass: 1e-13, dofs: [z]}
points:
  p: {body: heavy, position: [0, 0, 0]}
  q: {body: dust, position: [0, 0, 0]}
elements:
  s1: {type: spring, from: p, to: ground, stiffness: 1000}
  s2: {type: spring, from: q, to: p, stiffness: 1000}
)")); });
  // The compiler knows no line for this whole-model property.
  expect_location(e, 4, "bodies.dust", "mass matrix is singular");
  EXPECT_NE(e.detail().find("dust.z"), std::string::npos) << e.what();
}

TEST(ModelErrors, SingularMassMatrixFromADescription) {
  // The parser refuses a rotational DOF without inertia, so M can only become
  // singular after parsing; the compiler still guards against it.
  ModelDescription d = parse_model(yaml(R"(
name: x
bodies:
  b: {mass: 10, inertia: {pitch: 2}, dofs: [z, pitch]}
points:
  f: {body: b, position: [1, 0, 0]}
  r: {body: b, position: [-1, 0, 0]}
elements:
  s1: {type: spring, from: f, to: ground, stiffness: 1000}
  s2: {type: spring, from: r, to: ground, stiffness: 1000}
)"), kFile);
  EXPECT_NO_THROW(compile_model(d));
  d.bodies[0].inertia.setZero();
  const InputError e = expect_input_error([&] { compile_model(d); });
  expect_location(e, 3, "bodies.b", "mass matrix is singular");
  EXPECT_NE(e.detail().find("b.pitch"), std::string::npos) << e.what();
}

TEST(ModelErrors, BodyWithoutSupport) {
  // `free` has a vertical DOF but nothing connects it to anything.
  const InputError e = expect_input_error([] { compile_text(yaml(R"(
name: x
bodies:
  b:    {mass: 10, dofs: [z]}
  free: {mass: 2, dofs: [z]}
points:
  p: {body: b, position: [0, 0, 0]}
tires:
  t: {point: p, stiffness: 1000}
)")); });
  expect_location(e, 4, "bodies.free", "no support along 'z'");
}

TEST(ModelErrors, PitchWithoutSupport) {
  // One spring under the CG holds the body up but does not resist pitch.
  const InputError e = expect_input_error([] { compile_text(yaml(R"(
name: x
bodies:
  b:
    mass: 10
    inertia: {pitch: 2}
    dofs: [z, pitch]
points:
  p: {body: b, position: [0, 0, 0]}
tires:
  t: {point: p, stiffness: 1000}
)")); });
  expect_location(e, 3, "bodies.b", "no support along 'pitch'");
}

TEST(ModelErrors, JointsLeavingNoDof) {
  const InputError e = expect_input_error([] { compile_text(yaml(R"(
name: x
bodies:
  b: {mass: 10, dofs: [z]}
joints:
  j: {type: rigid, bodies: [b, ground], position: [0, 0, 0]}
)")); });
  expect_location(e, 0, "joints", "no degree of freedom");
}

TEST(ModelErrors, YamlSyntaxError) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
bodies:
  b: {mass: 10, dofs: [z}
)"), kFile); });
  EXPECT_EQ(e.file(), kFile);
  EXPECT_EQ(e.line(), 3) << e.what();
  EXPECT_EQ(e.field(), "");
  EXPECT_NE(e.detail().find("YAML syntax error"), std::string::npos) << e.what();
}

TEST(ModelErrors, YamlBadIndentation) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
bodies:
  b:
    mass: 10
   dofs: [z]
)"), kFile); });
  EXPECT_EQ(e.line(), 5) << e.what();
  EXPECT_NE(e.detail().find("YAML syntax error"), std::string::npos) << e.what();
}

TEST(ModelErrors, BadExpression) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
parameters:
  m: 10
bodies:
  b:
    mass: m * * 2
    dofs: [z]
)"), kFile); });
  expect_location(e, 6, "bodies.b.mass", "cannot evaluate 'm * * 2'");
}

TEST(ModelErrors, BadExpressionInAVector) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
bodies:
  b: {mass: 10, dofs: [z]}
points:
  p: {body: b, position: [0, (1 + , 0]}
)"), kFile); });
  expect_location(e, 5, "points.p.position[1]", "cannot evaluate");
}

TEST(ModelErrors, UndefinedParameterInAField) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
parameters:
  m: 10
bodies:
  b:
    mass: 2 * mass_body
    dofs: [z]
)"), kFile); });
  expect_location(e, 6, "bodies.b.mass", "cannot evaluate '2 * mass_body'");
  EXPECT_NE(e.detail().find("mass_body"), std::string::npos) << e.what();
}

TEST(ModelErrors, UndefinedParameterInAParameter) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
parameters:
  a: 1
  b: a + c
bodies:
  body: {mass: 1, dofs: [z]}
)"), kFile); });
  expect_location(e, 4, "parameters.b", "cannot evaluate 'a + c'");
}

TEST(ModelErrors, ParameterCycle) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
parameters:
  base: 2
  a: b + base
  b: 2 * a
bodies:
  body: {mass: base, dofs: [z]}
)"), kFile); });
  EXPECT_EQ(e.file(), kFile);
  EXPECT_TRUE(e.field() == "parameters.a" || e.field() == "parameters.b") << e.what();
  EXPECT_EQ(e.line(), e.field() == "parameters.a" ? 4 : 5) << e.what();
  EXPECT_NE(e.detail().find("cycle"), std::string::npos) << e.what();
}

TEST(ModelErrors, SetOfAnUnknownParameter) {
  const InputError e = expect_input_error([] { parse_model(yaml(kGood), kFile, {{"mass_body", 300}}); });
  EXPECT_EQ(e.file(), kFile);
  EXPECT_EQ(e.line(), 0);  // it comes from the command line, not the file
  EXPECT_EQ(e.field(), "--set mass_body");
  EXPECT_NE(e.detail().find("no parameter 'mass_body'"), std::string::npos) << e.what();
}

TEST(ModelErrors, SetOverrideChangesTheResult) {
  const Model base = compile_text(yaml(kGood));
  const Model heavier = compile_text(yaml(kGood), {{"ms", 500}});
  // ms enters the body mass directly and the wheel mass through mu = ms / 10.
  EXPECT_DOUBLE_EQ(base.total_mass, 250.0 + 25.0);
  EXPECT_DOUBLE_EQ(heavier.total_mass, 500.0 + 50.0);
  double load = 0;
  for (Eigen::Index i = 0; i < heavier.static_state.tire_load.size(); ++i) load += heavier.static_state.tire_load[i];
  EXPECT_NEAR(load, 550.0 * 9.81, 1e-9 * 550.0 * 9.81);
  // The resolved parameter list reports the override, not the file's value.
  bool found = false;
  for (const auto& [name, value] : heavier.parameters)
    if (name == "ms") found = (value == 500.0);
  EXPECT_TRUE(found);
}

TEST(ModelErrors, SetOverrideOfADerivedParameter) {
  // Overriding an expression parameter replaces the expression.
  const Model m = compile_text(yaml(kGood), {{"mu", 40}});
  EXPECT_DOUBLE_EQ(m.total_mass, 290.0);
}

TEST(ModelErrors, UnknownElementType) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
bodies:
  b: {mass: 10, dofs: [z]}
points:
  p: {body: b, position: [0, 0, 0]}
elements:
  s:
    type: sprung
    from: p
    to: ground
)"), kFile); });
  expect_location(e, 8, "elements.s.type", "unknown element type 'sprung'");
}

TEST(ModelErrors, UnknownDof) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
bodies:
  b: {mass: 10, dofs: [z, heave]}
)"), kFile); });
  expect_location(e, 3, "bodies.b.dofs[1]", "must be one of x, y, z, roll, pitch, yaw");
}

TEST(ModelErrors, BadTrack) {
  const InputError e = expect_input_error([] { parse_model(yaml(R"(
name: x
bodies:
  b: {mass: 10, dofs: [z]}
points:
  p: {body: b, position: [0, 0, 0]}
tires:
  t:
    point: p
    stiffness: 1000
    track: middle
)"), kFile); });
  expect_location(e, 10, "tires.t.track", "must be left, right or surface");
}

TEST(ModelErrors, ElementThatCannotDeflect) {
  // A lateral spring on a body with only a vertical DOF is a modelling slip.
  const InputError e = expect_input_error([] { compile_text(yaml(R"(
name: x
bodies:
  b: {mass: 10, dofs: [z]}
points:
  p: {body: b, position: [0, 0, 0]}
elements:
  s: {type: spring, from: p, to: ground, stiffness: 100}
  lat: {type: spring, from: p, to: ground, axis: y, stiffness: 100}
)")); });
  expect_location(e, 8, "elements.lat", "cannot deflect");
}

TEST(ModelErrors, DuplicateNamesAcrossSectionsAreAllowedWithinOneSectionNot) {
  // One name in every section: a parameter, a body, a point, an element, a
  // tyre and a channel are all called `a` (and a second body, point and
  // channel `w`). It compiles, and each reference resolves in its own
  // section: the body's mass is the parameter, the element joins the points
  // a and w (not the bodies' origins), the tyre sits on point w, and the
  // channels name the element and the tyre.
  const Model m = compile_text(yaml(R"(
name: x
parameters:
  a: 100
bodies:
  a: {mass: a, position: [0, 0, 0.6], dofs: [z]}
  w: {mass: a / 10, position: [0, 0, 0.3], dofs: [z]}
points:
  a: {body: a, offset: [0, 0, 0]}
  w: {body: w, offset: [0, 0, 0]}
elements:
  a: {type: spring_damper, from: a, to: w, stiffness: 10000, damping: 100}
tires:
  a: {point: w, stiffness: 100000}
channels:
  a: {quantity: deflection, element: a}
  w: {quantity: force, tire: a}
)"));
  ASSERT_EQ(m.dof(), 2);
  EXPECT_DOUBLE_EQ(m.total_mass, 110.0);  // 100 + 100/10: the parameter, twice
  ASSERT_EQ(m.find_element("a"), 0);
  ASSERT_EQ(m.find_tire("a"), 0);
  const int ca = m.find_channel("a"), cw = m.find_channel("w");
  ASSERT_GE(ca, 0);
  ASSERT_GE(cw, 0);
  EXPECT_EQ(m.channels[std::size_t(ca)].source, ChannelSource::element);
  EXPECT_EQ(m.channels[std::size_t(cw)].source, ChannelSource::tire);
  // The spring between the two bodies and the tyre under the lower one:
  // the tyre carries the whole weight, the spring the upper body's.
  EXPECT_NEAR(m.static_state.tire_load[0], 110.0 * m.gravity, 1e-9 * 110.0 * m.gravity);
  EXPECT_NEAR(std::abs(m.static_state.element_force[0]), 100.0 * m.gravity, 1e-9 * 100.0 * m.gravity);  // compressed
  // Stiffness: the element joins a.z and w.z, the tyre grounds w.z.
  int za = -1, zw = -1;
  for (std::size_t i = 0; i < m.dof_names.size(); ++i) {
    if (m.dof_names[i] == "a.z") za = int(i);
    if (m.dof_names[i] == "w.z") zw = int(i);
  }
  ASSERT_GE(za, 0);
  ASSERT_GE(zw, 0);
  const Eigen::MatrixXd k = tangent_stiffness(m, m.static_state.z);
  EXPECT_NEAR(k(za, za), 10000.0, 1e-6);
  EXPECT_NEAR(k(za, zw), -10000.0, 1e-6);
  EXPECT_NEAR(k(zw, zw), 110000.0, 1e-6);

  // A name used twice in one section (here two channels) is an error.
  const InputError e = expect_input_error([] { compile_text(yaml(R"(
name: x
bodies:
  b: {mass: 10, dofs: [z]}
points:
  p: {body: b, position: [0, 0, 0]}
tires:
  t: {point: p, stiffness: 1000}
channels:
  c: {quantity: force, tire: t}
  c: {quantity: deflection, tire: t}
)")); });
  EXPECT_EQ(e.file(), kFile);
  EXPECT_EQ(e.line(), 10) << e.what();
  EXPECT_EQ(e.field(), "channels.c");
  EXPECT_NE(e.detail().find("used twice"), std::string::npos) << e.what();
}

TEST(ModelErrors, LoadModelOfAMissingFile) {
  const std::string path = "/nonexistent-dir/roughride-no-such-model.yaml";
  const InputError e = expect_input_error([&] { load_model(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_NE(e.detail().find("no such model file"), std::string::npos) << e.what();
  EXPECT_NE(e.detail().find("quarter-car"), std::string::npos) << e.what();  // lists the built-ins
}

// Errors yaml-cpp would report as "bad conversion", silently
// taken duplicates and hexadecimal numbers, text that cannot become JSON,
// and --set of a parameter that reaches no field.

TEST(ModelErrors, NonScalarKeyNamesFileAndLine) {
  const InputError e = expect_input_error([] { compile_text(yaml(R"(
name: m
bodies:
  ? [a, b]
  : {mass: 10, dofs: [z]}
)")); });
  EXPECT_EQ(e.file(), kFile);
  EXPECT_EQ(e.line(), 3) << e.what();
  EXPECT_EQ(e.field(), "bodies.(key)");
  EXPECT_NE(e.detail().find("plain name"), std::string::npos) << e.what();
}

TEST(ModelErrors, DuplicateKeysAreRefusedAtTheSecond) {
  const InputError top = expect_input_error([] { compile_text(yaml(R"(
name: first
bodies:
  b: {mass: 10, dofs: [z]}
name: second
)")); });
  EXPECT_EQ(top.line(), 4) << top.what();
  EXPECT_EQ(top.field(), "name");
  EXPECT_NE(top.detail().find("line 1"), std::string::npos) << top.what();
  const InputError inner = expect_input_error([] { compile_text(yaml(R"(
name: m
bodies:
  b: {mass: 10, mass: 20, dofs: [z]}
)")); });
  EXPECT_EQ(inner.line(), 3) << inner.what();
  EXPECT_EQ(inner.field(), "bodies.b.mass");
}

TEST(ModelErrors, HexadecimalNumbersAreRefused) {
  const InputError field = expect_input_error([] { compile_text(yaml(R"(
name: m
bodies:
  b: {mass: 0x100, dofs: [z]}
)")); });
  expect_location(field, 3, "bodies.b.mass", "hexadecimal");
  const InputError param = expect_input_error([] { compile_text(yaml(R"(
name: m
parameters:
  m: 0X1F
bodies:
  b: {mass: m, dofs: [z]}
)")); });
  expect_location(param, 3, "parameters.m", "hexadecimal");
}

TEST(ModelErrors, TextThatIsNotUtf8IsRefused) {
  const std::string text = "name: m\ndescription: caf\xe9\nbodies:\n  b: {mass: 10, dofs: [z]}\n";
  const InputError e = expect_input_error([&] { compile_text(text); });
  expect_location(e, 2, "description", "UTF-8");
}

TEST(ModelErrors, SetOfAParameterNoFieldUsesIsRefused) {
  const std::string text = yaml(R"(
name: m
parameters:
  base: 5
  mass_b: 2 * base
  spare: 3
bodies:
  b: {mass: mass_b, dofs: [z]}
)");
  const InputError e = expect_input_error([&] { parse_model(text, kFile, {{"spare", 1.0}}); });
  EXPECT_EQ(e.file(), kFile);
  EXPECT_EQ(e.field(), "--set spare");
  EXPECT_NE(e.detail().find("used by no field"), std::string::npos) << e.what();
  // A parameter that reaches a field through another one is used: 2·7 = 14 kg.
  const ModelDescription d = parse_model(text, kFile, {{"base", 7.0}});
  ASSERT_EQ(d.bodies.size(), 1u);
  EXPECT_DOUBLE_EQ(d.bodies[0].mass, 14.0);
}

TEST(ModelErrors, SourceTextKeepsTheFileAndWritesSetValuesOverTheParameters) {
  const std::string text = yaml(R"(
name: m   # a comment
parameters:
  k: 1000      # N/m
  c: "50"
  m: k / 100
bodies:
  b: {mass: m, dofs: [z]}
points:
  p: {body: b, position: [0, 0, 0]}
elements:
  s: {type: spring_damper, from: p, to: ground, stiffness: k, damping: c}
)");
  EXPECT_EQ(parse_model(text, kFile).source_text, text);
  const ModelDescription d = parse_model(text, kFile, {{"k", 2500}, {"c", 0.25}});
  std::string expected = text;
  expected.replace(expected.find("1000"), 4, "2500");
  expected.replace(expected.find("\"50\""), 4, "0.25");
  EXPECT_EQ(d.source_text, expected);
  // The rewritten text parses to the same model as the overrides did.
  const ModelDescription again = parse_model(d.source_text, kFile);
  EXPECT_DOUBLE_EQ(again.bodies[0].mass, 25.0);
  EXPECT_DOUBLE_EQ(again.elements[0].stiffness, 2500.0);
  EXPECT_DOUBLE_EQ(again.elements[0].damping, 0.25);
}
