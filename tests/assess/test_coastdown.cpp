// Coastdown timing tables (assess/coastdown.hpp): E_kg of the published runs
// of the tractor-semitrailer study from cone times constructed to reproduce
// them, the closed forms of a constant-deceleration run, the grade from
// going/returning, and every refusal with its line and column.
//
// Only E_kg per run and the mean speeds are published, not the cone times.
// tests/data/coastdown/published_means.csv (scripts/coastdown-published-table.py)
// gives each run the section and direction's published mean initial speed
// v_i, v_f = sqrt(v_i² − 2·E_kg), and a constant deceleration a chosen so that
// the mean speeds over the 10 m pairs are v_i and v_f exactly; the times are
// written to 1 µs. ConstantDecelerationTimes below rebuilds them.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "roughride/assess/coastdown.hpp"
#include "roughride/error.hpp"

using namespace roughride;

namespace {

const std::string kPublished = std::string(ROUGHRIDE_DATA_DIR) + "/coastdown/published_means.csv";

// Cone times of a vehicle entering the first pair (t1 = 0) at u0 and
// decelerating at a constant a: x(t) = u0·t − a·t²/2, so the time to reach x
// is 2x/(u0 + sqrt(u0² − 2ax)) (also for a = 0).
CoastdownTiming constant_deceleration(double u0, double a, double pair, double section) {
  const auto at = [&](double x) { return 2 * x / (u0 + std::sqrt(u0 * u0 - 2 * a * x)); };
  CoastdownTiming c;
  c.t1 = 0;
  c.t2 = at(pair);
  c.t3 = at(pair + section);
  c.t4 = at(2 * pair + section);
  c.pair_length = pair;
  c.section_length = section;
  return c;
}

// The construction of the data file: the constant deceleration whose pair
// mean speeds are v_i and v_f = sqrt(v_i² − 2E). A pair's mean speed v̄ is
// entered at v̄ + aL/(2v̄); equating the last pair's entry speed with
// sqrt(u0² − 2a(L + S)) gives c·a² − 2(L + S)·a + 2E = 0,
// c = L²/4·(1/v_i² − 1/v_f²), whose small root is taken.
CoastdownTiming published_run_times(double v_i, double e_kg, double pair, double section) {
  const double v_f = std::sqrt(v_i * v_i - 2 * e_kg);
  const double c = pair * pair / 4 * (1 / (v_i * v_i) - 1 / (v_f * v_f));
  const double d = pair + section;
  const double a = 2 * e_kg / (d + std::sqrt(d * d - 2 * c * e_kg));
  return constant_deceleration(v_i + a * pair / (2 * v_i), a, pair, section);
}

struct Published {
  const char* section;
  CoastDirection direction;
  double v_i_kmh, v_f_kmh;
  std::array<double, 5> e_kg;
  double mean;
};
// The tractor-semitrailer study's coastdown runs.
const std::array<Published, 4> kTable = {{
    {"East", CoastDirection::Going, 75.5, 61.7, {75.4, 73.7, 72.5, 72.1, 69.4}, 72.6},
    {"East", CoastDirection::Returning, 77.7, 58.7, {100.9, 98.3, 100.8, 101.1, 98.1}, 99.8},
    {"West", CoastDirection::Going, 77.6, 66.0, {65.0, 65.5, 64.5, 62.6, 63.8}, 64.3},
    {"West", CoastDirection::Returning, 77.2, 66.4, {61.4, 61.0, 59.4, 58.8, 57.6}, 59.6},
}};

// The message of the InputError `f` throws; fails when it throws none.
template <class F>
InputError input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("none");
}

const std::string kHeader = "section,direction,run,t1,t2,t3,t4,pair_length_m,section_length_m\n";
// A consistent run: about 20 → 17 m/s over 714 m.
const std::string kGoodRow = "East,going,1,0,0.476821,38.076523,38.664723,10,714\n";

InputError table_error(const std::string& text) {
  return input_error([&] { (void)parse_coastdown_table(text, "t.csv"); });
}

}  // namespace

