// Time-domain simulation of a compiled Model over a road.
//
// The vehicle starts at rest in static equilibrium with its front-most tyre
// at the start of the profile; each tyre reads the road at its own position
// (travelled distance minus its offset behind the front tyre), the profile
// extending flat beyond both ends. Forward motion is a state (the travelled
// distance), so the road lookup is a function of distance, not of t·v.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "roughride/model/model.hpp"
#include "roughride/road/profile.hpp"
#include "roughride/signal/statistics.hpp"

namespace roughride {

enum class SolverKind {
  dopri5,    // adaptive Dormand–Prince 5(4), dense output (MATLAB ode45's method and error norm)
  rk4,       // classical fixed-step Runge–Kutta
  implicit,  // SUNDIALS CVODE, variable-order BDF with Newton iteration (stiff models)
};
SolverKind parse_solver(const std::string& name);  // throws InputError
const char* solver_name(SolverKind kind);

struct SimulationOptions {
  SolverKind solver = SolverKind::dopri5;
  double speed = 0;       // m/s, constant forward speed (> 0)
  double rate = 1000;     // Hz, output sample rate
  double rtol = 1e-3;     // relative tolerance (dopri5, implicit)
  double atol = 1e-6;     // absolute tolerance (dopri5, implicit)
  double duration = 0;    // s; 0 = until the front tyre reaches the end of the profile (or `distance`)
  double distance = 0;    // m to travel; 0 = the profile length
  double step = 0;        // s, rk4 step (0 = the largest step ≤ 1/rate and ≤ one road sample interval)
  bool fixed_step = false;  // dopri5 with a constant `step` and no error control (convergence tests)
  double max_step = 0;    // s, adaptive step limit; 0 = none for dopri5 (its steps end on every road knot,
                          // so no road feature is stepped over), the larger of one road sample interval and
                          // the output interval for the implicit solver
  std::vector<int> channels;      // indices into Model::channels; empty = all
  Eigen::VectorXd initial_offset;  // independent coordinates added to static equilibrium at t = 0 (free-decay tests)
};

struct TireContactSummary {
  double lift_off_share = 0;   // share of output samples with zero contact force
  int lift_off_events = 0;     // number of contact losses
  double min_load = 0;         // N
  double static_load = 0;      // N, at t = 0
};

struct SimulationSummary {
  double duration = 0;                   // s
  std::size_t samples = 0;               // output samples, t = 0 included
  std::vector<int> channels;             // the channels reported (indices into Model::channels)
  std::vector<Statistics> channel_stats; // per reported channel (Ra is the Gaussian estimate, see RunningStatistics)
  std::vector<TireContactSummary> tires; // per tyre
  std::size_t steps = 0, rejected_steps = 0, rhs_evaluations = 0;
  StaticState initial_static;            // equilibrium on the road under the tyres at t = 0
};

// Called for every output sample: t (s), x (m, the front tyre's position on
// the profile, in the profile's own distance coordinate), and the reported
// channels' values in order.
using SampleSink = std::function<void(double t, double x, std::span<const double> values)>;

struct Workspace;

// A sink that also sees the run's workspace at each output sample: every
// element's deflection, rate and force, every tyre's load and road input
// (solve/forces.hpp). For assessments that need more than the channels.
using DetailedSampleSink =
    std::function<void(double t, double x, std::span<const double> values, const Workspace& workspace)>;

// road == nullptr: a flat road (then `duration` is required).
// Throws NumericalError on a diverging integration or a non-finite state.
SimulationSummary simulate(const Model& model, const RoadProfile* road, const SimulationOptions& options,
                           const SampleSink& sink = {});
SimulationSummary simulate_detailed(const Model& model, const RoadProfile* road, const SimulationOptions& options,
                                    const DetailedSampleSink& sink);

}  // namespace roughride
