#include "roughride/solve/simulate.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "exact.hpp"
#include "roughride/error.hpp"
#include "roughride/limits.hpp"
#include "roughride/model/statics.hpp"
#include "roughride/solve/forces.hpp"
#include "roughride/solve/rig.hpp"
#include "run.hpp"
#include "stepping.hpp"

namespace roughride {

SolverKind parse_solver(const std::string& name) {
  if (name == "dopri5" || name == "ode45") return SolverKind::dopri5;
  if (name == "rk4") return SolverKind::rk4;
  if (name == "implicit" || name == "bdf" || name == "cvode") return SolverKind::implicit;
  if (name == "exact") return SolverKind::exact;
  if (name == "auto") return SolverKind::automatic;
  throw InputError("", 0, "--solver", fmt::format("unknown solver '{}' (auto, dopri5, rk4, implicit, exact)", name));
}

LongitudinalMode parse_longitudinal(const std::string& name) {
  if (name == "constant") return LongitudinalMode::constant;
  if (name == "coastdown") return LongitudinalMode::coastdown;
  if (name == "cruise") return LongitudinalMode::cruise;
  if (name == "drive") return LongitudinalMode::drive;
  throw InputError("", 0, "--longitudinal",
                   fmt::format("unknown longitudinal mode '{}' (constant, coastdown, cruise, drive)", name));
}

const char* longitudinal_name(LongitudinalMode mode) {
  switch (mode) {
    case LongitudinalMode::coastdown: return "coastdown";
    case LongitudinalMode::cruise: return "cruise";
    case LongitudinalMode::drive: return "drive";
    case LongitudinalMode::constant: break;
  }
  return "constant";
}

const char* solver_name(SolverKind kind) {
  switch (kind) {
    case SolverKind::dopri5: return "dopri5";
    case SolverKind::rk4: return "rk4";
    case SolverKind::implicit: return "implicit";
    case SolverKind::exact: return "exact";
    case SolverKind::automatic: return "auto";
  }
  return "?";
}

namespace {

// The run. `sink_reads_workspace`: whether the sink reads the workspace (a
// detailed sink) or only the channel values, which lets exact stepping
// report its channels from linear rows instead of a full force evaluation.
// `prebuilt`: the run's contact, made by the caller; nullptr: made here.
SimulationSummary run_simulation(const Model& model, const RoadProfile* road, const SimulationOptions& opt,
                                 const DetailedSampleSink& sink, bool sink_reads_workspace,
                                 const RoadContact* prebuilt = nullptr);

void check_contact_matches(const RoadContact& contact, const SimulationOptions& options) {
  if (contact.rig != options.rig)
    throw InputError("", 0, "--rig",
                     contact.rig ? "a rig's contact given to a run on a road" : "a road's contact given to a rig run");
}

}  // namespace

StaticState initial_static_state(const Model& model, const RoadProfile* road, const SimulationOptions& options) {
  if (options.rig && !road) throw InputError("", 0, "--rig", "a rig run needs the actuators' displacement histories");
  return initial_static_state(model, options.rig ? make_rig_contact(model, *road) : make_road_contact(model, road),
                              options);
}

StaticState initial_static_state(const Model& model, const RoadContact& contact, const SimulationOptions& options) {
  check_contact_matches(contact, options);
  Workspace ws(model);
  sample_road(model, contact, options.speed, options.start_distance, ws);
  return solve_static(model, ws.road_elevation, ws.element_base);
}

SimulationSummary simulate(const Model& model, const RoadProfile* road, const SimulationOptions& opt,
                           const SampleSink& sink) {
  if (!sink) return run_simulation(model, road, opt, {}, false);
  return run_simulation(model, road, opt,
                        [&sink](double t, double x, std::span<const double> v, const Workspace&) { sink(t, x, v); },
                        false);
}

SimulationSummary simulate_detailed(const Model& model, const RoadProfile* road, const SimulationOptions& opt,
                                    const DetailedSampleSink& sink) {
  return run_simulation(model, road, opt, sink, true);
}

SimulationSummary simulate_detailed(const Model& model, const RoadContact& contact, const SimulationOptions& opt,
                                    const DetailedSampleSink& sink) {
  check_contact_matches(contact, opt);
  return run_simulation(model, contact.road, opt, sink, true, &contact);
}

namespace {

// The solver `auto` resolves to: exact stepping where it applies, dopri5
// otherwise (the same answer within dopri5's tolerance, at a fraction of the
// cost).
SolverKind resolved_solver(const Model& model, const RoadProfile* road, const SimulationOptions& opt) {
  if (opt.solver != SolverKind::automatic) return opt.solver;
  return opt.longitudinal == LongitudinalMode::constant && !opt.fixed_step && opt.forces.empty() &&
                 detail::exact_stepping_applies(model, nullptr) &&
                 !(opt.rig && road && rig_drives_ground_points(model, *road))
             ? SolverKind::exact
             : SolverKind::dopri5;
}

// Every option a run reads, checked before anything is built.
void check_run_options(const RoadProfile* road, const SimulationOptions& opt) {
  if (opt.rig) {
    if (!road) throw InputError("", 0, "--rig", "a rig run needs the actuators' displacement histories");
    if (opt.speed != 0) throw InputError("", 0, "--speed", "a vehicle on a rig stands still: no speed");
    if (opt.longitudinal != LongitudinalMode::constant)
      throw InputError("", 0, "--longitudinal", "a vehicle on a rig stands still: no longitudinal motion");
  } else if (!(opt.speed > 0) && !(opt.speed == 0 && !opt.forces.empty())) {
    throw InputError("", 0, "--speed",
                     opt.forces.empty() ? "speed must be positive"
                                        : "speed must be positive, or 0 for a standing vehicle under the force inputs");
  }
  if (!opt.forces.empty()) {
    if (opt.longitudinal != LongitudinalMode::constant)
      throw InputError("", 0, "--force", "force inputs act at constant speed (or on a standing vehicle), not in a " +
                                             std::string(longitudinal_name(opt.longitudinal)));
    if (opt.solver == SolverKind::exact)
      throw InputError("", 0, "--solver", "exact stepping follows the road's input only, not force inputs: use dopri5");
    if (opt.speed == 0 && !opt.rig && !(opt.duration > 0))
      throw InputError("", 0, "--duration", "a standing vehicle (speed 0) under force inputs needs a duration");
  }
  if (opt.longitudinal != LongitudinalMode::constant && opt.solver == SolverKind::exact)
    throw InputError("", 0, "--solver", "exact stepping runs at constant speed: use dopri5 for a coastdown or cruise");
  if (!(opt.rate > 0)) throw InputError("", 0, "--rate", "output rate must be positive");
  if (!(opt.distance >= 0 && opt.distance <= kMaxDistance))
    throw InputError("", 0, "--distance",
                     fmt::format("{:g} m is not a distance to travel: at least 0 and at most {:g} m", opt.distance,
                                 kMaxDistance));
  if (!(opt.duration >= 0 && std::isfinite(opt.duration)))
    throw InputError("", 0, "--duration", fmt::format("{:g} s is not a duration", opt.duration));
  const double start = opt.start_distance;  // m along the profile at t = 0
  if (!(start >= 0) || !std::isfinite(start))
    throw InputError("", 0, "start_distance", "the start must be a distance >= 0 along the profile");
  if (start > 0 && (opt.rig || opt.longitudinal != LongitudinalMode::constant))
    throw InputError("", 0, "start_distance", "a run starts down the road at constant speed only");
  if (!(opt.rtol > 0) || !(opt.atol > 0)) throw InputError("", 0, "--rtol", "tolerances must be positive");
  if (road && (road->samples() == 0 || !(road->dx > 0))) throw InputError(road->source, 0, "", "the road profile is empty");
}

// The run: the options checked, the contact and statics built, the t = 0
// sample recorded, then the integrator's loop (stepping.hpp) or, when the
// speed is a state, the forward-motion loop (simulate_forward.cpp).
SimulationSummary run_simulation(const Model& model, const RoadProfile* road, const SimulationOptions& options,
                                 const DetailedSampleSink& sink, bool sink_reads_workspace,
                                 const RoadContact* prebuilt) {
  SimulationOptions opt = options;
  opt.solver = resolved_solver(model, road, options);
  check_run_options(road, opt);

  SimulationSummary summary;
  summary.solver = solver_name(opt.solver);
  summary.channels = opt.channels;
  if (summary.channels.empty())
    for (std::size_t i = 0; i < model.channels.size(); ++i) summary.channels.push_back(int(i));

  RoadContact own_contact;
  if (!prebuilt) own_contact = opt.rig ? make_rig_contact(model, *road) : make_road_contact(model, road);
  const RoadContact& contact = prebuilt ? *prebuilt : own_contact;
  const double start = opt.start_distance;
  // The rate of the distance state: the speed, or on a rig its clock's 1.
  const double clock_rate = opt.rig ? 1.0 : opt.speed;
  const double bound = detail::divergence_bound(contact);
  Workspace ws(model);
  sample_road(model, contact, opt.speed, start, ws);
  summary.initial_static = solve_static(model, ws.road_elevation, ws.element_base);
  const Excitation excitation(model, opt.forces);
  const StaticState& st = summary.initial_static;

  const double travel = opt.distance > 0 ? opt.distance : (road ? road->length() : 0.0);
  const double duration = opt.duration > 0 ? opt.duration : (travel - start) / clock_rate;
  if (!(duration > 0)) throw InputError("", 0, "--duration", "nothing to simulate: give a road or a duration");
  // The output the run would write, bounded before anything runs.
  check_sample_count(std::floor(duration * opt.rate) + 1,
                     fmt::format("{:g} s of output at {:g} Hz", duration, opt.rate), "", 0,
                     opt.duration > 0 ? "--duration" : opt.rig ? "--rig" : "--rate");
  summary.duration = duration;

  const int n = model.dof();
  Eigen::VectorXd y0 = Eigen::VectorXd::Zero(model.state_size());
  y0.head(n) = st.z;
  if (opt.initial_offset.size() == n) y0.head(n) += opt.initial_offset;
  y0.segment(2 * n, model.internal_states) = st.internal;
  y0[model.state_size() - 1] = start;

  if (opt.longitudinal != LongitudinalMode::constant) {
    detail::simulate_forward(model, contact, road, opt, y0, bound, sink, summary);
    return summary;
  }
  summary.longitudinal.v_initial = summary.longitudinal.v_final = opt.speed;
  summary.longitudinal.distance = opt.speed * duration;

  detail::Recorder recorder(
      model, road,
      [&](double t, const double* y, Workspace& w, double* dydt) {
        detail::excite(excitation, t, w);
        compute_derivative(model, contact, opt.speed, y, w, dydt);
      },
      model.state_size(), st, sink, summary);
  recorder.standing = opt.rig;
  recorder.record(0.0, y0.data());

  detail::ConstantSpeedRun run(model, contact, road, opt, excitation, ws, recorder, summary, sink_reads_workspace);
  run.y0 = std::move(y0);
  run.start = start;
  run.clock_rate = clock_rate;
  run.duration = duration;
  run.bound = bound;
  run.distance_index = model.state_size() - 1;
  run.samples = std::size_t(std::floor(duration * opt.rate + 1e-9)) + 1;
  // Step limits. dopri5 ends a step on every road knot, so it needs no other
  // limit; CVODE (which would restart at every stop) takes the output
  // interval as its largest step and resolves the input by its error control.
  run.road_step = road && clock_rate > 0 ? road->dx / clock_rate : duration / 10.0;
  run.max_step = opt.max_step > 0 ? opt.max_step : duration / 10.0;
  run.implicit_max_step =
      opt.max_step > 0 ? opt.max_step : std::min(std::max(run.road_step, 1.0 / opt.rate), duration / 10.0);
  switch (opt.solver) {
    case SolverKind::automatic:  // resolved above
    case SolverKind::dopri5: detail::step_dopri5(run, 0.0, run.y0, 1); break;
    case SolverKind::exact: detail::step_exact(run); break;
    case SolverKind::rk4: detail::step_rk4(run); break;
    case SolverKind::implicit: detail::step_implicit(run); break;
  }
  recorder.finish();
  return summary;
}

}  // namespace

}  // namespace roughride
