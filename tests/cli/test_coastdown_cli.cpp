// `roughride coastdown` end to end: the published table's JSON (keys and
// values), the per-run CSV of -o, and bad tables exiting 2 with file:line and
// the column, leaving no output file behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_util.hpp"

using roughride::test::run_cli;

namespace {
const std::string kPublished = std::string(ROUGHRIDE_DATA_DIR) + "/coastdown/published_means.csv";

std::filesystem::path temp_dir() { return roughride::test::cli_temp_dir("coastdown-cli"); }

std::string write_file(const std::string& name, const std::string& text) {
  return roughride::test::write_test_file(temp_dir(), name, text);
}
}  // namespace

TEST(CoastdownCli, PublishedTableJsonHasTheRunsAndSections) {
  const auto r = run_cli("coastdown " + kPublished + " --time-resolution 1e-6 --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"source", "time_resolution_s", "g_mps2", "runs", "sections"}) EXPECT_TRUE(j.contains(k)) << k;
  ASSERT_EQ(j["runs"].size(), 20u);
  const auto& run = j["runs"][0];
  for (const char* k : {"section", "direction", "run", "line", "times_s", "pair_length_m", "section_length_m",
                        "v_i_mps", "v_f_mps", "v_i_kmh", "v_f_kmh", "e_kg", "e_kg_resolution_bound", "dt_mid_s",
                        "deceleration_mps2", "midpoint_distance_m", "section_mean_speed_mps", "resistance_n_per_kg"})
    EXPECT_TRUE(run.contains(k)) << k;
  EXPECT_EQ(run["section"], "East");
  EXPECT_EQ(run["direction"], "going");
  EXPECT_NEAR(run["e_kg"].get<double>(), 75.4, 0.002);
  EXPECT_NEAR(run["v_i_kmh"].get<double>(), 75.5, 0.001);
  ASSERT_EQ(j["sections"].size(), 2u);
  const auto& east = j["sections"][0];
  for (const char* k : {"section", "pair_length_m", "section_length_m", "midpoint_distance_m", "going", "returning",
                        "e_kg_average", "fall_going_m", "grade_going_percent"})
    EXPECT_TRUE(east.contains(k)) << k;
  for (const char* k : {"runs", "e_kg_mean", "e_kg_std", "v_i_mean_mps", "v_f_mean_mps", "v_i_mean_kmh", "v_f_mean_kmh"})
    EXPECT_TRUE(east["going"].contains(k)) << k;
  EXPECT_NEAR(east["going"]["e_kg_mean"].get<double>(), 72.6, 0.05);
  EXPECT_NEAR(east["returning"]["e_kg_mean"].get<double>(), 99.8, 0.05);
  EXPECT_NEAR(j["sections"][1]["going"]["e_kg_mean"].get<double>(), 64.3, 0.05);
  EXPECT_NEAR(j["sections"][1]["returning"]["e_kg_mean"].get<double>(), 59.6, 0.05);
  EXPECT_GT(east["fall_going_m"].get<double>(), 1.3);  // going East runs downhill
}

TEST(CoastdownCli, TableAndCsvOutput) {
  const auto out = temp_dir() / "runs.csv";
  const auto r = run_cli("coastdown " + kPublished + " -o " + out.string(), false);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("East"), std::string::npos);
  EXPECT_NE(r.out.find("average of both directions"), std::string::npos);
  std::ifstream f(out);
  std::string header, line;
  std::getline(f, header);
  EXPECT_EQ(header.rfind("section,direction,run,v_i_mps,v_f_mps,", 0), 0u) << header;
  int rows = 0;
  while (std::getline(f, line)) ++rows;
  EXPECT_EQ(rows, 20);
}

TEST(CoastdownCli, BadTableExitsTwoWithFileLineAndColumnAndWritesNothing) {
  const std::string bad = write_file("bad.csv",
                                     "section,direction,run,t1,t2,t3,t4,section_length_m\n"
                                     "East,going,1,0,0.476821,38.076523,38.664723,714\n"
                                     "East,going,2,0,0.476821,0.3,38.664723,714\n");
  const auto out = temp_dir() / "never.csv";
  std::filesystem::remove(out);
  const auto r = run_cli("coastdown " + bad + " -o " + out.string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(bad + ":3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("'t3'"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));

  const std::string missing = write_file("missing.csv", "section,direction,run,t1,t2,t3\nEast,going,1,0,1,2\n");
  const auto m = run_cli("coastdown " + missing + " --json");
  EXPECT_EQ(m.status, 2) << m.out;
  EXPECT_NE(m.out.find(missing + ":1"), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("missing column 't4'"), std::string::npos) << m.out;

  EXPECT_EQ(run_cli("coastdown /nonexistent/coast.csv").status, 2);
  const auto res = run_cli("coastdown " + kPublished + " --time-resolution -1");
  EXPECT_EQ(res.status, 2);
  EXPECT_NE(res.out.find("field '--time-resolution'"), std::string::npos) << res.out;
  EXPECT_EQ(res.out.find(kPublished + ":"), std::string::npos) << res.out;  // not the file's fault
  EXPECT_EQ(run_cli("coastdown --help", false).status, 0);
}
