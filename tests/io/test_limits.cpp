// Size limits (include/roughride/limits.hpp) on signal functions, the time
// series reader's refusals, and the shared tokenizer.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "roughride/error.hpp"
#include "roughride/io/tokenizer.hpp"
#include "roughride/limits.hpp"
#include "roughride/signal/density.hpp"
#include "roughride/signal/spectrum.hpp"
#include "roughride/signal/timeseries.hpp"

using namespace roughride;

TEST(Limits, CheckSampleCount) {
  EXPECT_NO_THROW(check_sample_count(0, "x"));
  EXPECT_NO_THROW(check_sample_count(double(max_samples()), "x"));
  EXPECT_THROW(check_sample_count(double(max_samples()) * 2, "x"), InputError);
  EXPECT_THROW(check_sample_count(NAN, "x"), InputError);
  EXPECT_THROW(check_sample_count(INFINITY, "x"), InputError);
  EXPECT_THROW(check_sample_count(-1, "x"), InputError);
  try {
    check_sample_count(1e20, "a road", "f.csv", 3, "length");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "f.csv");
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "length");
  }
}

TEST(Limits, HistogramBins) {
  const std::vector<double> x{0, 1, 2, 3, 4};
  try {
    probability_density(x, 2'000'000'000);  // --bins 2e9 reached a 16 GB allocation
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--bins");
  }
  EXPECT_EQ(probability_density(x, 4).x.size(), 4u);
}

TEST(Limits, PeriodogramPadding) {
  const std::vector<double> x{0, 1, 0, -1};
  EXPECT_THROW(periodogram(x, 100.0, std::size_t(4e9)), InputError);
  EXPECT_EQ(periodogram(x, 100.0, 8).value.size(), 5u);
}

TEST(TimeSeries, TimesSpanningTheDoublesAreRefused) {
  // t = ±1e308: the rate was 0 Hz and the run went on as one sample.
  const CsvTable t = parse_csv_table("t,a\n-1e308,0\n0,1\n1e308,0\n", "huge.csv");
  try {
    table_sampling(t, std::nullopt);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "huge.csv");
    EXPECT_EQ(e.field(), "t");
    EXPECT_GT(e.line(), 0);
  }
}

TEST(TimeSeries, TokenizerBehaviourKept) {
  // Separators as before: comma, then semicolon, tab, blanks.
  EXPECT_EQ(parse_csv_table("a;b\n1;2\n", "s").names, (std::vector<std::string>{"a", "b"}));
  const CsvTable tab = parse_csv_table("a\tb\n1\t2\n", "s");
  EXPECT_EQ(tab.columns[1][0], 2.0);
  const CsvTable blanks = parse_csv_table("a  b\n  +1   2.5e1 \n", "s");
  EXPECT_EQ(blanks.columns[0][0], 1.0);
  EXPECT_EQ(blanks.columns[1][0], 25.0);
  EXPECT_THROW(parse_csv_table("a,b\n1,nan\n", "s"), InputError);
  EXPECT_THROW(parse_csv_table("a,b\n1,1e400\n", "s"), InputError);
  EXPECT_THROW(parse_csv_table("a,b\n1,,\n", "s"), InputError);
}

TEST(Tokenizer, SplitAndParse) {
  std::vector<std::string_view> f;
  text::split_fields("1,,2", ',', f);
  EXPECT_EQ(f.size(), 3u);
  EXPECT_EQ(f[1], "");
  text::split_fields("  1 \t 2  ", 0, f);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0], "1");
  EXPECT_EQ(f[1], "2");
  EXPECT_EQ(text::detect_delimiter("a;b,c", ",;"), ',');
  EXPECT_EQ(text::detect_delimiter("a b", ",;"), 0);
  double v = 0;
  EXPECT_TRUE(text::parse_double(" +1.5 ", v));
  EXPECT_EQ(v, 1.5);
  EXPECT_FALSE(text::parse_double("1.5x", v));
  EXPECT_FALSE(text::parse_double("", v));
  EXPECT_FALSE(text::parse_double("+", v));
  EXPECT_FALSE(text::parse_double("1e400", v));
}
