// The measured-data workbench from the CLI: `signal ... table | pdf --with |
// crop | csd | coherence | frf`, on generated files with closed-form
// answers, chained (every output is input of the next) and with bad input.
#include <gtest/gtest.h>

#include "cli_util.hpp"

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

namespace {

using roughride::test::CliRun;
using roughride::test::run_cli;
namespace fs = std::filesystem;

fs::path dir() { return roughride::test::cli_temp_dir("workbench"); }
CliRun run(const std::string& args) { return run_cli(args, false); }

// t, x (m at 10 m/s), a = amp·sin(2π·2t), b = 0.5·cos(2π·3t); 100 Hz, 20 s.
std::string sines(const std::string& name, double amp) {
  std::string text = "t,x,a,b\n";
  for (int i = 0; i < 2000; ++i) {
    const double t = i / 100.0;
    text += fmt::format("{},{},{:.12g},{:.12g}\n", t, 10 * t, amp * std::sin(2 * M_PI * 2 * t),
                        0.5 * std::cos(2 * M_PI * 3 * t));
  }
  return roughride::test::write_test_file(dir(), name, text);
}

// t, u (white), y = 0.5u[n] + u[n−1] − 0.3u[n−2] + noise; 200 Hz.
const double kH[] = {0.5, 1.0, -0.3};
std::string fir_file() {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> d(0.0, 1.0);
  std::vector<double> u(256 * 120);
  for (double& v : u) v = d(rng);
  std::string text = "t,u,y\n";
  for (std::size_t i = 0; i < u.size(); ++i) {
    double y = 0.4 * d(rng);
    for (std::size_t k = 0; k < 3 && k <= i; ++k) y += kH[k] * u[i - k];
    text += fmt::format("{},{:.12g},{:.12g}\n", double(i) / 200.0, u[i], y);
  }
  return roughride::test::write_test_file(dir(), "fir.csv", text);
}

std::complex<double> fir_h(double f) {
  std::complex<double> h = 0;
  for (int k = 0; k < 3; ++k) h += kH[k] * std::polar(1.0, -2 * M_PI * f * k / 200.0);
  return h;
}

}  // namespace

