#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "dopri5.hpp"
#include "forward.hpp"
#include "roughride/error.hpp"
#include "run.hpp"

namespace roughride::detail {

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
  if (opt.solver == SolverKind::implicit)
    throw InputError("", 0, "--solver",
                     "the implicit solver does not run a coastdown, cruise or drive yet: use dopri5 or rk4");
  if (!road && !(opt.duration > 0) && !(opt.distance > 0))
    throw InputError("", 0, "--duration", "nothing to simulate: give a road, a distance or a duration");
  detail::ForwardMotion::Cruise cruise;
  if (opt.longitudinal == LongitudinalMode::cruise) {
    const double m_eff = model.total_mass + model.road_load.rotating_mass;
    cruise = {true, opt.speed, m_eff / 2.0, m_eff / 20.0};
  }
  detail::ForwardMotion::Drive drive;
  const bool driven = opt.longitudinal == LongitudinalMode::drive;
  if (driven) {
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
      model, road, [&](const double* y, Workspace& w, double* dydt) { forward.derivative(y, w, dydt); }, size,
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
      // As at constant speed, steps end on the next road knot, its time
      // predicted from the speed and deceleration at the step's start (a
      // point tyre's −N·slope makes v̇ jump there). A step that falls short
      // leaves a sliver that the next step closes.
      const double* y = integrator.y().data();
      const double gap = next_road_knot(model, contact, 1.0, 0.0, y[distance_index]);
      const double v = forward.speed(y), a = ws.forward_acceleration;
      const auto arrival = [&](double ahead) {  // when the front tyre has covered `ahead` m more
        return std::isfinite(ahead) ? integrator.t() + 2 * ahead / (v + std::sqrt(std::max(v * v + 2 * a * ahead, 0.0)))
                                    : std::numeric_limits<double>::infinity();
      };
      double knot = arrival(gap);
      // A drive history's samples, where its slope changes, end steps too.
      if (driven) {
        const double ahead = forward.next_drive_sample(y);
        knot = std::min(knot, forward.drive_by_time() ? integrator.t() + ahead : arrival(ahead));
      }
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

  // The energy account of the forward motion (simulate.hpp LongitudinalSummary).
  LongitudinalSummary& L = summary.longitudinal;
  const Eigen::VectorXd& y1 = out;  // the state at t_end
  L.mode = opt.longitudinal;
  L.v_initial = opt.speed;
  L.v_final = forward.speed(y1.data());
  L.distance = y1[distance_index];
  L.effective_mass = forward.effective_mass();
  L.stopped = L.v_final < opt.stop_speed;
  // (v0² − v²)/2 = −(v − v0)·(v + v0)/2, from the state's change itself.
  L.e_kg = -0.5 * y1[v_index] * (L.v_initial + L.v_final);
  Workspace w0(model), w1(model);
  Eigen::VectorXd scratch(size);
  forward.derivative(y0.data(), w0, scratch.data());
  forward.derivative(y1.data(), w1, scratch.data());
  const double m = L.effective_mass;
  const auto potential = [&](const Eigen::VectorXd& y) { return -model.gravity_force.dot(y.head(n)); };
  const auto vibration = [&](const Eigen::VectorXd& y, const Workspace& w) {
    return forward.vibration_kinetic_energy(y.data()) + stored_energy(model, w);
  };
  using W = detail::ForwardMotion::Work;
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
  if (cruise.active || driven) {
    L.drive_energy = y1[forward.work_index(W::drive)];
    L.drive_power_mean = t_end > 0 ? L.drive_energy / t_end : 0.0;
    L.drive_force_mean = L.distance > 0 ? L.drive_energy / L.distance : 0.0;
    L.speed_deviation_max = cruise.active ? deviation : 0.0;
    // A drive history's fuel: its positive work only (braking wins none back).
    L.traction_energy = driven ? y1[forward.traction_index()] : std::max(L.drive_energy, 0.0);
    const double fuelled = driven ? L.traction_energy : L.drive_energy;
    L.fuel_l_per_100km = L.distance > 0 ? fuel_litres(fuelled, opt) * 1e5 / L.distance : 0.0;
  }
  double sum = 0;
  for (const auto& c : L.causes) sum += c.second;
  L.residual = L.e_kg - sum;
}

}  // namespace roughride::detail
