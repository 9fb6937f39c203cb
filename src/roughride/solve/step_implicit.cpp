// CVODE's BDF over a constant-speed run (stepping.hpp), with the analytic
// Jacobian from the laws' tangents; road knots are its stop times.
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <fmt/format.h>

#include <limits>
#include <string>

#include "roughride/error.hpp"
#include "stepping.hpp"

namespace roughride::detail {
namespace {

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

void step_implicit(ConstantSpeedRun& run) {
  const SimulationOptions& opt = run.opt;
  CvodeData data{&run.model, &run.contact, opt.speed, &run.ws, {}};
  data.excitation = &run.excitation;
  CvodeRun cv;
  if (SUNContext_Create(nullptr, &cv.ctx) != 0) throw NumericalError("cannot create a SUNDIALS context");
  const sunindextype size = run.model.state_size();
  cv.y = N_VNew_Serial(size, cv.ctx);
  std::copy(run.y0.data(), run.y0.data() + size, N_VGetArrayPointer(cv.y));
  cv.mem = CVodeCreate(CV_BDF, cv.ctx);
  if (!cv.mem) throw NumericalError("cannot create the CVODE solver");
  CVodeSetErrHandlerFn(cv.mem, cvode_error, &data);
  check_cvode(CVodeInit(cv.mem, cvode_rhs, 0.0, cv.y), "CVodeInit", data);
  check_cvode(CVodeSStolerances(cv.mem, opt.rtol, opt.atol), "CVodeSStolerances", data);
  check_cvode(CVodeSetUserData(cv.mem, &data), "CVodeSetUserData", data);
  cv.a = SUNDenseMatrix(size, size, cv.ctx);
  cv.ls = SUNLinSol_Dense(cv.y, cv.a, cv.ctx);
  check_cvode(CVodeSetLinearSolver(cv.mem, cv.ls, cv.a), "CVodeSetLinearSolver", data);
  check_cvode(CVodeSetJacFn(cv.mem, cvode_jacobian), "CVodeSetJacFn", data);
  check_cvode(CVodeSetMaxStep(cv.mem, run.implicit_max_step), "CVodeSetMaxStep", data);
  check_cvode(CVodeSetStopTime(cv.mem, run.duration), "CVodeSetStopTime", data);
  check_cvode(CVodeSetMaxNumSteps(cv.mem, 100000000L), "CVodeSetMaxNumSteps", data);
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
  check_cvode(CVodeSetMaxErrTestFails(cv.mem, 20), "CVodeSetMaxErrTestFails", data);
  sunrealtype t_reached = 0;
  double stop = -1;
  for (std::size_t k = 1; k < run.samples; ++k) {
    const double tk = run.output_time(k);
    while (t_reached < tk * (1 - 1e-14) - 1e-15) {
      if (stop <= t_reached) {
        stop = std::min(run.duration, next_road_knot(run.model, run.contact, opt.speed, t_reached,
                                                 N_VGetArrayPointer(cv.y)[run.distance_index]));
        data.side_split = 0.5 * (t_reached + stop);
        check_cvode(CVodeSetStopTime(cv.mem, stop), "CVodeSetStopTime", data);
      }
      const int flag = CVode(cv.mem, tk, cv.y, &t_reached, CV_NORMAL);
      if (flag < 0) fail_cvode(flag, cv.mem, data);
      if (flag != CV_TSTOP_RETURN) break;
    }
    if (t_reached < tk * (1 - 1e-14) - 1e-15 || t_reached > tk * (1 + 1e-14) + 1e-15)
      check_cvode(CVodeGetDky(cv.mem, tk, 0, cv.y), "CVodeGetDky", data);
    Eigen::Map<const Eigen::VectorXd> yk(N_VGetArrayPointer(cv.y), size);
    check_state(yk, run.model.dof(), tk, run.bound);
    run.recorder.record(tk, yk.data());
  }
  run.ws.knot_side = +1;
  const CvodeStatistics stats(cv.mem);
  run.summary.steps = std::size_t(stats.steps);
  run.summary.rhs_evaluations = std::size_t(stats.rhs_evaluations);
  run.summary.rejected_steps = std::size_t(stats.error_test_failures + stats.convergence_failures);
}

}  // namespace roughride::detail
