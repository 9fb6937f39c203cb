// The spectral and frf verbs: JSON keys of interfaces.md, sweeps, CSV files,
// warnings and exit statuses.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <unistd.h>

namespace {

struct CliRun {
  int status = -1;
  std::string out, err;
};

std::string temp_path(const std::string& name) {
  return (std::filesystem::path(testing::TempDir()) / (std::to_string(::getpid()) + "_spectral_" + name)).string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

CliRun run(const std::string& args) {
  const std::string err = temp_path("stderr.txt");
  const std::string cmd = std::string(ROUGHRIDE_BIN) + " " + args + " 2>" + err;
  CliRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.err = slurp(err);
  std::filesystem::remove(err);
  return r;
}

std::size_t count_lines(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

}  // namespace

TEST(SpectralCli, SingleRunJsonHasInterfaceKeys) {
  const CliRun r = run("spectral truck-trailer-9dof --road-psd powerlaw:class=B --speed 90 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["model"], "truck-trailer-9dof");
  EXPECT_DOUBLE_EQ(j["speed_kmh"].get<double>(), 90.0);
  ASSERT_EQ(j["band_hz"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["band_hz"][0].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(j["band_hz"][1].get<double>(), 80.0);
  for (const char* name : {"seat.az", "susp1.travel", "susp4.travel", "tire1.deflection", "tire4.force"}) {
    ASSERT_TRUE(j["channels"].contains(name)) << name;
    const auto& c = j["channels"][name];
    EXPECT_GT(c["rms"].get<double>(), 0.0);
    ASSERT_TRUE(c["third_octave"].is_array());
    ASSERT_FALSE(c["third_octave"].empty());
    EXPECT_TRUE(c["third_octave"][0].contains("fc"));
    EXPECT_TRUE(c["third_octave"][0].contains("rms"));
  }
  EXPECT_EQ(j["channels"]["seat.az"]["weighting"], "Wk");
  EXPECT_GT(j["channels"]["seat.az"]["aw"].get<double>(), 0.0);
  EXPECT_FALSE(j["channels"]["susp1.travel"].contains("aw"));
  ASSERT_TRUE(j.contains("iso2631_1978"));
  EXPECT_EQ(j["iso2631_1978"]["channel"], "seat.az");
  EXPECT_TRUE(j["iso2631_1978"]["bands"][0].contains("limit_8h"));
  EXPECT_TRUE(j["tires"]["tire1"].contains("lift_off_probability"));
  // The linearisation's warning names what it left out.
  EXPECT_NE(r.err.find("roughride: warning:"), std::string::npos);
  EXPECT_NE(r.err.find("tyre lift-off"), std::string::npos);
}

TEST(SpectralCli, SweepOverSpeedsAndCasesGivesResultsArray) {
  const CliRun r = run(
      "spectral truck-trailer-9dof --road-psd powerlaw:class=B --speed 60,90 --case empty:cargo_tractor=0,cargo_trailer=0 "
      "--case full:cargo_tractor=12400,cargo_trailer=12400 --channels seat.az,tire1.force --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["results"].is_array());
  ASSERT_EQ(j["results"].size(), 4u);
  EXPECT_EQ(j["results"][0]["case"]["label"], "empty");
  EXPECT_DOUBLE_EQ(j["results"][0]["speed_kmh"].get<double>(), 60.0);
  EXPECT_DOUBLE_EQ(j["results"][1]["speed_kmh"].get<double>(), 90.0);
  EXPECT_EQ(j["results"][3]["case"]["label"], "full");
  EXPECT_DOUBLE_EQ(j["results"][3]["case"]["set"]["cargo_trailer"].get<double>(), 12400.0);
  EXPECT_EQ(j["results"][0]["channels"].size(), 2u);
  // Faster is rougher; an empty truck rides harder than a full one.
  const auto sigma = [&](int k) { return j["results"][k]["channels"]["seat.az"]["rms"].get<double>(); };
  EXPECT_GT(sigma(1), sigma(0));
  EXPECT_NE(sigma(1), sigma(3));

  const CliRun t = run(
      "spectral truck-trailer-9dof --road-psd powerlaw:class=B --speed 60,90 --case empty:cargo_tractor=0 "
      "--channels seat.az");
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_NE(t.out.find("empty@60"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("empty@90"), std::string::npos) << t.out;
}

TEST(SpectralCli, WritesPsdCsv) {
  const std::string path = temp_path("psd.csv");
  const CliRun r = run("spectral quarter-car --road-psd iso8608:C --speed 72 --band 0.5:30 --points 300 -o " + path);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = slurp(path);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "f,body.az,wheel.az,susp.travel,susp.velocity,tire.deflection,tire.force");
  EXPECT_EQ(count_lines(csv), 301u);
  std::filesystem::remove(path);
}

TEST(SpectralCli, BadInputExitsTwoAndLeavesNoFile) {
  const std::string path = temp_path("bad.csv");
  CliRun r = run("spectral quarter-car --road-psd iso8608:C --speed 72 --band 30:1 -o " + path);
  EXPECT_EQ(r.status, 2);
  EXPECT_FALSE(std::filesystem::exists(path));
  r = run("spectral quarter-car --road-psd iso8608:Q --speed 72");
  EXPECT_EQ(r.status, 2);
  r = run("spectral quarter-car --road-psd iso8608:C --speed 72 --channels nope");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("nope"), std::string::npos);
  r = run("spectral truck-trailer-9dof --road-psd iso8608:C --speed 72 --case cargo_tractor");
  EXPECT_EQ(r.status, 2);
}

TEST(SpectralCli, FrfCsvAndJson) {
  const std::string path = temp_path("frf.csv");
  const CliRun r = run("frf quarter-car --input tire --channel body.az --band 0.5:20 --points 200 -o " + path + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = slurp(path);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "f,magnitude,phase_deg");
  EXPECT_EQ(count_lines(csv), 201u);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["channel"], "body.az");
  EXPECT_EQ(j["magnitude"].size(), 200u);
  // Body acceleration per road displacement peaks near the wheel-hop mode
  // (about 11 Hz for the quarter car).
  const double fp = j["peak"]["f"].get<double>();
  EXPECT_GT(fp, 8.0);
  EXPECT_LT(fp, 14.0);
  std::filesystem::remove(path);

  const CliRun bad = run("frf quarter-car --input front --channel body.az");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("tire"), std::string::npos);
  const CliRun road = run("frf truck-trailer-9dof --input road --speed 72 --channel seat.az --band 1:10");
  EXPECT_EQ(road.status, 0) << road.err;
  EXPECT_NE(road.out.find("peak"), std::string::npos);
}

TEST(SpectralCli, HelpListsOptions) {
  const CliRun r = run("spectral --help");
  EXPECT_EQ(r.status, 0);
  for (const char* opt : {"--road-psd", "--speed", "--band", "--coherence", "--track-width", "--channels", "--case",
                          "--json", "--output"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
  const CliRun f = run("frf --help");
  EXPECT_EQ(f.status, 0);
  EXPECT_NE(f.out.find("--input"), std::string::npos);
}

TEST(SpectralCli, TwoTrackModelUsesCoherenceAndModelTrackWidth) {
  const std::string path = temp_path("roll-axle.yaml");
  {
    std::ofstream f(path);
    f << R"(name: roll-axle
description: one axle on two tracks
bodies:
  body: {mass: 800, inertia: {roll: 300}, position: [0, 0, 0.6], dofs: [z, roll]}
  wl:   {mass: 40, position: [0, 0.8, 0.3], dofs: [z]}
  wr:   {mass: 40, position: [0, -0.8, 0.3], dofs: [z]}
points:
  cg: {body: body, position: [0, 0, 0.6]}
  bl: {body: body, position: [0, 0.8, 0.6]}
  br: {body: body, position: [0, -0.8, 0.6]}
  pl: {body: wl, position: [0, 0.8, 0.3]}
  pr: {body: wr, position: [0, -0.8, 0.3]}
elements:
  sl: {type: spring_damper, from: bl, to: pl, axis: z, stiffness: 20000, damping: 1500}
  sr: {type: spring_damper, from: br, to: pr, axis: z, stiffness: 20000, damping: 1500}
tires:
  tl: {point: pl, track: left, stiffness: 200000}
  tr: {point: pr, track: right, stiffness: 200000}
channels:
  cg.az:     {quantity: acceleration, point: cg, axis: z}
  body.roll: {quantity: acceleration, body: body, dof: roll}
)";
  }
  const auto sigma = [&](const std::string& coherence, nlohmann::json* out = nullptr) {
    const CliRun r = run("spectral " + path + " --road-psd iso8608:C --speed 50 --coherence " + coherence + " --json");
    EXPECT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    if (out) *out = j;
    return std::make_pair(j["channels"]["cg.az"]["rms"].get<double>(), j["channels"]["body.roll"]["rms"].get<double>());
  };
  nlohmann::json j;
  const auto none = sigma("none"), full = sigma("full"), par = sigma("parametric:class=C", &j);
  EXPECT_NEAR(j["track_width_m"].get<double>(), 1.6, 1e-12);
  EXPECT_EQ(j["coherence"], "parametric:class=C");
  EXPECT_EQ(j["channels"]["body.roll"]["weighting"], "We");
  // Identical tracks double the bounce power (σ × √2) and remove roll.
  EXPECT_NEAR(full.first, std::sqrt(2.0) * none.first, 1e-9 * full.first);
  EXPECT_LT(full.second, 1e-9 * none.second);
  EXPECT_GT(par.first, none.first);
  EXPECT_LT(par.first, full.first);
  EXPECT_LT(par.second, none.second);
  std::filesystem::remove(path);
}
