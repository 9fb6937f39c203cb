// The spectral and frf verbs: the documented JSON keys, sweeps, CSV files,
// warnings and exit statuses.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <unistd.h>

#include "roughride/model/model.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/solve/spectral.hpp"

using namespace roughride;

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
  // The values are the library's spectral_analysis for the same input (the
  // library is checked against closed forms in tests/solve/test_spectral.cpp).
  const Model m = load_model("truck-trailer-9dof");
  SpectralOptions o;
  o.speed = 90 / 3.6;
  const SpectralResult lib = spectral_analysis(m, RoadInput{parse_psd_spec("powerlaw:class=B"), {}}, o);
  const auto lib_channel = [&](const std::string& name) -> const ChannelSpectrum& {
    for (const auto& c : lib.channels)
      if (c.name == name) return c;
    throw std::runtime_error("no channel " + name);
  };
  for (const char* name : {"seat.az", "susp1.travel", "susp4.travel", "tire1.deflection", "tire4.force"}) {
    ASSERT_TRUE(j["channels"].contains(name)) << name;
    const auto& c = j["channels"][name];
    const ChannelSpectrum& expected = lib_channel(name);
    EXPECT_NEAR(c["rms"].get<double>(), expected.rms, 1e-12 * expected.rms) << name;
    ASSERT_TRUE(c["third_octave"].is_array());
    ASSERT_EQ(c["third_octave"].size(), expected.third_octave.size()) << name;
    for (std::size_t b = 0; b < expected.third_octave.size(); ++b) {
      EXPECT_DOUBLE_EQ(c["third_octave"][b]["fc"].get<double>(), expected.third_octave[b].nominal_hz) << name;
      EXPECT_NEAR(c["third_octave"][b]["rms"].get<double>(), expected.third_octave[b].rms,
                  1e-12 * expected.third_octave[b].rms + 1e-300) << name << " band " << b;
    }
  }
  EXPECT_EQ(j["channels"]["seat.az"]["weighting"], "Wk");
  EXPECT_NEAR(j["channels"]["seat.az"]["aw"].get<double>(), lib_channel("seat.az").aw, 1e-12 * lib_channel("seat.az").aw);
  EXPECT_FALSE(j["channels"]["susp1.travel"].contains("aw"));
  ASSERT_TRUE(j.contains("iso2631_1978"));
  EXPECT_EQ(j["iso2631_1978"]["channel"], "seat.az");
  EXPECT_TRUE(j["iso2631_1978"]["bands"][0].contains("limit_8h"));
  ASSERT_EQ(lib.tyres.size(), 4u);
  EXPECT_EQ(lib.tyres[0].name, "tire1");
  EXPECT_NEAR(j["tires"]["tire1"]["lift_off_probability"].get<double>(), lib.tyres[0].lift_off_probability,
              1e-12 * lib.tyres[0].lift_off_probability + 1e-300);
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
  // Each result is the library's analysis of that case at that speed.
  const auto sigma = [&](int k, const char* name) { return j["results"][k]["channels"][name]["rms"].get<double>(); };
  const ParameterOverrides empty = {{"cargo_tractor", 0}, {"cargo_trailer", 0}};
  const ParameterOverrides full = {{"cargo_tractor", 12400}, {"cargo_trailer", 12400}};
  int k = 0;
  for (const ParameterOverrides* sets : {&empty, &full}) {
    const Model m = load_model("truck-trailer-9dof", *sets);
    for (double kmh : {60.0, 90.0}) {
      SpectralOptions o;
      o.speed = kmh / 3.6;
      o.channels = {m.find_channel("seat.az"), m.find_channel("tire1.force")};
      const SpectralResult lib = spectral_analysis(m, RoadInput{parse_psd_spec("powerlaw:class=B"), {}}, o);
      EXPECT_DOUBLE_EQ(j["results"][k]["speed_kmh"].get<double>(), kmh);
      EXPECT_NEAR(sigma(k, "seat.az"), lib.channels[0].rms, 1e-12 * lib.channels[0].rms) << k;
      EXPECT_NEAR(sigma(k, "tire1.force"), lib.channels[1].rms, 1e-12 * lib.channels[1].rms) << k;
      ++k;
    }
  }
  // Faster is rougher; an empty truck rides harder than a full one.
  EXPECT_GT(sigma(1, "seat.az"), sigma(0, "seat.az"));
  EXPECT_GT(sigma(1, "seat.az"), sigma(3, "seat.az"));

  const CliRun t = run(
      "spectral truck-trailer-9dof --road-psd powerlaw:class=B --speed 60,90 --case empty:cargo_tractor=0 "
      "--channels seat.az");
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_NE(t.out.find("empty@60"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("empty@90"), std::string::npos) << t.out;
}

