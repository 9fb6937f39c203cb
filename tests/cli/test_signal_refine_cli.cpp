// `signal distance | refine | average` with --lowpass-wavenumber end to end:
// the study's pipeline on generated files, checked against closed forms
// (a known mark latency, a known filter gain), and its input errors (exit 2).
#include <gtest/gtest.h>

#include "cli_util.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <unistd.h>

#include "roughride/signal/timeseries.hpp"

namespace {

using roughride::test::CliRun;
CliRun run(const std::string& args) { return roughride::test::run_cli(args, false); }
CliRun run_err(const std::string& args) { return roughride::test::run_cli(args, true); }

std::string temp_path(const std::string& name) {
  return testing::TempDir() + "/roughride_refinecli_" + std::to_string(getpid()) + "_" + name;
}

// Coastdown over 200 m: v0 = 21 m/s, 0.3 m/s²; response g(x) along the road.
constexpr double v0 = 21.0, decel = 0.3;
double t_of_x(double x) { return (v0 - std::sqrt(v0 * v0 - 2 * decel * x)) / decel; }
double v_of_x(double x) { return std::sqrt(v0 * v0 - 2 * decel * x); }
double g(double x) {
  static const double k[] = {0.07, 0.13, 0.31, 0.52, 0.77, 0.95, 1.21, 1.44, 1.63, 1.79};
  double s = 0;
  for (int i = 0; i < 10; ++i) s += std::sin(2 * M_PI * k[i] * x + 0.7 * i) / (1 + 0.3 * i);
  return s;
}

struct Files {
  std::string run, marks, ref;
};
// A run at 1 kHz with white noise, marks every 25 m read `latency` s late,
// and the reference g on a 1 cm grid.
Files write_study_files(double latency) {
  Files f{temp_path("run.csv"), temp_path("marks.csv"), temp_path("ref.csv")};
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.05);
  std::ofstream r(f.run), m(f.marks), x(f.ref);
  r.precision(10);
  m.precision(10);
  x.precision(10);
  r << "t,az\n";
  for (double t = -0.5; t <= t_of_x(200) + 0.5; t += 1e-3) r << t << "," << g(v0 * t - 0.5 * decel * t * t) + noise(rng) << "\n";
  m << "t,x\n";
  for (int i = 0; i <= 8; ++i) m << t_of_x(25.0 * i) + latency << "," << 25.0 * i << "\n";
  x << "# reference response on the road\nx,az\n";
  for (int i = 0; i <= 20000; ++i) x << 0.01 * i << "," << g(0.01 * i) << "\n";
  return f;
}

void remove_all(const Files& f) {
  for (const auto& p : {f.run, f.marks, f.ref}) std::remove(p.c_str());
}

}  // namespace

TEST(SignalRefineCli, DistanceThenRefineRemovesAMarkLatency) {
  // Marks 2 ms late: features land v·2 ms early; the refinement must find
  // shift(x) = −v(x)·0.002 (−4.2 cm at the start, −3.6 cm at 200 m).
  const Files f = write_study_files(0.002);
  const std::string dist = temp_path("run_x.csv"), refined = temp_path("run_refined.csv");
  CliRun r = run("signal " + f.run + " -c az distance --marks " + f.marks +
                 " --dx 0.01 --lowpass-wavenumber 2 --json -o " + dist);
  ASSERT_EQ(r.status, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["lowpass_wavenumber"].get<double>(), 2.0);
  EXPECT_LT(j["rms_residual_m"].get<double>(), 1e-5);
  r = run("signal " + dist + " -c az refine --reference " + f.ref + " --lowpass-wavenumber 2 --json -o " + refined);
  ASSERT_EQ(r.status, 0) << r.out;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["degree"].get<int>(), 5);
  EXPECT_EQ(j["windows_used"].get<std::size_t>(), j["windows"].size());
  EXPECT_GE(j["windows"].size(), 15u);
  for (const auto& w : j["windows"]) {
    EXPECT_EQ(w["status"], "used");
    EXPECT_NEAR(w["lag_m"].get<double>(), -v_of_x(w["centre_m"].get<double>()) * 0.002, 1.5e-3) << w.dump();
  }
  EXPECT_GT(j["correlation_after"].get<double>(), j["correlation_before"].get<double>());
  EXPECT_LT(j["rms_residual_m"].get<double>(), 1e-3);
  // The written shift column follows the closed form inside the fitted span.
  const roughride::CsvTable t = roughride::read_csv_table(refined);
  ASSERT_EQ(t.names, (std::vector<std::string>{"x", "az", "shift"}));
  const double lo = j["fit_from_m"].get<double>(), hi = j["fit_to_m"].get<double>();
  double worst = 0;
  for (std::size_t i = 0; i < t.rows(); i += 100) {
    const double x = t.columns[0][i];
    if (x >= lo && x <= hi) worst = std::max(worst, std::abs(t.columns[2][i] + v_of_x(x) * 0.002));
  }
  EXPECT_LT(worst, 1e-3);
  // Human report names the kept windows and the shift range.
  r = run("signal " + dist + " -c az refine --reference " + f.ref);
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("windows of 20 m kept"), std::string::npos) << r.out;
  remove_all(f);
  std::remove(dist.c_str());
  std::remove(refined.c_str());
}

