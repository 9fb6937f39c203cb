// sweep from the command line: its cases are the impact runs they stand
// for, --jobs changes nothing, the CSV appears whole, bad input exits 2
// naming the option.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_util.hpp"
#include "study/rigid_body_model.hpp"

using roughride::test::run_cli;

namespace {
std::filesystem::path temp_dir() { return roughride::test::cli_temp_dir("sweep-cli"); }
const std::string kRoad = "quarter-car --road iso8608:C --length 120 --seed 7 --speed 50";
}  // namespace

TEST(SweepCli, CasesEqualThePlainImpactRuns) {
  const auto sweep = run_cli("sweep " + kRoad + " --vary ks=+50% --case heavy:ms=*1.2,cs=1200 --json", false);
  ASSERT_EQ(sweep.status, 0) << sweep.out;
  const auto j = nlohmann::json::parse(sweep.out);
  ASSERT_TRUE(j.contains("results"));
  ASSERT_EQ(j["results"].size(), 3u);
  const auto& nominal = j["results"][0];
  const auto& stiff = j["results"][1];
  const auto& heavy = j["results"][2];
  EXPECT_EQ(nominal["case"], "nominal");
  EXPECT_EQ(stiff["case"], "ks+50%");
  EXPECT_EQ(stiff["parameters"]["ks"].get<double>(), 24000.0);
  EXPECT_EQ(heavy["parameters"]["ms"].get<double>(), 300.0);

  const auto impact = [](const std::string& sets) {
    const auto r = run_cli("impact " + kRoad + " --segment 0 --json" + sets, false);
    EXPECT_EQ(r.status, 0) << r.out;
    return nlohmann::json::parse(r.out)["total"];
  };
  // Doubles print with round-trip precision: equal runs give equal numbers.
  const auto same = [](const nlohmann::json& case_, const nlohmann::json& total) {
    const auto& f = case_["figures"];
    EXPECT_EQ(f["aw_z"].get<double>(), total["seat"]["aw"].get<double>());
    EXPECT_EQ(f["av_health"].get<double>(), total["seat"]["av_health"].get<double>());
    EXPECT_EQ(f["a8"].get<double>(), total["seat"]["a8"].get<double>());
    EXPECT_EQ(f["a8_av"].get<double>(), total["seat"]["a8_av"].get<double>());
    EXPECT_EQ(f["vdv"].get<double>(), total["seat"]["vdv"].get<double>());
    EXPECT_EQ(f["dlc"].get<double>(), total["safety"]["dlc"].get<double>());
    EXPECT_EQ(f["lift_off_share"].get<double>(), total["safety"]["lift_off_share"].get<double>());
    EXPECT_EQ(f["road_damage_factor"].get<double>(), total["road_damage_factor"].get<double>());
    EXPECT_EQ(f["energy_per_km_J"].get<double>(), total["energy_per_km_J"].get<double>());
    EXPECT_EQ(f["iri_z"].get<double>(), total["iri"]["z"].get<double>());
  };
  same(nominal, impact(""));
  same(stiff, impact(" --set ks=24000"));
  same(heavy, impact(" --set ms=300 --set cs=1200"));
  const double aw0 = nominal["figures"]["aw_z"], aw1 = stiff["figures"]["aw_z"];
  EXPECT_DOUBLE_EQ(stiff["change"]["aw_z"].get<double>(), (aw1 - aw0) / aw0);
  EXPECT_EQ(nominal["change"]["aw_z"].get<double>(), 0.0);
}

TEST(SweepCli, SeatAxesOfASpatialModelAndSpeedsWithoutSpeed) {
  // The rigid body of the per-axis closed-form test, with the skidder's
  // seat channel names (seat.ax/ay/az, seat.aroll/apitch).
  const auto model = temp_dir() / "rigid.yaml";
  std::ofstream(model) << roughride::test::kRigidBodyOnFourTyres;
  const auto r = run_cli("sweep '" + model.string() + "' --road iso8608:C --length 60 --speeds 30,40 --vary k=*2 --exposure 4h --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["results"].size(), 3u);
  EXPECT_NEAR(j["results"][0]["speed_kmh"].get<double>(), 30.0, 1e-12);  // the first of --speeds is the nominal
  EXPECT_EQ(j["results"][1]["case"], "speed=40kmh");
  EXPECT_EQ(j["results"][2]["case"], "k*2");
  for (const auto& res : j["results"]) {
    const auto& f = res["figures"];
    for (const char* k : {"aw_x", "aw_y", "aw_z", "aw_roll", "aw_pitch", "av_health", "a8_av", "iri_left", "iri_right"})
      EXPECT_TRUE(f.contains(k)) << k;
    EXPECT_EQ(res["seat_axes"]["roll"]["weighting"], "We");
    EXPECT_EQ(res["seat_axes"]["x"]["channel"], "seat.ax");
    const double ax = f["aw_x"], ay = f["aw_y"], az = f["aw_z"];
    EXPECT_NEAR(f["av_health"].get<double>(), std::sqrt(1.96 * ax * ax + 1.96 * ay * ay + az * az), 1e-12);
    EXPECT_NEAR(f["a8_av"].get<double>(), f["av_health"].get<double>() * std::sqrt(0.5), 1e-12);
  }
}

TEST(SweepCli, JobsChangeNothing) {
  const std::string args = "sweep " + kRoad + " --speeds 30,50,70 --vary ks,cs=-50%,+50% --json";
  const auto one = run_cli(args + " --jobs 1", false);
  const auto two = run_cli(args + " --jobs 2", false);
  ASSERT_EQ(one.status, 0) << one.out;
  ASSERT_EQ(two.status, 0) << two.out;
  EXPECT_EQ(one.out, two.out);
  EXPECT_EQ(nlohmann::json::parse(one.out)["results"].size(), 1u + 2u + 4u);
}

TEST(SweepCli, TableAndCsv) {
  const auto csv = temp_dir() / "sweep.csv";
  const auto r = run_cli("sweep " + kRoad + " --road-classes B,C,D -o '" + csv.string() + "'");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("road=iso8608:B"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Change against the nominal"), std::string::npos) << r.out;
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("case,speed_kmh,road,seed,parameters,aw_z,", 0), 0u) << header;
  EXPECT_NE(header.find(",aw_z_change"), std::string::npos) << header;
  std::size_t rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 3u);  // nominal (class C), B, D
}

