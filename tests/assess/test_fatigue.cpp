#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "roughride/assess/fatigue.hpp"
#include "roughride/error.hpp"

using namespace roughride;

namespace {
// Count per range (ranges rounded to 1e-9 for grouping).
std::map<long long, double> by_range(const std::vector<RainflowCycle>& cs) {
  std::map<long long, double> m;
  for (const auto& c : cs) m[std::llround(c.range * 1e9)] += c.count;
  return m;
}
double total_count(const std::vector<RainflowCycle>& cs) {
  double s = 0;
  for (const auto& c : cs) s += c.count;
  return s;
}
long long key(double r) { return std::llround(r * 1e9); }

// Literal, non-streaming transcription of ASTM E1049-85 §5.4.4 on a
// precomputed list of reversals — a second implementation to compare the
// streaming counter (and its own reversal extraction) with.
std::vector<RainflowCycle> reference_rainflow(const std::vector<double>& x) {
  std::vector<double> rev;
  for (double v : x) {
    if (!rev.empty() && v == rev.back()) continue;
    if (rev.size() >= 2 && (rev.back() - rev[rev.size() - 2]) * (v - rev.back()) > 0)
      rev.back() = v;  // still going the same way: extend the leg
    else
      rev.push_back(v);
  }
  std::vector<RainflowCycle> out;
  std::vector<double> pts;
  std::size_t s = 0;  // index in pts of the start point S
  for (double r : rev) {
    pts.push_back(r);
    for (;;) {
      const std::size_t n = pts.size() - s;
      if (n < 3) break;
      const double X = std::abs(pts.back() - pts[pts.size() - 2]);
      const double Y = std::abs(pts[pts.size() - 2] - pts[pts.size() - 3]);
      if (X < Y) break;
      const double a = pts[pts.size() - 3], b = pts[pts.size() - 2];
      if (pts.size() - 3 == s) {
        out.push_back({Y, (a + b) / 2, 0.5});
        ++s;
      } else {
        out.push_back({Y, (a + b) / 2, 1.0});
        pts.erase(pts.end() - 3, pts.end() - 1);
      }
    }
  }
  for (std::size_t i = s + 1; i < pts.size(); ++i)
    out.push_back({std::abs(pts[i] - pts[i - 1]), (pts[i] + pts[i - 1]) / 2, 0.5});
  return out;
}
}  // namespace

TEST(Rainflow, AstmE1049WorkedExample) {
  // ASTM E1049-85 Fig. 6: A..I = −2, 1, −3, 5, −1, 3, −4, 4, −2. Published
  // result (Fig. 6(f) table): range 3: 0.5, 4: 1.5, 6: 0.5, 8: 1.0, 9: 0.5.
  const std::vector<double> x = {-2, 1, -3, 5, -1, 3, -4, 4, -2};
  const auto cs = rainflow_count(x);
  const auto m = by_range(cs);
  ASSERT_EQ(m.size(), 5u);
  EXPECT_DOUBLE_EQ(m.at(key(3)), 0.5);
  EXPECT_DOUBLE_EQ(m.at(key(4)), 1.5);
  EXPECT_DOUBLE_EQ(m.at(key(6)), 0.5);
  EXPECT_DOUBLE_EQ(m.at(key(8)), 1.0);
  EXPECT_DOUBLE_EQ(m.at(key(9)), 0.5);
  // Order and means as the standard's steps find them: A-B, B-C half; E-F
  // full; C-D half; residue D-G, G-H, H-I.
  const std::vector<RainflowCycle> expect = {{3, -0.5, 0.5}, {4, -1, 0.5}, {4, 1, 1.0}, {8, 1, 0.5},
                                             {9, 0.5, 0.5},  {8, 0, 0.5},  {6, 1, 0.5}};
  ASSERT_EQ(cs.size(), expect.size());
  for (std::size_t i = 0; i < cs.size(); ++i) {
    EXPECT_DOUBLE_EQ(cs[i].range, expect[i].range) << i;
    EXPECT_DOUBLE_EQ(cs[i].mean, expect[i].mean) << i;
    EXPECT_DOUBLE_EQ(cs[i].count, expect[i].count) << i;
  }
}

