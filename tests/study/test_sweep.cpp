// The sweep study: each case is exactly the impact run it stands for (the
// nominal = a plain run; "ks +50 %" = a run with ks set to 1.5·ks), the
// relative changes are (value − nominal)/nominal, the thread count changes
// nothing, and the case syntax parses and refuses what it should.
#include <gtest/gtest.h>

#include "roughride/error.hpp"
#include "roughride/road/load.hpp"
#include "roughride/study/sweep.hpp"

using namespace roughride;

namespace {
RoadProfile generated_road(const std::string& spec, std::uint64_t seed) {
  RoadLoadOptions o;
  o.length = 150;
  o.seed = seed;
  return load_road(spec, o);
}

SweepOptions quarter_car_sweep() {
  SweepOptions o;
  o.model = "quarter-car";
  o.load_road = [](const Model&, const std::string& road, std::uint64_t seed) { return generated_road(road, seed); };
  return o;
}

SweepPlan plan_at(double kmh) {
  SweepPlan p;
  p.speed = kmh / 3.6;
  p.road = "iso8608:C";
  p.seed = 3;
  return p;
}

std::vector<SweepFigure> direct_figures(const ParameterOverrides& sets, double speed, const std::string& road,
                                        std::uint64_t seed) {
  const Model m = load_model("quarter-car", sets);
  SimulationOptions sim;
  sim.speed = speed;
  ImpactOptions opt;
  opt.segment_length = 0;
  return headline_figures(assess_impact(m, generated_road(road, seed), sim, opt));
}

void expect_same_figures(const std::vector<SweepFigure>& a, const std::vector<SweepFigure>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].key, b[i].key);
    EXPECT_EQ(a[i].value, b[i].value) << a[i].key;  // the same run: bit for bit
  }
}
}  // namespace

TEST(Sweep, NominalAndScaledCasesAreThePlainImpactRuns) {
  SweepPlan plan = plan_at(50);
  plan.vary.push_back(parse_vary("ks=+50%"));
  plan.speeds = {30 / 3.6, 50 / 3.6};  // 50 km/h is the nominal: no case of its own
  plan.seeds = {3, 4};
  const auto cases = build_sweep_cases(plan);
  ASSERT_EQ(cases.size(), 4u);
  const auto results = run_sweep(cases, quarter_car_sweep());
  ASSERT_EQ(results.size(), 4u);
  EXPECT_EQ(results[0].spec.name, "nominal");
  EXPECT_EQ(results[1].spec.name, "speed=30kmh");
  EXPECT_EQ(results[2].spec.name, "ks+50%");
  EXPECT_EQ(results[3].spec.name, "seed=4");

  expect_same_figures(results[0].figures, direct_figures({}, 50 / 3.6, "iso8608:C", 3));
  expect_same_figures(results[1].figures, direct_figures({}, 30 / 3.6, "iso8608:C", 3));
  ASSERT_EQ(results[2].parameters.size(), 1u);
  EXPECT_EQ(results[2].parameters[0].first, "ks");
  EXPECT_EQ(results[2].parameters[0].second, 24000.0);  // 1.5 × 16 000 N/m (quarter-car.yaml)
  expect_same_figures(results[2].figures, direct_figures({{"ks", 24000}}, 50 / 3.6, "iso8608:C", 3));
  expect_same_figures(results[3].figures, direct_figures({}, 50 / 3.6, "iso8608:C", 4));

  // The nominal's changes are zero; a stiffer suspension shakes the seat more.
  for (const auto& c : results[0].change) EXPECT_EQ(c.value_or(0.0), 0.0);
  const auto& f = results[2].figures;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f[i].key == "aw_z") {
      ASSERT_TRUE(results[2].change[i]);
      // (f − n)/n and f/n − 1 round differently: a few ulps of the ratio.
      EXPECT_NEAR(*results[2].change[i], f[i].value / results[0].figures[i].value - 1, 1e-13);
      EXPECT_GT(*results[2].change[i], 0.0);
    }
}

TEST(Sweep, BaseOverridesApplyToEveryCaseAndFactorsScaleTheirValues) {
  SweepOptions o = quarter_car_sweep();
  o.base = {{"ks", 20000}, {"cs", 1500}};
  SweepPlan plan = plan_at(40);
  plan.cases.push_back(parse_named_case("soft:ks=*0.5,ms=300"));
  const auto results = run_sweep(build_sweep_cases(plan), o);
  ASSERT_EQ(results.size(), 2u);
  ASSERT_EQ(results[1].parameters.size(), 2u);
  EXPECT_EQ(results[1].parameters[0].second, 10000.0);  // half the --set value, not of the file's
  EXPECT_EQ(results[1].parameters[1].second, 300.0);
  expect_same_figures(results[0].figures, direct_figures({{"ks", 20000}, {"cs", 1500}}, 40 / 3.6, "iso8608:C", 3));
  expect_same_figures(results[1].figures,
                      direct_figures({{"cs", 1500}, {"ks", 10000}, {"ms", 300}}, 40 / 3.6, "iso8608:C", 3));
}

