// The calibration study file (docs/calibrate.md): parsed into a
// CalibrationStudy, every message naming the file, line and field; the
// model is loaded once here so that parameter, channel and tyre names are
// checked before any optimisation starts, and the measured files are read
// and put on position (signal/resample.hpp: the timing-mark polynomial and
// the average of runs).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <set>
#include <sstream>

#include "roughride/assess/coastdown.hpp"
#include "roughride/error.hpp"
#include "roughride/limits.hpp"
#include "roughride/io/read_file.hpp"
#include "roughride/signal/filter.hpp"
#include "roughride/signal/position_refine.hpp"
#include "roughride/signal/resample.hpp"
#include "roughride/signal/timeseries.hpp"
#include "roughride/study/calibrate.hpp"
#include "study_yaml.hpp"

namespace roughride {

const char* calibration_term_name(CalibrationTermKind kind) {
  switch (kind) {
    case CalibrationTermKind::acceleration_r2: return "acceleration_r2";
    case CalibrationTermKind::natural_frequency: return "natural_frequency";
    case CalibrationTermKind::e_kg: return "e_kg";
    case CalibrationTermKind::wheel_loads: return "wheel_loads";
  }
  return "?";
}

namespace {

struct AlgorithmName {
  CalibrationAlgorithm algorithm;
  const char* name;
  bool global;
};
constexpr AlgorithmName kAlgorithms[] = {
    {CalibrationAlgorithm::bobyqa, "bobyqa", false},   {CalibrationAlgorithm::neldermead, "neldermead", false},
    {CalibrationAlgorithm::sbplx, "sbplx", false},     {CalibrationAlgorithm::cobyla, "cobyla", false},
    {CalibrationAlgorithm::crs2, "crs2", true},        {CalibrationAlgorithm::isres, "isres", true},
    {CalibrationAlgorithm::direct, "direct", true},
};

// Reads one calibration study file (the generic readers: study_yaml.hpp).
class StudyReader : public detail::StudyYamlReader {
 public:
  using StudyYamlReader::StudyYamlReader;
  CalibrationStudy read(const std::string& text);

