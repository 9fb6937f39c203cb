// What a few bytes of YAML may cost: nested aliases (a "billion laughs")
// are refused by the expanded node count before any reader walks the tree;
// control bytes in a text given in memory are refused by line; a model's
// parameters are evaluated in dependency order whatever their order in the
// file, and bounded in number; keys are scalars and appear once per mapping.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "input_error_util.hpp"
#include "roughride/error.hpp"
#include "roughride/model/builtin.hpp"
#include "roughride/model/model.hpp"
#include "roughride/study/calibrate.hpp"

using namespace roughride;
using test::expect_input_error;

namespace {
std::string quarter_car() { return find_builtin_model("quarter-car")->text; }

// Nine levels of ten aliases each: 10⁹ nodes from 400 bytes.
std::string laughs() {
  std::string t = "a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int i = 1; i <= 9; ++i) {
    t += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) t += (k ? ", *a" : "*a") + std::to_string(i - 1);
    t += "]\n";
  }
  return t;
}

double seconds_of(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

TEST(ModelYamlBounds, NestedAliasesAreRefusedByTheirExpandedSize) {
  const std::string text = laughs() + quarter_car();
  const InputError e = expect_input_error([&] { parse_model(text, "laughs.yaml"); });
  EXPECT_EQ(e.file(), "laughs.yaml");
  EXPECT_GE(e.line(), 2);
  EXPECT_NE(e.detail().find("expands to more than"), std::string::npos) << e.what();
  // The same bound for a calibration study.
  const InputError s = expect_input_error([&] { parse_calibration_study(laughs() + "model: quarter-car\n", "s.yaml"); });
  EXPECT_NE(s.detail().find("the study expands to more than"), std::string::npos) << s.what();
}

TEST(ModelYamlBounds, AnAliasInsideItsOwnAnchorIsRefused) {
  // `&a [*a]` is a node that contains itself: without the check, walking it
  // never ends (a fuzzer's stack overflow).
  const InputError e = expect_input_error([&] { parse_model("loop: &a [1, *a]\n" + quarter_car(), "loop.yaml"); });
  EXPECT_EQ(e.file(), "loop.yaml");
  EXPECT_EQ(e.line(), 1);
  EXPECT_EQ(e.field(), "loop[1]");
  EXPECT_NE(e.detail().find("contain itself"), std::string::npos) << e.what();
  const InputError m = expect_input_error([&] { parse_model("loop: &m {self: *m}\n" + quarter_car(), "loop.yaml"); });
  EXPECT_EQ(m.field(), "loop.self");
  const InputError s =
      expect_input_error([&] { parse_calibration_study("x: &s [*s]\nmodel: quarter-car\n", "s.yaml"); });
  EXPECT_NE(s.detail().find("contain itself"), std::string::npos) << s.what();
}

TEST(ModelYamlBounds, AFewAliasesThatExpandLittleAreRead) {
  // An anchor reused once is legitimate YAML: the model reads and compiles.
  std::string text = quarter_car();
  const std::string channel = "{quantity: acceleration, point: body_mount, axis: z}";
  text.replace(text.find(channel), channel.size(), "&az " + channel);
  text += "  body.az.again: *az\n";
  const Model m = compile_model(parse_model(text, "alias.yaml"));
  EXPECT_EQ(m.channels.size(), compile_model(parse_model(quarter_car(), "q.yaml")).channels.size() + 1);
}

TEST(ModelYamlBounds, ControlBytesInATextGivenInMemoryAreRefusedByLine) {
  std::string text = quarter_car();
  text.replace(text.find("ms: 250"), 7, std::string("ms: 25\0" "0", 8));
  const InputError e = expect_input_error([&] { parse_model(text, "nul.yaml"); });
  EXPECT_GT(e.line(), 1);
  EXPECT_NE(e.detail().find("control character 0x00"), std::string::npos) << e.what();
}

TEST(ModelYamlBounds, DuplicateKeysInStudiesAreRefusedWithBothLines) {
  const InputError e = expect_input_error([&] {
    parse_calibration_study("model: quarter-car\nalgorithm: bobyqa\nalgorithm: sbplx\n", "twice.yaml");
  });
  test::expect_location(e, "twice.yaml", 3, "algorithm", "first on line 2");
}

TEST(ModelYamlBounds, AChainOfParametersInReverseOrderEvaluatesInDependencyOrder) {
  // p0 = p1 + 1, p1 = p2 + 1, …, p_n = 1, written first to last: a sweep
  // until nothing changes would evaluate n²/2 expressions.
  const int n = 5000;
  std::string params;
  for (int i = 0; i < n; ++i) params += "  p" + std::to_string(i) + ": p" + std::to_string(i + 1) + " + 1\n";
  params += "  p" + std::to_string(n) + ": 1\n";
  std::string text = quarter_car();
  text.replace(text.find("parameters:\n") + 12, 0, params);
  text.replace(text.find("mass: ms,"), 9, "mass: p0 * 0 + ms,");
  ModelDescription d;
  const double s = seconds_of([&] { d = parse_model(text, "chain.yaml"); });
  double p0 = 0;
  for (const auto& [name, v] : d.parameters)
    if (name == "p0") p0 = v;
  EXPECT_EQ(p0, double(n + 1));
  RecordProperty("seconds", std::to_string(s));
}

TEST(ModelYamlBounds, ACycleAndTooManyParametersAreNamed) {
  std::string cycle = quarter_car();
  cycle.replace(cycle.find("parameters:\n") + 12, 0, "  a: b + 1\n  b: a * 2\n");
  const InputError c = expect_input_error([&] { parse_model(cycle, "cycle.yaml"); });
  EXPECT_NE(c.detail().find("cycle"), std::string::npos) << c.what();
  std::string many = quarter_car();
  std::string params;
  for (int i = 0; i < 10001; ++i) params += "  q" + std::to_string(i) + ": 1\n";
  many.replace(many.find("parameters:\n") + 12, 0, params);
  const InputError m = expect_input_error([&] { parse_model(many, "many.yaml"); });
  EXPECT_EQ(m.field(), "parameters");
  EXPECT_NE(m.detail().find("at most 10000"), std::string::npos) << m.what();
}

TEST(ErrorMessages, FileTextIsQuotedShortAndPrintable) {
  EXPECT_EQ(excerpt("abc"), "'abc'");
  EXPECT_EQ(excerpt(std::string("a\x01\xff" "b", 4)), "'a\\x01\\xFFb'");
  EXPECT_EQ(excerpt(std::string(100, 'x'), 10), "'" + std::string(10, 'x') + "…'");
  EXPECT_EQ(excerpt("é"), "'é'");  // UTF-8 kept
  const InputError e("f.csv", 2, std::string(200, 'k'), std::string("raw \x02 byte"));
  EXPECT_EQ(e.field(), std::string(64, 'k') + "…");
  EXPECT_EQ(e.detail(), "raw \\x02 byte");
}