TEST(SweepCli, BadInputExitsTwoNamingTheOptionAndLeavesNoFile) {
  const auto csv = temp_dir() / "never.csv";
  const std::pair<const char*, const char*> bad[] = {
      {"--vary ks=abc%", "--vary"},       {"--vary ks=50%%", "--vary"},        {"--vary nope=+50%", "--vary"},
      {"--vary ks", "--vary"},            {"--case loaded", "--case"},         {"--case x:nope=*2", "--case"},
      {"--seeds 1,x", "--seeds"},         {"--jobs -1", "--jobs"},             {"--road-classes Q", "--road-classes"},
      {"--speeds 20,fast", "--speeds"},   {"--vary ks=+5%,+5%", "--vary"}};
  for (const auto& [args, option] : bad) {
    const auto r = run_cli("sweep " + kRoad + " " + args + " -o '" + csv.string() + "'");
    EXPECT_EQ(r.status, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find(option), std::string::npos) << args << ": " << r.out;
    EXPECT_FALSE(std::filesystem::exists(csv)) << args;
  }
  const auto help = run_cli("sweep --help");
  EXPECT_EQ(help.status, 0);
  for (const char* opt : {"--vary", "--case", "--speeds", "--road-classes", "--seeds", "--jobs", "--exposure"})
    EXPECT_NE(help.out.find(opt), std::string::npos) << opt;
}

TEST(SweepCli, CruiseAddsTheFuelFiguresOfThePlainImpactRun) {
  const std::string road = "truck-trailer-9dof --road iso8608:C --length 200 --seed 3 --speed 60";
  const auto sweep = run_cli("sweep " + road + " --longitudinal cruise --road-classes B --json", false);
  ASSERT_EQ(sweep.status, 0) << sweep.out;
  const auto j = nlohmann::json::parse(sweep.out);
  ASSERT_EQ(j["results"].size(), 2u);
  const auto impact = run_cli("impact " + road + " --longitudinal cruise --segment 0 --json", false);
  ASSERT_EQ(impact.status, 0) << impact.out;
  const auto fuel = nlohmann::json::parse(impact.out)["total"]["fuel"];
  const auto& f = j["results"][0]["figures"];
  EXPECT_EQ(f["fuel_l_per_100km"].get<double>(), fuel["l_per_100km"].get<double>());
  EXPECT_EQ(f["fuel_roughness_l_per_100km"].get<double>(), fuel["roughness_l_per_100km"].get<double>());
  // The smoother class costs less fuel for its roughness.
  EXPECT_LT(j["results"][1]["figures"]["fuel_roughness_l_per_100km"].get<double>(),
            f["fuel_roughness_l_per_100km"].get<double>());
  // A coastdown is refused: a report holds its speed.
  const auto coast = run_cli("sweep " + road + " --longitudinal coastdown");
  EXPECT_EQ(coast.status, 2) << coast.out;
  EXPECT_NE(coast.out.find("--longitudinal"), std::string::npos) << coast.out;
}

TEST(SweepCli, ProgressLinesOnStderrUnlessQuiet) {
  // stderr is a pipe here: plain lines (a terminal would get one redrawn bar).
  const std::string args = "sweep quarter-car --road iso8608:C --length 60 --seed 7 --speeds 40,50,60 --json";
  const auto loud = run_cli(args);  // stdout and stderr
  ASSERT_EQ(loud.status, 0) << loud.out;
  EXPECT_NE(loud.out.find("roughride sweep: 33 %"), std::string::npos) << loud.out;
  EXPECT_NE(loud.out.find("roughride sweep: 100 %"), std::string::npos) << loud.out;
  EXPECT_NE(loud.out.find("3 of 3 cases"), std::string::npos) << loud.out;
  const auto quiet = run_cli(args + " --quiet");
  ASSERT_EQ(quiet.status, 0) << quiet.out;
  EXPECT_EQ(quiet.out.find("roughride sweep"), std::string::npos) << quiet.out;
}
