// simulate and impact from the command line: output files, JSON keys, exit
// statuses, no partial files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_util.hpp"

using roughride::test::run_cli;

namespace {
std::filesystem::path temp_dir() {
  const auto dir = std::filesystem::path(testing::TempDir()) / ("roughride-sim-cli-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}
}  // namespace

TEST(SimulateCli, WritesCsvWithHeaderAndOneRowPerSample) {
  const auto out = temp_dir() / "run.csv";
  const auto r = run_cli("simulate quarter-car --road iso8608:C --length 100 --speed 36 --rate 200 -o '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream in(out);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,x,body.az,wheel.az,susp.travel,susp.velocity,tire.deflection,tire.force");
  std::size_t rows = 0;
  std::string line, last;
  while (std::getline(in, line)) ++rows, last = line;
  EXPECT_EQ(rows, 10u * 200u + 1u);  // 100 m at 10 m/s, t = 0 included
  EXPECT_EQ(last.substr(0, last.find(',')), "10.000000");
  // x is the front axle's position: 100 m at the end.
  const auto second = last.find(',', last.find(',') + 1);
  EXPECT_NEAR(std::stod(last.substr(last.find(',') + 1, second)), 100.0, 1e-6);
}

TEST(SimulateCli, JsonHasTheInterfaceKeys) {
  const auto r = run_cli("simulate truck-trailer-9dof --road iso8608:B --length 200 --speed 90 --channels seat.az,tire1.force --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"model", "speed_kmh", "duration_s", "samples", "channels"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_NEAR(j["speed_kmh"].get<double>(), 90.0, 1e-9);
  EXPECT_NEAR(j["duration_s"].get<double>(), 8.0, 1e-9);
  EXPECT_EQ(j["samples"].get<int>(), 8001);
  ASSERT_EQ(j["channels"].size(), 2u);
  for (const char* k : {"mean", "rms", "std", "min", "max"}) EXPECT_TRUE(j["channels"]["seat.az"].contains(k)) << k;
  EXPECT_GT(j["channels"]["seat.az"]["rms"].get<double>(), 0.0);
}

TEST(SimulateCli, BadInputExitsTwoAndLeavesNoFile) {
  const auto out = temp_dir() / "never.csv";
  for (const std::string bad : {"--road iso8608:C --speed 50 --channels nope", "--road /no/such/road.csv --speed 50",
                                "--road iso8608:C --speed fast", "--road iso8608:C --speed 50 --solver euler"}) {
    const auto r = run_cli("simulate quarter-car " + bad + " -o '" + out.string() + "'");
    EXPECT_EQ(r.status, 2) << bad << ": " << r.out;
    EXPECT_NE(r.out.find("error"), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(out)) << bad;
  }
  for (const auto& e : std::filesystem::directory_iterator(temp_dir()))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(SimulateCli, SolversAgreeOnTheSameRun) {
  double rms[3];
  int i = 0;
  for (const char* solver : {"dopri5", "rk4", "implicit"}) {
    const auto r = run_cli(std::string("simulate truck-trailer-9dof --road iso8608:B --length 300 --speed 72 --channels seat.az --json --solver ") + solver, false);
    ASSERT_EQ(r.status, 0) << r.out;
    rms[i++] = nlohmann::json::parse(r.out)["channels"]["seat.az"]["rms"].get<double>();
  }
  EXPECT_NEAR(rms[1], rms[0], 0.01 * rms[0]);
  EXPECT_NEAR(rms[2], rms[0], 0.01 * rms[0]);
}

TEST(ImpactCli, TableNamesIriAndA8AndJsonHasSegments) {
  const auto table = run_cli("impact truck-trailer-9dof --road iso8608:C --length 600 --speed 80 --segment 200");
  ASSERT_EQ(table.status, 0) << table.out;
  EXPECT_NE(table.out.find("IRI"), std::string::npos);
  EXPECT_NE(table.out.find("A(8)"), std::string::npos);
  const auto r = run_cli("impact truck-trailer-9dof --road iso8608:C --length 600 --speed 80 --segment 200 --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["segments"].size(), 3u);
  const auto& total = j["total"];
  for (const char* k : {"iri", "seat", "safety", "road_damage_factor", "energy_per_km_J"}) EXPECT_TRUE(total.contains(k)) << k;
  // A(8) for 8 h of exposure equals a_w; the EU verdict follows the thresholds.
  const double aw = total["seat"]["aw"].get<double>(), a8 = total["seat"]["a8"].get<double>();
  EXPECT_NEAR(a8, aw, 1e-12);
  EXPECT_EQ(total["seat"]["eu_directive"]["action_exceeded"].get<bool>(), a8 > 0.5);
  // Segment energies average to the total (equal-length segments, constant speed).
  double e = 0;
  for (const auto& s : j["segments"]) e += s["energy_per_km_J"].get<double>();
  EXPECT_NEAR(e / 3, total["energy_per_km_J"].get<double>(), 0.01 * total["energy_per_km_J"].get<double>());
  // 4 h of exposure halves A(8)²: A(8) = a_w·√(4/8).
  const auto half = run_cli("impact truck-trailer-9dof --road iso8608:C --length 600 --speed 80 --segment 0 --exposure 4h --json", false);
  ASSERT_EQ(half.status, 0) << half.out;
  EXPECT_NEAR(nlohmann::json::parse(half.out)["total"]["seat"]["a8"].get<double>(), aw * std::sqrt(0.5), 1e-9);
}

TEST(ModelShowCli, JsonCarriesResolvedExpressions) {
  const auto r = run_cli("model show golden-car --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["model"], "golden-car");
  // kt = k1·ms = 653 · 250 (ASTM E1926's golden car).
  EXPECT_NEAR(j["file"]["parameters"]["kt"].get<double>(), 163250.0, 1e-6);
  EXPECT_NEAR(j["file"]["elements"]["susp"]["stiffness"].get<double>(), 15825.0, 1e-6);
}

TEST(VibrationCli, NonFiniteSampleIsAnInputErrorNotAVerdict) {
  const auto path = temp_dir() / "nan.csv";
  std::ofstream(path) << "t,az\n0,1\n0.001,nan\n0.002,1\n";
  const auto r = run_cli("vibration '" + path.string() + "' --z az --json");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(path.string() + ":3: field 'az'"), std::string::npos) << r.out;
}

// ---- Speed lists, two-track roads, limits, impact table.

TEST(SimulateCli, SpeedListRunsOnceEachIntoOneJsonArrayAndOneTable) {
  const auto r = run_cli("simulate quarter-car --road iso8608:C --length 100 --speed 36,72 --rate 200 --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["results"].size(), 2u);
  // 100 m at 10 and 20 m/s.
  EXPECT_NEAR(j["results"][0]["speed_kmh"].get<double>(), 36.0, 1e-9);
  EXPECT_NEAR(j["results"][0]["duration_s"].get<double>(), 10.0, 1e-9);
  EXPECT_NEAR(j["results"][1]["duration_s"].get<double>(), 5.0, 1e-9);
  const auto t = run_cli("simulate quarter-car --road iso8608:C --length 100 --speed 36,72 --rate 200 --channels body.az", false);
  ASSERT_EQ(t.status, 0) << t.out;
  EXPECT_NE(t.out.find("km/h"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("   36.0 body.az"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("   72.0 body.az"), std::string::npos) << t.out;
  // One time series file per run: a list with -o is refused.
  const auto o = run_cli("simulate quarter-car --road iso8608:C --length 100 --speed 36,72 -o '" +
                         (temp_dir() / "two.csv").string() + "'");
  EXPECT_EQ(o.status, 2) << o.out;
  EXPECT_FALSE(std::filesystem::exists(temp_dir() / "two.csv"));
}

TEST(SimulateCli, AbsurdSpeedsAreRefused) {
  for (const std::string v : {"1e308", "1e-300", "0", "-5", "2000"}) {
    const auto r = run_cli("simulate quarter-car --road iso8608:C --length 100 --speed " + v);
    EXPECT_EQ(r.status, 2) << v << ": " << r.out;
    EXPECT_NE(r.out.find("--speed"), std::string::npos) << r.out;
    EXPECT_EQ(run_cli("impact quarter-car --road iso8608:C --length 100 --speed " + v).status, 2) << v;
  }
  const auto list = run_cli("impact quarter-car --road iso8608:C --length 100 --speed 30,50");
  EXPECT_EQ(list.status, 2) << list.out;
  EXPECT_NE(list.out.find("list"), std::string::npos) << list.out;
}

TEST(ImpactCli, TwoTrackModelGetsTwoGeneratedTracks) {
  const auto r = run_cli("impact mini-baja --road iso8608:C --length 100 --speed 20 --segment 0 --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto& iri = j["total"]["iri"];
  ASSERT_TRUE(iri.contains("left") && iri.contains("right")) << iri.dump();
  EXPECT_NE(iri["left"].get<double>(), iri["right"].get<double>());  // correlated, not identical
  EXPECT_TRUE(j["total"].contains("hri"));
  // --tracks 1 keeps the old behaviour, with its warning.
  const auto one = run_cli("impact mini-baja --road iso8608:C --length 100 --speed 20 --segment 0 --tracks 1");
  ASSERT_EQ(one.status, 0) << one.out;
  EXPECT_NE(one.out.find("one-track road"), std::string::npos) << one.out;
}

TEST(ImpactCli, OneTrackFileWithATwoTrackModelIsRefusedUnlessAsked) {
  const auto road = temp_dir() / "one.csv";
  {
    std::ofstream f(road);
    f << "x,z\n";
    for (int i = 0; i <= 1000; ++i) f << i * 0.1 << "," << 0.01 * std::sin(i * 0.1) << "\n";
  }
  const auto r = run_cli("simulate mini-baja --road '" + road.string() + "' --speed 20");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--same-track"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(road.string()), std::string::npos) << r.out;
  const auto ok = run_cli("simulate mini-baja --road '" + road.string() + "' --speed 20 --same-track");
  EXPECT_EQ(ok.status, 0) << ok.out;
}

TEST(ImpactCli, TableLabelsFitTheirColumns) {
  const auto r = run_cli("impact quarter-car --road iso8608:E --length 200 --add leadin:length=121,ramp=10 "
                         "--speed 60 --segment 100",
                         false);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out.find("IRI z"), std::string::npos) << r.out;  // one track: plain "IRI"
  EXPECT_EQ(r.out.find("--"), std::string::npos) << r.out;     // no "-131--31"
  EXPECT_NE(r.out.find("-131 to -31"), std::string::npos) << r.out;
  // Every line of the table (header to "total") is as long as the header:
  // no label pushes the columns to its right.
  std::istringstream in(r.out);
  std::string line, header;
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    if (line.find("segment m") != std::string::npos) {
      header = line;
      continue;
    }
    if (header.empty()) continue;
    if (line.empty()) break;
    EXPECT_EQ(line.size(), header.size()) << line << "\n" << header;
    ++rows;
  }
  EXPECT_GE(rows, 3u);
  EXPECT_EQ(r.out.back(), '\n');
}

TEST(ImpactCli, FatigueOfTheTyreLoadMatchesSignalFatigueOfTheSimulatedForce) {
  // The same run twice: impact counts the tyre load as it streams; signal
  // fatigue counts the written dynamic tyre force (static − load, so the
  // same ranges) from the CSV.
  const std::string road = "--road iso8608:C --length 200 --speed 50 --seed 3";
  const auto csv = temp_dir() / "fatigue.csv";
  ASSERT_EQ(run_cli("simulate quarter-car " + road + " -o '" + csv.string() + "'").status, 0);
  const auto imp = run_cli("impact quarter-car " + road + " --segment 0 --sn-exponent 4 --json", false);
  ASSERT_EQ(imp.status, 0) << imp.out;
  const auto ji = nlohmann::json::parse(imp.out);
  const auto& tyre = ji["fatigue"]["tires"]["tire"];
  const double duration = 200 / (50 / 3.6);
  const auto sig = run_cli("signal '" + csv.string() + "' fatigue --column tire.force --sn-exponent 4 --n-equivalent " +
                               std::to_string(duration) + " --json",
                           false);
  ASSERT_EQ(sig.status, 0) << sig.out;
  const auto js = nlohmann::json::parse(sig.out);
  const auto& f = js["fatigue"];
  EXPECT_GT(tyre["cycles"].get<double>(), 10.0);
  EXPECT_NEAR(tyre["cycles"].get<double>(), f["cycles"].get<double>(), 1.0);
  EXPECT_NEAR(tyre["max_range_N"].get<double>() / f["max_range"].get<double>(), 1.0, 1e-6);
  EXPECT_NEAR(tyre["pseudo_damage"].get<double>() / f["pseudo_damage"].get<double>(), 1.0, 1e-4);
  EXPECT_NEAR(tyre["equivalent_range_N"].get<double>() / f["equivalent_range"].get<double>(), 1.0, 1e-3);
  EXPECT_TRUE(ji["fatigue"]["elements"].contains("susp"));
}

TEST(CliLimits, HugeCountsAreRefusedBeforeAllocating) {
  const auto seg = run_cli("impact quarter-car --road iso8608:C --length 100 --speed 50 --segment 1e-6");
  EXPECT_EQ(seg.status, 2) << seg.out;
  EXPECT_NE(seg.out.find("--segment"), std::string::npos) << seg.out;
  const auto pts = run_cli("spectral quarter-car --road-psd iso8608:C --speed 50 --points 2e9");
  EXPECT_EQ(pts.status, 2) << pts.out;
  EXPECT_NE(pts.out.find("--points"), std::string::npos) << pts.out;
  const auto frf = run_cli("frf quarter-car --input tire --channel body.az --points 2e9");
  EXPECT_EQ(frf.status, 2) << frf.out;
  const auto csv = temp_dir() / "small.csv";
  std::ofstream(csv) << "t,a\n0,1\n0.01,2\n0.02,0\n0.03,1\n";
  const auto bins = run_cli("signal '" + csv.string() + "' pdf --column a --bins 2e9");
  EXPECT_EQ(bins.status, 2) << bins.out;
}

TEST(CliOutput, TextReportsEndWithANewline) {
  for (const std::string args : {"modes quarter-car", "modes quarter-car --json", "frf quarter-car --input tire --channel body.az",
                                 "frf quarter-car --input tire --channel body.az --json", "model show golden-car",
                                 "impact quarter-car --road iso8608:C --length 100 --speed 50"}) {
    const auto r = run_cli(args, false);
    ASSERT_EQ(r.status, 0) << args << ": " << r.out;
    ASSERT_FALSE(r.out.empty()) << args;
    EXPECT_EQ(r.out.back(), '\n') << args;
  }
}

TEST(SimulateCli, CoastdownJsonHasTheLongitudinalBlockOfTheInterface) {
  // The documented keys: "longitudinal": {mode, v_initial_kmh, v_final_kmh,
  // distance_m, e_kg, energy_j_per_kg: {aero, rolling, driveline, grade,
  // dampers, tires, friction, drive, …}} whose causes sum to e_kg.
  const auto r = run_cli("simulate tractor-semitrailer --road flat --length 200 --speed 77 --longitudinal coastdown "
                         "--channels seat.az --rate 100 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto& l = j.at("longitudinal");
  EXPECT_EQ(l.at("mode"), "coastdown");
  EXPECT_DOUBLE_EQ(l.at("v_initial_kmh").get<double>(), 77.0);
  EXPECT_LT(l.at("v_final_kmh").get<double>(), 77.0);
  EXPECT_NEAR(l.at("distance_m").get<double>(), 200.0, 1e-6);
  double sum = 0;
  for (const char* cause : {"aero", "rolling", "driveline", "grade", "dampers", "tires", "friction", "drive"})
    sum += l.at("energy_j_per_kg").at(cause).get<double>();
  sum += l.at("energy_j_per_kg").at("vibration").get<double>();
  EXPECT_NEAR(sum, l.at("e_kg").get<double>(), 1e-3 * l.at("e_kg").get<double>());
  // The drive mode without its history is refused with exit 2; the implicit
  // solver runs a coastdown (tests/solve/test_forward_implicit.cpp).
  EXPECT_EQ(run_cli("simulate quarter-car --road flat --length 50 --speed 30 --longitudinal drive").status, 2);
  EXPECT_EQ(run_cli("simulate quarter-car --road flat --length 50 --speed 30 --longitudinal coastdown --solver implicit")
                .status,
            0);
}

TEST(SimulateCli, OutputUnitsGDividesTranslationalAccelerationsByStandardGravity) {
  // --output-units g: accelerations ÷ 9.80665 in the JSON statistics and the CSV,
  // with the unit named; a deflection stays in m; a bad unit exits 2.
  const std::string base = "simulate quarter-car --road iso8608:C --length 100 --speed 36 --rate 200";
  const auto si = run_cli(base + " --json", false), g = run_cli(base + " --output-units g --json", false);
  ASSERT_EQ(si.status, 0) << si.out;
  ASSERT_EQ(g.status, 0) << g.out;
  const auto a = nlohmann::json::parse(si.out), b = nlohmann::json::parse(g.out);
  EXPECT_EQ(b["units"], "g");
  for (const char* field : {"rms", "min", "max"}) {
    EXPECT_NEAR(b["channels"]["body.az"][field].get<double>() * 9.80665, a["channels"]["body.az"][field].get<double>(),
                1e-12 * std::abs(a["channels"]["body.az"][field].get<double>()));
    EXPECT_EQ(b["channels"]["susp.travel"][field], a["channels"]["susp.travel"][field]);
  }
  EXPECT_EQ(b["channels"]["body.az"]["unit"], "g");
  EXPECT_EQ(b["channels"]["susp.travel"]["unit"], "m");
  const auto out_si = temp_dir() / "si.csv", out_g = temp_dir() / "g.csv";
  ASSERT_EQ(run_cli(base + " --channels body.az,susp.travel -o '" + out_si.string() + "'").status, 0);
  ASSERT_EQ(run_cli(base + " --channels body.az,susp.travel --output-units g -o '" + out_g.string() + "'").status, 0);
  std::ifstream fs(out_si), fg(out_g);
  std::string ls, lg;
  std::getline(fs, ls), std::getline(fg, lg);
  int rows = 0;
  while (std::getline(fs, ls) && std::getline(fg, lg)) {
    std::stringstream s(ls), t(lg);
    std::string c[4], d[4];
    for (int i = 0; i < 4; ++i) std::getline(s, c[i], ','), std::getline(t, d[i], ',');
    EXPECT_NEAR(std::stod(d[2]) * 9.80665, std::stod(c[2]), 3e-8 * (1e-6 + std::abs(std::stod(c[2])))) << rows;
    EXPECT_EQ(d[3], c[3]);
    ++rows;
  }
  EXPECT_EQ(rows, 2001);  // 10 s at 200 Hz, t = 0 included
  const auto bad = run_cli(base + " --output-units furlong");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.out.find("--output-units"), std::string::npos) << bad.out;
}

TEST(SimulateCli, MeasuredRunsAtSeveralSpeedsStandBesideTheSimulatedRms) {
  // Two "measured" runs (a softer car, at 36 and 72 km/h, written by -o);
  // the nominal car at both speeds with --measured: each measured r.m.s. is
  // the one the softer run's own JSON gives (to the CSV's nine digits), and
  // the difference is 100·(sim − meas)/meas.
  const std::string road = " --road iso8608:C --length 300 --seed 2 --rate 200";
  std::map<int, double> truth;
  for (int v : {36, 72}) {
    const auto file = temp_dir() / ("meas" + std::to_string(v) + ".csv");
    const std::string run = "simulate quarter-car --set ks=22000 --channels body.az,susp.travel" + road +
                            " --speed " + std::to_string(v);
    ASSERT_EQ(run_cli(run + " -o '" + file.string() + "'").status, 0);
    truth[v] = nlohmann::json::parse(run_cli(run + " --json", false).out)["channels"]["body.az"]["rms"].get<double>();
  }
  const std::string measured = " --measured 36:" + (temp_dir() / "meas36.csv").string() + ",72:" +
                               (temp_dir() / "meas72.csv").string();
  const auto r = run_cli("simulate quarter-car --channels body.az,tire.force" + road + " --speed 36,72 --json" +
                             measured, false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["results"].size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& res = j["results"][k];
    const int v = k == 0 ? 36 : 72;
    const auto& m = res["measured"][0]["channels"];
    EXPECT_FALSE(m.contains("tire.force"));  // not in the measured file
    const double meas = m["body.az"]["rms"].get<double>(), sim = res["channels"]["body.az"]["rms"].get<double>();
    EXPECT_NEAR(meas, truth[v], 1e-8 * truth[v]) << v;
    EXPECT_NEAR(m["body.az"]["diff_pct"].get<double>(), 100 * (sim - meas) / meas, 1e-9) << v;
    EXPECT_NE(sim, meas);
  }
  const auto text = run_cli("simulate quarter-car --channels body.az" + road + " --speed 36,72" + measured);
  EXPECT_NE(text.out.find("r.m.s. against measured runs"), std::string::npos) << text.out;
  const auto bad = run_cli("simulate quarter-car" + road + " --speed 36 --measured 50:" +
                           (temp_dir() / "meas36.csv").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.out.find("not among --speed"), std::string::npos) << bad.out;
}
