// The `signal`, `vibration` and `compare` verbs end to end: run the built
// binary on generated files and check the JSON against closed forms.
#include <gtest/gtest.h>

#include "cli_util.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include "roughride/assess/weighting.hpp"

namespace {

using roughride::test::CliRun;
// stdout only; stderr is discarded.
CliRun run(const std::string& args) { return roughride::test::run_cli(args, false); }

std::string temp_path(const std::string& name) {
  return testing::TempDir() + "/roughride_sigcli_" + std::to_string(getpid()) + "_" + name;
}

// t, ax, ay, az: sines of 1, 2 and 5 Hz, amplitudes 0.5, 0.3, 1.0 m/s².
std::string write_seat_file(double fs, double T, double z_amp = 1.0) {
  const std::string path = temp_path("seat.csv");
  std::ofstream f(path);
  f << "# synthetic seat accelerations\nt,ax,ay,az\n";
  for (std::size_t i = 0; i < std::size_t(T * fs); ++i) {
    const double t = double(i) / fs;
    f << t << "," << 0.5 * std::sin(2 * M_PI * 1 * t) << "," << 0.3 * std::sin(2 * M_PI * 2 * t) << ","
      << z_amp * std::sin(2 * M_PI * 5 * t) << "\n";
  }
  return path;
}

}  // namespace

TEST(SignalCli, VibrationJsonHasTheInterfaceKeysAndAnalyticValues) {
  const std::string file = write_seat_file(500, 200);
  const CliRun r = run("vibration " + file + " --z az --x ax --y ay --exposure 4h --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"axes", "av_health", "av_comfort", "a8", "eu_directive", "comfort"}) EXPECT_TRUE(j.contains(k)) << k;
  for (const char* ax : {"x", "y", "z"})
    for (const char* k : {"weighting", "aw", "vdv", "mtvv", "crest_factor"}) EXPECT_TRUE(j["axes"][ax].contains(k)) << ax << k;
  for (const char* k : {"a8", "action_exceeded", "limit_exceeded"}) EXPECT_TRUE(j["eu_directive"].contains(k)) << k;
  EXPECT_EQ(j["axes"]["z"]["weighting"], "Wk");
  EXPECT_EQ(j["axes"]["x"]["weighting"], "Wd");
  using roughride::Weighting;
  const double awz = 1.0 * roughride::weighting_magnitude(Weighting::Wk, 5) / std::sqrt(2.0);
  const double awx = 0.5 * roughride::weighting_magnitude(Weighting::Wd, 1) / std::sqrt(2.0);
  const double awy = 0.3 * roughride::weighting_magnitude(Weighting::Wd, 2) / std::sqrt(2.0);
  EXPECT_NEAR(j["axes"]["z"]["aw"].get<double>() / awz, 1.0, 0.005);
  EXPECT_NEAR(j["axes"]["x"]["aw"].get<double>() / awx, 1.0, 0.005);
  // A(8) for 4 h from max(1.4 a_wx, 1.4 a_wy, a_wz) = a_wz here.
  EXPECT_NEAR(j["a8"].get<double>() / (awz * std::sqrt(0.5)), 1.0, 0.005);
  EXPECT_EQ(j["eu_directive"]["action_exceeded"].get<bool>(), awz * std::sqrt(0.5) > 0.5);
  EXPECT_FALSE(j["eu_directive"]["limit_exceeded"].get<bool>());
  const double avh = std::sqrt(1.96 * awx * awx + 1.96 * awy * awy + awz * awz);
  EXPECT_NEAR(j["av_health"].get<double>() / avh, 1.0, 0.005);
  EXPECT_TRUE(j["comfort"].is_string());
  // The readable form names A(8).
  const CliRun t = run("vibration " + file + " --z az");
  EXPECT_EQ(t.status, 0);
  EXPECT_NE(t.out.find("A(8)"), std::string::npos);
  std::remove(file.c_str());
}

TEST(SignalCli, SignalStatsPsdAndFilter) {
  const std::string file = write_seat_file(200, 60);
  CliRun r = run("signal " + file + " --column az --json");
  ASSERT_EQ(r.status, 0);
  auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["stats"]["rms"].get<double>(), 1 / std::sqrt(2.0), 1e-3);
  EXPECT_NEAR(j["stats"]["kurtosis"].get<double>(), 1.5, 1e-3);
  EXPECT_NEAR(j["rate_hz"].get<double>(), 200, 1e-6);
  r = run("signal " + file + " --column az psd --segment 10s --json");
  ASSERT_EQ(r.status, 0);
  j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["peak_hz"].get<double>(), 5.0, 0.05);
  EXPECT_NEAR(j["rms"].get<double>(), 1 / std::sqrt(2.0), 0.01);
  r = run("signal " + file + " --column az spectrum --json");
  j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["peak_hz"].get<double>(), 5.0, 0.05);
  // A 2 Hz low-pass (8th order after both passes) removes the 5 Hz sine.
  const std::string out = temp_path("lp.csv");
  r = run("signal " + file + " --column az filter --lowpass 2 -o " + out + " --json");
  ASSERT_EQ(r.status, 0);
  j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["stats"]["rms"].get<double>(), 0.01);
  std::ifstream f(out);
  std::string header;
  std::getline(f, header);
  EXPECT_EQ(header, "t,az");
  std::remove(out.c_str());
  std::remove(file.c_str());
}

TEST(SignalCli, CompareResamplesTheSimulationOntoTheMeasuredBase) {
  const std::string meas = write_seat_file(200, 60);
  const std::string sim = temp_path("sim.csv");
  {
    std::ofstream f(sim);
    f << "t,x,seat_az\n";
    for (int i = 0; i < 500 * 60; ++i) {  // 500 Hz, 10 % larger amplitude
      const double t = i / 500.0;
      f << t << "," << 20 * t << "," << 1.1 * std::sin(2 * M_PI * 5 * t) << "\n";
    }
  }
  const CliRun r = run("compare " + meas + " " + sim + " --column az --sim-column seat_az --band 1:20 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto& c = j["channels"]["az"];
  EXPECT_NEAR(c["rms_difference_pct"].get<double>(), 10.0, 0.2);
  // R² = 1 − Σ(0.1 sin)²/Σ sin² = 0.99.
  EXPECT_NEAR(c["r2"].get<double>(), 0.99, 0.002);
  EXPECT_NEAR(c["peak_frequency"]["measured_hz"].get<double>(), 5.0, 0.05);
  EXPECT_NEAR(c["peak_frequency"]["relative_error"].get<double>(), 0.0, 0.01);
  EXPECT_NEAR(c["psd"]["level_ratio"].get<double>(), 1.1, 0.01);
  ASSERT_FALSE(j["notes"].empty());
  EXPECT_NE(j["notes"][0].get<std::string>().find("resampled"), std::string::npos);
  std::remove(meas.c_str());
  std::remove(sim.c_str());
}

TEST(SignalCli, BadInputExitsWithStatusTwo) {
  const std::string file = write_seat_file(100, 5);
  EXPECT_EQ(run("vibration " + file + " --z nosuch").status, 2);
  EXPECT_EQ(run("signal " + file + " --column az nosuchop").status, 2);
  EXPECT_EQ(run("vibration " + file + " --z az --exposure 8parsecs").status, 2);
  EXPECT_EQ(run("signal /nonexistent.csv --column a").status, 2);
  EXPECT_EQ(run("vibration --help").status, 0);
  EXPECT_EQ(run("compare --help").status, 0);
  EXPECT_EQ(run("signal --help").status, 0);
  std::remove(file.c_str());
}
