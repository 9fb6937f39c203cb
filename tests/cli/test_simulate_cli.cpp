// simulate and impact from the command line: output files, JSON keys, exit
// statuses, no partial files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_util.hpp"

using roughride::test::run_cli;

namespace {
std::filesystem::path temp_dir() {
  const auto dir = std::filesystem::path(testing::TempDir()) / ("roughride-sim-cli-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}
}  // namespace

TEST(SimulateCli, WritesCsvWithHeaderAndOneRowPerSample) {
  const auto out = temp_dir() / "run.csv";
  const auto r = run_cli("simulate quarter-car --road iso8608:C --length 100 --speed 36 --rate 200 -o '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream in(out);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,x,body.az,wheel.az,susp.travel,susp.velocity,tire.deflection,tire.force");
  std::size_t rows = 0;
  std::string line, last;
  while (std::getline(in, line)) ++rows, last = line;
  EXPECT_EQ(rows, 10u * 200u + 1u);  // 100 m at 10 m/s, t = 0 included
  EXPECT_EQ(last.substr(0, last.find(',')), "10.000000");
  // x is the front axle's position: 100 m at the end.
  const auto second = last.find(',', last.find(',') + 1);
  EXPECT_NEAR(std::stod(last.substr(last.find(',') + 1, second)), 100.0, 1e-6);
}

TEST(SimulateCli, JsonHasTheInterfaceKeys) {
  const auto r = run_cli("simulate truck-trailer-9dof --road iso8608:B --length 200 --speed 90 --channels seat.az,tire1.force --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"model", "speed_kmh", "duration_s", "samples", "channels"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_NEAR(j["speed_kmh"].get<double>(), 90.0, 1e-9);
  EXPECT_NEAR(j["duration_s"].get<double>(), 8.0, 1e-9);
  EXPECT_EQ(j["samples"].get<int>(), 8001);
  ASSERT_EQ(j["channels"].size(), 2u);
  for (const char* k : {"mean", "rms", "std", "min", "max"}) EXPECT_TRUE(j["channels"]["seat.az"].contains(k)) << k;
  EXPECT_GT(j["channels"]["seat.az"]["rms"].get<double>(), 0.0);
}

TEST(SimulateCli, BadInputExitsTwoAndLeavesNoFile) {
  const auto out = temp_dir() / "never.csv";
  for (const std::string bad : {"--road iso8608:C --speed 50 --channels nope", "--road /no/such/road.csv --speed 50",
                                "--road iso8608:C --speed fast", "--road iso8608:C --speed 50 --solver euler"}) {
    const auto r = run_cli("simulate quarter-car " + bad + " -o '" + out.string() + "'");
    EXPECT_EQ(r.status, 2) << bad << ": " << r.out;
    EXPECT_NE(r.out.find("error"), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(out)) << bad;
  }
  for (const auto& e : std::filesystem::directory_iterator(temp_dir()))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(SimulateCli, SolversAgreeOnTheSameRun) {
  double rms[3];
  int i = 0;
  for (const char* solver : {"dopri5", "rk4", "implicit"}) {
    const auto r = run_cli(std::string("simulate truck-trailer-9dof --road iso8608:B --length 300 --speed 72 --channels seat.az --json --solver ") + solver, false);
    ASSERT_EQ(r.status, 0) << r.out;
    rms[i++] = nlohmann::json::parse(r.out)["channels"]["seat.az"]["rms"].get<double>();
  }
  EXPECT_NEAR(rms[1], rms[0], 0.01 * rms[0]);
  EXPECT_NEAR(rms[2], rms[0], 0.01 * rms[0]);
}

TEST(ImpactCli, TableNamesIriAndA8AndJsonHasSegments) {
  const auto table = run_cli("impact truck-trailer-9dof --road iso8608:C --length 600 --speed 80 --segment 200");
  ASSERT_EQ(table.status, 0) << table.out;
  EXPECT_NE(table.out.find("IRI"), std::string::npos);
  EXPECT_NE(table.out.find("A(8)"), std::string::npos);
  const auto r = run_cli("impact truck-trailer-9dof --road iso8608:C --length 600 --speed 80 --segment 200 --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["segments"].size(), 3u);
  const auto& total = j["total"];
  for (const char* k : {"iri", "seat", "safety", "road_damage_factor", "energy_per_km_J"}) EXPECT_TRUE(total.contains(k)) << k;
  // A(8) for 8 h of exposure equals a_w; the EU verdict follows the thresholds.
  const double aw = total["seat"]["aw"].get<double>(), a8 = total["seat"]["a8"].get<double>();
  EXPECT_NEAR(a8, aw, 1e-12);
  EXPECT_EQ(total["seat"]["eu_directive"]["action_exceeded"].get<bool>(), a8 > 0.5);
  // Segment energies average to the total (equal-length segments, constant speed).
  double e = 0;
  for (const auto& s : j["segments"]) e += s["energy_per_km_J"].get<double>();
  EXPECT_NEAR(e / 3, total["energy_per_km_J"].get<double>(), 0.01 * total["energy_per_km_J"].get<double>());
  // 4 h of exposure halves A(8)²: A(8) = a_w·√(4/8).
  const auto half = run_cli("impact truck-trailer-9dof --road iso8608:C --length 600 --speed 80 --segment 0 --exposure 4h --json", false);
  ASSERT_EQ(half.status, 0) << half.out;
  EXPECT_NEAR(nlohmann::json::parse(half.out)["total"]["seat"]["a8"].get<double>(), aw * std::sqrt(0.5), 1e-9);
}

TEST(ModelShowCli, JsonCarriesResolvedExpressions) {
  const auto r = run_cli("model show golden-car --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["model"], "golden-car");
  // kt = k1·ms = 653 · 250 (models.md §2).
  EXPECT_NEAR(j["file"]["parameters"]["kt"].get<double>(), 163250.0, 1e-6);
  EXPECT_NEAR(j["file"]["elements"]["susp"]["stiffness"].get<double>(), 15825.0, 1e-6);
}

TEST(VibrationCli, NonFiniteSampleIsAnInputErrorNotAVerdict) {
  const auto path = temp_dir() / "nan.csv";
  std::ofstream(path) << "t,az\n0,1\n0.001,nan\n0.002,1\n";
  const auto r = run_cli("vibration '" + path.string() + "' --z az --json");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(path.string() + ":3: field 'az'"), std::string::npos) << r.out;
}