// The sweep's analyses run in parallel (--jobs): the output does not depend
// on the thread count, and --jobs is checked.
TEST(SpectralCli, SweepIsTheSameForAnyJobCount) {
  const std::string args =
      "spectral truck-trailer-9dof --road-psd iso8608:C --speed 50,70,90 --case a:k_seat=3000 --case b:k_seat=5000 "
      "--points 300 --json --jobs ";
  const CliRun one = run(args + "1"), two = run(args + "2"), three = run(args + "3");
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_EQ(nlohmann::json::parse(one.out)["results"].size(), 6u);
  EXPECT_EQ(one.out, two.out);
  EXPECT_EQ(one.out, three.out);
  EXPECT_EQ(one.err, two.err);
  EXPECT_EQ(run(args + "-1").status, 2);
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
  ASSERT_EQ(j["magnitude"].size(), 200u);
  ASSERT_EQ(j["frequency_hz"].size(), 200u);
  // Body acceleration per road displacement, from the quarter car's equations
  // of motion: s²·kt(cs·s + ks)/Δ(s), Δ = (ms·s² + cs·s + ks)(mu·s² + cs·s
  // + ks + kt) − (cs·s + ks)². Magnitude and phase at every point, and the
  // peak at the grid maximum of the hand FRF (the wheel-hop mode, ~11 Hz).
  const auto hand = [](double f) {
    const double ms = 250, mu = 35, ks = 16000, cs = 1000, kt = 160000;
    const std::complex<double> s(0, 2 * M_PI * f);
    const auto c = cs * s + ks;
    return s * s * kt * c / ((ms * s * s + c) * (mu * s * s + c + kt) - c * c);
  };
  std::size_t peak = 0;
  for (std::size_t i = 0; i < 200; ++i) {
    const double f = j["frequency_hz"][i].get<double>();
    const auto h = hand(f);
    EXPECT_NEAR(j["magnitude"][i].get<double>(), std::abs(h), 1e-9 * std::abs(h)) << f;
    EXPECT_NEAR(j["phase_deg"][i].get<double>(), std::arg(h) * 180 / M_PI, 1e-6) << f;
    if (std::abs(h) > std::abs(hand(j["frequency_hz"][peak].get<double>()))) peak = i;
  }
  EXPECT_NEAR(j["frequency_hz"][0].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(j["frequency_hz"][199].get<double>(), 20.0, 1e-9);
  EXPECT_DOUBLE_EQ(j["peak"]["f"].get<double>(), j["frequency_hz"][peak].get<double>());
  EXPECT_GT(j["peak"]["f"].get<double>(), 10.0);
  EXPECT_LT(j["peak"]["f"].get<double>(), 12.0);
  // The CSV carries the same curve (9 significant digits).
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  for (std::size_t i = 0; std::getline(lines, line); ++i) {
    double f = 0, mag = 0, ph = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &f, &mag, &ph), 3) << line;
    ASSERT_LT(i, 200u);
    EXPECT_NEAR(f, j["frequency_hz"][i].get<double>(), 1e-8 * f) << line;
    EXPECT_NEAR(mag, j["magnitude"][i].get<double>(), 1e-8 * mag) << line;
    EXPECT_NEAR(ph, j["phase_deg"][i].get<double>(), 1e-5) << line;
  }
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