TEST(Coastdown, PublishedRunsAreRecoveredFromTheConstructedTimes) {
  const CoastdownTable table = read_coastdown_table(kPublished, 1e-6);
  ASSERT_EQ(table.rows.size(), 20u);
  const CoastdownAnalysis a = analyze_coastdown(table, 1e-6);
  std::size_t i = 0;
  for (const auto& p : kTable)
    for (std::size_t k = 0; k < 5; ++k, ++i) {
      const auto& row = table.rows[i];
      const auto& r = a.runs[i];
      ASSERT_EQ(row.section, p.section);
      ASSERT_EQ(row.direction, p.direction);
      ASSERT_EQ(row.run, int(k + 1));
      // The file holds the construction, rounded to 1 µs.
      const CoastdownTiming want = published_run_times(p.v_i_kmh / 3.6, p.e_kg[k], 10, *row.timing.section_length);
      EXPECT_NEAR(row.timing.t2, want.t2, 0.5e-6 + 1e-12);
      EXPECT_NEAR(row.timing.t3, want.t3, 0.5e-6 + 1e-12);
      EXPECT_NEAR(row.timing.t4, want.t4, 0.5e-6 + 1e-12);
      // Each time off by at most 0.5 µs moves E_kg by at most
      // (v_i³ + v_f³)·1 µs/L_pair (≈ 0.0015 J/kg): the resolution bound.
      EXPECT_LT(r.e_kg_resolution_bound, 0.002);
      EXPECT_NEAR(r.e_kg, p.e_kg[k], r.e_kg_resolution_bound) << p.section << " " << to_string(p.direction) << k;
      EXPECT_NEAR(r.v_i * 3.6, p.v_i_kmh, 1e-3);
    }
  ASSERT_EQ(a.sections.size(), 2u);
  for (const auto& p : kTable) {
    const auto& s = a.sections[std::string(p.section) == "East" ? 0 : 1];
    EXPECT_EQ(s.section, p.section);
    const auto& st = p.direction == CoastDirection::Going ? s.going : s.returning;
    ASSERT_TRUE(st);
    EXPECT_EQ(st->runs, 5u);
    // The published means to their printed 0.1 J/kg.
    EXPECT_NEAR(st->e_kg_mean, p.mean, 0.05) << p.section << " " << to_string(p.direction);
    ASSERT_TRUE(st->e_kg_std);
    // The final speeds implied by the published v_i and E_kg agree with the
    // published mean final speeds (which are not used) to 0.15 km/h.
    EXPECT_NEAR(st->v_f_mean * 3.6, p.v_f_kmh, 0.15) << p.section << " " << to_string(p.direction);
  }
  // Going and returning: the average removes the grade, the difference is it.
  const auto& east = a.sections[0];
  EXPECT_NEAR(*east.e_kg_average, (72.62 + 99.84) / 2, 0.01);
  EXPECT_NEAR(*east.fall_going, (99.84 - 72.62) / (2 * kCoastdownGravity), 0.001);  // 1.388 m downhill going
  EXPECT_NEAR(*east.grade_going, -*east.fall_going / 724.0, 1e-12);
  const auto& west = a.sections[1];
  EXPECT_NEAR(*west.fall_going, (59.64 - 64.28) / (2 * kCoastdownGravity), 0.001);  // 0.237 m uphill going
}

TEST(Coastdown, ZeroDecelerationGivesTheSpeedExactly) {
  const CoastdownRunResult r = coastdown_run(constant_deceleration(20.0, 0.0, 10, 714));
  EXPECT_NEAR(r.v_i, 20.0, 1e-12);
  EXPECT_NEAR(r.v_f, 20.0, 1e-12);
  EXPECT_NEAR(r.e_kg, 0.0, 1e-10);
  EXPECT_NEAR(r.deceleration, 0.0, 1e-12);
  EXPECT_NEAR(*r.section_mean_speed, 20.0, 1e-12);
  EXPECT_NEAR(r.dt_mid, 724.0 / 20.0, 1e-12);
  EXPECT_NEAR(*r.resistance_per_kg, 0.0, 1e-12);
}

