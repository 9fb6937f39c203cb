// `road infer` and `road merge` from the command line: their options are
// the library's, so these check the mapping and the refusals (exit 2, the
// option named, no output written).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "cli_util.hpp"

namespace roughride::test {
namespace {

// A quarter car's body acceleration at 100 Hz over 300 m of class C at
// 72 km/h (simulated by the CLI itself).
std::string ride(const std::filesystem::path& dir) {
  const std::string road = (dir / "road.csv").string(), rec = (dir / "ride.csv").string();
  if (!std::filesystem::exists(rec)) {
    EXPECT_EQ(run_cli("road generate --psd iso8608:C --length 340 --seed 3 -o " + road).status, 0);
    EXPECT_EQ(run_cli("simulate quarter-car --road " + road + " --speed 72 --rate 100 --distance 300 --channels "
                      "body.az -o " + rec).status, 0);
  }
  return rec;
}

TEST(RoadInferCli, CalibrationOptionsAreRefusedUnlessComplete) {
  const auto dir = cli_temp_dir("road-infer");
  const std::string rec = ride(dir), out = (dir / "est.csv").string();
  std::filesystem::remove(out);
  const std::string base = "road infer " + rec + " --model quarter-car --channels body.az --draws 4 -o " + out;
  CliRun r = run_cli(base + " --calibrate ks=8000:40000");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--calibrate"), std::string::npos) << r.out;
  r = run_cli(base + " --consistency");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--consistency"), std::string::npos) << r.out;
  r = run_cli(base + " --calibrate ks=8000:40000 --consistency");  // one axle: nothing to be consistent with
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("one axle"), std::string::npos) << r.out;
  r = run_cli(base + " --calibrate nope=1:2 --reference " + (dir / "road.csv").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("no parameter 'nope'"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));  // nothing written by a refused run
}

TEST(RoadInferCli, InferThenMerge) {
  const auto dir = cli_temp_dir("road-infer");
  const std::string rec = ride(dir), a = (dir / "a.csv").string(), b = (dir / "b.csv").string();
  ASSERT_EQ(run_cli("road infer " + rec + " --model quarter-car --channels body.az --noise body.az=0.03 --draws 4 "
                    "--seed 1 -o " + a).status, 0);
  ASSERT_EQ(run_cli("road infer " + rec + " --model quarter-car --channels body.az --noise body.az=0.03 --draws 4 "
                    "--seed 2 --dx 0.1 -o " + b).status, 0);
  const CliRun m = run_cli("road merge " + a + " " + b + " --json", false);
  ASSERT_EQ(m.status, 0) << m.out;
  EXPECT_NE(m.out.find("\"mean_spread\""), std::string::npos) << m.out;
  const CliRun one = run_cli("road merge " + a);
  EXPECT_NE(one.status, 0);  // two estimates or more
  const CliRun bad = run_cli("road merge " + a + " " + b + " --align nearest");
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("--align"), std::string::npos) << bad.out;
}

}  // namespace
}  // namespace roughride::test
