// sweep: `roughride sweep` from Python, the dict `sweep --json` prints.
#include <filesystem>

#include "roughride/io/read_file.hpp"
#include "roughride/io/option_values.hpp"
#include "roughride/study/run_inputs.hpp"
#include "common.hpp"
#include "roughride/assess/weighting.hpp"
#include "roughride/error.hpp"
#include "roughride/study/sweep.hpp"
#include "roughride/study/sweep_json.hpp"

namespace roughride::python {

namespace {

std::vector<std::string> strings_of(py::handle v, const std::string& field) {
  std::vector<std::string> out;
  if (v.is_none()) return out;
  if (py::isinstance<py::str>(v)) return {v.cast<std::string>()};
  try {
    for (auto item : v) out.push_back(py::str(item).cast<std::string>());
  } catch (const py::error_already_set&) {
    throw InputError("", 0, field, "expected a string or a list of strings");
  }
  return out;
}

}  // namespace

void register_sweep(py::module_& m) {
  const ImpactRequest kImpact;  // the library's defaults, shown by help(roughride.sweep)
  const RoadRequest kRoad;
  m.def(
      "sweep",
      [](py::object model, py::object road, py::object speed, py::object speeds, py::object vary, py::object cases,
         py::object road_classes, const std::vector<std::uint64_t>& seeds, py::object set, double length, double dx,
         std::uint64_t seed, int tracks, const std::string& coherence, double track_width, const std::string& units,
         bool strict, bool same_track, const std::vector<std::string>& add, py::object exposure, double rate,
         const std::string& solver, const std::string& longitudinal, double bsfc, double damage_exponent,
         double sn_exponent, int jobs) {
        const py::object fspath = py::module_::import("os").attr("fspath");
        SweepPlan plan;
        if (!speeds.is_none()) plan.speeds = parse_speed_list_arg(speeds, "speeds");
        if (!speed.is_none())
          plan.speed = parse_speed_arg(speed);
        else if (!plan.speeds.empty())
          plan.speed = plan.speeds.front();
        else
          throw InputError("", 0, "speed", "give the nominal speed (speed) or a list (speeds)");
        if (!py::isinstance<py::str>(road) && !py::hasattr(road, "__fspath__"))
          throw InputError("", 0, "road", "a sweep's road is a generator spec or a profile path (cases rebuild it)");
        plan.road = fspath(road).cast<std::string>();
        plan.seed = seed;
        plan.road_classes = strings_of(road_classes, "road_classes");
        plan.seeds = seeds;
        if (!plan.seeds.empty() && not_a_regular_file(plan.road).empty())
          throw InputError("", 0, "seeds", "the road '" + plan.road + "' is a file: seeds vary generated roads only");
        for (const auto& v : strings_of(vary, "vary")) plan.vary.push_back(parse_vary(v));
        for (const auto& c : strings_of(cases, "cases")) plan.cases.push_back(parse_named_case(c));
        if (jobs < 0) throw InputError("", 0, "jobs", "the number of jobs must be at least 1 (0: all hardware threads)");

        SweepOptions opt;
        // The cases reload the model with their changes, so a sweep takes the
        // model's name or file and the overrides (`set`). A compiled Model
        // stands for its file only when it carries no overrides: pinning its
        // resolved parameters would freeze those derived from a varied one.
        if (py::isinstance<Model>(model)) {
          const Model& given = model.cast<const Model&>();
          opt.model = given.source.rfind("builtin:", 0) == 0 ? given.source.substr(8) : given.source;
          if (load_model(opt.model).parameters != given.parameters)
            throw InputError("", 0, "model",
                             "this Model was loaded with overrides: pass its name or file and the overrides as set={...}");
        } else {
          opt.model = fspath(model).cast<std::string>();
        }
        opt.base = overrides_from(set);
        const ImpactRequest request =
            impact_request_arg(exposure, rate, solver, longitudinal, bsfc, damage_exponent, sn_exponent);
        report_run_options(request, opt.simulation, opt.impact);
        opt.simulation.distance = length;
        opt.jobs = jobs;
        const RoadRequest road_options =
            road_args(length, dx, seed, tracks, coherence, track_width, units, strict, same_track, add);
        opt.load_road = [road_options](const Model& mm, const std::string& r, std::uint64_t s) {
          RoadRequest o = road_options;
          o.road = r;
          o.seed = s;
          return load_road_warned(mm, o);
        };
        const std::vector<SweepCase> plan_cases = build_sweep_cases(plan);
        std::vector<SweepResult> results;
        {
          py::gil_scoped_release unlocked;
          results = run_sweep(plan_cases, opt);
        }
        return to_python(sweep_json(results, opt.impact.exposure_s));
      },
      py::arg("model"), py::arg("road"), py::arg("speed") = py::none(), py::arg("speeds") = py::none(),
      py::arg("vary") = py::none(), py::arg("cases") = py::none(), py::arg("road_classes") = py::none(),
      py::arg("seeds") = std::vector<std::uint64_t>{}, py::arg("set") = py::none(), py::arg("length") = kRoad.length,
      py::arg("dx") = kRoad.dx, py::arg("seed") = kRoad.seed, py::arg("tracks") = kRoad.tracks,
      py::arg("coherence") = kRoad.coherence, py::arg("track_width") = kRoad.track_width, py::arg("units") = kRoad.units,
      py::arg("strict") = kRoad.strict, py::arg("same_track") = kRoad.same_track,
      py::arg("add") = std::vector<std::string>{}, py::arg("exposure") = kImpact.exposure, py::arg("rate") = kImpact.rate,
      py::arg("solver") = kImpact.solver, py::arg("longitudinal") = kImpact.forward.longitudinal,
      py::arg("bsfc") = kImpact.forward.bsfc, py::arg("damage_exponent") = kImpact.report.damage_exponent,
      py::arg("sn_exponent") = kImpact.report.sn_exponent, py::arg("jobs") = 0,
      "`roughride sweep`: the impact report over cases (extra speeds, vary 'P=L1,L2', cases 'NAME:P=L', road "
      "classes, seeds), each against the nominal; the dict `sweep --json` prints.");
}

}  // namespace roughride::python
