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

namespace {

struct CliRun {
  int status = -1;
  std::string out, err;
};

std::string temp_path(const std::string& name) {
  return (std::filesystem::path(testing::TempDir()) / (std::to_string(::getpid()) + "_rig_" + name)).string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

CliRun run(const std::string& args) {
  const std::string err = temp_path("stderr.txt");
  const std::string cmd = std::string(ROUGHRIDE_BIN) + " " + args + " 2>" + err;
  CliRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.err = slurp(err);
  std::filesystem::remove(err);
  return r;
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
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["rig"], rig);
  EXPECT_DOUBLE_EQ(j["duration_s"].get<double>(), 3.0);
  EXPECT_GT(j["channels"]["cg.az"]["rms"].get<double>(), 0.0);
  const std::string csv = slurp(out);
  EXPECT_EQ(csv.substr(0, 4), "t,x,");
  std::filesystem::remove(out);

  const CliRun sine = run("simulate quarter-car --rig sine:f=2,amplitude=0.01,duration=5 --rig-rate 500");
  ASSERT_EQ(sine.status, 0) << sine.err;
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
    const CliRun r = run(args + " -o " + out);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  }
  const std::string rig = temp_path("wrong.csv");
  std::ofstream(rig) << "t,front\n0,0\n0.01,0\n";
  const CliRun r = run("simulate quarter-car --rig " + rig);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no column for tyre 'tire'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(rig), std::string::npos) << r.err;
}