TEST(Rainflow, EqualRangesCloseACycle) {
  // ASTM step 3 counts Y when X >= Y: in 0, 10, 2, 8, 2 the last range (6)
  // equals the one before, so 2-8 is a full cycle, not two residue halves.
  const std::vector<double> x = {0, 10, 2, 8, 2};
  const auto cs = rainflow_count(x);
  const std::vector<RainflowCycle> expect = {{6, 5, 1.0}, {10, 5, 0.5}, {8, 6, 0.5}};
  ASSERT_EQ(cs.size(), expect.size());
  for (std::size_t i = 0; i < cs.size(); ++i) {
    EXPECT_DOUBLE_EQ(cs[i].range, expect[i].range) << i;
    EXPECT_DOUBLE_EQ(cs[i].mean, expect[i].mean) << i;
    EXPECT_DOUBLE_EQ(cs[i].count, expect[i].count) << i;
  }
}

TEST(Rainflow, CosineGivesNFullCyclesOfTwiceTheAmplitude) {
  const double A = 2.5;
  const int per = 1000, N = 12;
  std::vector<double> x(std::size_t(per) * N + 1);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 1.0 + A * std::cos(2 * M_PI * double(i) / per);
  const auto cs = rainflow_count(x);
  double n2a = 0;
  for (const auto& c : cs) {
    EXPECT_NEAR(c.range, 2 * A, 1e-12);
    EXPECT_NEAR(c.mean, 1.0, 1e-12);
    n2a += c.count;
  }
  EXPECT_DOUBLE_EQ(n2a, N);
}

TEST(Rainflow, SineFromZeroHasTwoQuarterHalfCycles) {
  // 0, A, −A, …, 0 over N periods: N − ½ cycles of 2A, and the two end
  // quarter-waves as half cycles of range A.
  const double A = 1.0;
  const int per = 400, N = 7;
  std::vector<double> x(std::size_t(per) * N + 1);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = A * std::sin(2 * M_PI * double(i) / per);
  const auto m = by_range(rainflow_count(x));
  ASSERT_EQ(m.size(), 2u);
  EXPECT_DOUBLE_EQ(m.at(key(2 * A)), N - 0.5);
  EXPECT_DOUBLE_EQ(m.at(key(A)), 1.0);
}

TEST(Rainflow, IntermediatePointsAndPlateausDoNotChangeTheCount) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-10, 10);
  std::uniform_int_distribution<int> k(0, 6);
  // Alternating reversals.
  std::vector<double> rev = {0};
  for (int i = 0; i < 300; ++i) {
    const double step = std::abs(u(rng)) + 0.1;
    rev.push_back(rev.back() + (i % 2 == 0 ? step : -step));
  }
  std::vector<double> dense;
  for (std::size_t i = 0; i + 1 < rev.size(); ++i) {
    dense.push_back(rev[i]);
    const int extra = k(rng);
    for (int j = 1; j <= extra; ++j) dense.push_back(rev[i] + (rev[i + 1] - rev[i]) * j / (extra + 1.0));
    if (k(rng) == 0) dense.push_back(rev[i + 1]);  // plateau at the next reversal
  }
  dense.push_back(rev.back());
  const auto a = rainflow_count(rev), b = rainflow_count(dense);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_DOUBLE_EQ(a[i].range, b[i].range);
    EXPECT_DOUBLE_EQ(a[i].mean, b[i].mean);
    EXPECT_DOUBLE_EQ(a[i].count, b[i].count);
  }
}

