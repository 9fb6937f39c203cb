// The model verbs through the real binary: exit status 2 and file:line for a
// bad model file, and the documented JSON keys.
#include <gtest/gtest.h>

#include "cli_util.hpp"
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "roughride/model/model.hpp"
#include "roughride/model/statics.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

namespace {

using RunResult = roughride::test::CliRun;
using roughride::test::run_cli;

std::filesystem::path temp_file(const std::string& stem, const std::string& text) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) /
                                    ("roughride-model-cli-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / (stem + ".yaml");
  std::ofstream(path) << text;
  return path;
}

nlohmann::json parse_json(const RunResult& r) {
  try {
    return nlohmann::json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not one JSON object: " << e.what() << "\n" << r.out;
    return nlohmann::json::object();
  }
}

}  // namespace

TEST(ModelCli, BadModelFileExitsTwoNamingFileAndLine) {
  const auto path = temp_file("undefined-point", R"(name: bad
bodies:
  b: {mass: 10, dofs: [z]}
points:
  p: {body: b, position: [0, 0, 0]}
elements:
  s: {type: spring, from: p, to: hub, stiffness: 100}
)");
  for (const char* verb : {"model check", "modes", "model show"}) {
    SCOPED_TRACE(verb);
    const RunResult r = run_cli(std::string(verb) + " '" + path.string() + "'");
    if (std::string(verb) == "model show") {
      // show only parses; the undefined point is a compile-time error.
      EXPECT_EQ(r.status, 0) << r.out;
      continue;
    }
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_NE(r.out.find(path.string() + ":7: field 'elements.s.to': undefined point 'hub'"), std::string::npos) << r.out;
  }
}

TEST(ModelCli, YamlSyntaxErrorExitsTwo) {
  const auto path = temp_file("syntax", "name: bad\nbodies:\n  b: {mass: 10, dofs: [z}\n");
  const RunResult r = run_cli("model show '" + path.string() + "'");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(path.string() + ":3: YAML syntax error"), std::string::npos) << r.out;
}

TEST(ModelCli, UnknownSetParameterExitsTwo) {
  const RunResult r = run_cli("model check quarter-car --set no_such_parameter=3");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("no_such_parameter"), std::string::npos) << r.out;
}

TEST(ModelCli, MissingModelExitsTwo) {
  const RunResult r = run_cli("model check /nonexistent-roughride-model.yaml");
  EXPECT_EQ(r.status, 2) << r.out;
}

