#include "roughride/solve/simulate.hpp"
#include "exact.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>

#include "dopri5.hpp"
#include "run.hpp"
#include "roughride/error.hpp"
#include "roughride/solve/forces.hpp"
#include "roughride/solve/rig.hpp"
#include "roughride/model/statics.hpp"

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

using detail::check_state;
using detail::divergence_bound;
using detail::next_road_knot;
using detail::Recorder;

struct CvodeData {
  const Model* model;
  const RoadContact* contact;
  double speed;
  Workspace* ws;
  std::string last_error;
  // Between two stop times no tyre crosses a knot: evaluations in the first
  // half of the interval read the slope after its start, those in the second
  // half the slope before its end (the stop itself).
  double side_split = -std::numeric_limits<double>::infinity();
  const Excitation* excitation = nullptr;  // the applied forces, or none
};

// The applied forces at t into the workspace (nothing without any).
void excite(const Excitation& excitation, double t, Workspace& ws) {
  if (excitation.empty()) return;
  ws.external_active = true;
  excitation.generalized_force(t, ws.external_force);
}

int cvode_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* d = static_cast<CvodeData*>(user);
  d->ws->knot_side = t > d->side_split ? -1 : +1;
  if (d->excitation) excite(*d->excitation, t, *d->ws);
  compute_derivative(*d->model, *d->contact, d->speed, N_VGetArrayPointer(y), *d->ws, N_VGetArrayPointer(ydot));
  return 0;
}

// The analytic Jacobian from the laws' tangents (forces.hpp), instead of
// CVODE's dense finite differences (one rhs call per state per update).
int cvode_jacobian(sunrealtype t, N_Vector y, N_Vector, SUNMatrix jac, void* user, N_Vector, N_Vector, N_Vector) {
  auto* d = static_cast<CvodeData*>(user);
  d->ws->knot_side = t > d->side_split ? -1 : +1;
  compute_jacobian(*d->model, *d->contact, d->speed, N_VGetArrayPointer(y), *d->ws, SUNDenseMatrix_Data(jac));
  return 0;
}

void cvode_error(int code, const char* module, const char* function, char* msg, void* user) {
  static_cast<CvodeData*>(user)->last_error = fmt::format("{} in {}: {}", module, function, msg);
}