TEST(SignalRefineCli, ASimulationOutputServesAsReference) {
  // `simulate`'s layout: t, x (at the coastdown's varying speed), channels.
  const Files f = write_study_files(-0.003);
  const std::string dist = temp_path("run_x3.csv"), sim = temp_path("sim.csv");
  {
    std::ofstream o(sim);
    o.precision(10);
    o << "t,x,seat.az\n";
    for (double t = 0; t <= t_of_x(200) + 0.2; t += 1e-3) {
      const double x = v0 * t - 0.5 * decel * t * t;
      o << t << "," << x << "," << g(x) << "\n";
    }
  }
  ASSERT_EQ(run("signal " + f.run + " -c az distance --marks " + f.marks + " --dx 0.01 -o " + dist).status, 0);
  const CliRun r = run("signal " + dist + " -c az refine --reference " + sim +
                       " --ref-column seat.az --lowpass-wavenumber 2 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["notes"].size(), 1u);
  EXPECT_NE(j["notes"][0].get<std::string>().find("uniform"), std::string::npos);
  // Marks 3 ms early: s = +v(x)·0.003.
  for (const auto& w : j["windows"]) {
    EXPECT_EQ(w["status"], "used");
    EXPECT_NEAR(w["lag_m"].get<double>(), v_of_x(w["centre_m"].get<double>()) * 0.003, 1.5e-3) << w.dump();
  }
  remove_all(f);
  std::remove(dist.c_str());
  std::remove(sim.c_str());
}

TEST(SignalRefineCli, AverageLowPassesEveryRunAtTheWavenumber) {
  // Two distance-domain runs: 0.5 cycles/m (amplitude 1) passes, 8 cycles/m
  // (amplitude 1) is cut to its closed-form gain ~1e-5.
  const std::string a = temp_path("a.csv"), b = temp_path("b.csv");
  for (const auto& p : {a, b}) {
    std::ofstream o(p);
    o.precision(10);
    o << "x,az\n";
    for (int i = 0; i <= 10000; ++i) {
      const double x = 0.01 * i;
      o << x << "," << std::sin(2 * M_PI * 0.5 * x) + std::sin(2 * M_PI * 8 * x + (p == a ? 0 : 1)) << "\n";
    }
  }
  const std::string avg = temp_path("avg.csv");
  CliRun r = run("signal " + a + " -c az average --runs " + b + " --lowpass-wavenumber 2 --json -o " + avg);
  ASSERT_EQ(r.status, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["lowpass_wavenumber"].get<double>(), 2.0);
  EXPECT_NEAR(j["mean_stats"]["rq"].get<double>(), 1 / std::sqrt(2.0), 0.01 / std::sqrt(2.0));
  // Away from the ends (the odd reflection holds each run's end values), the
  // runs differ only by what is left of their 8 cycles/m parts, 1 rad apart:
  // std = |a − b|/√2 peaks at √2·sin(0.5)·G(8), G the forward-backward gain.
  const double r8 = std::tan(M_PI * 8 * 0.01) / std::tan(M_PI * 2 * 0.01);
  const double g8 = 1 / (1 + std::pow(r8, 8));
  const roughride::CsvTable t = roughride::read_csv_table(avg);
  double worst = 0;
  for (std::size_t i = 0; i < t.rows(); ++i)
    if (t.columns[0][i] > 5 && t.columns[0][i] < 95) worst = std::max(worst, t.columns[2][i]);
  EXPECT_NEAR(worst / (std::sqrt(2.0) * std::sin(0.5) * g8), 1.0, 0.05) << worst;
  std::remove(avg.c_str());
  // Without the low-pass the 8 cycles/m parts (out of phase by 1 rad) differ.
  r = run("signal " + a + " -c az average --runs " + b + " --json");
  ASSERT_EQ(r.status, 0);
  EXPECT_GT(nlohmann::json::parse(r.out)["max_std_between_runs"].get<double>(), 0.5);
  // On a distance-domain file any operation takes it: stats of the 0.5 cycles/m sine alone.
  r = run("signal " + a + " -c az stats --lowpass-wavenumber 2 --json");
  ASSERT_EQ(r.status, 0);
  EXPECT_NEAR(nlohmann::json::parse(r.out)["stats"]["rms"].get<double>(), 1 / std::sqrt(2.0), 0.01);
  std::remove(a.c_str());
  std::remove(b.c_str());
}

TEST(SignalRefineCli, MalformedAndUnrelatedInputsExitTwo) {
  const Files f = write_study_files(0.0);
  const std::string dist = temp_path("run_x2.csv"), bad = temp_path("bad_ref.csv"), other = temp_path("other.csv");
  ASSERT_EQ(run("signal " + f.run + " -c az distance --marks " + f.marks + " --dx 0.01 -o " + dist).status, 0);
  {
    std::ofstream o(bad);
    o << "x,az\n0,0.1\n0.01,0.2\n0.02,abc\n0.03,0.4\n";
  }
  CliRun r = run_err("signal " + dist + " -c az refine --reference " + bad);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(bad + ":4"), std::string::npos) << r.out;  // file and line of the bad cell
  EXPECT_NE(r.out.find("az"), std::string::npos) << r.out;
  // A reference that shares nothing with the run: refused, not aligned.
  {
    std::ofstream o(other);
    o.precision(10);
    o << "x,az\n";
    std::mt19937 rng(5);
    std::normal_distribution<double> n(0, 1);
    for (int i = 0; i <= 20000; ++i) o << 0.01 * i << "," << n(rng) << "\n";
  }
  r = run_err("signal " + dist + " -c az refine --reference " + other + " --lowpass-wavenumber 2");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("does not correlate"), std::string::npos) << r.out;
  // refine on a time series, without --reference, with a bad window.
  EXPECT_EQ(run("signal " + f.run + " -c az refine --reference " + f.ref).status, 2);
  EXPECT_EQ(run("signal " + dist + " -c az refine").status, 2);
  r = run_err("signal " + dist + " -c az refine --reference " + f.ref + " --window-length 0.01");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("--window-length"), std::string::npos) << r.out;
  // A wavenumber low-pass on a time series (other than distance), or above Nyquist.
  EXPECT_EQ(run("signal " + f.run + " -c az stats --lowpass-wavenumber 2").status, 2);
  EXPECT_EQ(run("signal " + dist + " -c az stats --lowpass-wavenumber 60").status, 2);
  remove_all(f);
  for (const auto& p : {dist, bad, other}) std::remove(p.c_str());
}

TEST(SignalRefineCli, HelpDescribesRefineAndTheWavenumberLowpass) {
  const CliRun r = run("signal --help");
  EXPECT_EQ(r.status, 0);
  for (const char* s : {"refine", "--reference", "--lowpass-wavenumber", "--window-length", "--max-lag",
                        "--min-correlation", "cycles/m"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}
