// The output of one verb is a valid input of the next, without
// tricks. Each test runs a producing verb and feeds its file to a consumer.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_util.hpp"

using roughride::test::run_cli;

namespace {

std::string temp(const std::string& name) {
  const auto dir = std::filesystem::path(testing::TempDir()) / ("roughride-pipe-cli-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string first_line(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

}  // namespace

TEST(PipelineCli, TwoTrackRoadPsdFeedsSpectralAndGenerate) {
  const std::string road = temp("road2.csv"), psd = temp("psd2.csv");
  ASSERT_EQ(run_cli("road generate --psd iso8608:C --length 400 --dx 0.1 --tracks 2 -o '" + road + "'").status, 0);
  const auto an = run_cli("road analyze '" + road + "' -o '" + psd + "'");
  ASSERT_EQ(an.status, 0) << an.out;
  EXPECT_EQ(first_line(psd), "n,gd");
  const auto sp = run_cli("spectral quarter-car --road-psd '" + psd + "' --speed 50 --json", false);
  ASSERT_EQ(sp.status, 0) << sp.out;
  EXPECT_GT(nlohmann::json::parse(sp.out)["channels"]["body.az"]["rms"].get<double>(), 0.0);
  EXPECT_EQ(run_cli("road generate --psd '" + psd + "' --length 100 -o '" + temp("again.csv") + "'").status, 0);
  // One track's PSD on request; an unknown track is refused.
  const std::string left = temp("left.csv");
  ASSERT_EQ(run_cli("road analyze '" + road + "' -o '" + left + "' --psd-track left").status, 0);
  EXPECT_EQ(run_cli("spectral quarter-car --road-psd '" + left + "' --speed 50").status, 0);
  EXPECT_EQ(run_cli("road analyze '" + road + "' -o '" + temp("bad.csv") + "' --psd-track middle").status, 2);
}

TEST(PipelineCli, TwoTrackPsdIsTheMeanOfTheTracks) {
  // `full` coherence: identical tracks, so the mean equals either track's PSD.
  const std::string road = temp("full.csv"), both = temp("both.csv"), left = temp("fleft.csv");
  ASSERT_EQ(run_cli("road generate --psd iso8608:D --length 200 --dx 0.1 --tracks 2 --coherence full -o '" + road + "'")
                .status,
            0);
  ASSERT_EQ(run_cli("road analyze '" + road + "' -o '" + both + "'").status, 0);
  ASSERT_EQ(run_cli("road analyze '" + road + "' -o '" + left + "' --psd-track left").status, 0);
  std::ifstream a(both), b(left);
  std::string la, lb;
  int rows = 0;
  while (std::getline(a, la) && std::getline(b, lb)) {
    if (rows++ == 0) continue;
    const double ga = std::stod(la.substr(la.find(',') + 1)), gb = std::stod(lb.substr(lb.find(',') + 1));
    EXPECT_NEAR(ga / gb, 1.0, 1e-9) << la << " | " << lb;
  }
  EXPECT_GT(rows, 10);
}

TEST(PipelineCli, DistanceOutputFeedsFilterAverageAndPsd) {
  const std::string run = temp("run.csv"), marks = temp("marks.csv"), dist = temp("dist.csv");
  ASSERT_EQ(run_cli("simulate quarter-car --road iso8608:C --length 200 --speed 36 --rate 200 -o '" + run + "'").status, 0);
  {
    std::ofstream f(marks);
    f << "t,x\n";
    for (int i = 0; i <= 20; ++i) f << i << "," << 10.0 * i << "\n";  // 10 m/s
  }
  ASSERT_EQ(run_cli("signal '" + run + "' distance --column body.az --marks '" + marks + "' --dx 0.1 -o '" + dist + "'")
                .status,
            0);
  EXPECT_EQ(first_line(dist), "x,body.az");
  // filter: read on its distance axis (10 samples per m), written with it.
  const std::string filtered = temp("filtered.csv");
  const auto f = run_cli("signal '" + dist + "' filter --column body.az --lowpass 2 -o '" + filtered + "' --json", false);
  ASSERT_EQ(f.status, 0) << f.out;
  const auto jf = nlohmann::json::parse(f.out);
  EXPECT_EQ(jf["abscissa"], "x");
  EXPECT_NEAR(jf["rate_hz"].get<double>(), 10.0, 1e-6);
  EXPECT_EQ(first_line(filtered), "x,body.az");
  // average of a run with itself: the mean is the run, the spread zero.
  const auto av = run_cli("signal '" + dist + "' average --column body.az --runs '" + dist + "' --json", false);
  ASSERT_EQ(av.status, 0) << av.out;
  const auto ja = nlohmann::json::parse(av.out);
  const auto st = run_cli("signal '" + dist + "' stats --column body.az --json", false);
  ASSERT_EQ(st.status, 0) << st.out;
  EXPECT_EQ(ja["align"], "x");
  EXPECT_NEAR(ja["max_std_between_runs"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(ja["mean_stats"]["rms"].get<double>(), nlohmann::json::parse(st.out)["stats"]["rms"].get<double>(), 1e-9);
  // The filtered file feeds the next operation too.
  EXPECT_EQ(run_cli("signal '" + filtered + "' psd --column body.az").status, 0);
}

TEST(PipelineCli, SimulateOutputFeedsSignalVibrationAndCompare) {
  const std::string run = temp("sim.csv"), resampled = temp("res.csv");
  ASSERT_EQ(run_cli("simulate quarter-car --road iso8608:C --length 300 --speed 54 --rate 500 -o '" + run + "'").status, 0);
  EXPECT_EQ(run_cli("vibration '" + run + "' --z body.az").status, 0);
  EXPECT_EQ(run_cli("signal '" + run + "' fatigue --column tire.force").status, 0);
  ASSERT_EQ(run_cli("signal '" + run + "' resample --column body.az --to-rate 250 -o '" + resampled + "'").status, 0);
  const auto c = run_cli("compare '" + run + "' '" + resampled + "' --column body.az --json", false);
  ASSERT_EQ(c.status, 0) << c.out;
  EXPECT_GT(nlohmann::json::parse(c.out)["channels"]["body.az"]["correlation"].get<double>(), 0.9);
}
