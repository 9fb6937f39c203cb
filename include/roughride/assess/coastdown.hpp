// Coastdown timing tables: from the times at which a coasting vehicle passes
// two cone pairs to its speeds there and the kinetic energy it lost per kg
// of mass, E_kg = (v_i² − v_f²)/2 (the tractor-semitrailer study, docs/coastdown.md).
//
// A run is timed at four cones: t1, t2 at the entry and exit of the first
// cone pair, t3, t4 at the entry and exit of the last one; each pair is
// L_pair long (10 m by default) and the pairs are `section_length` apart
// (from the first pair's exit cone to the last pair's entry cone), so their
// midpoints are D = section_length + L_pair apart.
//
//   v_i = L_pair/(t2 − t1), v_f = L_pair/(t4 − t3)
//
// are the mean speeds over the pairs, attributed to the pairs' midpoints.
// Under a constant deceleration a the mean speed over a pair is exactly the
// speed at the pair's mean time (t1 + t2)/2; the speed at its midpoint in
// space is higher, sqrt(v̄² + (a·L_pair/(2·v̄))²), by about a²·L_pair²/(8·v̄³)
// (1·10⁻⁵ m/s for the truck of the tractor-semitrailer study, a ≈ 0.1 m/s²); the energy lost
// between the midpoints is E_kg + (a·L_pair)²/8·(1/v_i² − 1/v_f²), about
// 1·10⁻⁴ J/kg less than E_kg there.
//
// Everything is SI inside (s, m, m/s, J/kg); the functions are pure.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace roughride {

// Standard gravity (m/s²) used for the grade estimate; local g differs from
// it by up to 0.3 %.
inline constexpr double kCoastdownGravity = 9.80665;

// The four cone times of one run and the geometry of its section.
struct CoastdownTiming {
  double t1 = 0, t2 = 0;   // s: entry and exit of the first cone pair
  double t3 = 0, t4 = 0;   // s: entry and exit of the last cone pair
  double pair_length = 10;  // m: length of each cone pair
  // m: from the first pair's exit cone to the last pair's entry cone; without
  // it the quantities that need a distance (and the consistency check) are
  // absent.
  std::optional<double> section_length;
};

struct CoastdownRunResult {
  double v_i = 0, v_f = 0;  // m/s: mean speeds over the first and last pair
  double e_kg = 0;          // J/kg: (v_i² − v_f²)/2
  double dt_mid = 0;        // s: (t3 + t4)/2 − (t1 + t2)/2, between the pairs' mean times
  // m/s²: (v_i − v_f)/dt_mid, the time-mean deceleration (exact under a
  // constant deceleration, where v_i and v_f are the speeds at the mean times).
  double deceleration = 0;
  // J/kg: the most E_kg can be off when every time is off by at most half the
  // timing resolution: (v_i³ + v_f³)·resolution/L_pair.
  double e_kg_resolution_bound = 0;
  // With a section length:
  std::optional<double> midpoint_distance;    // m: section_length + pair_length
  std::optional<double> section_mean_speed;   // m/s: midpoint_distance/dt_mid
  std::optional<double> resistance_per_kg;    // N/kg: e_kg/midpoint_distance, the distance-mean retarding force
};

// v_i, v_f, E_kg and the rest of one run. Throws InputError (field t1…t4,
// pair_length_m or section_length_m) when a value is not finite, the times
// do not increase (t1 < t2 < t3 < t4), a length is not positive, or the
// section's mean speed does not lie between v_f and v_i (within what a
// timing error of half of `time_resolution` (s) per time allows): a table
// whose times cannot come from one vehicle coasting over that section.
CoastdownRunResult coastdown_run(const CoastdownTiming& timing, double time_resolution = 0.001);

enum class CoastDirection { Going, Returning };
const char* to_string(CoastDirection d);

// One row of a timing table.
struct CoastdownRow {
  std::string section;
  CoastDirection direction = CoastDirection::Going;
  int run = 0;
  CoastdownTiming timing;
  int line = 0;  // 1-based line of the file
};

struct CoastdownTable {
  std::string source;  // file name for messages
  std::vector<CoastdownRow> rows;
};

// The CSV timing table of docs/coastdown.md: a header with the columns
// section, direction, run, t1, t2, t3, t4 and optionally pair_length_m,
// section_length_m (any order; other columns are ignored), then one row per
// run; '#' starts a comment, blank lines are skipped. Throws InputError with
// the file, line and column of the first problem: a missing column, a
// malformed or non-finite number, a direction other than going|returning, a
// run that is not a positive integer or repeats within its section and
// direction, a pair or section length that differs between the rows of one
// section, and every check of coastdown_run().
CoastdownTable parse_coastdown_table(std::string_view text, const std::string& source,
                                     double time_resolution = 0.001);
CoastdownTable read_coastdown_table(const std::string& path, double time_resolution = 0.001);

// Mean and sample standard deviation (n − 1; absent for one run) of the runs
// of one section in one direction.
struct CoastdownStats {
  std::size_t runs = 0;
  double e_kg_mean = 0;
  std::optional<double> e_kg_std;
  double v_i_mean = 0, v_f_mean = 0;  // m/s
};

// Per section: each direction's statistics and, with both directions, the
// grade-free average and the grade.
//
// With E_kg = R + g·h (R the retarding work per kg over the section, h the
// rise between the pairs in the direction of travel), going gives R_go + g·h
// and returning R_ret − g·h. Their average (E_go + E_ret)/2 cancels g·h
// exactly (the cones are the same, so h is), leaving (R_go + R_ret)/2, which
// is R when the losses do not depend on the direction: speed-independent
// losses, or the same speed history both ways. It does not cancel what
// differs between the directions: aerodynamic drag at different speeds, the
// wind (a head/tail wind w adds ∝ (v ± w)², whose average keeps the w² term
// and the cross-wind yaw), a changed load, tyre and driveline temperature.
// The difference estimates the fall along the going direction,
// Δh = (E_ret − E_go)/(2g), contaminated by (R_ret − R_go)/(2g); and with
// rotating parts of effective mass m_eff > m the energy balance is
// (m_eff/m)·E_kg = R + g·h, so Δh is underestimated by the factor m/m_eff.
struct CoastdownSectionSummary {
  std::string section;
  double pair_length = 10;                     // m
  std::optional<double> section_length;        // m
  std::optional<double> midpoint_distance;     // m
  std::optional<CoastdownStats> going, returning;
  std::optional<double> e_kg_average;          // J/kg: (E_go + E_ret)/2 of the direction means
  std::optional<double> fall_going;            // m: (E_ret − E_go)/(2g); > 0 when going runs downhill
  std::optional<double> grade_going;           // rise/run along the going direction: −fall_going/midpoint_distance
};

struct CoastdownAnalysis {
  std::vector<CoastdownRunResult> runs;              // one per table row, same order
  std::vector<CoastdownSectionSummary> sections;     // in order of first appearance
};

CoastdownAnalysis analyze_coastdown(const CoastdownTable& table, double time_resolution = 0.001);

}  // namespace roughride
