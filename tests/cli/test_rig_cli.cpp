// simulate --rig: a four-post run from a CSV file and from a generated
// input, its outputs, and the refusals (exit status 2, nothing written).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <unistd.h>

#include "cli_util.hpp"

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