TEST(SignalWorkbenchCli, TableGivesTheStatisticsSideBySideWithDifferencesInPercent) {
  const std::string meas = sines("meas.csv", 1.0), sim = sines("sim.csv", 1.1);
  const std::string out = (dir() / "table.csv").string();
  const CliRun r = run("signal " + meas + " table --column a,b --with " + sim + " -o " + out + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["series"].size(), 4u);
  EXPECT_EQ(j["series"][2]["label"], "sim:a");
  EXPECT_NEAR(j["series"][0]["stats"]["rms"].get<double>(), 1 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(j["series"][2]["difference_pct"]["rms"].get<double>(), 10.0, 1e-6);
  EXPECT_NEAR(j["series"][2]["difference_pct"]["variance"].get<double>(), 21.0, 1e-6);
  EXPECT_NEAR(j["series"][3]["difference_pct"]["rms"].get<double>(), 0.0, 1e-9);
  EXPECT_FALSE(j["series"][0].contains("difference_pct"));
  // The table file is input of the next verb (a numbered row per series).
  const CliRun s = run("signal " + out + " stats --column rms_diff_pct --rate 1 --json");
  ASSERT_EQ(s.status, 0) << s.out;
  EXPECT_NEAR(nlohmann::json::parse(s.out)["stats"]["max"].get<double>(), 10.0, 1e-6);
  // The readable form names the statistics.
  const CliRun h = run("signal " + meas + " table --column a --with " + sim);
  EXPECT_NE(h.out.find("kurtosis"), std::string::npos);
  EXPECT_NE(h.out.find("diff %"), std::string::npos);
}

TEST(SignalWorkbenchCli, PdfOfSeveralFilesSharesTheBins) {
  const std::string meas = sines("meas.csv", 1.0), sim = sines("sim.csv", 2.0);
  const CliRun r = run("signal " + meas + " pdf --column a --with " + sim + " --bins 20 --range=-1:1 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["series"].size(), 2u);
  EXPECT_EQ(j["bins"], 20);
  EXPECT_NEAR(j["bin_width"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(j["series"][0]["outside"].get<double>(), 0.0, 1e-12);
  // |2 sin| > 1 for two thirds of the period (32 of the 50 samples of a period).
  EXPECT_NEAR(j["series"][1]["outside"].get<double>(), 2.0 / 3.0, 0.03);
  double inside = 0;
  for (const auto& v : j["series"][1]["density"]) inside += v.get<double>() * 0.1;
  EXPECT_NEAR(inside, 1 - j["series"][1]["outside"].get<double>(), 1e-9);
  EXPECT_EQ(j["series"][0]["density"].size(), j["x"].size());
  const std::string out = (dir() / "pdf.csv").string();
  ASSERT_EQ(run("signal " + meas + " pdf --column a,b --bins 10 -o " + out).status, 0);
  const CliRun s = run("signal " + out + " stats --column b.density --rate 1 --json");
  ASSERT_EQ(s.status, 0) << s.out;
  // One file alone keeps the single-series output.
  const auto one = nlohmann::json::parse(run("signal " + meas + " pdf --column a --range=-2:2 --bins 8 --json").out);
  EXPECT_EQ(one["x"].size(), 8u);
  EXPECT_NEAR(one["outside"].get<double>(), 0.0, 1e-12);
}

TEST(SignalWorkbenchCli, CropByDistanceAndChain) {
  const std::string file = sines("run.csv", 1.0);
  const std::string out = (dir() / "cropped.csv").string();
  // The study's "first 65 m ignored": x from 65 m, written from 0.
  const CliRun r = run("signal " + file + " crop --by x --from 65 --shift -65 -o " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(run("signal " + file + " crop --by x --from 65 --shift -65 --json").out);
  EXPECT_EQ(j["rows"], 2000 - 650);
  EXPECT_EQ(j["first_row"], 651);
  // The cropped file is a time series again (t kept), x starting at 0.
  const auto s = nlohmann::json::parse(run("signal " + out + " stats --column x --json").out);
  EXPECT_NEAR(s["stats"]["min"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(s["stats"]["max"].get<double>(), 199.9 - 65, 1e-9);
  EXPECT_NEAR(s["rate_hz"].get<double>(), 100.0, 1e-6);
  // By time (the file's own abscissa).
  const auto jt = nlohmann::json::parse(run("signal " + file + " crop --from 1 --to 2 --json").out);
  EXPECT_EQ(jt["rows"], 101);
  EXPECT_EQ(jt["by"], "t");
}

TEST(SignalWorkbenchCli, FrfOfAKnownFilterAndTheModelCheck) {
  const std::string file = fir_file();
  const CliRun r = run("signal " + file + " frf --input u --column y --segment 256 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto& f = j["frequency_hz"];
  std::size_t inside = 0, bins = 0;
  for (std::size_t k = 1; k + 1 < f.size(); ++k) {
    const double h = std::abs(fir_h(f[k].get<double>()));
    if (h < 0.5) continue;
    ++bins;
    inside += h >= j["magnitude_lower"][k].get<double>() && h <= j["magnitude_upper"][k].get<double>();
  }
  EXPECT_GT(double(inside) / double(bins), 0.88);
  // A model FRF file in the `roughride frf -o` form: the true filter passes.
  std::string model = "f,magnitude,phase_deg\n";
  for (double v = 0.5; v <= 99.0; v *= 1.02)
    model += fmt::format("{},{:.12g},{:.12g}\n", v, std::abs(fir_h(v)), std::arg(fir_h(v)) * 180 / M_PI);
  const std::string mfile = roughride::test::write_test_file(dir(), "model_frf.csv", model);
  const std::string out = (dir() / "frf.csv").string();
  const CliRun c = run("signal " + file + " frf --input u --column y --segment 256 --against " + mfile +
                       " --band 1:95 -o " + out + " --json");
  ASSERT_EQ(c.status, 0) << c.out;
  const auto m = nlohmann::json::parse(c.out)["model"];
  EXPECT_GT(m["bins"].get<int>(), 50);
  EXPECT_GT(m["magnitude_within"].get<double>(), 0.88);
  EXPECT_GT(m["phase_within"].get<double>(), 0.88);
  // The estimate file is a `frf -o`-style file (f, magnitude, phase_deg, ...).
  const CliRun again = run("signal " + file + " frf --input u --column y --segment 256 --against " + out + " --json");
  ASSERT_EQ(again.status, 0) << again.out;
  // Coherence of y with u: |H|²/(|H|² + 0.16).
  const auto g = nlohmann::json::parse(run("signal " + file + " coherence --input u --column y --segment 256 --json").out);
  const double f40 = g["frequency_hz"][51].get<double>();
  const double h2 = std::norm(fir_h(f40));
  EXPECT_NEAR(g["coherence"][51].get<double>(), h2 / (h2 + 0.16), 0.05);
  EXPECT_GT(g["coherence_threshold"].get<double>(), 0.0);
  const auto csd = nlohmann::json::parse(run("signal " + file + " csd --input u --column y --segment 256 --json").out);
  // White u of unit variance at 200 Hz: Puu = 2/200 = 0.01 per Hz, Puy = Puu·H.
  EXPECT_NEAR(csd["pxx"][51].get<double>(), 0.01, 0.003);
}

TEST(SignalWorkbenchCli, BadInputExitsWithStatusTwoAndWritesNothing) {
  const std::string file = sines("bad.csv", 1.0);
  const std::string out = (dir() / "never.csv").string();
  EXPECT_EQ(run("signal " + file + " frf --column a -o " + out).status, 2);
  EXPECT_EQ(run("signal " + file + " frf --column a --input nosuch -o " + out).status, 2);
  EXPECT_EQ(run("signal " + file + " frf --column a --input b --confidence 1.5 -o " + out).status, 2);
  EXPECT_EQ(run("signal " + file + " crop --from 5 --to 1 -o " + out).status, 2);
  EXPECT_EQ(run("signal " + file + " crop --by a --from 0 -o " + out).status, 2);  // not increasing
  EXPECT_EQ(run("signal " + file + " crop --from 500 -o " + out).status, 2);       // nothing inside
  EXPECT_EQ(run("signal " + file + " table --column a,nosuch -o " + out).status, 2);
  EXPECT_EQ(run("signal " + file + " pdf --column a --with /nonexistent.csv -o " + out).status, 2);
  EXPECT_EQ(run("signal " + file + " pdf --column a,b --range 2:1 -o " + out).status, 2);
  EXPECT_EQ(run("signal " + file + " stats").status, 2);
  EXPECT_FALSE(fs::exists(out));
  // The message names file, line and column of a non-increasing crop column.
  const CliRun m = run_cli("signal " + file + " crop --by a --from 0 -o " + out, true);
  EXPECT_NE(m.out.find("bad.csv"), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("bad.csv:"), std::string::npos) << m.out;  // file:line:
  EXPECT_NE(m.out.find("'a'"), std::string::npos) << m.out;
}

TEST(WorkbenchCli, LagFindsTheDelayAndWritesTheAlignedRecord) {
  // A "measured" record 0.25 s late against the simulated one: lag reports
  // it; -o writes the column on t − 0.25, which then lines up with the
  // reference sample by sample.
  const auto ref = dir() / "lag_ref.csv", late = dir() / "lag_late.csv", out = dir() / "lag_out.csv";
  const auto write = [](const fs::path& p, double delay) {
    std::ofstream f(p);
    f << "t,a\n";
    for (int i = 0; i < 3000; ++i) {
      const double t = i / 100.0, u = t - delay;
      f << fmt::format("{:.2f},{:.12g}\n", t, std::sin(2.1 * u) + 0.5 * std::sin(7.3 * u + 1) + 0.3 * std::sin(19.7 * u));
    }
  };
  write(ref, 0.0);
  write(late, 0.25);
  const CliRun r = run_cli("signal " + late.string() + " lag --column a --reference " + ref.string() + " --json -o " +
                               out.string(), false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["lag"].get<double>(), 0.25, 0.002);
  EXPECT_NEAR(j["shift"].get<double>(), 0.25, 0.002);
  EXPECT_GT(j["correlation"].get<double>(), 0.99);
  std::ifstream in(out);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "t,a");
  std::getline(in, line);
  EXPECT_NEAR(std::stod(line.substr(0, line.find(','))), -0.25, 0.002);
  const CliRun bad = run_cli("signal " + late.string() + " lag --column a");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.out.find("--reference"), std::string::npos) << bad.out;
}
