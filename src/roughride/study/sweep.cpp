// Running a sweep: serial preparation (models, roads), parallel impact runs.
#include "roughride/study/sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <map>
#include <memory>
#include <set>

#include "roughride/error.hpp"
#include "roughride/parallel.hpp"

namespace roughride {

std::vector<SweepFigure> headline_figures(const ImpactReport& r) {
  std::vector<SweepFigure> f;
  for (const auto& a : r.total.seat_axes) f.push_back({"aw_" + a.axis, a.aw});
  const ImpactFigures& t = r.total;
  for (const auto& [key, value] :
       {std::pair<const char*, double>{"av_health", t.av_health}, {"a8_av", t.a8_av}, {"a8", t.a8}, {"vdv", t.vdv},
        {"dlc", t.dlc}, {"lift_off_share", t.lift_off_share}, {"min_tire_load_N", t.min_tire_load},
        {"road_damage_factor", t.road_damage_factor}, {"energy_per_km_J", t.energy_per_km}})
    f.push_back({key, value});
  if (t.fuel_l_per_100km >= 0) {  // cruising: the fuel and the share the roughness costs
    f.push_back({"fuel_l_per_100km", t.fuel_l_per_100km});
    f.push_back({"fuel_roughness_l_per_100km", t.fuel_roughness_l_per_100km});
  }
  for (std::size_t i = 0; i < r.tracks.size() && i < t.iri.size(); ++i) f.push_back({"iri_" + r.tracks[i], t.iri[i]});
  return f;
}

std::vector<std::optional<double>> relative_changes(const std::vector<SweepFigure>& figures,
                                                    const std::vector<SweepFigure>& nominal) {
  std::vector<std::optional<double>> out;
  for (const auto& f : figures) {
    const auto it = std::find_if(nominal.begin(), nominal.end(), [&](const SweepFigure& n) { return n.key == f.key; });
    if (it == nominal.end() || it->value == 0)
      out.emplace_back(std::nullopt);
    else
      out.emplace_back((f.value - it->value) / it->value);
  }
  return out;
}

ParameterOverrides resolve_changes(const Model& nominal, const std::vector<ParameterChange>& changes,
                                   const std::string& change_origin) {
  ParameterOverrides out;
  for (const auto& c : changes) {
    const auto it = std::find_if(nominal.parameters.begin(), nominal.parameters.end(),
                                 [&](const auto& p) { return p.first == c.name; });
    if (it == nominal.parameters.end())
      throw InputError("", 0, change_origin,
                       fmt::format("model '{}' has no parameter '{}' (see `roughride model show {}`)", nominal.name,
                                   c.name, nominal.name));
    out.emplace_back(c.name, c.kind == ParameterChange::Kind::factor ? it->second * c.amount : c.amount);
  }
  return out;
}

namespace {

// The base overrides with the case's on top (a case's value wins over --set
// for the same parameter).
ParameterOverrides merge_overrides(const ParameterOverrides& base, const ParameterOverrides& changes) {
  ParameterOverrides out;
  for (const auto& b : base)
    if (std::none_of(changes.begin(), changes.end(), [&](const auto& c) { return c.first == b.first; }))
      out.push_back(b);
  out.insert(out.end(), changes.begin(), changes.end());
  return out;
}

// A case's failure, rethrown with the case named (same error type, so the
// CLI's exit status stays 2 for bad input and 1 for numerical trouble).
[[noreturn]] void rethrow_for_case(std::exception_ptr e, const std::string& name) {
  try {
    std::rethrow_exception(e);
  } catch (const InputError& x) {
    throw InputError(x.file(), x.line(), x.field(), fmt::format("sweep case '{}': {}", name, x.detail()));
  } catch (const NumericalError& x) {
    throw NumericalError(fmt::format("sweep case '{}': {}", name, x.what()));
  } catch (const std::exception& x) {
    throw std::runtime_error(fmt::format("sweep case '{}': {}", name, x.what()));
  }
}

struct PreparedCase {
  Model model;
  std::shared_ptr<const RoadProfile> road;
  SimulationOptions simulation;
};

}  // namespace

std::vector<SweepResult> run_sweep(const std::vector<SweepCase>& cases, const SweepOptions& options) {
  if (cases.empty()) throw InputError("sweep: no cases to run");
  if (!options.load_road) throw InputError("sweep: no road loader given");
  std::set<std::string> names;
  for (const auto& c : cases)
    if (!names.insert(c.name).second)
      throw InputError("", 0, c.origin, fmt::format("two sweep cases are named '{}'", c.name));

  // Serial part: every model parsed and compiled, every distinct road built
  // once. The nominal model gives the values that factors scale.
  std::vector<SweepResult> results(cases.size());
  std::vector<PreparedCase> prepared;
  prepared.reserve(cases.size());
  std::map<std::pair<std::string, std::uint64_t>, std::shared_ptr<const RoadProfile>> roads;
  std::optional<Model> nominal;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const SweepCase& c = cases[i];
    results[i].spec = c;
    try {
      if (!nominal) nominal = load_model(options.model, options.base);
      results[i].parameters = resolve_changes(*nominal, c.changes, c.origin);
      for (const auto& [name, value] : results[i].parameters)
        for (const auto& [pname, pvalue] : nominal->parameters)
          if (pname == name) results[i].nominal_parameters.emplace_back(name, pvalue);
      Model m = results[i].parameters.empty() ? *nominal
                                              : load_model(options.model, merge_overrides(options.base, results[i].parameters));
      auto& road = roads[{c.road, c.seed}];
      if (!road) road = std::make_shared<const RoadProfile>(options.load_road(m, c.road, c.seed));
      SimulationOptions sim = options.simulation;
      sim.speed = c.speed;
      prepared.push_back({std::move(m), road, sim});
    } catch (...) {
      rethrow_for_case(std::current_exception(), c.name);
    }
  }

  // Parallel part: a pool of workers takes the next case index; each result
  // is written to its own slot.
  ImpactOptions impact = options.impact;
  impact.segment_length = 0;
  impact.progress = nullptr;
  const std::size_t jobs = detail::worker_count(cases.size(), options.jobs);
  // Cases are the parallel unit when there are several workers; a single
  // worker lets each impact run use a second thread for its accumulations.
  impact.jobs = jobs > 1 ? 1 : options.jobs;
  std::atomic<std::size_t> done{0};
  const std::vector<std::exception_ptr> errors = detail::parallel_for(cases.size(), jobs, [&](std::size_t i) {
    std::exception_ptr error;
    try {
      const PreparedCase& p = prepared[i];
      results[i].report = assess_impact(p.model, *p.road, p.simulation, impact);
      results[i].figures = headline_figures(results[i].report);
    } catch (...) {
      error = std::current_exception();
    }
    if (options.progress) options.progress(done.fetch_add(1) + 1, cases.size());
    if (error) std::rethrow_exception(error);
  });
  for (std::size_t i = 0; i < cases.size(); ++i)
    if (errors[i]) rethrow_for_case(errors[i], cases[i].name);

  for (auto& r : results) r.change = relative_changes(r.figures, results.front().figures);
  return results;
}

}  // namespace roughride
