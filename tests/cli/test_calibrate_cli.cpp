// `roughride calibrate` end to end: a study of files made by the CLI itself
// (a generated road, a simulated "measurement" at known parameter values)
// is fitted, the fitted model file is a model the CLI reads back with the
// values in it; malformed studies exit 2 naming the file, line and field and
// leave no model file behind.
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

std::filesystem::path temp_dir() { return roughride::test::cli_temp_dir("calibrate-cli"); }

std::string write_file(const std::string& name, const std::string& text) {
  return roughride::test::write_test_file(temp_dir(), name, text);
}

// The road and the measurement, made once.
void make_measurement() {
  static bool made = false;
  if (made) return;
  const auto dir = temp_dir();
  ASSERT_EQ(run_cli("road generate --psd iso8608:C --length 200 --seed 5 -o " + (dir / "road.csv").string()).status, 0);
  ASSERT_EQ(run_cli("simulate quarter-car --road " + (dir / "road.csv").string() +
                    " --speed 50 --rate 200 --set ks=24000 --set cs=1300 --channels body.az -o " +
                    (dir / "measured.csv").string())
                .status,
            0);
  made = true;
}

const char* kStudy = R"(model: quarter-car
parameters:
  ks: {min: 8000, max: 40000}
  cs: {min: 300, max: 4000}
runs:
  rough: {road: road.csv, speed_kmh: 50, rate: 200}
terms:
  - {kind: acceleration_r2, run: rough, channel: body.az, measured: measured.csv, skip: 10}
  - {kind: natural_frequency, run: rough, channel: body.az, measured: measured.csv, band: [0.5, 4], weight: 0.2}
)";

}  // namespace

TEST(CalibrateCli, FitsTheMeasurementAndWritesAReadableModel) {
  make_measurement();
  const std::string study = write_file("study.yaml", kStudy);
  const std::string fitted = (temp_dir() / "fitted.yaml").string();
  const auto r = run_cli("calibrate " + study + " -o " + fitted + " --json --quiet", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"study", "model", "output", "stages", "evaluations", "objective", "parameters", "terms"})
    EXPECT_TRUE(j.contains(k)) << k;
  ASSERT_EQ(j["parameters"].size(), 2u);
  EXPECT_EQ(j["parameters"][0]["name"], "ks");
  EXPECT_NEAR(j["parameters"][0]["fitted"].get<double>() / 24000, 1.0, 0.01);
  EXPECT_NEAR(j["parameters"][1]["fitted"].get<double>() / 1300, 1.0, 0.02);
  EXPECT_LT(j["objective"]["fitted"].get<double>(), 0.01 * j["objective"]["initial"].get<double>());
  EXPECT_GT(j["terms"][0]["fitted_detail"]["r2"].get<double>(), 0.999);

  // The fitted file is a model: the CLI reads it, with the fitted value.
  const auto show = run_cli("model show " + fitted + " --json", false);
  ASSERT_EQ(show.status, 0) << show.out;
  const auto m = nlohmann::json::parse(show.out);
  EXPECT_NEAR(m["file"]["parameters"]["ks"].get<double>(), j["parameters"][0]["fitted"].get<double>(), 1e-6);
}