TEST(Rainflow, RandomHistoryMatchesReferenceAndCountIdentity) {
  // Independent transcription agrees cycle by cycle, and every range between
  // successive reversals is counted once as a half: Σ count = (R − 1)/2.
  std::mt19937_64 rng(21);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> x(20000);
  double s = 0;
  for (auto& v : x) v = (s = 0.9 * s + g(rng));
  const auto a = rainflow_count(x), b = reference_rainflow(x);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_DOUBLE_EQ(a[i].range, b[i].range);
    EXPECT_DOUBLE_EQ(a[i].count, b[i].count);
  }
  std::size_t R = 1;
  for (std::size_t i = 1; i + 1 < x.size(); ++i)
    if ((x[i] - x[i - 1]) * (x[i + 1] - x[i]) < 0) ++R;
  ++R;  // the last sample
  EXPECT_DOUBLE_EQ(total_count(a), (double(R) - 1) / 2);
}

TEST(Rainflow, StreamingWithDrainEqualsWholeCount) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> x(5000);
  for (auto& v : x) v = g(rng);
  const auto whole = rainflow_count(x);
  RainflowCounter rc;
  std::vector<RainflowCycle> got;
  for (std::size_t i = 0; i < x.size(); ++i) {
    rc.add(x[i]);
    if (i % 97 == 0) {
      got.insert(got.end(), rc.cycles().begin(), rc.cycles().end());
      rc.clear_cycles();
    }
  }
  rc.finish();
  got.insert(got.end(), rc.cycles().begin(), rc.cycles().end());
  ASSERT_EQ(got.size(), whole.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_DOUBLE_EQ(got[i].range, whole[i].range);
  EXPECT_THROW(rc.add(1.0), NumericalError);
}

TEST(Rainflow, HysteresisRemovesSmallNoiseCycles) {
  // ±0.02 jitter on a unit cosine: without a gate it adds hundreds of tiny
  // cycles; a 0.1 gate leaves N cycles of range ≈ 2.
  const int per = 200, N = 10;
  std::vector<double> x(std::size_t(per) * N + 1);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = std::cos(2 * M_PI * double(i) / per) + (i % 2 ? 0.02 : -0.02);
  EXPECT_GT(rainflow_count(x).size(), 100u);
  const auto cs = rainflow_count(x, 0.1);
  double n = 0;
  for (const auto& c : cs) {
    EXPECT_NEAR(c.range, 2.0, 0.05);
    n += c.count;
  }
  EXPECT_DOUBLE_EQ(n, N);
}

TEST(Miner, ConstantAmplitudeMatchesClosedForm) {
  // N cycles of range S: D = N·(S/S_ref)^m / N_ref; S_eq at N_eq = N is S.
  const double A = 40.0, S = 2 * A;
  const int per = 100, N = 50;
  std::vector<double> x(std::size_t(per) * N + 1);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = A * std::cos(2 * M_PI * double(i) / per);
  const SNCurve curve{3.0, 90.0, 2e6};  // a FAT 90 welded-steel detail
  const auto cs = rainflow_count(x);
  const double expect = N * std::pow(S / 90.0, 3) / 2e6;
  EXPECT_NEAR(miner_damage(cs, curve), expect, 1e-12 * expect);
  EXPECT_NEAR(damage_equivalent_range(cs, 3.0, N), S, 1e-9);
  EXPECT_NEAR(damage_equivalent_range(cs, 5.0, 2.0 * N), S * std::pow(0.5, 0.2), 1e-9);

  FatigueOptions o;
  o.curve = {5.0, 100.0, 1e6};
  const FatigueResult r = assess_fatigue(x, o);
  EXPECT_DOUBLE_EQ(r.cycles, N);
  EXPECT_NEAR(r.damage, N * std::pow(S / 100.0, 5) / 1e6, 1e-9 * r.damage);
  EXPECT_NEAR(r.pseudo_damage, N * std::pow(S, 5), 1e-9 * r.pseudo_damage);
  EXPECT_NEAR(r.equivalent_range, S, 1e-9);  // default N_eq = counted cycles
  EXPECT_NEAR(r.max_range, S, 1e-12);
}

