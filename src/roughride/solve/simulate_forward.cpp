#include <cvode/cvode.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <functional>
#include <limits>

#include "dopri5.hpp"
#include "forward.hpp"
#include "roughride/error.hpp"
#include "run.hpp"

namespace roughride::detail {
namespace {

// CVODE (BDF, Newton with a dense difference-quotient Jacobian: the forward
// motion's rows are not in compute_jacobian) one step at a time, with the
// interface the forward loop uses: steps that stop on a barrier (a road
// knot, a drive sample), dense output over the last step (CVodeGetDky).
// Between a step's start and its barrier evaluations in the first half read
// the slope after the start's knot, those in the second half the slope
// before the barrier's (as the constant-speed run's side_split).
class CvodeStepper {
 public:
  using Rhs = std::function<void(const double* y, double* dydt, int side)>;
  CvodeStepper(int n, double rtol, double atol, double max_step, Rhs rhs) : n_(n), rhs_(std::move(rhs)), y_(n) {
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw NumericalError("cannot create a SUNDIALS context");
    v_ = N_VNew_Serial(n, ctx_);
    tmp_ = N_VNew_Serial(n, ctx_);
    mem_ = CVodeCreate(CV_BDF, ctx_);
    if (!mem_) throw NumericalError("cannot create the CVODE solver");
    CVodeSetErrHandlerFn(mem_, [](int, const char* m, const char* f, char* msg, void* u) {
      static_cast<CvodeStepper*>(u)->error_ = fmt::format("{} in {}: {}", m, f, msg);
    }, this);
    rtol_ = rtol, atol_ = atol, max_step_ = max_step;
  }
  ~CvodeStepper() {
    if (mem_) CVodeFree(&mem_);
    if (ls_) SUNLinSolFree(ls_);
    if (a_) SUNMatDestroy(a_);
    if (tmp_) N_VDestroy(tmp_);
    if (v_) N_VDestroy(v_);
    if (ctx_) SUNContext_Free(&ctx_);
  }
  CvodeStepper(const CvodeStepper&) = delete;
  CvodeStepper& operator=(const CvodeStepper&) = delete;

  void start(double t0, const Eigen::VectorXd& y0, double t_end) {
    t_ = t0, t_end_ = t_end, y_ = y0;
    std::copy(y0.data(), y0.data() + n_, N_VGetArrayPointer(v_));
    check(CVodeInit(mem_, &CvodeStepper::f, t0, v_), "CVodeInit");
    check(CVodeSStolerances(mem_, rtol_, atol_), "CVodeSStolerances");
    check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
    a_ = SUNDenseMatrix(n_, n_, ctx_);
    ls_ = SUNLinSol_Dense(v_, a_, ctx_);
    check(CVodeSetLinearSolver(mem_, ls_, a_), "CVodeSetLinearSolver");
    check(CVodeSetMaxStep(mem_, max_step_), "CVodeSetMaxStep");
    check(CVodeSetMaxNumSteps(mem_, 100000000L), "CVodeSetMaxNumSteps");
    // As at constant speed (simulate.cpp): a jump of the right-hand side on
    // a knot is resolved by CVODE's order reduction, which needs more than
    // its default 7 error-test failures on one step.
    check(CVodeSetMaxErrTestFails(mem_, 20), "CVodeSetMaxErrTestFails");
  }
  // One step, stopping at `barrier` if it would pass it.
  bool step(double barrier) {
    const double stop = std::min(barrier, t_end_);
    if (stop != stop_) {
      check(CVodeSetStopTime(mem_, stop), "CVodeSetStopTime");
      stop_ = stop;
      split_ = 0.5 * (t_ + stop);
    }
    sunrealtype reached = t_;
    const int flag = CVode(mem_, t_end_, v_, &reached, CV_ONE_STEP);
    if (flag < 0)
      throw NumericalError(fmt::format("implicit solver (CVODE BDF) stopped at t = {:.6g} s ({}){}; --solver dopri5 "
                                       "steps through discontinuities", t_, CVodeGetReturnFlagName(flag),
                                       error_.empty() ? "" : ": " + error_));
    t_ = reached;
    std::copy(N_VGetArrayPointer(v_), N_VGetArrayPointer(v_) + n_, y_.data());
    return true;
  }
  void interpolate(double t, double* out) {
    check(CVodeGetDky(mem_, std::clamp(t, t_prev(), t_), 0, tmp_), "CVodeGetDky");
    std::copy(N_VGetArrayPointer(tmp_), N_VGetArrayPointer(tmp_) + n_, out);
  }
  double t() const { return t_; }
  const Eigen::VectorXd& y() const { return y_; }
  long counter(int (*get)(void*, long*)) const {
    long v = 0;
    get(mem_, &v);
    return v;
  }