TEST(Sweep, ResultsDoNotDependOnTheThreadCount) {
  SweepPlan plan = plan_at(60);
  plan.vary.push_back(parse_vary("ks,cs=-50%,+50%"));
  plan.road_classes = {"B", "D"};
  const auto cases = build_sweep_cases(plan);
  ASSERT_EQ(cases.size(), 7u);
  SweepOptions serial = quarter_car_sweep(), parallel = quarter_car_sweep();
  serial.jobs = 1;
  parallel.jobs = 3;
  const auto a = run_sweep(cases, serial), b = run_sweep(cases, parallel);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE(a[i].spec.name);
    EXPECT_EQ(a[i].spec.name, b[i].spec.name);
    expect_same_figures(a[i].figures, b[i].figures);
    ASSERT_EQ(a[i].change.size(), b[i].change.size());
    for (std::size_t k = 0; k < a[i].change.size(); ++k) EXPECT_EQ(a[i].change[k], b[i].change[k]);
  }
}

TEST(Sweep, RelativeChangesAgainstTheNominal) {
  const std::vector<SweepFigure> nominal = {{"a", 2.0}, {"b", 0.0}, {"c", 4.0}};
  const std::vector<SweepFigure> other = {{"c", 1.0}, {"a", 3.0}, {"b", 5.0}, {"d", 1.0}};
  const auto ch = relative_changes(other, nominal);
  ASSERT_EQ(ch.size(), 4u);
  EXPECT_DOUBLE_EQ(*ch[0], -0.75);  // 1 against 4
  EXPECT_DOUBLE_EQ(*ch[1], 0.5);    // 3 against 2
  EXPECT_FALSE(ch[2]);              // nominal 0: no relative change
  EXPECT_FALSE(ch[3]);              // the nominal lacks it
}

TEST(Sweep, ChangeLevelsParse) {
  const auto f = [](const std::string& level) { return parse_change_level("k", level, "--vary"); };
  EXPECT_EQ(f("-50%").kind, ParameterChange::Kind::factor);
  EXPECT_DOUBLE_EQ(f("-50%").amount, 0.5);
  EXPECT_DOUBLE_EQ(f("+50%").amount, 1.5);
  EXPECT_DOUBLE_EQ(f("25%").amount, 1.25);
  EXPECT_DOUBLE_EQ(f("*1.5").amount, 1.5);
  EXPECT_EQ(f("2000").kind, ParameterChange::Kind::value);
  EXPECT_DOUBLE_EQ(f("2000").amount, 2000);
  for (const std::string bad : {"", "%", "50%%", "abc%", "++5%", "*", "*x", "1.5x", "fifty", "nan%"}) {
    try {
      f(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "--vary") << bad;
    }
  }
}

TEST(Sweep, CaseListOfTheSkidderStudy) {
  // The forestry-skidder study: each suspension stiffness and damping ±50 %, L0 ±25 %, loaded.
  SweepPlan plan = plan_at(5);
  plan.vary.push_back(parse_vary("k_z,k_y,k_t,c_z,c_y,c_t=-50%,+50%"));
  plan.vary.push_back(parse_vary("L0=-25%,+25%"));
  plan.cases.push_back(parse_named_case("loaded:m_sprung=*1.5"));
  const auto cases = build_sweep_cases(plan);
  ASSERT_EQ(cases.size(), 1u + 12u + 2u + 1u);
  EXPECT_EQ(cases[1].name, "k_z-50%");
  EXPECT_EQ(cases[2].name, "k_z+50%");
  EXPECT_EQ(cases[12].name, "c_t+50%");
  EXPECT_EQ(cases[13].name, "L0-25%");
  EXPECT_EQ(cases[15].name, "loaded");
  ASSERT_EQ(cases[15].changes.size(), 1u);
  EXPECT_EQ(cases[15].changes[0].name, "m_sprung");
  EXPECT_DOUBLE_EQ(cases[15].changes[0].amount, 1.5);
  for (const auto& c : cases) {
    EXPECT_EQ(c.speed, plan.speed);
    EXPECT_EQ(c.road, plan.road);
    EXPECT_EQ(c.seed, plan.seed);
  }
}

TEST(Sweep, BadCasesAreInputErrorsNamingTheirOption) {
  const auto field_of = [](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(field_of([] { parse_vary("ks"); }), "--vary");
  EXPECT_EQ(field_of([] { parse_vary("1ks=+5%"); }), "--vary");
  EXPECT_EQ(field_of([] { parse_named_case("loaded"); }), "--case");
  EXPECT_EQ(field_of([] { parse_named_case("loaded:ms"); }), "--case");
  EXPECT_EQ(field_of([] { parse_named_case("loaded:ms=*x"); }), "--case");
  SweepPlan classes = plan_at(50);
  classes.road_classes = {"Z"};
  EXPECT_EQ(field_of([&] { build_sweep_cases(classes); }), "--road-classes");
  SweepPlan unknown = plan_at(50);
  unknown.vary.push_back(parse_vary("k_z=+50%"));
  EXPECT_EQ(field_of([&] { run_sweep(build_sweep_cases(unknown), quarter_car_sweep()); }), "--vary");
  SweepPlan twice = plan_at(50);
  twice.vary.push_back(parse_vary("ks=+50%,+50%"));
  EXPECT_EQ(field_of([&] { run_sweep(build_sweep_cases(twice), quarter_car_sweep()); }), "--vary");
}