// Under a constant deceleration a, v = u0 − a·t is linear in time, so the
// mean speed over a pair, L/τ, is the speed at the pair's mean time and
// (v_i − v_f)/dt_mid is a exactly. In space, v² = u0² − 2ax is linear, so the
// speed at the pair's midpoint is the rms of its entry and exit speeds,
// sqrt(v̄² + (aL/(2v̄))²) since entry − exit = a·τ = aL/v̄: the midpoint
// attribution errs by a²L²/(8v̄³) to first order, and the kinetic energy lost
// between the midpoints is E_kg + (aL)²/8·(1/v_i² − 1/v_f²).
TEST(Coastdown, ConstantDecelerationClosedForm) {
  const double u0 = 21.0, a = 0.1, L = 10, S = 714;
  const CoastdownTiming c = constant_deceleration(u0, a, L, S);
  const CoastdownRunResult r = coastdown_run(c);
  EXPECT_NEAR(r.v_i, u0 - a * 0.5 * (c.t1 + c.t2), 1e-12);
  EXPECT_NEAR(r.v_f, u0 - a * 0.5 * (c.t3 + c.t4), 1e-12);
  EXPECT_NEAR(r.deceleration, a, 1e-12);
  EXPECT_NEAR(r.e_kg, 0.5 * (r.v_i * r.v_i - r.v_f * r.v_f), 1e-12);

  const auto speed_at = [&](double x) { return std::sqrt(u0 * u0 - 2 * a * x); };
  const double mid_i = speed_at(L / 2), mid_f = speed_at(L + S + L / 2);
  EXPECT_NEAR(mid_i, std::sqrt(r.v_i * r.v_i + std::pow(a * L / (2 * r.v_i), 2)), 1e-12);
  EXPECT_NEAR(mid_i - r.v_i, a * a * L * L / (8 * std::pow(r.v_i, 3)), 1e-9);
  EXPECT_GT(mid_i, r.v_i);
  const double e_mid = 0.5 * (mid_i * mid_i - mid_f * mid_f);
  EXPECT_NEAR(e_mid, a * (S + L), 1e-9);  // the work of the constant deceleration between the midpoints
  const double attribution = a * a * L * L / 8 * (1 / (r.v_i * r.v_i) - 1 / (r.v_f * r.v_f));
  EXPECT_NEAR(e_mid - r.e_kg, attribution, 1e-9);
  EXPECT_LT(std::abs(attribution), 2e-4);  // J/kg: negligible beside the 0.1 J/kg of the table
  // The section's mean speed lies between v_f and v_i, and the distance-mean
  // retarding force per kg is a up to the same attribution term.
  EXPECT_GT(*r.section_mean_speed, r.v_f);
  EXPECT_LT(*r.section_mean_speed, r.v_i);
  EXPECT_NEAR(*r.resistance_per_kg, a, std::abs(attribution) / (S + L) + 1e-12);
}

TEST(Coastdown, GoingReturningAverageRemovesTheGradeAndItsDifferenceEstimatesIt) {
  // A section rising h = 0.5 m along the going direction, a speed-independent
  // loss R = 60 J/kg: E_go = R + g·h, E_ret = R − g·h.
  const double R = 60, h = 0.5, g = kCoastdownGravity;
  CoastdownTable t;
  t.source = "synthetic";
  for (int k = 1; k <= 3; ++k) {
    t.rows.push_back({"S", CoastDirection::Going, k, published_run_times(21.0, R + g * h, 10, 500), k});
    t.rows.push_back({"S", CoastDirection::Returning, k, published_run_times(21.5, R - g * h, 10, 500), 3 + k});
  }
  const CoastdownAnalysis a = analyze_coastdown(t);
  ASSERT_EQ(a.sections.size(), 1u);
  const auto& s = a.sections[0];
  EXPECT_NEAR(s.going->e_kg_mean, R + g * h, 1e-9);
  EXPECT_NEAR(s.returning->e_kg_mean, R - g * h, 1e-9);
  EXPECT_NEAR(*s.going->e_kg_std, 0.0, 1e-9);
  EXPECT_NEAR(*s.e_kg_average, R, 1e-9);
  EXPECT_NEAR(*s.fall_going, -h, 1e-10);
  EXPECT_NEAR(*s.grade_going, h / 510.0, 1e-12);
  EXPECT_NEAR(*s.midpoint_distance, 510.0, 0);

  // One direction only: statistics, no grade.
  t.rows.resize(1);
  const CoastdownAnalysis one = analyze_coastdown(t);
  EXPECT_TRUE(one.sections[0].going);
  EXPECT_FALSE(one.sections[0].returning);
  EXPECT_FALSE(one.sections[0].e_kg_average);
  EXPECT_FALSE(one.sections[0].fall_going);
  EXPECT_FALSE(one.sections[0].going->e_kg_std);  // one run: no sample standard deviation
}

