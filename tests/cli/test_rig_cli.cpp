// simulate --rig: a four-post run from a CSV file and from a generated
// input, its outputs, and the refusals (exit status 2, nothing written).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <unistd.h>

#include "cli_util.hpp"
#include "solve/rig_test_util.hpp"

namespace {

using roughride::test::CliRun;

CliRun run(const std::string& args) { return roughride::test::run_cli(args, false); }
CliRun run_with_stderr(const std::string& args) { return roughride::test::run_cli(args, true); }
std::string temp_path(const std::string& name) { return (roughride::test::cli_temp_dir("rig") / name).string(); }
std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST(RigCli, FourPostFromAFileAndAGeneratedSine) {
  // Each corner of the Mini Baja on its own post: a 1 cm bump under the
  // front-left wheel only.
  const std::string rig = temp_path("posts.csv");
  {
    std::ofstream f(rig);
    f << "t,tire_fl,tire_fr,tire_rl,tire_rr\n";
    for (int k = 0; k <= 300; ++k) {
      const double t = k * 0.01;
      f << t << "," << (t > 1 && t < 1.2 ? 0.01 : 0.0) << ",0,0,0\n";
    }
  }
  const std::string out = temp_path("run.csv");
  const CliRun r = run("simulate mini-baja --rig " + rig + " --json -o " + out);
  ASSERT_EQ(r.status, 0);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["rig"], rig);
  EXPECT_DOUBLE_EQ(j["duration_s"].get<double>(), 3.0);
  EXPECT_GT(j["channels"]["cg.az"]["rms"].get<double>(), 0.0);
  const std::string csv = slurp(out);
  EXPECT_EQ(csv.substr(0, 4), "t,x,");
  std::filesystem::remove(out);

  const CliRun sine = run("simulate quarter-car --rig sine:f=2,amplitude=0.01,duration=5 --rig-rate 500");
  ASSERT_EQ(sine.status, 0);
  EXPECT_NE(sine.out.find("on the rig sine:f=2"), std::string::npos) << sine.out;
}

TEST(RigCli, RefusalsExitTwoAndWriteNothing) {
  const std::string out = temp_path("never.csv");
  for (const std::string& args : {
           std::string("simulate quarter-car --rig sine:f=2,amplitude=0.01 --speed 50"),
           std::string("simulate quarter-car --rig sine:f=2,amplitude=0.01 --road iso8608:C"),
           std::string("simulate quarter-car --rig sine:f=2"),
           std::string("simulate quarter-car"),
           std::string("simulate skidder --rig step:height=0.01"),
       }) {
    const CliRun r = run_with_stderr(args + " -o " + out);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  }
  const std::string rig = temp_path("wrong.csv");
  std::ofstream(rig) << "t,front\n0,0\n0.01,0\n";
  const CliRun r = run_with_stderr("simulate quarter-car --rig " + rig);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("no column for tyre 'tire'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(rig), std::string::npos) << r.out;
}

// The quasi-static load case from the CLI: a slow ramp under one wheel
// reports each wheel's rates; the ramped corner's wheel rate is the one
// model check gives from the geometry (the Mini Baja's corner spring), and
// a wheel whose pad did not move has no ride rate.
TEST(RigCli, ARampReportsTheWheelRates) {
  const CliRun r =
      run("simulate mini-baja --rig ramp:height=0.01,time=10,duration=15,tyres=tire_fl --rig-rate 200 --rate 50 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto& fl = j["ramp_rates"]["corners"][0];
  EXPECT_EQ(j["ramp_rates"]["sprung_body"], "body");
  EXPECT_EQ(fl["tire"], "tire_fl");
  EXPECT_NEAR(fl["pad_travel_m"].get<double>(), 0.01, 1e-12);
  const double geometric = fl["geometric_wheel_rate_n_per_m"].get<double>();
  EXPECT_NEAR(fl["wheel_rate_n_per_m"].get<double>(), geometric, 1e-3 * geometric);
  EXPECT_GT(fl["ride_rate_n_per_m"].get<double>(), 0.0);
  EXPECT_TRUE(j["ramp_rates"]["corners"][1]["ride_rate_n_per_m"].is_null());
  const CliRun text = run("simulate mini-baja --rig ramp:height=0.01,time=10,duration=15,tyres=tire_fl --rig-rate 200 --rate 50");
  ASSERT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("quasi-static rates"), std::string::npos) << text.out;
}

// A body post from a file: the quarter car with an actuator from a ground
// point to its body, the post's column beside the tyre's, solved by dopri5;
// a column naming no tyre and no ground point is refused naming it.
TEST(RigCli, ABodyPostFromAFile) {
  const std::string model = temp_path("post.yaml");
  std::ofstream(model) << roughride::test::kQuarterCarWithPost;
  const std::string rig = temp_path("post.csv");
  {
    std::ofstream f(rig);
    f << "t,tire,post\n";
    for (int k = 0; k <= 200; ++k) f << k * 0.01 << ",0," << (k >= 50 ? 0.01 : 0.0) << "\n";
  }
  const CliRun r = run("simulate " + model + " --rig " + rig + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["solver"], "dopri5");
  // Raised 1 cm at 0.5 s: the post then carries kp·(1 cm − the body's
  // rise) = 136 N more (linear statics), after a transient.
  const auto& force = j["channels"]["actuator.force"];
  EXPECT_GT(std::max(std::abs(force["max"].get<double>()), std::abs(force["min"].get<double>())), 100.0);

  const std::string wrong = temp_path("pillar.csv");
  std::ofstream(wrong) << "t,tire,pillar\n0,0,0\n0.01,0,0\n";
  const CliRun bad = run_with_stderr("simulate " + model + " --rig " + wrong);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.out.find("column 'pillar' names no tyre and no ground point"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("ground points: post"), std::string::npos) << bad.out;
}
