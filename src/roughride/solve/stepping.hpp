// The stepping interface of a constant-speed run (or a rig run, or a
// standing vehicle under force inputs): what every integrator is handed and
// what it must do with it. Private to src/roughride/solve/.
//
// run_simulation (simulate.cpp) checks the options, builds the run's
// contact, statics and output grid into a ConstantSpeedRun, records the
// t = 0 sample, and hands the run to one integrator, each in its own file:
//   step_dopri5.cpp   Dormand–Prince 5(4), steps ending on road knots (the default)
//   step_rk4.cpp      classical Runge–Kutta at a fixed step
//   step_exact.cpp    exact stepping of the linear model between knots, dopri5 through lift-offs
//   step_implicit.cpp CVODE's BDF with the analytic Jacobian
// An integrator records every output sample k = 1 … samples−1 through
// run.recorder (in order, at run.output_time(k)), guards the state with
// check_state, and adds its counters to run.summary. run_simulation then
// finishes the recorder. Runs whose speed is a state have their own loop
// (simulate_forward.cpp).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <functional>

#include "roughride/solve/excitation.hpp"
#include "roughride/solve/forces.hpp"
#include "roughride/solve/simulate.hpp"
#include "run.hpp"

namespace roughride::detail {

// The applied forces at t into the workspace (nothing without any).
inline void excite(const Excitation& excitation, double t, Workspace& ws) {
  if (excitation.empty()) return;
  ws.external_active = true;
  excitation.generalized_force(t, ws.external_force);
}

struct ConstantSpeedRun {
  ConstantSpeedRun(const Model& m, const RoadContact& c, const RoadProfile* r, const SimulationOptions& o,
                   const Excitation& e, Workspace& w, Recorder& rec, SimulationSummary& s, bool reads_workspace)
      : model(m), contact(c), road(r), opt(o), excitation(e), ws(w), recorder(rec), summary(s),
        sink_reads_workspace(reads_workspace) {}
  const Model& model;
  const RoadContact& contact;
  const RoadProfile* road;  // nullptr: no road (a flat run under force inputs)
  const SimulationOptions& opt;
  const Excitation& excitation;
  Workspace& ws;  // the integrators' own evaluations (the recorder has its own)
  Recorder& recorder;
  SimulationSummary& summary;
  // Whether the sink reads the workspace (a detailed sink) or only the
  // channel values, which lets exact stepping report its channels from
  // linear rows instead of a full force evaluation.
  bool sink_reads_workspace = false;

  Eigen::VectorXd y0;          // the state at t = 0 (statics, any offset, the start distance)
  double start = 0;            // m along the profile at t = 0
  double clock_rate = 0;       // m/s: the rate of the distance state (the speed, or a rig's clock 1)
  double duration = 0;         // s
  double bound = 0;            // the divergence guard of check_state
  double road_step = 0;        // s between road knots (a tenth of the run without a road)
  double max_step = 0;         // s, the explicit solvers' largest step
  double implicit_max_step = 0;  // s, CVODE's largest step
  std::size_t samples = 0;     // output samples, t = 0 included
  int distance_index = 0;      // the distance state's index
  Eigen::VectorXd last_output; // the state at the last sample dopri5 recorded

  double output_time(std::size_t k) const { return std::min(double(k) / opt.rate, duration); }
  // dy/dt at (t, y) into dydt, through ws.
  void derivative(double t, const double* y, double* dydt) {
    excite(excitation, t, ws);
    compute_derivative(model, contact, opt.speed, y, ws, dydt);
  }
};

// How dopri5 ended: after a sample at which `leave` held (left, with that
// sample's time and the next sample's index), or at the end of the run.
struct Dopri5Exit {
  bool left = false;
  double t = 0;
  std::size_t k_next = 0;
};
using LeaveTest = std::function<bool(double t, const Eigen::VectorXd& y)>;

// dopri5 from (t_start, y_start), recording the outputs from index k_first
// on: the default solver, and the exact solver's fallback. With `leave`, it
// stops after the first output sample at which leave(t, y) holds (the state
// there in run.last_output); without, it runs to the end.
Dopri5Exit step_dopri5(ConstantSpeedRun& run, double t_start, const Eigen::VectorXd& y_start, std::size_t k_first,
                       const LeaveTest& leave = {});
void step_rk4(ConstantSpeedRun& run);
void step_exact(ConstantSpeedRun& run);
void step_implicit(ConstantSpeedRun& run);

}  // namespace roughride::detail
