// `road analyze --density` from the CLI: shared bins integrating to
// 1 − outside, the help naming the options, and bad --bins/--range refused.
#include <gtest/gtest.h>

#include "cli_util.hpp"

#include <nlohmann/json.hpp>
#include <string>

namespace {

using roughride::test::CliRun;
using roughride::test::run_cli;

const std::string kRoad = "road analyze iso8608:C --length 500 --tracks 2 --seed 2";

}  // namespace

TEST(RoadDensityCli, BinsIntegrateToOneMinusOutside) {
  // A range of ±σ-ish cuts the tails off: outside > 0 and the rest in the bins.
  const CliRun r = run_cli(kRoad + " --density --bins 40 --range=-0.004:0.004 --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["density"]["bins"].get<int>(), 40);
  ASSERT_EQ(j["density"]["x"].size(), 40u);
  const double h = j["density"]["bin_width"].get<double>();
  EXPECT_NEAR(h, 0.008 / 40, 1e-15);
  for (const char* track : {"left", "right"}) {
    const auto& d = j["tracks"][track]["density"];
    ASSERT_EQ(d["density"].size(), 40u) << track;
    ASSERT_EQ(d["gaussian"].size(), 40u) << track;
    double mass = 0;
    for (const auto& v : d["density"]) mass += v.get<double>() * h;
    const double outside = d["outside"].get<double>();
    EXPECT_GT(outside, 0.0) << track;
    EXPECT_NEAR(mass, 1.0 - outside, 1e-9) << track;
    EXPECT_NEAR(d["std"].get<double>(), j["tracks"][track]["stats"]["rq"].get<double>(), 1e-12) << track;
  }
  // Without --density the JSON is as before.
  const auto plain = nlohmann::json::parse(run_cli(kRoad + " --json", false).out);
  EXPECT_FALSE(plain.contains("density"));
  EXPECT_FALSE(plain["tracks"]["left"].contains("density"));
}

TEST(RoadDensityCli, HelpAndBadOptions) {
  const CliRun h = run_cli("road analyze --help");
  EXPECT_NE(h.out.find("--density"), std::string::npos);
  EXPECT_NE(h.out.find("--bins"), std::string::npos);
  EXPECT_NE(h.out.find("--range"), std::string::npos);
  const CliRun b = run_cli(kRoad + " --density --bins 0");
  EXPECT_EQ(b.status, 2);
  EXPECT_NE(b.out.find("--bins"), std::string::npos) << b.out;
  const CliRun g = run_cli(kRoad + " --density --range=1:0");
  EXPECT_EQ(g.status, 2);
  EXPECT_NE(g.out.find("--range"), std::string::npos) << g.out;
  EXPECT_EQ(g.out.find("IRI"), std::string::npos) << "no partial report: " << g.out;
}
