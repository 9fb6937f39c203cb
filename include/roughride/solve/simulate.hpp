// Time-domain simulation of a compiled Model over a road.
//
// The vehicle starts at rest in static equilibrium with its front-most tyre
// at the start of the profile; each tyre reads the road at its own position
// (travelled distance minus its offset behind the front tyre), the profile
// extending flat beyond both ends. Forward motion is a state (the travelled
// distance), so the road lookup is a function of distance, not of t·v.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "roughride/model/model.hpp"
#include "roughride/road/profile.hpp"
#include "roughride/solve/excitation.hpp"
#include "roughride/signal/statistics.hpp"

namespace roughride {

enum class SolverKind {
  dopri5,    // adaptive Dormand–Prince 5(4), dense output (MATLAB ode45's method and error norm)
  rk4,       // classical fixed-step Runge–Kutta
  implicit,  // SUNDIALS CVODE, variable-order BDF with Newton iteration (stiff models)
  exact,     // linear models with point tyres: the exact solution between road knots (matrix exponential);
             // dopri5 while a tyre is off the road, exact again once it has settled back (constant speed)
  automatic, // "auto", the default: exact where it applies (constant speed, every law linear, point tyres,
             // no fixed step), dopri5 otherwise; the summary's `solver` says which ran
};
SolverKind parse_solver(const std::string& name);  // throws InputError
const char* solver_name(SolverKind kind);

// How the vehicle moves forward. `constant`: at `speed`, held (the forces
// that would change it are taken up by the drive). `coastdown`: from
// `speed`, in neutral, slowed by the model's road_load (drag, rolling
// resistance, driveline), the road's grades and its unevenness (the tyres'
// horizontal forces): the speed is a state (solve/forward.hpp).
// `cruise`: holds `speed` with a PI controller on the drive force at the
// wheels (kp = M_eff/2 s, ki = kp/10 s: a 2 s speed response and a 10 s
// integral, started in balance with the level road's resistance), and
// reports the drive's work and power and the fuel it takes. `drive`: from
// `speed`, pushed by a given history of the drive at the wheels
// (SimulationOptions::drive), with the road load and the road as in a
// coastdown; reports as cruise does.
enum class LongitudinalMode { constant, coastdown, cruise, drive };
LongitudinalMode parse_longitudinal(const std::string& name);  // throws InputError
const char* longitudinal_name(LongitudinalMode mode);

// The drive of LongitudinalMode::drive: the force, torque or power at the
// driven wheels against time or travelled distance, linear between samples
// and held beyond the ends. force: N, total at the wheels. torque: N·m,
// total at the driven wheels, divided by the model's road_load.drive_radius
// (m, the driven tyres' effective rolling radius; required). power: W, the
// force P / max(v, stop_speed). Positive drives the vehicle forward.
struct DriveHistory {
  enum class Abscissa { time, distance };     // t (s from the start) or x (m travelled by the front tyre)
  enum class Quantity { force, torque, power };
  Abscissa abscissa = Abscissa::time;
  Quantity quantity = Quantity::force;
  std::vector<double> at;     // s or m, strictly increasing, at least one
  std::vector<double> value;  // N, N·m or W, one per `at`
  std::string source;         // where it came from, for messages
};
// A CSV file (signal/timeseries.hpp CsvTable) with a column `t` (s) or `x`
// (m) and one of `force`, `torque`, `power`; other columns are refused.
// Throws InputError naming the file, line and column.
DriveHistory read_drive_history(const std::string& path);
DriveHistory parse_drive_history(const std::string& text, const std::string& source);
// Checks a history given as arrays (sizes, finite values, increasing
// abscissa); throws InputError naming its source and the sample.
void validate_drive_history(const DriveHistory& drive);
const char* drive_quantity_name(DriveHistory::Quantity quantity);

struct SimulationOptions {
  SolverKind solver = SolverKind::automatic;
  LongitudinalMode longitudinal = LongitudinalMode::constant;
  double wind = 0;         // m/s, head wind along the road (coastdown; negative: tail wind)
  double stop_speed = 0.5; // m/s, a coastdown ends when the vehicle has slowed below it
  double bsfc = 200;       // g/kWh, cruise: the engine's brake-specific fuel consumption (constant)
  double fuel_density = 0.835;  // kg/L, cruise: diesel (EN 590: 0.820–0.845)
  DriveHistory drive;           // LongitudinalMode::drive: the drive at the wheels
  double speed = 0;       // m/s, constant forward speed, or the initial speed of a coastdown (> 0)
  // A rig run: the road is no road but the tyres' actuator
  // displacement histories (m), one track per tyre named after it, sampled
  // every road.dx seconds from road.x0; the vehicle stands (speed 0), and the
  // run lasts the histories' span (or `duration`). Point tyres, constant mode.
  bool rig = false;
  double rate = 1000;     // Hz, output sample rate
  double rtol = 1e-3;     // relative tolerance (dopri5, implicit)
  double atol = 1e-6;     // absolute tolerance (dopri5, implicit)
  double duration = 0;    // s; 0 = until the front tyre reaches the end of the profile (or `distance`)
  double distance = 0;    // m to travel; 0 = the profile length
  // m: where the front tyre starts, as the distance travelled along the
  // profile before t = 0 (0 = its start). The run starts at rest in static
  // equilibrium on the road under the tyres there (rear tyres on the road
  // behind it, not on a flat run-in) and, without a duration, ends where a
  // run from the start would (distance or profile end). Constant speed only:
  // the pieces of a long road run in parallel, each from its own lead-in.
  double start_distance = 0;
  double step = 0;        // s, rk4 step (0 = the largest step ≤ 1/rate and ≤ one road sample interval)
  bool fixed_step = false;  // dopri5 with a constant `step` and no error control (convergence tests)
  double max_step = 0;    // s, adaptive step limit; 0 = none for dopri5 (its steps end on every road knot,
                          // so no road feature is stepped over), the larger of one road sample interval and
                          // the output interval for the implicit solver
  std::vector<int> channels;      // indices into Model::channels; empty = all
  // Forces and moments applied over time (solve/excitation.hpp), beside the
  // road or the rig: at constant speed (or standing: speed 0 on a flat road
  // for a given duration); solved by dopri5 (or rk4, implicit), not exactly.
  std::vector<ForceInput> forces;
  Eigen::VectorXd initial_offset;  // independent coordinates added to static equilibrium at t = 0 (free-decay tests)
};

struct TireContactSummary {
  double lift_off_share = 0;   // share of output samples with zero contact force
  int lift_off_events = 0;     // number of contact losses
  double min_load = 0;         // N
  double static_load = 0;      // N, at t = 0
};

// The forward motion of a coastdown: where it started and ended, and the
// forward kinetic energy it lost per kilogram, e_kg = (v_i² − v_f²)/2 (J/kg),
// split by where it went (J per kg of the effective mass M + m_rot, so that
// the causes sum to e_kg): aero, rolling, driveline (work against them),
// grade (the vehicle's potential energy gained), vibration (the vibratory
// kinetic and stored energy gained), dampers, tires, friction (heat), drive
// (work of the drive, negative: none in neutral), enveloping (the work the
// vehicle loses to the road through the tandem-cam enveloping law's
// non-conservative slope). residual = e_kg − Σ causes: the integration
// error, and a footprint tyre's law on curved terrain (docs/engine.md).
struct LongitudinalSummary {
  LongitudinalMode mode = LongitudinalMode::constant;
  double v_initial = 0, v_final = 0;  // m/s
  double distance = 0;                // m, travelled by the front tyre
  double effective_mass = 0;          // kg, M + rotating mass
  double e_kg = 0;                    // J/kg
  std::vector<std::pair<std::string, double>> causes;  // J/kg, in the order above
  double residual = 0;                // J/kg
  bool stopped = false;               // slowed below stop_speed before the end of the road
  // Cruise and drive: the drive's work at the wheels (J), its mean power (W)
  // and force (N), the speed's largest deviation from the set speed (m/s,
  // cruise), and the fuel at the given BSFC (L/100 km; the driveline's
  // losses are the road load's, so the drive's work is the engine's). A
  // drive history's fuel is that of its positive work (traction_energy: no
  // fuel is won back while it brakes); cruise's of its net work, none when that is negative.
  double drive_energy = 0, drive_power_mean = 0, drive_force_mean = 0, speed_deviation_max = 0;
  double traction_energy = 0;  // J, the drive's positive work (drive)
  double fuel_l_per_100km = 0;
};

// Litres of fuel for `drive_energy` J at the wheels: J → kWh, × BSFC (g/kWh)
// → g → kg, ÷ density (kg/L). Net work below zero (downhill, slowing) burns
// none: no fuel is won back. The run's and the impact report's one formula.
inline double fuel_litres(double drive_energy, const SimulationOptions& options) {
  return std::max(drive_energy, 0.0) / 3.6e6 * options.bsfc / 1000.0 / options.fuel_density;
}

struct SimulationSummary {
  double duration = 0;                   // s
  std::size_t samples = 0;               // output samples, t = 0 included
  std::vector<int> channels;             // the channels reported (indices into Model::channels)
  std::vector<Statistics> channel_stats; // per reported channel (Ra is the Gaussian estimate, see RunningStatistics)
  std::vector<TireContactSummary> tires; // per tyre
  std::size_t steps = 0, rejected_steps = 0, rhs_evaluations = 0;
  StaticState initial_static;            // equilibrium on the road under the tyres at t = 0
  LongitudinalSummary longitudinal;      // constant speed: v_initial = v_final = speed, no causes
  std::string solver;                    // the solver that ran: "dopri5", "exact", "exact+dopri5" (exact
                                         // with dopri5 through lift-offs), "rk4", "implicit"
  double exact_until = 0;                // s: how far the exact solver went before its first hand-over
  double exact_share = 0;                // share of the run's time stepped exactly (exact solvers)
  int exact_handovers = 0;               // times exact stepping handed over to dopri5 at a lift-off
};

// Called for every output sample: t (s), x (m, the front tyre's position on
// the profile, in the profile's own distance coordinate), and the reported
// channels' values in order.
using SampleSink = std::function<void(double t, double x, std::span<const double> values)>;

struct Workspace;
struct RoadContact;  // solve/forces.hpp

// A sink that also sees the run's workspace at each output sample: every
// element's deflection, rate and force, every tyre's load and road input
// (solve/forces.hpp). For assessments that need more than the channels.
using DetailedSampleSink =
    std::function<void(double t, double x, std::span<const double> values, const Workspace& workspace)>;

// The static equilibrium a run starts from (its summary's initial_static):
// on the road under the tyres at options.start_distance, without running.
StaticState initial_static_state(const Model& model, const RoadProfile* road, const SimulationOptions& options);
StaticState initial_static_state(const Model& model, const RoadContact& contact, const SimulationOptions& options);

// road == nullptr: a flat road (then `duration` is required).
// Throws NumericalError on a diverging integration or a non-finite state.
SimulationSummary simulate(const Model& model, const RoadProfile* road, const SimulationOptions& options,
                           const SampleSink& sink = {});
SimulationSummary simulate_detailed(const Model& model, const RoadProfile* road, const SimulationOptions& options,
                                    const DetailedSampleSink& sink);
// The same run on a contact made beforehand (make_road_contact or
// make_rig_contact, of this model; its road must outlive the call): runs
// over the same road share one, so the pass over the whole road that a
// `surface` tyre's line or an enveloping tyre's effective road takes is
// made once, not once per run (impact's pieces). contact.rig must match
// options.rig.
SimulationSummary simulate_detailed(const Model& model, const RoadContact& contact, const SimulationOptions& options,
                                    const DetailedSampleSink& sink);

}  // namespace roughride