// RAII for the SUNDIALS objects of one run.
struct CvodeRun {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix a = nullptr;
  SUNLinearSolver ls = nullptr;
  void* mem = nullptr;
  ~CvodeRun() {
    if (mem) CVodeFree(&mem);
    if (ls) SUNLinSolFree(ls);
    if (a) SUNMatDestroy(a);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

void check_cvode(int flag, const char* what, const CvodeData& data) {
  if (flag < 0)
    throw NumericalError(fmt::format("implicit solver failed ({}: {}){}", what, CVodeGetReturnFlagName(flag),
                                     data.last_error.empty() ? "" : ": " + data.last_error));
}

// CVODE's counters of one run.
struct CvodeStatistics {
  long steps = 0, rhs_evaluations = 0, error_test_failures = 0, convergence_failures = 0;
  explicit CvodeStatistics(void* mem) {
    CVodeGetNumSteps(mem, &steps);
    CVodeGetNumRhsEvals(mem, &rhs_evaluations);
    CVodeGetNumErrTestFails(mem, &error_test_failures);
    CVodeGetNumNonlinSolvConvFails(mem, &convergence_failures);
  }
};

// A failed CVode call: what happened, where, and what to do instead.
[[noreturn]] void fail_cvode(int flag, void* mem, const CvodeData& data) {
  sunrealtype t = 0, h = 0;
  CVodeGetCurrentTime(mem, &t);
  CVodeGetCurrentStep(mem, &h);
  const CvodeStatistics stats(mem);
  const char* what = nullptr;
  switch (flag) {
    case CV_ERR_FAILURE: what = "the local error test failed repeatedly on one step"; break;
    case CV_CONV_FAILURE: what = "the Newton iteration failed to converge repeatedly on one step"; break;
    case CV_TOO_CLOSE: what = "the step size fell to the roundoff of t"; break;
    default: what = "the step could not be completed"; break;
  }
  throw NumericalError(fmt::format(
      "implicit solver (CVODE BDF) stopped at t = {:.6g} s with the step size down to {:.3g} s: {} ({}; {} steps, {} "
      "error-test and {} Newton convergence failures before it). The right-hand side is probably discontinuous there "
      "(a tyre lifting off or touching down, a stop or friction switching); --solver dopri5 steps through such "
      "points{}",
      t, h, what, CVodeGetReturnFlagName(flag), stats.steps, stats.error_test_failures, stats.convergence_failures,
      data.last_error.empty() ? "" : " [" + data.last_error + "]"));
}

}  // namespace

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

SimulationSummary run_simulation(const Model& model, const RoadProfile* road, const SimulationOptions& opt,
                                 const DetailedSampleSink& sink, bool sink_reads_workspace,
                                 const RoadContact* prebuilt) {
  if (opt.solver == SolverKind::automatic) {
    // Exact stepping where it applies, dopri5 otherwise (the same answer
    // within dopri5's tolerance, at a fraction of the cost).
    SimulationOptions resolved = opt;
    resolved.solver = opt.longitudinal == LongitudinalMode::constant && !opt.fixed_step && opt.forces.empty() &&
                              detail::exact_stepping_applies(model, nullptr) &&
                              !(opt.rig && road && rig_drives_ground_points(model, *road))
                          ? SolverKind::exact
                          : SolverKind::dopri5;
    return run_simulation(model, road, resolved, sink, sink_reads_workspace, prebuilt);
  }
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
  if (!(opt.rate > 0)) throw InputError("", 0, "--rate", "output rate must be positive");
  const double start = opt.start_distance;  // m along the profile at t = 0
  if (!(start >= 0) || !std::isfinite(start))
    throw InputError("", 0, "start_distance", "the start must be a distance >= 0 along the profile");
  if (start > 0 && (opt.rig || opt.longitudinal != LongitudinalMode::constant))
    throw InputError("", 0, "start_distance", "a run starts down the road at constant speed only");
  if (!(opt.rtol > 0) || !(opt.atol > 0)) throw InputError("", 0, "--rtol", "tolerances must be positive");
  if (road && (road->samples() == 0 || !(road->dx > 0))) throw InputError(road->source, 0, "", "the road profile is empty");

  SimulationSummary summary;
  summary.solver = solver_name(opt.solver);
  summary.channels = opt.channels;
  if (summary.channels.empty())
    for (std::size_t i = 0; i < model.channels.size(); ++i) summary.channels.push_back(int(i));

  RoadContact own_contact;
  if (!prebuilt) own_contact = opt.rig ? make_rig_contact(model, *road) : make_road_contact(model, road);
  const RoadContact& contact = prebuilt ? *prebuilt : own_contact;
  // The rate of the distance state: the speed, or on a rig its clock's 1.
  const double clock_rate = opt.rig ? 1.0 : opt.speed;
  const double bound = divergence_bound(contact);
  Workspace ws(model);
  sample_road(model, contact, opt.speed, start, ws);
  summary.initial_static = solve_static(model, ws.road_elevation, ws.element_base);
  const Excitation excitation(model, opt.forces);
  const StaticState& st = summary.initial_static;

  const double travel = opt.distance > 0 ? opt.distance : (road ? road->length() : 0.0);
  const double duration = opt.duration > 0 ? opt.duration : (travel - start) / clock_rate;
  if (!(duration > 0)) throw InputError("", 0, "--duration", "nothing to simulate: give a road or a duration");
  summary.duration = duration;

  const int n = model.dof();
  const int distance_index = model.state_size() - 1;
  Eigen::VectorXd y0 = Eigen::VectorXd::Zero(model.state_size());
  y0.head(n) = st.z;
  if (opt.initial_offset.size() == n) y0.head(n) += opt.initial_offset;
  y0.segment(2 * n, model.internal_states) = st.internal;
  y0[distance_index] = start;

  // Step limits. dopri5 ends a step on every road knot (it never steps over
  // a road feature, and never has a step rejected for the slope's jump), so
  // it needs no other limit; CVODE (which would restart at every stop) takes
  // the output interval as its largest step and resolves the input by its
  // error control.
  const double road_step = road && clock_rate > 0 ? road->dx / clock_rate : duration / 10.0;
  const double output_interval = 1.0 / opt.rate;
  const double max_step = opt.max_step > 0 ? opt.max_step : duration / 10.0;
  const double implicit_max_step =
      opt.max_step > 0 ? opt.max_step : std::min(std::max(road_step, output_interval), duration / 10.0);
  const std::size_t samples = std::size_t(std::floor(duration * opt.rate + 1e-9)) + 1;
  const auto output_time = [&](std::size_t k) { return std::min(double(k) / opt.rate, duration); };

  if (opt.longitudinal != LongitudinalMode::constant) {
    if (opt.solver == SolverKind::exact)
      throw InputError("", 0, "--solver", "exact stepping runs at constant speed: use dopri5 for a coastdown or cruise");
    detail::simulate_forward(model, contact, road, opt, y0, bound, sink, summary);
    return summary;
  }
  summary.longitudinal.v_initial = summary.longitudinal.v_final = opt.speed;
  summary.longitudinal.distance = opt.speed * duration;

  Recorder recorder(
      model, road,
      [&](double t, const double* y, Workspace& w, double* dydt) {
        excite(excitation, t, w);
        compute_derivative(model, contact, opt.speed, y, w, dydt);
      },
      model.state_size(), st, sink, summary);
  auto rhs = [&](double t, const double* y, double* dydt) {
    excite(excitation, t, ws);
    compute_derivative(model, contact, opt.speed, y, ws, dydt);
  };
  Eigen::VectorXd out(model.state_size());
  recorder.standing = opt.rig;
  recorder.record(0.0, y0.data());

  // dopri5 from (t_start, y_start), recording the outputs from index
  // k_first on: the default solver, and the exact solver's fallback. With
  // `leave`, it stops after the first output sample at which leave(t, y)
  // holds and returns that sample's time; otherwise it runs to the end.
  struct Dopri5Exit {
    bool left = false;
    double t = 0;
    std::size_t k_next = 0;
  };
  const std::function<bool(double, const Eigen::VectorXd&)> run_to_end;
  const auto run_dopri5 = [&](double t_start, const Eigen::VectorXd& y_start, std::size_t k_first,
                              const std::function<bool(double, const Eigen::VectorXd&)>& leave) {
    detail::Dopri5 integrator(model.state_size(), opt.rtol, opt.atol, max_step);
    integrator.start(rhs, t_start, y_start, duration);
    const double h_fixed = opt.step > 0 ? opt.step : std::min(road_step, max_step);
    Dopri5Exit exit;
    for (std::size_t k = k_first; k < samples; ++k) {
      const double tk = output_time(k);
      while (integrator.t() < tk * (1 - 1e-14) - 1e-15) {
        if (opt.fixed_step) {
          integrator.fixed_step(rhs, std::min(h_fixed, duration - integrator.t()));
        } else {
          // Steps end on road knots; their last stages read the slope
          // before the knot, the next step starts with the slope after it.
          const double knot = next_road_knot(model, contact, opt.speed, integrator.t(), integrator.y()[distance_index]);
          ws.knot_side = -1;
          const bool ok = integrator.step(rhs, knot);
          ws.knot_side = +1;
          if (!ok)
            throw NumericalError(fmt::format(
                "dopri5: step size underflow at t = {:.6g} s; the integration diverges or the model is too stiff "
                "(try --solver implicit)", integrator.t()));
          if (integrator.landed_on_barrier()) integrator.refresh_derivative(rhs);
        }
        check_state(integrator.y(), n, integrator.t(), bound);
      }
      integrator.interpolate(tk, out.data());
      recorder.record(tk, out.data());
      if (leave && k + 1 < samples && leave(tk, out)) {
        exit = {true, tk, k + 1};
        break;
      }
    }
    summary.steps += std::size_t(integrator.steps());
    summary.rejected_steps += std::size_t(integrator.rejected());
    summary.rhs_evaluations += std::size_t(integrator.evaluations());
    return exit;
  };

  switch (opt.solver) {
    case SolverKind::automatic:  // resolved above
    case SolverKind::dopri5:
      run_dopri5(0.0, y0, 1, run_to_end);
      break;
    case SolverKind::exact: {
      std::string why;
      if (!detail::exact_stepping_applies(model, &why))
        throw InputError("", 0, "--solver",
                         "exact stepping needs a model that is linear while its tyres touch the road: " + why +
                             " (use dopri5)");
      if (!contact.element_bases.empty())
        throw InputError("", 0, "--solver",
                         "exact stepping follows the tyres' inputs only, not a rig's driven ground points: use dopri5");
      detail::ExactStepper exact(model, opt.speed);
      const int N = exact.size();
      Eigen::VectorXd offset = Eigen::VectorXd::Zero(N);  // the flat-road static state of the linearisation
      offset.head(n) = model.static_state.z;
      offset.tail(model.internal_states) = model.static_state.internal;
      Eigen::VectorXd x = y0.head(N) - offset, xb(N), fa(N), fb(N), ga(N), gb(N), xk(N), r, rate, r_before, rate_before, yk = y0;
      const auto full_state = [&](const Eigen::VectorXd& xs, double t) {
        yk.head(N) = xs + offset;
        yk[distance_index] = start + clock_rate * t;
      };
      const auto road_at = [&](double t) {
        ws.knot_side = +1;  // the slope after a knot: the one the next step sees
        sample_road(model, contact, opt.speed, start + clock_rate * t, ws);
        r = ws.road_elevation;
        rate = ws.road_rate;
      };
      // Back to exact stepping once every tyre has pressed on the road for
      // a settling time at every output sample (a bouncing wheel would
      // otherwise hand over at each bounce): 50 ms, several periods of a
      // wheel hop.
      const double settle = 0.05;
      double contact_since = -1;
      const auto settled = [&](double tk, const Eigen::VectorXd& y) {
        road_at(tk);
        const bool touching = exact.in_contact(y.head(N) - offset, r, rate);
        if (!touching) {
          contact_since = -1;
          return false;
        }
        if (contact_since < 0) contact_since = tk;
        return tk - contact_since >= settle - 1e-12;
      };
      // Steps end on every knot (on a flat road, or past the profile's end,
      // on every output), so the input is linear within each; outputs
      // inside a step are the quintic Hermite interpolant of its two exact
      // ends (state, rate and acceleration of the linear system), whose
      // error is about (ω·h)⁶/46080 of the response at ω: for the truck at
      // 10 km/h over knots 5 cm (18 ms) apart, 3e-6 of the r.m.s. (the
      // cubic on state and rate, (ω·h)⁴/384, was 3e-4 there).
      // With a road the cap is a step and a half: the next knot, at most one
      // interval ahead of a tyre just short of a knot (within the knot rule's
      // 1e-6 of an interval), is always reached, so t never trails the knots.
      const double h_cap = road ? 1.5 * road_step : output_interval;
      // Channels from linear rows where the sink needs no workspace and the
      // run starts in contact (the t = 0 sample, recorded in full, gives the
      // constant column: every channel's static offset).
      road_at(0.0);
      const bool linear_outputs = !sink_reads_workspace && exact.in_contact(x, r, rate);
      const Eigen::Index m = Eigen::Index(model.tires.size()), nc = Eigen::Index(summary.channels.size());
      Eigen::MatrixXd outputs;
      Eigen::VectorXd output_input, output_values;
      if (linear_outputs) {
        outputs = exact.output_map(summary.channels);
        output_input.resize(N + 2 * m + 1);
        output_input << x, r, rate, 0.0;
        Eigen::VectorXd first(nc + m);
        first << Eigen::Map<const Eigen::VectorXd>(recorder.values().data(), nc), recorder.tire_loads();
        outputs.col(N + 2 * m) = first - outputs * output_input;
        output_input[N + 2 * m] = 1.0;
        output_values.resize(nc + m);
      }
      double t = 0, exact_time = 0;
      std::size_t k = 1;
      summary.exact_until = duration;
      while (k < samples) {
        road_at(t);
        exact.derivative(x, r, rate, fa);
        exact.second_derivative(fa, rate, ga);
        bool lifted = false;
        while (k < samples) {
          const double tb =
              std::min({next_road_knot(model, contact, opt.speed, t, start + clock_rate * t), t + h_cap, duration});
          const double h = tb - t;
          exact.step(h, x, r, rate);
          if (!exact.in_contact_after()) {
            lifted = true;  // a tyre leaves the linear regime in (t, tb]: dopri5 from t on
            break;
          }
          xb = exact.state_after();
          fb = exact.derivative_after();
          gb = exact.acceleration_after();
          // The road from the step's end on (at a knot, the slope after it:
          // what a sample there reads).
          rate_before = rate;
          r_before = r;
          road_at(tb);
          const double tb_low = tb * (1 - 1e-14) - 1e-15;
          for (; k < samples && output_time(k) <= tb * (1 + 1e-14) + 1e-15; ++k) {
            const double tk = output_time(k), u = std::clamp((tk - t) / h, 0.0, 1.0);
            const double u2 = u * u, u3 = u2 * u, u4 = u3 * u, u5 = u4 * u;
            const double h0 = 1 - 10 * u3 + 15 * u4 - 6 * u5, h1 = u - 6 * u3 + 8 * u4 - 3 * u5;
            const double h2 = 0.5 * (u2 - 3 * u3 + 3 * u4 - u5), h5 = 10 * u3 - 15 * u4 + 6 * u5;
            const double h4 = -4 * u3 + 7 * u4 - 3 * u5, h3 = 0.5 * (u3 - 2 * u4 + u5);
            xk = h0 * x + (h1 * h) * fa + (h2 * h * h) * ga + h5 * xb + (h4 * h) * fb + (h3 * h * h) * gb;
            full_state(xk, tk);
            check_state(yk, n, tk, bound);
            if (linear_outputs) {
              output_input.head(N) = xk;
              if (tk >= tb_low) {
                output_input.segment(N, m) = r;
                output_input.segment(N + m, m) = rate;
              } else {
                output_input.segment(N, m) = r_before + rate_before * (tk - t);
                output_input.segment(N + m, m) = rate_before;
              }
              output_values.noalias() = outputs * output_input;
              recorder.record_outputs(tk, start + clock_rate * tk, output_values.data(), output_values.data() + nc);
            } else {
              recorder.record(tk, yk.data());
            }
          }
          x.swap(xb);
          exact_time += h;
          t = tb;
          // The derivative at the step's end, with the next interval's slope.
          fa.swap(fb);
          ga.swap(gb);
          exact.add_rate_change(rate - rate_before, fa, ga);
          ++summary.steps;
        }
        if (!lifted) break;
        // Through the lift-off with dopri5 (it locates the contact changes
        // by its own steps), back to exact stepping once settled.
        if (summary.exact_handovers++ == 0) summary.exact_until = t;
        full_state(x, t);
        contact_since = -1;
        const Dopri5Exit back = run_dopri5(t, yk, k, settled);
        if (!back.left) break;
        t = back.t;
        k = back.k_next;
        x = out.head(N) - offset;
      }
      summary.solver = summary.exact_handovers > 0 ? "exact+dopri5" : "exact";
      summary.exact_share = std::min(1.0, exact_time / duration);
      break;
    }
    case SolverKind::rk4: {
      double h = opt.step;
      if (!(h > 0)) {
        const double interval = 1.0 / opt.rate;
        h = interval / std::ceil(interval / road_step - 1e-9);
      }
      detail::Rk4 integrator(model.state_size());
      integrator.start(rhs, 0.0, y0);
      long j = 0;
      for (std::size_t k = 1; k < samples; ++k) {
        const double tk = output_time(k);
        while (integrator.t() < tk * (1 - 1e-14) - 1e-15) {
          ++j;
          const double t_next = std::min(double(j) * h, duration);
          integrator.step(rhs, t_next - integrator.t());
          check_state(integrator.y(), n, integrator.t(), bound);
        }
        integrator.interpolate(tk, out.data());
        recorder.record(tk, out.data());
      }
      summary.steps = std::size_t(integrator.steps());
      summary.rhs_evaluations = std::size_t(integrator.evaluations());
      break;
    }
    case SolverKind::implicit: {
      CvodeData data{&model, &contact, opt.speed, &ws, {}};
      data.excitation = &excitation;
      CvodeRun run;
      if (SUNContext_Create(nullptr, &run.ctx) != 0) throw NumericalError("cannot create a SUNDIALS context");
      const sunindextype size = model.state_size();
      run.y = N_VNew_Serial(size, run.ctx);
      std::copy(y0.data(), y0.data() + size, N_VGetArrayPointer(run.y));
      run.mem = CVodeCreate(CV_BDF, run.ctx);
      if (!run.mem) throw NumericalError("cannot create the CVODE solver");
      CVodeSetErrHandlerFn(run.mem, cvode_error, &data);
      check_cvode(CVodeInit(run.mem, cvode_rhs, 0.0, run.y), "CVodeInit", data);
      check_cvode(CVodeSStolerances(run.mem, opt.rtol, opt.atol), "CVodeSStolerances", data);
      check_cvode(CVodeSetUserData(run.mem, &data), "CVodeSetUserData", data);
      run.a = SUNDenseMatrix(size, size, run.ctx);
      run.ls = SUNLinSol_Dense(run.y, run.a, run.ctx);
      check_cvode(CVodeSetLinearSolver(run.mem, run.ls, run.a), "CVodeSetLinearSolver", data);
      check_cvode(CVodeSetJacFn(run.mem, cvode_jacobian), "CVodeSetJacFn", data);
      check_cvode(CVodeSetMaxStep(run.mem, implicit_max_step), "CVodeSetMaxStep", data);
      check_cvode(CVodeSetStopTime(run.mem, duration), "CVodeSetStopTime", data);
      check_cvode(CVodeSetMaxNumSteps(run.mem, 100000000L), "CVodeSetMaxNumSteps", data);
      // Road knots are stop times: no BDF step spans a jump of the input's
      // slope, and the solver's history carries on across them (no
      // restart). Evaluations read the slope after the interval's first knot
      // and before its last (side_split). Where the right-hand side itself
      // jumps on a knot (a damped point tyre's load by c·Δslope·U; a wheel in
      // the air that touches down there switches on its slip force, whose
      // rate jumps by (C/σ)·v, ~1e5 N/s on a state near 0 N), the first step
      // after it, carrying the derivative from before the knot, fails its
      // error test down to steps of atol/jump (~1e-11 s), unless CVODE's
      // remedy comes first: cut the step (3 failures), lower the order one
      // failure at a time, and at order 1 reload the history from f(t, y) at
      // the step's start, the knot (hence the slope after it there). From
      // order q that reload comes at failure 3 + q; CVODE's default limit of
      // 7 failures per step stopped the run before it from order 4 or 5
      // (CV_ERR_FAILURE with h ~ 1e-9 s), hence 20.
      check_cvode(CVodeSetMaxErrTestFails(run.mem, 20), "CVodeSetMaxErrTestFails", data);
      sunrealtype t_reached = 0;
      double stop = -1;
      for (std::size_t k = 1; k < samples; ++k) {
        const double tk = output_time(k);
        while (t_reached < tk * (1 - 1e-14) - 1e-15) {
          if (stop <= t_reached) {
            stop = std::min(duration, next_road_knot(model, contact, opt.speed, t_reached,
                                                     N_VGetArrayPointer(run.y)[distance_index]));
            data.side_split = 0.5 * (t_reached + stop);
            check_cvode(CVodeSetStopTime(run.mem, stop), "CVodeSetStopTime", data);
          }
          const int flag = CVode(run.mem, tk, run.y, &t_reached, CV_NORMAL);
          if (flag < 0) fail_cvode(flag, run.mem, data);
          if (flag != CV_TSTOP_RETURN) break;
        }
        if (t_reached < tk * (1 - 1e-14) - 1e-15 || t_reached > tk * (1 + 1e-14) + 1e-15)
          check_cvode(CVodeGetDky(run.mem, tk, 0, run.y), "CVodeGetDky", data);
        Eigen::Map<const Eigen::VectorXd> yk(N_VGetArrayPointer(run.y), size);
        check_state(yk, n, tk, bound);
        recorder.record(tk, yk.data());
      }
      ws.knot_side = +1;
      const CvodeStatistics stats(run.mem);
      summary.steps = std::size_t(stats.steps);
      summary.rhs_evaluations = std::size_t(stats.rhs_evaluations);
      summary.rejected_steps = std::size_t(stats.error_test_failures + stats.convergence_failures);
      break;
    }
  }
  recorder.finish();
  return summary;
}

}  // namespace

}  // namespace roughride
