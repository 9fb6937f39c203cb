// The `road` verbs end to end: generate -> analyze JSON keys, determinism of
// the written file, filter, exit status 2 and no output on bad input.
#include <gtest/gtest.h>

#include "cli_util.hpp"
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

namespace {

using roughride::test::CliRun;
// stdout only; stderr is discarded.
CliRun run(const std::string& args) { return roughride::test::run_cli(args, false); }

std::string tmp(const std::string& name) {
  return testing::TempDir() + "roughride_cli_" + std::to_string(::getpid()) + "_" + name;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(RoadCli, GenerateThenAnalyzeJson) {
  const std::string f = tmp("two.csv");
  ASSERT_EQ(run("road generate --psd iso8608:C --length 500 --dx 0.05 --tracks 2 --coherence piecewise:n1=0.1 "
                "--seed 3 --add bump:at=250,height=0.05,length=2 -o " + f).status, 0);
  const CliRun a = run("road analyze " + f + " --segment 100 --json");
  ASSERT_EQ(a.status, 0);
  const auto j = nlohmann::json::parse(a.out);
  for (const char* k : {"length_m", "dx_m", "tracks", "mri", "hri", "segments"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_NEAR(j["length_m"].get<double>(), 500.0, 1e-9);
  EXPECT_NEAR(j["dx_m"].get<double>(), 0.05, 1e-12);
  for (const char* t : {"left", "right"}) {
    const auto& tr = j["tracks"][t];
    EXPECT_GT(tr["iri"].get<double>(), 0.5);
    for (const char* k : {"mean", "ra", "rq", "variance", "rms", "skewness", "kurtosis", "min", "max", "range"})
      EXPECT_TRUE(tr["stats"].contains(k)) << k;
    for (const char* k : {"class", "gd_n0", "w_fitted", "gd_n0_fitted"}) EXPECT_TRUE(tr["iso8608"].contains(k)) << k;
  }
  ASSERT_EQ(j["segments"].size(), 5u);
  EXPECT_TRUE(j["segments"][0]["iri"].contains("left"));
  EXPECT_NEAR(j["segments"][4]["end_m"].get<double>(), 500.0, 1e-9);
  // One track is named after its column.
  const std::string g = tmp("one.erd");
  ASSERT_EQ(run("road generate --psd iso8608:Gd=2.56e-4 --length 200 --dx 0.25 -o " + g).status, 0);
  const auto k = nlohmann::json::parse(run("road analyze " + g + " --json").out);
  EXPECT_TRUE(k["tracks"].contains("z"));
  EXPECT_FALSE(k.contains("mri"));
  // A PSD written by analyze reads back as a PSD table.
  const std::string psd = tmp("psd.csv");
  ASSERT_EQ(run("road analyze " + g + " -o " + psd).status, 0);
  EXPECT_EQ(slurp(psd).rfind("n,gd\n", 0), 0u);
  EXPECT_EQ(run("road generate --psd " + psd + " --length 100 --dx 0.25 -o " + tmp("from_table.csv")).status, 0);
}

TEST(RoadCli, FixedSeedGivesIdenticalFiles) {
  const std::string a = tmp("seed_a.csv"), b = tmp("seed_b.csv"), c = tmp("seed_c.csv");
  const std::string args = "road generate --psd iso8608:D --length 300 --dx 0.1 --tracks 2 --coherence full -o ";
  ASSERT_EQ(run(args + a + " --seed 9").status, 0);
  ASSERT_EQ(run(args + b + " --seed 9").status, 0);
  ASSERT_EQ(run(args + c + " --seed 10").status, 0);
  EXPECT_EQ(slurp(a), slurp(b));
  EXPECT_NE(slurp(a), slurp(c));
}

TEST(RoadCli, FilterHighpassAndFormats) {
  const std::string in = std::string(ROUGHRIDE_DATA_DIR) + "/profiles/geodetic_0.25m.txt";
  const std::string out = tmp("hp.erd");
  ASSERT_EQ(run("road filter " + in + " --highpass 91 -o " + out).status, 0);
  const auto raw = nlohmann::json::parse(run("road analyze " + in + " --no-detrend --json").out);
  const auto hp = nlohmann::json::parse(run("road analyze " + out + " --no-detrend --json").out);
  // The grade and the long hills are gone; the IRI barely moves.
  EXPECT_LT(std::abs(hp["tracks"]["z"]["stats"]["mean"].get<double>()), 0.01);
  EXPECT_NEAR(raw["tracks"]["z"]["stats"]["mean"].get<double>(), 583.0, 1.0);
  EXPECT_NEAR(hp["tracks"]["z"]["iri"].get<double>(), raw["tracks"]["z"]["iri"].get<double>(),
              0.05 * raw["tracks"]["z"]["iri"].get<double>());
  // Without a filter option it converts: the same profile in another format
  // (plain text → ERD here), the same IRI and mean.
  const std::string conv = tmp("converted.erd");
  ASSERT_EQ(run("road filter " + in + " -o " + conv).status, 0);
  const auto cv = nlohmann::json::parse(run("road analyze " + conv + " --no-detrend --json").out);
  EXPECT_NEAR(cv["tracks"]["z"]["iri"].get<double>(), raw["tracks"]["z"]["iri"].get<double>(),
              1e-6 * raw["tracks"]["z"]["iri"].get<double>());
  EXPECT_NEAR(cv["tracks"]["z"]["stats"]["mean"].get<double>(), raw["tracks"]["z"]["stats"]["mean"].get<double>(), 1e-6);
}

TEST(RoadCli, BadInputExitsTwoAndLeavesNoFile) {
  const std::string out = tmp("never.csv");
  EXPECT_EQ(run("road generate --psd iso8608:Q --length 100 -o " + out).status, 2);
  EXPECT_EQ(run("road generate --psd iso8608:C --length 100 --coherence maybe --tracks 2 -o " + out).status, 2);
  EXPECT_EQ(run("road generate --psd iso8608:C --length 100 --dx 0.1 --band 0.1:9 -o " + out).status, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(run("road analyze /nonexistent/profile.csv").status, 2);
  const std::string bad = tmp("bad.csv");
  std::ofstream(bad) << "x,z\n0,0\n0.1,nan\n";
  EXPECT_EQ(run("road analyze " + bad + " --json").status, 2);
  const std::string irr = std::string(ROUGHRIDE_DATA_DIR) + "/profiles/geodetic_irregular.txt";
  EXPECT_EQ(run("road analyze " + irr + " --strict").status, 2);
  EXPECT_EQ(run("road analyze " + irr + " --json").status, 0);
}

TEST(RoadCli, HelpForEverySubcommand) {
  for (const char* sub : {"road", "road generate", "road analyze", "road filter"}) {
    const CliRun r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.status, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
  }
}