 private:
  static int f(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* s = static_cast<CvodeStepper*>(user);
    s->rhs_(N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), t > s->split_ ? -1 : +1);
    return 0;
  }
  double t_prev() const {
    sunrealtype h = 0;
    CVodeGetLastStep(mem_, &h);
    return t_ - h;
  }
  void check(int flag, const char* what) const {
    if (flag < 0)
      throw NumericalError(fmt::format("implicit solver failed ({}: {}){}", what, CVodeGetReturnFlagName(flag),
                                       error_.empty() ? "" : ": " + error_));
  }
  int n_;
  Rhs rhs_;
  Eigen::VectorXd y_;
  double rtol_ = 0, atol_ = 0, max_step_ = 0, t_ = 0, t_end_ = 0;
  double stop_ = std::numeric_limits<double>::quiet_NaN(), split_ = -std::numeric_limits<double>::infinity();
  std::string error_;
  SUNContext ctx_ = nullptr;
  N_Vector v_ = nullptr, tmp_ = nullptr;
  SUNMatrix a_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  void* mem_ = nullptr;
};

// The cruise control's set speed and gains, or the drive history, of a run
// (neither in a coastdown), checked against the model.
void forward_inputs(const Model& model, const SimulationOptions& opt, ForwardMotion::Cruise& cruise,
                    ForwardMotion::Drive& drive) {
  if (opt.longitudinal == LongitudinalMode::cruise) {
    const double m_eff = model.total_mass + model.road_load.rotating_mass;
    cruise = {true, opt.speed, m_eff / 2.0, m_eff / 20.0};
  }
  if (opt.longitudinal == LongitudinalMode::drive) {
    if (opt.drive.at.empty())
      throw InputError("", 0, "--drive", "the drive mode needs a drive history (--drive FILE: t or x, and force, torque or power)");
    validate_drive_history(opt.drive);
    if (opt.drive.quantity == DriveHistory::Quantity::torque && !(model.road_load.drive_radius > 0))
      throw InputError(model.source, 0, "road_load.drive_radius",
                       fmt::format("model '{}': a torque history needs the driven tyres' rolling radius, "
                                   "road_load.drive_radius (m), to turn it into a force at the wheels",
                                   model.name));
    drive = {&opt.drive, model.road_load.drive_radius, opt.stop_speed};
  }
}

// The energy account of the forward motion (simulate.hpp LongitudinalSummary)
// between the run's first state y0 and its last y1 (at t_end, s):
// E_kg from the speed's change, and its causes from the work states.
// `deviation`: cruise's largest |v − v_set| (m/s), 0 otherwise.
void energy_account(const Model& model, const ForwardMotion& forward, const SimulationOptions& opt,
                    const Eigen::VectorXd& y0, const Eigen::VectorXd& y1, double t_end, double deviation,
                    LongitudinalSummary& L) {
  const int n = model.dof(), distance_index = model.state_size() - 1, v_index = forward.speed_index();
  const bool driven = opt.longitudinal == LongitudinalMode::drive;
  L.mode = opt.longitudinal;
  L.v_initial = opt.speed;
  L.v_final = forward.speed(y1.data());
  L.distance = y1[distance_index];
  L.effective_mass = forward.effective_mass();
  L.stopped = L.v_final < opt.stop_speed;
  // (v0² − v²)/2 = −(v − v0)·(v + v0)/2, from the state's change itself.
  L.e_kg = -0.5 * y1[v_index] * (L.v_initial + L.v_final);
  Workspace w0(model), w1(model);
  Eigen::VectorXd scratch(forward.state_size());
  forward.derivative(y0.data(), w0, scratch.data());
  forward.derivative(y1.data(), w1, scratch.data());
  const double m = L.effective_mass;
  const auto potential = [&](const Eigen::VectorXd& y) { return -model.gravity_force.dot(y.head(n)); };
  const auto vibration = [&](const Eigen::VectorXd& y, const Workspace& w) {
    return forward.vibration_kinetic_energy(y.data()) + stored_energy(model, w);
  };
  using W = ForwardMotion::Work;
  L.causes = {{"aero", y1[forward.work_index(W::aero)] / m},
              {"rolling", y1[forward.work_index(W::rolling)] / m},
              {"driveline", y1[forward.work_index(W::driveline)] / m},
              {"grade", (potential(y1) - potential(y0)) / m},
              {"vibration", (vibration(y1, w1) - vibration(y0, w0)) / m},
              {"dampers", y1[forward.work_index(W::dampers)] / m},
              {"tires", y1[forward.work_index(W::tires)] / m},
              {"friction", y1[forward.work_index(W::friction)] / m},
              {"drive", -y1[forward.work_index(W::drive)] / m},
              {"enveloping", y1[forward.work_index(W::enveloping)] / m}};
  if (opt.longitudinal == LongitudinalMode::cruise || driven) {
    L.drive_energy = y1[forward.work_index(W::drive)];
    L.drive_power_mean = t_end > 0 ? L.drive_energy / t_end : 0.0;
    L.drive_force_mean = L.distance > 0 ? L.drive_energy / L.distance : 0.0;
    L.speed_deviation_max = deviation;
    // A drive history's fuel: its positive work only (braking wins none back);
    // cruise's: its net work, none when that is negative.
    L.traction_energy = driven ? y1[forward.traction_index()] : std::max(L.drive_energy, 0.0);
    L.fuel_l_per_100km = L.distance > 0 ? fuel_litres(L.traction_energy, opt) * 1e5 / L.distance : 0.0;
  }
  double sum = 0;
  for (const auto& c : L.causes) sum += c.second;
  L.residual = L.e_kg - sum;
}

}  // namespace