TEST(Coastdown, SampleStandardDeviation) {
  const CoastdownAnalysis a = analyze_coastdown(read_coastdown_table(kPublished, 1e-6), 1e-6);
  // East going: 75.4, 73.7, 72.5, 72.1, 69.4 → mean 72.62, sample std 2.207.
  double ss = 0;
  for (double e : kTable[0].e_kg) ss += (e - 72.62) * (e - 72.62);
  EXPECT_NEAR(*a.sections[0].going->e_kg_std, std::sqrt(ss / 4), 0.002);
}

TEST(Coastdown, WithoutSectionLengthOnlyTheDistanceFreeQuantities) {
  const CoastdownTable t = parse_coastdown_table(
      "section,direction,run,t1,t2,t3,t4\nA,going,1,0,0.5,30,30.6\nA,returning,1,0,0.5,30,30.7\n", "t.csv");
  const CoastdownAnalysis a = analyze_coastdown(t);
  EXPECT_DOUBLE_EQ(a.runs[0].v_i, 20.0);
  EXPECT_NEAR(a.runs[0].v_f, 10 / 0.6, 1e-12);
  EXPECT_NEAR(a.runs[0].e_kg, 0.5 * (400 - 100 / 0.36), 1e-9);
  EXPECT_NEAR(a.runs[0].dt_mid, 30.3 - 0.25, 1e-12);
  EXPECT_FALSE(a.runs[0].section_mean_speed);
  EXPECT_FALSE(a.sections[0].midpoint_distance);
  EXPECT_TRUE(a.sections[0].fall_going);
  EXPECT_FALSE(a.sections[0].grade_going);
}

TEST(Coastdown, ColumnsInAnyOrderExtraColumnsCommentsAndSemicolons) {
  const CoastdownTable t = parse_coastdown_table(
      "# a comment\n\nt4;t3;t2;t1;run;direction;section;note;section_length_m\n"
      "38.664723;38.076523;0.476821;0;2;going;East;dry;714  # E_kg 75.4\n",
      "t.csv");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0].line, 4);
  EXPECT_EQ(t.rows[0].run, 2);
  EXPECT_EQ(t.rows[0].timing.pair_length, 10.0);  // the default
  EXPECT_NEAR(coastdown_run(t.rows[0].timing).e_kg, 75.4, 0.002);
}

