// Classical Runge–Kutta at a fixed step over a constant-speed run
// (stepping.hpp): a whole number of steps per output interval, each no
// longer than the time between road knots unless --step says otherwise.
#include <cmath>

#include "dopri5.hpp"
#include "stepping.hpp"

namespace roughride::detail {

void step_rk4(ConstantSpeedRun& run) {
  const SimulationOptions& opt = run.opt;
  double h = opt.step;
  if (!(h > 0)) {
    const double interval = 1.0 / opt.rate;
    h = interval / std::ceil(interval / run.road_step - 1e-9);
  }
  auto rhs = [&run](double t, const double* y, double* dydt) { run.derivative(t, y, dydt); };
  Rk4 integrator(run.model.state_size());
  integrator.start(rhs, 0.0, run.y0);
  Eigen::VectorXd out(run.model.state_size());
  long j = 0;
  for (std::size_t k = 1; k < run.samples; ++k) {
    const double tk = run.output_time(k);
    while (integrator.t() < tk * (1 - 1e-14) - 1e-15) {
      ++j;
      const double t_next = std::min(double(j) * h, run.duration);
      integrator.step(rhs, t_next - integrator.t());
      check_state(integrator.y(), run.model.dof(), integrator.t(), run.bound);
    }
    integrator.interpolate(tk, out.data());
    run.recorder.record(tk, out.data());
  }
  run.summary.steps = std::size_t(integrator.steps());
  run.summary.rhs_evaluations = std::size_t(integrator.evaluations());
}

}  // namespace roughride::detail
