// dopri5 over a constant-speed run: the default integrator, and the exact
// stepper's way through lift-offs (stepping.hpp).
#include <fmt/format.h>

#include "dopri5.hpp"
#include "roughride/error.hpp"
#include "stepping.hpp"

namespace roughride::detail {

Dopri5Exit step_dopri5(ConstantSpeedRun& run, double t_start, const Eigen::VectorXd& y_start, std::size_t k_first,
                       const LeaveTest& leave) {
  const SimulationOptions& opt = run.opt;
  const int n = run.model.dof();
  auto rhs = [&run](double t, const double* y, double* dydt) { run.derivative(t, y, dydt); };
  Dopri5 integrator(run.model.state_size(), opt.rtol, opt.atol, run.max_step);
  integrator.start(rhs, t_start, y_start, run.duration);
  const double h_fixed = opt.step > 0 ? opt.step : std::min(run.road_step, run.max_step);
  Eigen::VectorXd& out = run.last_output;
  out.resize(run.model.state_size());
  Dopri5Exit exit;
  for (std::size_t k = k_first; k < run.samples; ++k) {
    const double tk = run.output_time(k);
    while (integrator.t() < tk * (1 - 1e-14) - 1e-15) {
      if (opt.fixed_step) {
        integrator.fixed_step(rhs, std::min(h_fixed, run.duration - integrator.t()));
      } else {
        // Steps end on road knots (dopri5 never steps over a road feature,
        // and never has a step rejected for the slope's jump); their last
        // stages read the slope before the knot, the next step starts with
        // the slope after it.
        const double knot =
            next_road_knot(run.model, run.contact, opt.speed, integrator.t(), integrator.y()[run.distance_index]);
        run.ws.knot_side = -1;
        const bool ok = integrator.step(rhs, knot);
        run.ws.knot_side = +1;
        if (!ok)
          throw NumericalError(fmt::format(
              "dopri5: step size underflow at t = {:.6g} s; the integration diverges or the model is too stiff "
              "(try --solver implicit)", integrator.t()));
        if (integrator.landed_on_barrier()) integrator.refresh_derivative(rhs);
      }
      check_state(integrator.y(), n, integrator.t(), run.bound);
    }
    integrator.interpolate(tk, out.data());
    run.recorder.record(tk, out.data());
    if (leave && k + 1 < run.samples && leave(tk, out)) {
      exit = {true, tk, k + 1};
      break;
    }
  }
  run.summary.steps += std::size_t(integrator.steps());
  run.summary.rejected_steps += std::size_t(integrator.rejected());
  run.summary.rhs_evaluations += std::size_t(integrator.evaluations());
  return exit;
}

}  // namespace roughride::detail