TEST(Coastdown, RefusesBadTablesNamingLineAndColumn) {
  struct Case {
    std::string text, field;
    int line;
    std::string words;
  };
  const std::string ok = kHeader + kGoodRow;
  const std::vector<Case> cases = {
      {"section,direction,run,t1,t2,t4\nA,going,1,0,1,3\n", "t3", 1, "missing column"},
      {"section,direction,run,t1,t1,t2,t3,t4\n", "t1", 1, "twice"},
      {kHeader, "", 0, "no runs"},
      {"# only a comment\n", "", 0, "no header"},
      {ok + "East,going,2,0,0.476821,38.076523\n", "", 3, "fields"},
      {ok + "East,going,2,0,abc,38.076523,38.664723,10,714\n", "t2", 3, "not a number"},
      {ok + "East,going,2,0,nan,38.076523,38.664723,10,714\n", "t2", 3, "finite"},
      {ok + "East,uphill,2,0,0.476821,38.076523,38.664723,10,714\n", "direction", 3, "going or returning"},
      {ok + "East,going,1.5,0,0.476821,38.076523,38.664723,10,714\n", "run", 3, "positive integer"},
      {ok + "East,going,0,0,0.476821,38.076523,38.664723,10,714\n", "run", 3, "positive integer"},
      {ok + "East,going,1,0,0.476821,38.076523,38.664723,10,714\n", "run", 3, "already on line 2"},
      {ok + ",going,2,0,0.476821,38.076523,38.664723,10,714\n", "section", 3, "empty section"},
      {ok + "East,going,2,0.5,0.5,38.076523,38.664723,10,714\n", "t2", 3, "not positive"},
      {ok + "East,going,2,0,0.476821,0.4,38.664723,10,714\n", "t3", 3, "do not increase"},
      {ok + "East,going,2,0,0.476821,38.076523,38.0,10,714\n", "t4", 3, "not positive"},
      {ok + "East,going,2,0,0.476821,38.076523,38.664723,0,714\n", "pair_length_m", 3, "positive"},
      {ok + "East,going,2,0,0.476821,38.076523,38.664723,1e308,714\n", "pair_length_m", 3, "at most 1000 m"},
      {ok + "East,going,2,0,0.476821,38.076523,38.664723,10,-714\n", "section_length_m", 3, "positive"},
      {ok + "East,going,2,0,0.476821,38.076523,38.664723,10.5,714\n", "pair_length_m", 3, "on line 2"},
      {ok + "East,going,2,0,0.476821,38.076523,38.664723,10,700\n", "section_length_m", 3, "on line 2"},
      // 714 m in 38 s is 18.9 m/s, between v_f = 17.0 and v_i = 21.0; 500 m
      // (13.3 m/s) and 900 m (23.9 m/s) are not.
      {ok + "West,going,1,0,0.476821,38.076523,38.664723,10,500\n", "section_length_m", 3, "inconsistent"},
      {ok + "West,going,1,0,0.476821,38.076523,38.664723,10,900\n", "section_length_m", 3, "inconsistent"},
  };
  for (const auto& c : cases) {
    const InputError e = table_error(c.text);
    EXPECT_EQ(e.file(), "t.csv") << c.text;
    EXPECT_EQ(e.line(), c.line) << c.text << e.what();
    EXPECT_EQ(e.field(), c.field) << c.text << e.what();
    EXPECT_NE(std::string(e.what()).find(c.words), std::string::npos) << e.what();
    if (c.line > 0) {
      EXPECT_NE(std::string(e.what()).find("t.csv:" + std::to_string(c.line)), std::string::npos);
    }
  }
  const InputError missing = input_error([] { (void)read_coastdown_table("/nonexistent/coast.csv"); });
  EXPECT_EQ(missing.file(), "/nonexistent/coast.csv");
  const InputError res = input_error([] { (void)coastdown_run(constant_deceleration(20, 0.1, 10, 500), -1); });
  EXPECT_EQ(res.field(), "--time-resolution");
}

// The consistency check allows the speed error of the timing resolution: a
// zero-deceleration run at 25 m/s whose last pair's times are 1 ms late puts
// the section's mean speed 0.0012 m/s below v_f = v_i: within the 0.0625 m/s
// that 1 ms allows, beyond the 6·10⁻⁵ m/s of 1 µs.
TEST(Coastdown, ConsistencyToleranceIsTheTimingResolution) {
  CoastdownTiming c = constant_deceleration(25.0, 0.0, 10, 500);
  c.t3 += 0.001;  // v_s = 510/20.4005 < v_f = v_i = 25 by 0.0012 m/s
  c.t4 += 0.001;
  EXPECT_NO_THROW((void)coastdown_run(c, 0.001));
  const InputError e = input_error([&] { (void)coastdown_run(c, 1e-6); });
  EXPECT_EQ(e.field(), "section_length_m");
}