TEST(CalibrateCli, EvaluateOnlyReportsTheTermsAndWritesNothing) {
  make_measurement();
  const std::string study = write_file("study-eval.yaml", kStudy);
  const auto r = run_cli("calibrate " + study + " --evaluate-only --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["terms"].size(), 2u);
  EXPECT_GT(j["objective"].get<double>(), 0.0);
  EXPECT_FALSE(std::filesystem::exists(temp_dir() / "study-eval.fitted.yaml"));
}

TEST(CalibrateCli, MalformedStudiesExit2WithFileLineAndField) {
  make_measurement();
  struct Case {
    const char* name;
    std::string from, to;  // replaced in kStudy
    std::string expect;    // in the message
  };
  const Case cases[] = {
      {"unknown-parameter", "  cs: {min: 300", "  cz: {min: 300", ".yaml:4: field 'parameters.cz'"},
      {"bounds", "ks: {min: 8000, max: 40000}", "ks: {min: 8000, max: 4000}", "parameters.ks"},
      {"outside", "ks: {min: 8000, max: 40000}", "ks: {min: 18000, max: 40000}", "parameters.ks.initial"},
      {"channel", "channel: body.az, measured: measured.csv, skip", "channel: body.ax, measured: measured.csv, skip",
       ".yaml:8: field 'terms[0].channel'"},
      {"run", "run: rough, channel: body.az, measured: measured.csv, band", "run: smooth, channel: body.az, "
       "measured: measured.csv, band", ".yaml:9: field 'terms[1].run'"},
      {"key", "  rough: {road", "  rough: {rood: x, road", ".yaml:6: field 'runs.rough.rood'"},
      {"e_kg", "  - {kind: natural_frequency, run: rough, channel: body.az, measured: measured.csv, band: [0.5, 4], "
       "weight: 0.2}", "  - {kind: e_kg, run: rough, measured: 80}", "not a coastdown"},
      {"column", "measured: measured.csv, skip", "measured: measured.csv, column: nope, skip", "nope"},
  };
  for (const Case& c : cases) {
    std::string text = kStudy;
    const auto at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.name;
    text.replace(at, c.from.size(), c.to);
    const std::string study = write_file(std::string("bad-") + c.name + ".yaml", text);
    const std::string out = (temp_dir() / (std::string("bad-") + c.name + ".fitted.yaml")).string();
    const auto r = run_cli("calibrate " + study + " -o " + out + " --quiet");
    EXPECT_EQ(r.status, 2) << c.name << ": " << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.name << ": " << r.out;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.name;
  }
}

TEST(CalibrateCli, RunsAlignedOntoTheFirstBeforeAveragingAndLowPassedAlike) {
  make_measurement();
  // A second run whose positions are 0.3 m off (a late timing mark): averaged
  // as it is, it smears the mean; aligned onto the first, it does not.
  std::ifstream in(temp_dir() / "measured.csv");
  std::ostringstream shifted;
  std::string line;
  std::getline(in, line);
  shifted << line << "\n";
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string t, x, rest;
    std::getline(cells, t, ',');
    std::getline(cells, x, ',');
    std::getline(cells, rest);
    shifted << t << "," << std::stod(x) + 0.3 << "," << rest << "\n";
  }
  write_file("measured-late.csv", shifted.str());
  const auto r2_at_truth = [&](const std::string& options) {
    const std::string study = write_file("align.yaml", std::string(R"(model: quarter-car
set: {cs: 1300}
parameters:
  ks: {min: 8000, max: 40000, initial: 24000}
runs:
  rough: {road: road.csv, speed_kmh: 50, rate: 200}
terms:
  - {kind: acceleration_r2, run: rough, channel: body.az, measured: [measured.csv, measured-late.csv], skip: 20)") +
                                                                 options + "}\n");
    const auto r = run_cli("calibrate " + study + " --evaluate-only --json", false);
    EXPECT_EQ(r.status, 0) << r.out;
    return nlohmann::json::parse(r.out)["terms"][0]["initial_detail"]["r2"].get<double>();
  };
  const double smeared = r2_at_truth("");
  const double aligned = r2_at_truth(", align_runs: true, align_window: 10");
  const double lowpassed = r2_at_truth(", align_runs: true, align_window: 10, lowpass_wavenumber: 2");
  EXPECT_LT(smeared, 0.95);
  EXPECT_GT(aligned, 0.999);
  EXPECT_GT(lowpassed, 0.999);
}

TEST(CalibrateCli, ParametersAndRunsListedTwiceAreRefused) {
  make_measurement();
  std::string text = kStudy;
  text.replace(text.find("  cs: {min: 300"), 0, "  ks: {min: 9000, max: 30000}\n");
  const auto r = run_cli("calibrate " + write_file("twice.yaml", text) + " --quiet");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("twice.yaml:4: field 'parameters.ks': duplicate key: 'ks' is used twice in this mapping (first on line 3)"), std::string::npos) << r.out;
}