 private:
  void read_parameters(const YAML::Node& n, CalibrationStudy& s, const Model& model) const;
  void read_runs(const YAML::Node& n, CalibrationStudy& s) const;
  CalibrationTerm read_term(const YAML::Node& n, const std::string& field, const CalibrationStudy& s,
                            const Model& model) const;
  MeasuredSignal read_measured(const YAML::Node& n, const std::string& field, const CalibrationRun* run,
                               const std::string& column) const;
};

CalibrationStudy StudyReader::read(const std::string& text_in) {
  const YAML::Node root = load(text_in);
  if (!root.IsMap()) throw InputError(file_, 0, "", "a calibration study is a YAML mapping (docs/calibrate.md)");
  check_keys(root, "",
             {"model", "set", "parameters", "runs", "terms", "algorithm", "polish", "max_evaluations", "x_tolerance",
              "f_tolerance", "seed", "output", "solver", "rtol", "atol"});
  CalibrationStudy s;
  s.file = file_;
  s.model = resolve(text(root["model"], "model"), root["model"], "model");
  if (const YAML::Node set = root["set"]; set.IsDefined()) {
    if (!set.IsMap()) fail(set, "set", "expected a mapping NAME: VALUE");
    for (const auto& kv : set) {
      const std::string name = kv.first.as<std::string>();
      s.fixed.emplace_back(name, number(kv.second, "set." + name));
    }
  }
  if (const YAML::Node a = root["algorithm"]; a.IsDefined()) {
    try {
      s.algorithm = parse_calibration_algorithm(text(a, "algorithm"));
    } catch (const InputError& e) {
      fail(a, "algorithm", e.detail());
    }
  }
  if (const YAML::Node p = root["polish"]; p.IsDefined()) {
    const std::string v = text(p, "polish");
    if (v != "true" && v != "false") fail(p, "polish", "expected true or false");
    s.polish = v == "true";
  }
  const double max_eval = number_or(root, "max_evaluations", "", 200);
  if (!(max_eval >= 1 && max_eval <= 1e6) || max_eval != std::floor(max_eval))
    fail(root["max_evaluations"], "max_evaluations", "expected a whole number from 1 to 1e6");
  s.max_evaluations = int(max_eval);
  s.x_tolerance = number_or(root, "x_tolerance", "", s.x_tolerance);
  s.f_tolerance = number_or(root, "f_tolerance", "", s.f_tolerance);
  if (!(s.x_tolerance > 0 && s.x_tolerance < 1)) fail(root["x_tolerance"], "x_tolerance", "expected 0 < x_tolerance < 1");
  if (!(s.f_tolerance >= 0 && s.f_tolerance < 1)) fail(root["f_tolerance"], "f_tolerance", "expected 0 ≤ f_tolerance < 1");
  const double seed = number_or(root, "seed", "", 1);
  if (!(seed >= 0 && seed < 4e9) || seed != std::floor(seed)) fail(root["seed"], "seed", "expected a whole number ≥ 0");
  s.seed = std::uint64_t(seed);
  if (const YAML::Node o = root["output"]; o.IsDefined()) {
    s.output = resolve_output(text(o, "output"), o, "output");
  }
  if (const YAML::Node sv = root["solver"]; sv.IsDefined()) {
    try {
      s.simulation.solver = parse_solver(text(sv, "solver"));
    } catch (const InputError& e) {
      fail(sv, "solver", e.detail());
    }
  }
  s.simulation.rtol = number_or(root, "rtol", "", s.simulation.rtol);
  s.simulation.atol = number_or(root, "atol", "", s.simulation.atol);
  if (!(s.simulation.rtol > 0 && s.simulation.atol > 0)) fail(root, "rtol", "tolerances must be positive");

  // The model, with the fixed values: names are checked against it now.
  Model model;
  try {
    model = load_model(s.model, s.fixed);
  } catch (const InputError& e) {
    if (e.file().empty()) fail(root["model"], "model", e.detail());
    throw;
  }
  const YAML::Node params = root["parameters"];
  if (!params.IsDefined()) throw InputError(file_, 0, "parameters", "missing: the parameters to fit, with bounds");
  read_parameters(params, s, model);
  if (const YAML::Node runs = root["runs"]; runs.IsDefined()) read_runs(runs, s);
  const YAML::Node terms = root["terms"];
  if (!terms.IsDefined() || !terms.IsSequence() || terms.size() == 0)
    throw InputError(file_, terms.IsDefined() ? int(terms.Mark().line) + 1 : 0, "terms",
                     "expected a list of objective terms (acceleration_r2, natural_frequency, e_kg, wheel_loads)");
  for (std::size_t i = 0; i < terms.size(); ++i) s.terms.push_back(read_term(terms[i], fmt::format("terms[{}]", i), s, model));
  return s;
}

void StudyReader::read_parameters(const YAML::Node& n, CalibrationStudy& s, const Model& model) const {
  if (!n.IsMap() || n.size() == 0) fail(n, "parameters", "expected a mapping NAME: {min: …, max: …}");
  for (const auto& kv : n) {
    CalibrationParameter p;
    p.name = kv.first.as<std::string>();
    const std::string field = "parameters." + p.name;
    p.where = where(kv.first);
    const auto it = std::find_if(model.parameters.begin(), model.parameters.end(),
                                 [&](const auto& mp) { return mp.first == p.name; });
    if (it == model.parameters.end()) fail(kv.first, field, fmt::format("model '{}' has no parameter '{}'", model.name, p.name));
    check_keys(kv.second, field, {"min", "max", "initial"});
    if (!kv.second["min"].IsDefined() || !kv.second["max"].IsDefined()) fail(kv.second, field, "needs min and max");
    p.lower = number(kv.second["min"], field + ".min");
    p.upper = number(kv.second["max"], field + ".max");
    if (!(p.lower < p.upper)) fail(kv.second, field, fmt::format("min {:g} must be below max {:g}", p.lower, p.upper));
    p.initial = number_or(kv.second, "initial", field, it->second);
    if (!(p.initial >= p.lower && p.initial <= p.upper))
      fail(kv.second, field + ".initial",
           fmt::format("the initial value {:g} lies outside [{:g}, {:g}]", p.initial, p.lower, p.upper));
    if (std::any_of(s.fixed.begin(), s.fixed.end(), [&](const auto& f) { return f.first == p.name; }))
      fail(kv.first, field, "is both fitted and fixed under `set`");
    s.parameters.push_back(p);
  }
}

void StudyReader::read_runs(const YAML::Node& n, CalibrationStudy& s) const {
  if (!n.IsMap()) fail(n, "runs", "expected a mapping NAME: {road: …, speed_kmh: …}");
  for (const auto& kv : n) {
    CalibrationRun r;
    r.name = kv.first.as<std::string>();
    const std::string field = "runs." + r.name;
    r.where = where(kv.first);
    const YAML::Node m = kv.second;
    check_keys(m, field, {"road", "length", "dx", "seed", "add", "speed_kmh", "longitudinal", "wind_kmh", "distance", "rate"});
    r.road = resolve(text(m["road"], field + ".road"), m["road"], field + ".road");
    r.length = number_or(m, "length", field, 0);
    r.dx = number_or(m, "dx", field, r.dx);
    const double seed = number_or(m, "seed", field, 1);
    if (!(seed >= 0 && seed < 4e9) || seed != std::floor(seed)) fail(m["seed"], field + ".seed", "expected a whole number ≥ 0");
    r.seed = std::uint64_t(seed);
    if (m["add"].IsDefined()) r.add = texts(m["add"], field + ".add");
    if (!m["speed_kmh"].IsDefined()) fail(m, field + ".speed_kmh", "missing: the (initial) speed in km/h");
    const double kmh = number(m["speed_kmh"], field + ".speed_kmh");
    if (!(kmh > 0 && kmh <= 1000)) fail(m["speed_kmh"], field + ".speed_kmh", "expected 0 < speed ≤ 1000 km/h");
    r.speed = kmh / 3.6;
    if (const YAML::Node l = m["longitudinal"]; l.IsDefined()) {
      const std::string mode = text(l, field + ".longitudinal");
      if (mode == "constant") r.longitudinal = LongitudinalMode::constant;
      else if (mode == "coastdown") r.longitudinal = LongitudinalMode::coastdown;
      else fail(l, field + ".longitudinal", fmt::format("'{}': a calibration run is constant or coastdown", mode));
    }
    r.wind = number_or(m, "wind_kmh", field, 0) / 3.6;
    r.distance = number_or(m, "distance", field, 0);
    r.rate = number_or(m, "rate", field, r.rate);
    if (!(r.length >= 0 && r.dx > 0 && r.distance >= 0 && r.rate > 0 && r.rate <= 1e5 && std::abs(r.wind) < 100))
      fail(m, field, "length and distance ≥ 0, dx > 0, 0 < rate ≤ 1e5 Hz, |wind| < 360 km/h");
    // The work a run implies, bounded before the search starts (a coastdown
    // slows, so its duration at the initial speed is a lower bound: the
    // output check of each run still applies).
    const double reach = std::max(r.length, r.distance);
    const char* key = r.distance >= r.length ? "distance" : "length";
    if (!(reach <= kMaxDistance))
      fail(m[key], field + "." + key, fmt::format("{:g} m is beyond the {:g} m a road may have", reach, kMaxDistance));
    if (!(r.dx <= kMaxSampleInterval))
      fail(m["dx"], field + ".dx", fmt::format("{:g} m is more than the {:g} m a sample interval may be", r.dx,
                                              kMaxSampleInterval));
    try {
      check_sample_count(reach / r.dx, fmt::format("a road of {:g} m at {:g} m", reach, r.dx));
      check_sample_count(reach / r.speed * r.rate, fmt::format("{:g} m at {:g} km/h and {:g} Hz", reach, kmh, r.rate));
    } catch (const InputError& e) {
      fail(m[key], field + "." + key, e.detail());
    }
    s.runs.push_back(r);
  }
}

MeasuredSignal StudyReader::read_measured(const YAML::Node& n, const std::string& field, const CalibrationRun* run,
                                          const std::string& column) const {
  const YAML::Node files = n["measured"];
  const std::vector<std::string> paths = texts(files, field + ".measured");
  std::vector<std::string> marks;
  if (const YAML::Node mk = n["marks"]; mk.IsDefined()) {
    marks = texts(mk, field + ".marks");
    if (marks.size() != paths.size())
      fail(mk, field + ".marks", fmt::format("{} marks files for {} measured files", marks.size(), paths.size()));
  }
  const double degree = number_or(n, "degree", field, 2);
  if (!(degree >= 1 && degree <= 12) || degree != std::floor(degree)) fail(n["degree"], field + ".degree", "expected 1 to 12");
  const double dx = number_or(n, "dx", field, 0);
  if (!(dx >= 0)) fail(n["dx"], field + ".dx", "expected ≥ 0 (0: the first run's mean step)");

  MeasuredSignal out;
  std::vector<std::vector<double>> axes, values;
  for (std::size_t k = 0; k < paths.size(); ++k) {
    const CsvTable table = read_csv_table(resolve(paths[k], files, field + ".measured"));
    const std::vector<double>& v = table.column(column);
    const std::string tname = time_column_name(table);
    if (!tname.empty()) {
      const Sampling sm = table_sampling(table, std::nullopt);
      out.time_runs.push_back(v);
      out.time_rates.push_back(sm.fs);
    }
    if (!marks.empty()) {
      if (tname.empty()) throw InputError(table.source, 0, "t", "timing marks convert a time series: no t column");
      const CsvTable mk = read_csv_table(resolve(marks[k], n["marks"], field + ".marks"));
      const DistanceFit fit =
          fit_distance_polynomial(mk.column("t"), mk.column(mk.find("x") >= 0 ? "x" : "distance"), int(degree));
      DistanceSeries ds = time_to_distance(table.column(tname), v, fit, dx);
      axes.push_back(std::move(ds.x));
      values.push_back(std::move(ds.value));
    } else if (table.find("x") >= 0) {
      axes.push_back(table.column("x"));
      values.push_back(v);
    } else if (!tname.empty() && run && run->longitudinal == LongitudinalMode::constant) {
      // At constant speed the front tyre is at x = v·t (the simulator's convention).
      std::vector<double> x(table.column(tname));
      for (double& xi : x) xi *= run->speed;
      axes.push_back(std::move(x));
      values.push_back(v);
    } else {
      throw InputError(table.source, 0, column,
                       "cannot place this file on the road: give an x column, `marks` (timing marks t,x), or a "
                       "time column on a constant-speed run");
    }
    for (std::size_t i = 1; i < axes.back().size(); ++i)
      if (!(axes.back()[i] > axes.back()[i - 1]))
        throw InputError(table.source, table.lines.empty() ? 0 : table.lines[std::min(i, table.lines.size() - 1)], "x",
                         "the position must increase from row to row");
  }
  double step = dx;
  if (!(step > 0)) {
    const auto& a = axes.front();
    if (a.size() < 2) throw InputError(paths.front(), 0, column, "fewer than two samples");
    step = (a.back() - a.front()) / double(a.size() - 1);
  }
  if (const YAML::Node al = n["align_runs"]; al.IsDefined() && text(al, field + ".align_runs") == "true") {
    // The study's peak-alignment refinement: every run after the first
    // brought onto the first by a smooth shift of its positions
    // (signal/position_refine.hpp), before the runs are averaged.
    RefineOptions ro;
    ro.window = number_or(n, "align_window", field, ro.window);
    ro.max_lag = number_or(n, "align_max_lag", field, ro.max_lag);
    const double deg = number_or(n, "align_degree", field, ro.degree);
    if (!(deg >= 0 && deg <= 12) || deg != std::floor(deg)) fail(n["align_degree"], field + ".align_degree", "expected 0 to 12");
    ro.degree = int(deg);
    const auto uniform = [&](std::size_t k) {
      DistanceSeries d;
      d.dx = step;
      for (double x = axes[k].front(); x <= axes[k].back() + 1e-9 * step; x += step) d.x.push_back(x);
      d.value = interpolate_linear(axes[k], values[k], d.x);
      return d;
    };
    const DistanceSeries reference = uniform(0);
    for (std::size_t k = 1; k < axes.size(); ++k) {
      try {
        DistanceSeries refined = refine_position(uniform(k), reference, ro).series;
        axes[k] = std::move(refined.x);
        values[k] = std::move(refined.value);
      } catch (const InputError& e) {
        fail(n["align_runs"], field + ".align_runs", fmt::format("{} (run {}): {}", paths[k], k + 1, e.detail()));
      }
    }
  } else if (al.IsDefined() && text(al, field + ".align_runs") != "false") {
    fail(al, field + ".align_runs", "expected true or false");
  }
  RunAverage avg = average_runs(axes, values, step);
  out.x = std::move(avg.axis);
  out.value = std::move(avg.mean);
  out.runs = avg.runs;
  if (const double k = number_or(n, "lowpass_wavenumber", field, 0); k > 0) {
    try {
      out.value = lowpass_wavenumber(out.value, step, k);
    } catch (const InputError& e) {
      fail(n["lowpass_wavenumber"], field + ".lowpass_wavenumber", e.detail());
    }
  }
  return out;
}

CalibrationTerm StudyReader::read_term(const YAML::Node& n, const std::string& field, const CalibrationStudy& s,
                                       const Model& model) const {
  if (!n.IsMap()) fail(n, field, "expected a mapping with a `kind`");
  CalibrationTerm t;
  t.where = where(n);
  const std::string kind = text(n["kind"], field + ".kind");
  if (kind == "acceleration_r2") t.kind = CalibrationTermKind::acceleration_r2;
  else if (kind == "natural_frequency") t.kind = CalibrationTermKind::natural_frequency;
  else if (kind == "e_kg") t.kind = CalibrationTermKind::e_kg;
  else if (kind == "wheel_loads") t.kind = CalibrationTermKind::wheel_loads;
  else fail(n["kind"], field + ".kind", fmt::format("'{}' (expected acceleration_r2, natural_frequency, e_kg or wheel_loads)", kind));
  switch (t.kind) {
    case CalibrationTermKind::acceleration_r2:
      check_keys(n, field, {"kind", "weight", "run", "channel", "column", "measured", "marks", "degree", "dx", "skip",
                            "lowpass_wavenumber", "align_runs", "align_window", "align_max_lag", "align_degree"});
      break;
    case CalibrationTermKind::natural_frequency:
      check_keys(n, field, {"kind", "weight", "run", "channel", "column", "measured", "measured_hz", "marks", "degree",
                            "dx", "band", "segment_s", "align_runs", "align_window", "align_max_lag", "align_degree"});
      break;
    case CalibrationTermKind::e_kg:
      check_keys(n, field, {"kind", "weight", "run", "measured", "timing", "section", "direction"});
      break;
    case CalibrationTermKind::wheel_loads: check_keys(n, field, {"kind", "weight", "measured", "unit"}); break;
  }
  t.weight = number_or(n, "weight", field, 1);
  if (!(t.weight >= 0)) fail(n["weight"], field + ".weight", "expected a weight ≥ 0");
  t.label = kind;

  const CalibrationRun* run = nullptr;
  if (t.kind != CalibrationTermKind::wheel_loads) {
    const std::string rn = text(n["run"], field + ".run");
    const auto it = std::find_if(s.runs.begin(), s.runs.end(), [&](const CalibrationRun& r) { return r.name == rn; });
    if (it == s.runs.end()) fail(n["run"], field + ".run", fmt::format("no run '{}' under `runs`", rn));
    t.run = int(it - s.runs.begin());
    run = &*it;
    t.label += " " + rn;
  }
  if (t.kind == CalibrationTermKind::acceleration_r2 || t.kind == CalibrationTermKind::natural_frequency) {
    t.channel = text(n["channel"], field + ".channel");
    if (model.find_channel(t.channel) < 0) fail(n["channel"], field + ".channel", fmt::format("model '{}' has no channel '{}'", model.name, t.channel));
    t.label += " " + t.channel;
    const std::string column = n["column"].IsDefined() ? text(n["column"], field + ".column") : t.channel;
    if (t.kind == CalibrationTermKind::natural_frequency && n["measured_hz"].IsDefined()) {
      if (n["measured"].IsDefined()) fail(n, field, "give `measured` files or `measured_hz`, not both");
      t.measured_value = number(n["measured_hz"], field + ".measured_hz");
      if (!(t.measured_value > 0)) fail(n["measured_hz"], field + ".measured_hz", "expected a frequency > 0 Hz");
    } else {
      if (!n["measured"].IsDefined()) fail(n, field + ".measured", "missing: the measured file(s)");
      t.measured = read_measured(n, field, run, column);
    }
    t.skip = number_or(n, "skip", field, 0);
    t.lowpass_wavenumber = number_or(n, "lowpass_wavenumber", field, 0);
    if (!(t.lowpass_wavenumber >= 0)) fail(n["lowpass_wavenumber"], field + ".lowpass_wavenumber", "expected ≥ 0 cycles/m");
    if (!(t.skip >= 0)) fail(n["skip"], field + ".skip", "expected ≥ 0 m");
    if (const YAML::Node b = n["band"]; b.IsDefined()) {
      if (!b.IsSequence() || b.size() != 2) fail(b, field + ".band", "expected [low, high] in Hz");
      t.band_lo = number(b[0], field + ".band[0]");
      t.band_hi = number(b[1], field + ".band[1]");
      if (!(t.band_lo > 0 && t.band_lo < t.band_hi)) fail(b, field + ".band", "expected 0 < low < high");
    }
    t.segment_s = number_or(n, "segment_s", field, 0);
    if (t.kind == CalibrationTermKind::natural_frequency && t.measured_value == 0 && t.measured.time_runs.empty() &&
        run->longitudinal != LongitudinalMode::constant)
      fail(n, field, "a spectral peak needs measured time series (a t column) or, on position, a constant-speed run");
  } else if (t.kind == CalibrationTermKind::e_kg) {
    if (run->longitudinal != LongitudinalMode::coastdown)
      fail(n["run"], field + ".run", fmt::format("run '{}' is not a coastdown (longitudinal: coastdown)", run->name));
    if (n["measured"].IsDefined() == n["timing"].IsDefined())
      fail(n, field, "give `measured` (J/kg) or `timing` (a coastdown timing table), one of them");
    if (n["measured"].IsDefined()) {
      t.measured_value = number(n["measured"], field + ".measured");
    } else {
      const CoastdownAnalysis a = analyze_coastdown(read_coastdown_table(resolve(text(n["timing"], field + ".timing"), n["timing"], field + ".timing")));
      const std::string section = text(n["section"], field + ".section");
      const auto it = std::find_if(a.sections.begin(), a.sections.end(),
                                   [&](const CoastdownSectionSummary& c) { return c.section == section; });
      if (it == a.sections.end()) fail(n["section"], field + ".section", fmt::format("the table has no section '{}'", section));
      const std::string dir = n["direction"].IsDefined() ? text(n["direction"], field + ".direction") : "average";
      std::optional<double> e;
      if (dir == "average") e = it->e_kg_average;
      else if (dir == "going" && it->going) e = it->going->e_kg_mean;
      else if (dir == "returning" && it->returning) e = it->returning->e_kg_mean;
      else if (dir != "going" && dir != "returning") fail(n["direction"], field + ".direction", "expected going, returning or average");
      if (!e) fail(n["direction"], field + ".direction", fmt::format("section '{}' has no {} runs", section, dir));
      t.measured_value = *e;
      t.label += " " + section + " " + dir;
    }
    if (!(t.measured_value > 0)) fail(n, field + ".measured", "E_kg must be > 0 J/kg (a coastdown loses energy)");
  } else {
    const double scale = [&] {
      if (!n["unit"].IsDefined()) return model.gravity;
      const std::string u = text(n["unit"], field + ".unit");
      if (u == "kg") return model.gravity;
      if (u == "N") return 1.0;
      fail(n["unit"], field + ".unit", "expected kg or N");
    }();
    const YAML::Node m = n["measured"];
    if (!m.IsMap() || m.size() == 0) fail(m, field + ".measured", "expected a mapping WHEEL: load");
    for (const auto& kv : m) {
      const std::string key = kv.first.as<std::string>();
      // A wheel is a tyre by name, or every tyre whose name starts with it
      // (a dual pair "a2l" is a2lo + a2li).
      std::vector<std::string> tires;
      if (model.find_tire(key) >= 0) {
        tires.push_back(key);
      } else {
        for (const std::string& name : model.tire_names)
          if (name.rfind(key, 0) == 0) tires.push_back(name);
      }
      if (tires.empty()) fail(kv.first, field + ".measured." + key, fmt::format("model '{}' has no tyre named or starting with '{}'", model.name, key));
      const double load = number(kv.second, field + ".measured." + key) * scale;
      if (!(load >= 0)) fail(kv.second, field + ".measured." + key, "expected a load ≥ 0");
      t.wheel_loads.emplace_back(std::move(tires), load);
    }
  }
  return t;
}

}  // namespace

CalibrationAlgorithm parse_calibration_algorithm(const std::string& name) {
  for (const auto& a : kAlgorithms)
    if (name == a.name) return a.algorithm;
  throw InputError("", 0, "algorithm",
                   fmt::format("'{}' (expected bobyqa, neldermead, sbplx, cobyla, crs2, isres or direct)", name));
}

const char* calibration_algorithm_name(CalibrationAlgorithm algorithm) {
  for (const auto& a : kAlgorithms)
    if (algorithm == a.algorithm) return a.name;
  return "?";
}

bool is_global(CalibrationAlgorithm algorithm) {
  for (const auto& a : kAlgorithms)
    if (algorithm == a.algorithm) return a.global;
  return false;
}

CalibrationStudy parse_calibration_study(const std::string& yaml_text, const std::string& file,
                                         bool allow_outside_paths) {
  return StudyReader(file, allow_outside_paths).read(yaml_text);
}

CalibrationStudy read_calibration_study(const std::string& path, bool allow_outside_paths) {
  TextFileRule rule;
  rule.max_bytes = kMaxYamlFileBytes;
  rule.text_only = true;
  rule.what = "study file";
  return parse_calibration_study(read_text_file(path, rule), path, allow_outside_paths);
}

}  // namespace roughride