TEST(Miner, AssessFatigueEqualsCountThenSum) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g(0, 1e3);
  std::vector<double> x(30000);
  for (auto& v : x) v = g(rng);
  FatigueOptions o;
  o.curve = {4.0, 1e3, 1e5};
  o.n_equivalent = 3000;
  const auto r = assess_fatigue(x, o);
  const auto cs = rainflow_count(x);
  EXPECT_NEAR(r.damage, miner_damage(cs, o.curve), 1e-10 * r.damage);
  EXPECT_NEAR(r.equivalent_range, damage_equivalent_range(cs, 4.0, 3000), 1e-9 * r.equivalent_range);
  EXPECT_DOUBLE_EQ(r.cycles, total_count(cs));
  EXPECT_DOUBLE_EQ(r.n_equivalent, 3000);
}

TEST(Miner, BadInputThrows) {
  const std::vector<double> x = {0, 1, 0};
  FatigueOptions o;
  o.curve.m = 0;
  EXPECT_THROW(assess_fatigue(x, o), InputError);
  EXPECT_THROW(assess_fatigue(std::span<const double>{}), InputError);
  EXPECT_THROW(RainflowCounter(-1.0), InputError);
  EXPECT_THROW(damage_equivalent_range(rainflow_count(x), 3.0, 0.0), InputError);
}

TEST(Miner, AccumulatorSampleBySampleEqualsTheWholeRecord) {
  // The streaming form used by `impact` against the whole-record form and
  // the closed form of a constant-amplitude history.
  const double A = 12.0;
  const int per = 40, N = 25;
  FatigueOptions o;
  o.curve.m = 4;
  FatigueAccumulator acc(o);
  std::vector<double> x;
  for (int i = 0; i <= per * N; ++i) {
    x.push_back(A * std::cos(2 * M_PI * i / per));
    acc.add(x.back());
  }
  const FatigueResult s = acc.result();
  EXPECT_DOUBLE_EQ(s.cycles, N);
  EXPECT_NEAR(s.pseudo_damage, N * std::pow(2 * A, 4), 1e-9 * s.pseudo_damage);
  const FatigueResult w = assess_fatigue(x, o);
  EXPECT_DOUBLE_EQ(s.pseudo_damage, w.pseudo_damage);
  EXPECT_DOUBLE_EQ(s.equivalent_range, w.equivalent_range);
  EXPECT_THROW(acc.add(1.0), NumericalError);  // finished
  FatigueAccumulator empty(o);
  EXPECT_THROW(empty.result(), InputError);
  o.curve.m = -1;
  EXPECT_THROW(FatigueAccumulator{o}, InputError);
}

namespace {
// (range, count) pairs in a canonical order, for comparing counts found in
// different orders.
std::vector<std::pair<double, double>> sorted_counts(const std::vector<RainflowCycle>& cs) {
  std::map<long long, double> m = by_range(cs);
  std::vector<std::pair<double, double>> out;
  for (const auto& [r, n] : m) out.emplace_back(double(r) * 1e-9, n);
  return out;
}
std::vector<double> ar1_history(std::uint64_t seed, std::size_t n, bool quantised) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> x(n);
  double s = 0;
  for (auto& v : x) {
    s = 0.8 * s + g(rng);
    v = quantised ? std::round(2 * s) : s;  // quantised: many equal ranges and plateaus
  }
  return x;
}
}  // namespace

TEST(Rainflow, FourPointRuleCountsAsAstm) {
  // McInnes & Meehan (2008): the three-point rule of the standard and the
  // four-point rule with the residue as half cycles give the same cycles.
  for (bool quantised : {false, true})
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const std::vector<double> x = ar1_history(seed, 20000, quantised);
      RainflowCounter four(0.0, RainflowCounter::Rule::four_point);
      for (double v : x) four.add(v);
      four.finish();
      EXPECT_EQ(sorted_counts(four.cycles()), sorted_counts(rainflow_count(x))) << seed << quantised;
    }
  // The standard's worked example too.
  RainflowCounter four(0.0, RainflowCounter::Rule::four_point);
  for (double v : {-2, 1, -3, 5, -1, 3, -4, 4, -2}) four.add(v);
  four.finish();
  EXPECT_EQ(sorted_counts(four.cycles()), sorted_counts(rainflow_count(std::vector<double>{-2, 1, -3, 5, -1, 3, -4, 4, -2})));
}