TEST(ModelCli, ModelsJsonListsTheBuiltins) {
  const RunResult r = run_cli("models --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = parse_json(r);
  ASSERT_TRUE(j.contains("models") && j["models"].is_array()) << r.out;
  std::map<std::string, int> dof;
  for (const auto& m : j["models"]) {
    ASSERT_TRUE(m.contains("name") && m.contains("dof") && m.contains("description")) << m.dump();
    dof[m["name"].get<std::string>()] = m["dof"].get<int>();
  }
  const std::map<std::string, int> expected = {
      {"quarter-car", 2}, {"golden-car", 2}, {"truck-trailer-9dof", 9}, {"tatra-815", 9}, {"mini-baja", 7}};
  for (const auto& [name, n] : expected) {
    ASSERT_TRUE(dof.count(name)) << name << " missing from " << r.out;
    EXPECT_EQ(dof[name], n) << name;
  }
}

TEST(ModelCli, ModelCheckJsonKeys) {
  const RunResult r = run_cli("model check tatra-815 --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = parse_json(r);
  for (const char* key : {"model", "dof", "total_mass", "static_tire_loads"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["model"], "tatra-815");
  EXPECT_EQ(j["dof"], 9);
  EXPECT_NEAR(j["total_mass"].get<double>(), 21500.0, 1e-6);
  ASSERT_TRUE(j["static_tire_loads"].is_object());
  EXPECT_EQ(j["static_tire_loads"].size(), 6u);
  double sum = 0;
  for (const auto& [name, load] : j["static_tire_loads"].items()) sum += load.get<double>();
  EXPECT_NEAR(sum, 21500.0 * 9.81, 1e-6 * 21500.0 * 9.81);
}

TEST(ModelCli, ModesJsonKeysSortedByFrequency) {
  const RunResult r = run_cli("modes mini-baja --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = parse_json(r);
  for (const char* key : {"model", "dof", "modes"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["model"], "mini-baja");
  EXPECT_EQ(j["dof"], 7);
  ASSERT_EQ(j["modes"].size(), 7u);
  double previous = 0;
  for (const auto& mode : j["modes"]) {
    for (const char* key : {"index", "undamped_hz", "damped_hz", "damping_ratio", "dominant"})
      EXPECT_TRUE(mode.contains(key)) << key << " in " << mode.dump();
    EXPECT_GE(mode["undamped_hz"].get<double>(), previous);
    previous = mode["undamped_hz"].get<double>();
  }
  // The undamped frequencies are √eig(M⁻¹K)/2π of the compiled model's
  // mass and tangent stiffness matrices at static equilibrium.
  const roughride::Model m = roughride::load_model("mini-baja");
  const Eigen::MatrixXd k = roughride::tangent_stiffness(m, m.static_state.z);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(k, m.mass);
  ASSERT_EQ(eig.info(), Eigen::Success);
  for (int i = 0; i < 7; ++i) {
    const double f = std::sqrt(eig.eigenvalues()[i]) / (2 * M_PI);  // ascending
    EXPECT_NEAR(j["modes"][std::size_t(i)]["undamped_hz"].get<double>(), f, 1e-9 * f) << i;
    EXPECT_EQ(j["modes"][std::size_t(i)]["index"].get<int>(), i + 1);
  }
}

TEST(ModelCli, SetChangesModes) {
  const nlohmann::json base = parse_json(run_cli("modes quarter-car --json", false));
  const nlohmann::json soft = parse_json(run_cli("modes quarter-car --json --set ks=4000", false));
  ASSERT_FALSE(base["modes"].empty());
  ASSERT_FALSE(soft["modes"].empty());
  // Undamped quarter car: ω² are the roots of
  // ms·mu·ω⁴ − (ks(ms + mu) + kt·ms)·ω² + ks·kt = 0.
  const auto modes_hz = [](double ks) {
    const double ms = 250, mu = 35, kt = 160000;
    const double a = ms * mu, b = -(ks * (ms + mu) + kt * ms), c = ks * kt;
    const double d = std::sqrt(b * b - 4 * a * c);
    const double lo = 2 * c / (-b + d), hi = (-b + d) / (2 * a);  // stable forms of the two roots
    return std::make_pair(std::sqrt(lo) / (2 * M_PI), std::sqrt(hi) / (2 * M_PI));
  };
  ASSERT_EQ(base["modes"].size(), 2u);
  ASSERT_EQ(soft["modes"].size(), 2u);
  for (const auto& [json, ks] : {std::make_pair(&base, 16000.0), std::make_pair(&soft, 4000.0)}) {
    const auto [body, wheel] = modes_hz(ks);
    EXPECT_NEAR((*json)["modes"][0]["undamped_hz"].get<double>(), body, 1e-9 * body) << ks;
    EXPECT_NEAR((*json)["modes"][1]["undamped_hz"].get<double>(), wheel, 1e-9 * wheel) << ks;
  }
  // A quarter of the spring rate: the body mode drops to about half (0.52).
  const double ratio = soft["modes"][0]["undamped_hz"].get<double>() / base["modes"][0]["undamped_hz"].get<double>();
  EXPECT_NEAR(ratio, modes_hz(4000).first / modes_hz(16000).first, 1e-9);
}

TEST(ModelCli, CheckReportsTheLinkagesMotionRatios) {
  // model check: each wheel's rate, motion ratios, camber gain and roll
  // centre from the linkage's geometry; --sprung names the body held.
  const auto r = roughride::test::run_cli("model check mini-baja-linkage --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto& fl = j["suspension"]["corners"]["tire_fl"];
  EXPECT_EQ(j["suspension"]["sprung_body"], "body");
  EXPECT_NEAR(fl["motion_ratios"]["fl_coil"].get<double>(), 0.7217, 1e-4);
  EXPECT_LT(fl["camber_gain_deg_per_m"].get<double>(), 0.0);  // the top tilts in under bump
  EXPECT_NEAR(j["suspension"]["corners"]["tire_rl"]["motion_ratios"]["rl_coil"].get<double>(), 0.8, 1e-12);
  const auto text = roughride::test::run_cli("model check mini-baja-linkage");
  EXPECT_NE(text.out.find("fl_coil 0.7217"), std::string::npos) << text.out;
  const auto bad = roughride::test::run_cli("model check mini-baja --sprung chassis");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.out.find("no body 'chassis'"), std::string::npos) << bad.out;
}
