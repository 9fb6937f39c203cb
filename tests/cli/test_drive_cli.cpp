// `simulate --longitudinal drive --drive FILE` end to end: the drive block of
// the JSON, and bad histories exiting 2 with the file, line and column.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_util.hpp"

using roughride::test::run_cli;

namespace {
std::filesystem::path temp_dir() {
  const auto dir = std::filesystem::path(testing::TempDir()) / ("roughride-drive-cli-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

std::string write_file(const std::string& name, const std::string& text) {
  const auto path = temp_dir() / name;
  std::ofstream(path) << text;
  return path.string();
}

const std::string kRun = "simulate quarter-car --road flat --length 100 --speed 36 --rate 50 --longitudinal drive ";
}  // namespace

TEST(DriveCli, AForceHistoryDrivesTheRunAndIsReported) {
  // The quarter-car (no road load) pushed by 100 N over 100 m: 10 kJ.
  const std::string file = write_file("force.csv", "x,force\n0,100\n100,100\n");
  const auto r = run_cli(kRun + "--drive " + file + " --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto& l = j["longitudinal"];
  EXPECT_EQ(l["mode"], "drive");
  EXPECT_GT(l["v_final_kmh"].get<double>(), 36.0);
  const auto& d = l["drive"];
  EXPECT_EQ(d["quantity"], "force");
  EXPECT_EQ(d["abscissa"], "x");
  EXPECT_NEAR(d["drive_energy_j"].get<double>(), 100 * 100, 1e-3 * 100 * 100);
  EXPECT_NEAR(d["traction_energy_j"].get<double>(), 100 * 100, 1e-3 * 100 * 100);
  for (const char* k : {"drive_power_mean_w", "drive_force_mean_n", "bsfc_g_per_kwh", "fuel_l_per_100km", "source"})
    EXPECT_TRUE(d.contains(k)) << k;
  EXPECT_TRUE(l["energy_j_per_kg"].contains("drive"));
  const auto text = run_cli(kRun + "--drive " + file, false);
  ASSERT_EQ(text.status, 0) << text.out;
  EXPECT_NE(text.out.find("drive (force against x)"), std::string::npos) << text.out;
}

TEST(DriveCli, BadHistoriesExitTwoWithFileLineAndColumn) {
  const std::string bad = write_file("bad.csv", "t,force\n0,100\n2,200\n1,300\n");
  const auto r = run_cli(kRun + "--drive " + bad);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(bad + ":4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("'t'"), std::string::npos) << r.out;

  const std::string unknown = write_file("unknown.csv", "t,thrust\n0,100\n");
  const auto u = run_cli(kRun + "--drive " + unknown);
  EXPECT_EQ(u.status, 2) << u.out;
  EXPECT_NE(u.out.find(unknown + ":1"), std::string::npos) << u.out;
  EXPECT_NE(u.out.find("thrust"), std::string::npos) << u.out;

  // A torque history on a model without road_load.drive_radius.
  const std::string torque = write_file("torque.csv", "t,torque\n0,100\n");
  const auto t = run_cli(kRun + "--drive " + torque);
  EXPECT_EQ(t.status, 2) << t.out;
  EXPECT_NE(t.out.find("drive_radius"), std::string::npos) << t.out;

  EXPECT_EQ(run_cli(kRun + "--drive /nonexistent/drive.csv").status, 2);
  const auto none = run_cli(kRun);
  EXPECT_EQ(none.status, 2) << none.out;
  EXPECT_NE(none.out.find("--drive"), std::string::npos) << none.out;
  const std::string good = write_file("good.csv", "t,force\n0,100\n");
  EXPECT_EQ(run_cli("simulate quarter-car --road flat --length 100 --speed 36 --longitudinal coastdown --drive " + good)
                .status,
            2);
}
