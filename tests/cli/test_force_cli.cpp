// simulate --force: a standing quarter car shaken at 60 Hz, the same force
// on a road run, and the refusals (exit status 2, naming the option).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "cli_util.hpp"

namespace {

using roughride::test::CliRun;
using roughride::test::run_cli;

// The built-in quarter car's body acceleration amplitude under F0·sin(ωt) on
// its body, in steady state: ω²·|X1| from the 2 × 2 dynamic stiffness
// (models/quarter-car.yaml: ms 250, mu 35, ks 16000, cs 1000, kt 160000).
double body_amplitude(double f0, double hz) {
  using C = std::complex<double>;
  const double w = 2 * std::numbers::pi * hz;
  const C a11 = 16000.0 - w * w * 250 + C(0, w * 1000), a12 = -16000.0 - C(0, w * 1000);
  const C a22 = 176000.0 - w * w * 35 + C(0, w * 1000);
  return w * w * std::abs(a22 * f0 / (a11 * a22 - a12 * a12));
}

}  // namespace

TEST(ForceCli, StandingQuarterCarShakenAt60HzHasTheClosedFormRms) {
  // 20 s standing: the start's transient (decay 2.3 /s) weighs little in
  // the r.m.s. over the whole run.
  const CliRun r = run_cli("simulate quarter-car --force body_mount:z=450@60 --duration 20 --rate 1200 "
                           "--rtol 1e-8 --atol 1e-11 --channels body.az --json",
                           false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["solver"], "dopri5");
  EXPECT_EQ(j["forces"][0], "body_mount:z=450@60");
  const double rms = j["channels"]["body.az"]["rms"].get<double>();
  EXPECT_NEAR(rms, body_amplitude(450, 60) / std::sqrt(2.0), 0.01 * rms);

  // On a road, the force's response rides on the road's.
  const CliRun road = run_cli("simulate quarter-car --road iso8608:A --length 200 --speed 72 --force body:z=450@60 "
                              "--channels body.az");
  ASSERT_EQ(road.status, 0) << road.out;
  EXPECT_NE(road.out.find("force input body:z=450@60"), std::string::npos) << road.out;
}

TEST(ForceCli, RefusalsExitTwoAndNameTheOption) {
  const auto refused = [](const std::string& args, const std::string& what) {
    const CliRun r = run_cli("simulate quarter-car " + args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(what), std::string::npos) << args << "\n" << r.out;
  };
  refused("--force body:w=1@60 --duration 1", "unknown axis 'w'");
  refused("--force body:z=1@60", "--duration");
  refused("--force engine:z=1@60 --duration 1", "no point or body 'engine'");
  refused("--force body:x=1@60 --duration 1", "cannot move along x");
  refused("--force body:z=1@60 --duration 1 --solver exact", "exact stepping");
  refused("--force body:z=1@60 --duration 1 --speed 50", "--speed needs --road");
}

TEST(ForceCli, FrfToAForceInputIsPerNewton) {
  const CliRun r = run_cli("frf quarter-car --input force:body:z --channel body.az --band 59:61 --points 3 --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["unit"], "m/s^2/N");
  EXPECT_NEAR(j["magnitude"][1].get<double>(), body_amplitude(1.0, j["frequency_hz"][1].get<double>()), 1e-9);
  EXPECT_EQ(run_cli("frf quarter-car --input force:engine:z --channel body.az").status, 2);
}