// A run whose speed is a state (forward.hpp): coastdown, cruise or a drive
// history, from opt.speed until the front tyre has covered the road (or
// opt.distance), the vehicle has slowed below opt.stop_speed, or
// opt.duration has passed. dopri5 or rk4; no steps end on
// road knots (their times depend on the speed to come), so dopri5's step is
// held to one road interval at the initial speed and its error control
// resolves the slope's jumps.
void simulate_forward(const Model& model, const RoadContact& contact, const RoadProfile* road,
                      const SimulationOptions& opt, const Eigen::VectorXd& y_static, double bound,
                      const DetailedSampleSink& sink, SimulationSummary& summary) {
  if (!road && !(opt.duration > 0) && !(opt.distance > 0))
    throw InputError("", 0, "--duration", "nothing to simulate: give a road, a distance or a duration");
  detail::ForwardMotion::Cruise cruise;
  detail::ForwardMotion::Drive drive;
  forward_inputs(model, opt, cruise, drive);
  const bool driven = opt.longitudinal == LongitudinalMode::drive;
  const detail::ForwardMotion forward(model, contact, opt.wind, opt.speed, cruise, drive);
  const int size = forward.state_size(), n = model.dof();
  const int distance_index = model.state_size() - 1, v_index = forward.speed_index();
  Eigen::VectorXd y0 = Eigen::VectorXd::Zero(size);
  y0.head(model.state_size()) = y_static;
  if (cruise.active) y0[forward.integral_index()] = forward.balanced_integral(summary.initial_static.tire_load);
  const double travel = opt.distance > 0 ? opt.distance : (road ? road->length() : 0.0);
  // Without a duration: long enough to stop from the initial speed against
  // any plausible loss (it ends at the road's end or on stopping anyway).
  const double t_max = opt.duration > 0 ? opt.duration : 60.0 + 50.0 * std::max(travel, 1.0) / opt.speed;
  const double road_step = road ? road->dx / opt.speed : t_max / 1000.0;

  Workspace ws(model);
  auto rhs = [&](double, const double* y, double* dydt) { forward.derivative(y, ws, dydt); };
  Recorder recorder(
      model, road, [&](double, const double* y, Workspace& w, double* dydt) { forward.derivative(y, w, dydt); }, size,
      summary.initial_static, sink, summary);
  recorder.record(0.0, y0.data());

  // Where the run ends within the last step [t0, t1]: the instant the front
  // tyre reaches `travel` or the speed falls to the stop speed (bisection on
  // the step's dense output), else t1.
  Eigen::VectorXd out(size);
  auto finished = [&](const double* y) {
    return (travel > 0 && y[distance_index] >= travel) || forward.speed(y) < opt.stop_speed;
  };
  auto end_in_step = [&](auto& integrator, double t0, double t1) {
    double lo = t0, hi = t1;
    for (int i = 0; i < 100 && hi - lo > 1e-12 * std::max(1.0, hi); ++i) {
      const double mid = 0.5 * (lo + hi);
      integrator.interpolate(mid, out.data());
      (finished(out.data()) ? hi : lo) = mid;
    }
    return hi;
  };
  std::size_t k = 1;
  double t_end = t_max;
  double deviation = 0;  // cruise: the largest |v − v_set| at step ends
  auto advance = [&](auto& integrator, auto&& step) {
    while (integrator.t() < t_max * (1 - 1e-14)) {
      const double t0 = integrator.t();
      step();
      check_state(integrator.y(), n, integrator.t(), bound);
      deviation = std::max(deviation, std::abs(integrator.y()[v_index]));
      const bool done = finished(integrator.y().data());
      const double t1 = done ? end_in_step(integrator, t0, integrator.t()) : integrator.t();
      for (; double(k) / opt.rate <= t1 * (1 + 1e-14); ++k) {
        integrator.interpolate(double(k) / opt.rate, out.data());
        recorder.record(double(k) / opt.rate, out.data());
      }
      if (done) {
        t_end = t1;
        break;
      }
    }
    if (t_end == t_max) t_end = integrator.t();
    integrator.interpolate(t_end, out.data());
    if (std::abs(double(k - 1) / opt.rate - t_end) > 1e-12 * std::max(1.0, t_end)) recorder.record(t_end, out.data());
  };
  // As at constant speed, steps end on the next road knot, its time
  // predicted from the speed and deceleration at the step's start (a point
  // tyre's −N·slope makes v̇ jump there); a step that falls short leaves a
  // sliver that the next step closes. ws holds the last evaluation.
  auto next_barrier = [&](double t_now, const double* y) {
    const double gap = next_road_knot(model, contact, 1.0, 0.0, y[distance_index]);
    const double v = forward.speed(y), a = ws.forward_acceleration;
    const auto arrival = [&](double ahead) {  // when the front tyre has covered `ahead` m more
      return std::isfinite(ahead) ? t_now + 2 * ahead / (v + std::sqrt(std::max(v * v + 2 * a * ahead, 0.0)))
                                  : std::numeric_limits<double>::infinity();
    };
    double knot = arrival(gap);
    // A drive history's samples, where its slope changes, end steps too.
    if (driven) {
      const double ahead = forward.next_drive_sample(y);
      knot = std::min(knot, forward.drive_by_time() ? t_now + ahead : arrival(ahead));
    }
    return knot;
  };
  if (opt.solver == SolverKind::dopri5) {
    // At most a third of a road interval (at the initial speed) per step:
    // with one step per interval the forward speed, whose rate jumps at
    // every knot by N·Δslope/M, drifts by more than the error estimate sees
    // (E_kg 1.4 % off on a 3 m sine at 60 km/h, closing to 0.006 % at a
    // third; docs/engine.md "Forward motion").
    const double max_step = opt.max_step > 0 ? opt.max_step : road_step / 3.0;
    detail::Dopri5 integrator(size, opt.rtol, opt.atol, max_step);
    integrator.start(rhs, 0.0, y0, t_max);
    advance(integrator, [&] {
      const double knot = next_barrier(integrator.t(), integrator.y().data());
      ws.knot_side = -1;
      const bool ok = integrator.step(rhs, knot);
      ws.knot_side = +1;
      if (!ok)
        throw NumericalError(fmt::format("dopri5: step size underflow at t = {:.6g} s; the integration diverges or "
                                         "the model is too stiff", integrator.t()));
      // A step ending on a knot, shortened to it or not (the step limit can
      // end a step within the knot tolerance of it), starts the next one with
      // the derivative on the knot's far side, not its last stage's.
      if (integrator.landed_on_barrier() || on_road_knot(model, contact, integrator.y()[distance_index]))
        integrator.refresh_derivative(rhs);
    });
    summary.steps = std::size_t(integrator.steps());
    summary.rejected_steps = std::size_t(integrator.rejected());
    summary.rhs_evaluations = std::size_t(integrator.evaluations());
  } else if (opt.solver == SolverKind::implicit) {
    // The output interval or a road interval, whichever is longer, as the
    // largest step (simulate.cpp's choice at constant speed).
    const double max_step = opt.max_step > 0 ? opt.max_step : std::max(road_step, 1.0 / opt.rate);
    CvodeStepper integrator(size, opt.rtol, opt.atol, max_step, [&](const double* y, double* dydt, int side) {
      ws.knot_side = side;
      forward.derivative(y, ws, dydt);
    });
    integrator.start(0.0, y0, t_max);
    advance(integrator, [&] {
      const double barrier = next_barrier(integrator.t(), integrator.y().data());
      integrator.step(barrier);
      ws.knot_side = +1;
      forward.derivative(integrator.y().data(), ws, out.data());  // ws at the step's end, for the next barrier
    });
    summary.steps = std::size_t(integrator.counter(CVodeGetNumSteps));
    summary.rejected_steps = std::size_t(integrator.counter(CVodeGetNumErrTestFails) +
                                         integrator.counter(CVodeGetNumNonlinSolvConvFails));
    summary.rhs_evaluations = std::size_t(integrator.counter(CVodeGetNumRhsEvals));
  } else {
    double h = opt.step;
    if (!(h > 0)) {
      const double interval = 1.0 / opt.rate;
      h = interval / std::ceil(interval / road_step - 1e-9);
    }
    detail::Rk4 integrator(size);
    integrator.start(rhs, 0.0, y0);
    advance(integrator, [&] { integrator.step(rhs, std::min(h, t_max - integrator.t())); });
    summary.steps = std::size_t(integrator.steps());
    summary.rhs_evaluations = std::size_t(integrator.evaluations());
  }
  recorder.finish();
  summary.duration = t_end;

  energy_account(model, forward, opt, y0, out, t_end, cruise.active ? deviation : 0.0, summary.longitudinal);
}

}  // namespace roughride::detail