TEST(Rainflow, PiecesCountedAloneAndJoinedEqualTheWholeHistory) {
  // A history cut at random places (single-sample pieces, cuts on
  // reversals and on plateaus among them), each piece counted by its own
  // counter, the counters joined in order: the whole history's count.
  for (bool quantised : {false, true})
    for (std::uint64_t seed : {4u, 5u, 6u, 7u}) {
      const std::vector<double> x = ar1_history(seed, 12000, quantised);
      std::mt19937_64 rng(seed * 31);
      std::uniform_int_distribution<std::size_t> len(1, 900);
      std::vector<RainflowCounter> pieces;
      for (std::size_t i = 0; i < x.size();) {
        const std::size_t n = std::min(x.size() - i, len(rng) % 7 == 0 ? 1 : len(rng));
        pieces.emplace_back(0.0, RainflowCounter::Rule::four_point);
        for (std::size_t j = i; j < i + n; ++j) pieces.back().add(x[j]);
        i += n;
      }
      ASSERT_GT(pieces.size(), 20u);
      RainflowCounter joined(0.0, RainflowCounter::Rule::four_point);
      for (const auto& p : pieces) joined.join(p);
      joined.finish();
      EXPECT_EQ(sorted_counts(joined.cycles()), sorted_counts(rainflow_count(x))) << seed << quantised;
    }
}

TEST(Rainflow, JoinNeedsFourPointCountersWithoutHysteresis) {
  RainflowCounter astm, four(0.0, RainflowCounter::Rule::four_point), gated(0.1, RainflowCounter::Rule::four_point);
  EXPECT_THROW(astm.join(four), std::invalid_argument);
  EXPECT_THROW(four.join(astm), std::invalid_argument);
  EXPECT_THROW(four.join(gated), std::invalid_argument);
  RainflowCounter done(0.0, RainflowCounter::Rule::four_point);
  done.add(1.0);
  done.finish();
  EXPECT_THROW(four.join(done), std::invalid_argument);
}

TEST(Miner, MergedPiecesGiveTheWholeHistorysDamage) {
  const std::vector<double> x = ar1_history(8, 50000, false);
  FatigueOptions o;
  o.curve.m = 3;
  FatigueAccumulator whole(o), merged(o);
  for (double v : x) whole.add(v);
  // Five pieces of unequal length, the first merged into an empty accumulator.
  const std::size_t cuts[] = {0, 7, 10000, 10001, 33333, x.size()};
  for (std::size_t k = 0; k + 1 < std::size(cuts); ++k) {
    FatigueAccumulator piece(o);
    for (std::size_t i = cuts[k]; i < cuts[k + 1]; ++i) piece.add(x[i]);
    merged.merge(piece);
  }
  const FatigueResult a = whole.result(), b = merged.result();
  EXPECT_DOUBLE_EQ(a.cycles, b.cycles);
  EXPECT_DOUBLE_EQ(a.max_range, b.max_range);
  EXPECT_NEAR(a.pseudo_damage, b.pseudo_damage, 1e-12 * a.pseudo_damage);
  // And against the standard's count of the whole record.
  EXPECT_NEAR(b.pseudo_damage, miner_damage(rainflow_count(x), {3.0, 1.0, 1.0}), 1e-12 * b.pseudo_damage);
  FatigueAccumulator other(FatigueOptions{{4.0, 1.0, 1.0}, 0.0, 0.0});
  other.add(1.0);
  FatigueAccumulator fresh(o);
  EXPECT_THROW(fresh.merge(other), std::invalid_argument);
}
