// sweep: the impact report over speeds, parameter variations, load cases,
// road classes and seeds, each case against the nominal (docs/sweep.md).
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "progress.hpp"
#include "python_module.hpp"
#include "roughride/io/read_file.hpp"
#include "roughride/assess/weighting.hpp"
#include "roughride/error.hpp"
#include "roughride/io/atomic_file.hpp"
#include "roughride/study/sweep.hpp"
#include "roughride/study/sweep_json.hpp"

namespace roughride::cli {
namespace {

struct SweepArgs {
  std::string model, speed, speeds, road_classes, seeds, output, html;
  std::vector<std::string> sets, vary, cases;
  RoadCliOptions road;
  ReportLongitudinalOptions forward;
  ImpactRequest request;  // the report's options and their defaults (the library's)
  int jobs = 0;
  bool json = false, quiet = false;
};

std::vector<std::uint64_t> parse_seed_list(const std::string& text) {
  std::vector<std::uint64_t> out;
  for (const auto& s : split_list(text)) {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
    if (s.empty() || s.front() == '-' || end != s.c_str() + s.size())
      throw InputError("", 0, "--seeds", fmt::format("'{}' is not a seed (a whole number ≥ 0)", s));
    out.push_back(v);
  }
  if (out.empty()) throw InputError("", 0, "--seeds", "no seed given");
  return out;
}

// How a headline figure is shown in the table: label, scale, format.
struct Column {
  std::string label;
  double scale = 1;
};
Column column_of(const std::string& key) {
  if (key.rfind("aw_", 0) == 0) return {"a_w " + key.substr(3)};
  if (key.rfind("iri_", 0) == 0) return {"IRI " + key.substr(4)};
  if (key == "av_health") return {"a_v"};
  if (key == "a8_av") return {"A8(a_v)"};
  if (key == "a8") return {"A8(EU)"};
  if (key == "vdv") return {"VDV z"};
  if (key == "dlc") return {"DLC"};
  if (key == "lift_off_share") return {"lift %", 100};
  if (key == "min_tire_load_N") return {"min load N"};
  if (key == "road_damage_factor") return {"damage"};
  if (key == "energy_per_km_J") return {"kJ/km", 1e-3};
  return {key};
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string changes_text(const SweepResult& r) {
  std::string s;
  for (const auto& [name, value] : r.parameters) s += fmt::format("{}{}={:.10g}", s.empty() ? "" : ";", name, value);
  return s;
}

void write_csv(const std::vector<SweepResult>& results, const std::string& path) {
  AtomicOutputFile file(path);
  std::ostream& out = file.stream();
  const auto& keys = results.front().figures;
  out << "case,speed_kmh,road,seed,parameters";
  for (const auto& f : keys) out << ',' << f.key;
  for (const auto& f : keys) out << ',' << f.key << "_change";
  out << '\n';
  for (const auto& r : results) {
    out << csv_field(r.spec.name) << ',' << fmt::format("{:.10g}", r.spec.speed * 3.6) << ',' << csv_field(r.spec.road)
        << ',' << r.spec.seed << ',' << csv_field(changes_text(r));
    for (const auto& k : keys) {
      const auto it = std::find_if(r.figures.begin(), r.figures.end(), [&](const auto& f) { return f.key == k.key; });
      out << ',' << (it == r.figures.end() ? std::string() : fmt::format("{:.10g}", it->value));
    }
    for (const auto& k : keys) {
      const auto it = std::find_if(r.figures.begin(), r.figures.end(), [&](const auto& f) { return f.key == k.key; });
      const auto& c = it == r.figures.end() ? std::optional<double>() : r.change[std::size_t(it - r.figures.begin())];
      out << ',' << (c ? fmt::format("{:.10g}", *c) : std::string());
    }
    out << '\n';
  }
  file.commit();
}

void print_table(const std::vector<SweepResult>& results, const std::string& model, double exposure_s) {
  const auto& keys = results.front().figures;
  std::size_t name_w = std::string("case").size();
  for (const auto& r : results) name_w = std::max(name_w, r.spec.name.size());
  std::vector<std::size_t> width;
  for (const auto& k : keys) width.push_back(std::max<std::size_t>(9, column_of(k.key).label.size()));
  const auto header = [&] {
    std::cout << fmt::format("{:<{}}", "case", name_w);
    for (std::size_t i = 0; i < keys.size(); ++i) std::cout << fmt::format(" {:>{}}", column_of(keys[i].key).label, width[i]);
    std::cout << '\n';
  };
  const auto cell = [&](const SweepResult& r, std::size_t i, bool as_change) {
    const auto it = std::find_if(r.figures.begin(), r.figures.end(), [&](const auto& f) { return f.key == keys[i].key; });
    if (it == r.figures.end()) return fmt::format(" {:>{}}", "-", width[i]);
    if (!as_change) return fmt::format(" {:>{}.4g}", it->value * column_of(it->key).scale, width[i]);
    const auto& c = r.change[std::size_t(it - r.figures.begin())];
    return c ? fmt::format(" {:>{}}", fmt::format("{:+.1f}%", 100 * *c), width[i]) : fmt::format(" {:>{}}", "-", width[i]);
  };
  std::cout << fmt::format("Sweep: {}, {} cases, exposure {:.1f} h; nominal: {} km/h on {} (seed {})\n\n", model,
                           results.size(), exposure_s / 3600, fmt::format("{:g}", results.front().spec.speed * 3.6),
                           results.front().spec.road, results.front().spec.seed);
  header();
  for (const auto& r : results) {
    std::cout << fmt::format("{:<{}}", r.spec.name, name_w);
    for (std::size_t i = 0; i < keys.size(); ++i) std::cout << cell(r, i, false);
    std::cout << '\n';
  }
  std::cout << "\nChange against the nominal:\n";
  header();
  for (std::size_t n = 1; n < results.size(); ++n) {
    std::cout << fmt::format("{:<{}}", results[n].spec.name, name_w);
    for (std::size_t i = 0; i < keys.size(); ++i) std::cout << cell(results[n], i, true);
    std::cout << '\n';
  }
  std::cout << "\na_w per seat axis (ISO 2631-1: Wd x, y; Wk z; We roll, pitch) in m/s² (rad/s² for rotations); a_v = "
               "√((1.4·a_wx)² + (1.4·a_wy)² + a_wz²);\nA8(a_v) = a_v·√(T/8 h); A8(EU) = max(1.4·a_wx, 1.4·a_wy, "
               "a_wz)·√(T/8 h); VDV in m/s^1.75; DLC of the worst tyre; damage = fourth-power road-damage factor.\n";
}

}  // namespace

void register_sweep_verb(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  auto* cmd = app.add_subcommand(
      "sweep",
      "The impact report over many cases, each against the nominal (first) one: extra speeds, parameter variations "
      "(--vary), load cases (--case), road classes and seeds, one at a time. Cases run in parallel (--jobs); the "
      "results do not depend on the thread count.\nExample (docs/sweep.md): roughride sweep skidder-torsio --road "
      "hac:… --speed 5 --vary k_z,k_y,k_t,c_z,c_y,c_t=-50%,+50% --vary L0=-25%,+25% --case loaded:m_sprung=*1.5 "
      "--exposure 4h");
  cmd->add_option("MODEL", a->model, "Built-in model name or model file")->required();
  cmd->add_option("--set", a->sets, "Override a model parameter in every case: NAME=VALUE (repeatable)");
  add_road_options(cmd, a->road);
  cmd->add_option("--speed", a->speed, "Nominal speed: km/h (80, 80kmh) or m/s (22m/s); default the first of --speeds");
  cmd->add_option("--speeds", a->speeds, "Extra speeds, one case each: a list such as 20,40,60 (km/h or m/s)");
  cmd->add_option("--vary", a->vary,
                  "Parameters varied one at a time: P[,P2…]=LEVEL[,LEVEL…], one case per parameter and level; LEVEL "
                  "is -50% / +50% (of the nominal value), *1.5 (factor) or a value (repeatable)");
  cmd->add_option("--case", a->cases,
                  "A named case with several changes at once: NAME:P=LEVEL[,P2=LEVEL…], e.g. loaded:m_sprung=*1.5 "
                  "(repeatable)");
  cmd->add_option("--road-classes", a->road_classes, "ISO 8608 road classes, one case each on iso8608:CLASS: A,B,C");
  cmd->add_option("--seeds", a->seeds, "Extra seeds of a generated road, one case each: 2,3,4");
  cmd->add_option("--jobs", a->jobs, "Cases run at once (default: the machine's hardware threads)");
  cmd->add_option("--exposure", a->request.exposure, "Daily exposure for A(8): 8h, 4.5h, 90min, 3600s")->capture_default_str();
  cmd->add_option("--rate", a->request.rate, "Simulation output rate, Hz (≥ 250 for ISO 2631 weighting)")->capture_default_str();
  cmd->add_option("--solver", a->request.solver, "auto (exact where it applies, else dopri5), dopri5, rk4, implicit or exact; see simulate --help")->capture_default_str();
  add_report_longitudinal_options(cmd, a->request.forward);
  cmd->add_option("--damage-exponent", a->request.report.damage_exponent, "Exponent of the road-damage power law")->capture_default_str();
  cmd->add_option("--sn-exponent", a->request.report.sn_exponent, "Basquin S-N exponent of the fatigue sums")->capture_default_str();
  cmd->add_option("-o,--output", a->output, "Also write the results as CSV (one row per case)");
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  cmd->add_flag("--json", a->json, "Print one JSON object with a `results` array");
  cmd->add_option("--html", a->html,
                  "Also write a self-contained HTML report (the cases, their changes against the nominal, figures "
                  "against speed, the inputs); drawn by the Python package (docs/figures.md)");
  cmd->callback([a] {
    SweepPlan plan;
    if (!a->speeds.empty()) plan.speeds = parse_speed_list(a->speeds, "--speeds");
    if (!a->speed.empty())
      plan.speed = parse_speed(a->speed);
    else if (!plan.speeds.empty())
      plan.speed = plan.speeds.front();
    else
      throw InputError("", 0, "--speed", "give the nominal speed (--speed) or a list (--speeds)");
    plan.road = a->road.road;
    plan.seed = a->road.seed;
    if (!a->road_classes.empty()) plan.road_classes = split_list(a->road_classes);
    if (!a->seeds.empty()) {
      plan.seeds = parse_seed_list(a->seeds);
      if (not_a_regular_file(a->road.road).empty())
        throw InputError("", 0, "--seeds", fmt::format("the road '{}' is a file: seeds vary generated roads only", a->road.road));
    }
    for (const auto& v : a->vary) plan.vary.push_back(parse_vary(v));
    for (const auto& c : a->cases) plan.cases.push_back(parse_named_case(c));
    if (a->jobs < 0) throw InputError("", 0, "--jobs", "the number of jobs must be at least 1 (0: all hardware threads)");

    SweepOptions opt;
    opt.model = a->model;
    opt.base = parse_set_options(a->sets);
    report_run_options(a->request, opt.simulation, opt.impact);
    opt.simulation.distance = a->road.length;  // 0: the whole profile
    opt.jobs = a->jobs;
    const RoadCliOptions road_options = a->road;
    opt.load_road = [road_options](const Model& m, const std::string& road, std::uint64_t seed) {
      RoadCliOptions o = road_options;
      o.road = road;
      o.seed = seed;
      return load_road_and_warn(m, o);
    };
    const std::vector<SweepCase> cases = build_sweep_cases(plan);
    ProgressBar bar("roughride sweep", a->quiet || cases.size() < 2);
    opt.progress = [&bar](std::size_t done, std::size_t total) {
      bar.update(double(done) / double(total), fmt::format("{} of {} cases", done, total));
    };
    const std::vector<SweepResult> results = run_sweep(cases, opt);
    bar.finish();

    if (!a->output.empty()) write_csv(results, a->output);
    if (!a->html.empty())
      write_html_report("sweep", sweep_json(results, opt.impact.exposure_s),
                        {{"verb", "sweep"}, {"model", a->model}, {"set", a->sets}, {"road", road_inputs_json(a->road)},
                         {"speed", a->speed}, {"speeds", a->speeds}, {"vary", a->vary}, {"cases", a->cases},
                         {"road_classes", a->road_classes}, {"seeds", a->seeds}, {"exposure", a->request.exposure},
                         {"solver", a->request.solver}, {"rate_hz", a->request.rate},
                         {"longitudinal", a->request.forward.longitudinal}},
                        a->html);
    if (a->json) {
      print_json(sweep_json(results, opt.impact.exposure_s));
      return;
    }
    print_table(results, results.front().report.model, opt.impact.exposure_s);
  });
}

}  // namespace roughride::cli
