// `signal FILE resample --onto REF` from the CLI: columns onto another file's
// abscissa, the output read back by stats, table and compare, and the
// refusals (outside FILE's range without --crop, t onto x).
#include <gtest/gtest.h>

#include "cli_util.hpp"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <string>

namespace {

using roughride::test::CliRun;
using roughride::test::run_cli;
namespace fs = std::filesystem;

fs::path dir() { return roughride::test::cli_temp_dir("resample_onto"); }
CliRun run(const std::string& args) { return run_cli(args, false); }

// t at `rate` Hz from t0, n rows; x = 10 t; a = sin(2π·2t).
std::string series(const std::string& name, double rate, double t0, int n) {
  std::string text = "t,x,a\n";
  for (int i = 0; i < n; ++i) {
    const double t = t0 + i / rate;
    text += fmt::format("{:.12g},{:.12g},{:.12g}\n", t, 10 * t, std::sin(2 * M_PI * 2 * t));
  }
  return roughride::test::write_test_file(dir(), name, text);
}

}  // namespace

TEST(SignalResampleOntoCli, OntoTheReferenceTimesAndReadBack) {
  const std::string file = series("fine.csv", 500, 0.0, 10000);  // 0..19.998 s
  const std::string ref = series("coarse.csv", 37, 1.01, 600);   // 1.01..17.2 s
  const std::string out = (dir() / "onto.csv").string();
  const CliRun r = run("signal " + file + " resample --onto " + ref + " -o " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(run("signal " + out + " stats --column x --json").out);
  EXPECT_EQ(j["samples"].get<int>(), 600);
  EXPECT_NEAR(j["rate_hz"].get<double>(), 37.0, 1e-6);
  // x = 10 t is linear: exact (to the CSV digits); its range is the reference's.
  EXPECT_NEAR(j["stats"]["min"].get<double>(), 10.1, 1e-9);
  EXPECT_NEAR(j["stats"]["max"].get<double>(), 10 * (1.01 + 599 / 37.0), 1e-6);  // CSV: 10 digits
  // The sine within (h²/8)·ω² of the reference's own column: same statistics.
  const auto a = nlohmann::json::parse(run("signal " + out + " table --column a --with " + ref + " --json").out);
  ASSERT_EQ(a["series"].size(), 2u) << a.dump();
  const double bound = std::pow(1.0 / 500, 2) / 8 * std::pow(2 * M_PI * 2, 2);
  EXPECT_NEAR(a["series"][0]["stats"]["rms"].get<double>(), a["series"][1]["stats"]["rms"].get<double>(), bound);
  EXPECT_EQ(run("compare " + out + " " + ref + " --column a").status, 0);
  // The header: the reference's abscissa, then FILE's other columns.
  const auto info = nlohmann::json::parse(run("signal " + file + " resample --onto " + ref + " --json").out);
  EXPECT_EQ(info["columns"], nlohmann::json({"t", "x", "a"}));
}

TEST(SignalResampleOntoCli, OutsideTheRangeRefusedUnlessCropped) {
  const std::string file = series("short.csv", 100, 2.0, 500);  // 2..6.99 s
  const std::string ref = series("long.csv", 50, 0.0, 500);     // 0..9.98 s
  const std::string out = (dir() / "bad.csv").string();
  fs::remove(out);
  const CliRun r = run_cli("signal " + file + " resample --onto " + ref + " -o " + out, true);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("long.csv"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("'t'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--crop"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  const CliRun c = run("signal " + file + " resample --onto " + ref + " --crop -o " + out);
  ASSERT_EQ(c.status, 0) << c.out;
  const auto j = nlohmann::json::parse(run("signal " + out + " stats --column t --json").out);
  EXPECT_EQ(j["samples"].get<int>(), 250);  // 2.00 .. 6.98 s every 0.02 s
  EXPECT_NEAR(j["stats"]["min"].get<double>(), 2.0, 1e-12);
  // A distance-domain file onto a time series: refused, naming the abscissa.
  const std::string xonly = roughride::test::write_test_file(dir(), "xonly.csv", "x,a\n0,1\n1,2\n2,3\n3,4\n");
  const CliRun m = run_cli("signal " + xonly + " resample --onto " + ref + " -o " + out, true);
  EXPECT_EQ(m.status, 2);
  EXPECT_NE(m.out.find("'x'"), std::string::npos) << m.out;
  EXPECT_EQ(run("signal " + file + " resample --column a --to-rate 50 --crop").status, 2);
}
