// Exact stepping over a constant-speed run (stepping.hpp, docs/engine.md):
// between two road knots the tyres' input is linear in time, so a model that
// is linear while its tyres touch the road steps there by its transition
// matrix; a tyre that lifts off hands the run to dopri5, which hands it back
// once every tyre has pressed on the road for a settling time.
#include "exact.hpp"

#include <algorithm>
#include <string>

#include "roughride/error.hpp"
#include "stepping.hpp"

namespace roughride::detail {
namespace {

// The quintic Hermite interpolant on [t, t + h] through the state x, its
// rate f and acceleration g at both ends, at u = (tk − t)/h: its error is
// about (ω·h)⁶/46080 of the response at ω. For the truck at 10 km/h over
// knots 5 cm (18 ms) apart that is 3e-6 of the r.m.s. (the cubic on state
// and rate, (ω·h)⁴/384, was 3e-4 there).
void quintic_hermite(double u, double h, const Eigen::VectorXd& xa, const Eigen::VectorXd& fa,
                     const Eigen::VectorXd& ga, const Eigen::VectorXd& xb, const Eigen::VectorXd& fb,
                     const Eigen::VectorXd& gb, Eigen::VectorXd& out) {
  const double u2 = u * u, u3 = u2 * u, u4 = u3 * u, u5 = u4 * u;
  const double h0 = 1 - 10 * u3 + 15 * u4 - 6 * u5, h1 = u - 6 * u3 + 8 * u4 - 3 * u5;
  const double h2 = 0.5 * (u2 - 3 * u3 + 3 * u4 - u5), h5 = 10 * u3 - 15 * u4 + 6 * u5;
  const double h4 = -4 * u3 + 7 * u4 - 3 * u5, h3 = 0.5 * (u3 - 2 * u4 + u5);
  out = h0 * xa + (h1 * h) * fa + (h2 * h * h) * ga + h5 * xb + (h4 * h) * fb + (h3 * h * h) * gb;
}

// One exact run: the linear system's state x (about the flat-road static
// state), the road under the tyres, and the channels from linear rows.
class ExactRun {
 public:
  explicit ExactRun(ConstantSpeedRun& run) : run_(run), exact_(run.model, run.opt.speed), N_(exact_.size()) {
    offset_ = Eigen::VectorXd::Zero(N_);
    offset_.head(run.model.dof()) = run.model.static_state.z;
    offset_.tail(run.model.internal_states) = run.model.static_state.internal;
    x_ = run.y0.head(N_) - offset_;
    xb_.resize(N_), fa_.resize(N_), fb_.resize(N_), ga_.resize(N_), gb_.resize(N_), xk_.resize(N_);
    yk_ = run.y0;
  }

  void run();

 private:
  // The full state (distance included) of the linear state xs at t, in yk_.
  void full_state(const Eigen::VectorXd& xs, double t) {
    yk_.head(N_) = xs + offset_;
    yk_[run_.distance_index] = run_.start + run_.clock_rate * t;
  }
  // The road under the tyres at t, with the slope after a knot: the one the
  // next step sees.
  void road_at(double t) {
    run_.ws.knot_side = +1;
    sample_road(run_.model, run_.contact, run_.opt.speed, run_.start + run_.clock_rate * t, run_.ws);
    r_ = run_.ws.road_elevation;
    rate_ = run_.ws.road_rate;
  }
  // Back to exact stepping once every tyre has pressed on the road for a
  // settling time at every output sample (a bouncing wheel would otherwise
  // hand over at each bounce): 50 ms, several periods of a wheel hop.
  bool settled(double tk, const Eigen::VectorXd& y) {
    constexpr double settle = 0.05;  // s
    road_at(tk);
    if (!exact_.in_contact(y.head(N_) - offset_, r_, rate_)) {
      contact_since_ = -1;
      return false;
    }
    if (contact_since_ < 0) contact_since_ = tk;
    return tk - contact_since_ >= settle - 1e-12;
  }
  void set_up_linear_outputs();
  // Exact steps from t_ on while every tyre touches; false when one lifts
  // off in the next step (x_ and t_ then where that step began).
  bool steps_in_contact(std::size_t& k, double& exact_time);
  void record(double tk, double t, double tb, double tb_low);

  ConstantSpeedRun& run_;
  ExactStepper exact_;
  const int N_;
  Eigen::VectorXd offset_;  // the flat-road static state of the linearisation
  Eigen::VectorXd x_, xb_, fa_, fb_, ga_, gb_, xk_, r_, rate_, r_before_, rate_before_, yk_;
  double t_ = 0, contact_since_ = -1;
  // Channels from linear rows (when the sink needs no workspace and the run
  // starts in contact).
  bool linear_outputs_ = false;
  Eigen::Index m_ = 0, nc_ = 0;
  Eigen::MatrixXd outputs_;
  Eigen::VectorXd output_input_, output_values_;
};

void ExactRun::set_up_linear_outputs() {
  road_at(0.0);
  linear_outputs_ = !run_.sink_reads_workspace && exact_.in_contact(x_, r_, rate_);
  m_ = Eigen::Index(run_.model.tires.size());
  nc_ = Eigen::Index(run_.summary.channels.size());
  if (!linear_outputs_) return;
  // The t = 0 sample, recorded in full, gives the constant column: every
  // channel's static offset.
  outputs_ = exact_.output_map(run_.summary.channels);
  output_input_.resize(N_ + 2 * m_ + 1);
  output_input_ << x_, r_, rate_, 0.0;
  Eigen::VectorXd first(nc_ + m_);
  first << Eigen::Map<const Eigen::VectorXd>(run_.recorder.values().data(), nc_), run_.recorder.tire_loads();
  outputs_.col(N_ + 2 * m_) = first - outputs_ * output_input_;
  output_input_[N_ + 2 * m_] = 1.0;
  output_values_.resize(nc_ + m_);
}

// The output sample at tk inside the step (t, tb].
void ExactRun::record(double tk, double t, double tb, double tb_low) {
  const double h = tb - t, u = std::clamp((tk - t) / h, 0.0, 1.0);
  quintic_hermite(u, h, x_, fa_, ga_, xb_, fb_, gb_, xk_);
  full_state(xk_, tk);
  check_state(yk_, run_.model.dof(), tk, run_.bound);
  if (!linear_outputs_) {
    run_.recorder.record(tk, yk_.data());
    return;
  }
  output_input_.head(N_) = xk_;
  if (tk >= tb_low) {
    output_input_.segment(N_, m_) = r_;
    output_input_.segment(N_ + m_, m_) = rate_;
  } else {
    output_input_.segment(N_, m_) = r_before_ + rate_before_ * (tk - t);
    output_input_.segment(N_ + m_, m_) = rate_before_;
  }
  output_values_.noalias() = outputs_ * output_input_;
  run_.recorder.record_outputs(tk, run_.start + run_.clock_rate * tk, output_values_.data(),
                               output_values_.data() + nc_);
}

bool ExactRun::steps_in_contact(std::size_t& k, double& exact_time) {
  const SimulationOptions& opt = run_.opt;
  // Steps end on every knot (on a flat road, or past the profile's end, on
  // every output), so the input is linear within each. With a road the cap
  // is a step and a half: the next knot, at most one interval ahead of a
  // tyre just short of a knot (within the knot rule's 1e-6 of an interval),
  // is always reached, so t never trails the knots.
  const double h_cap = run_.road ? 1.5 * run_.road_step : 1.0 / opt.rate;
  road_at(t_);
  exact_.derivative(x_, r_, rate_, fa_);
  exact_.second_derivative(fa_, rate_, ga_);
  while (k < run_.samples) {
    const double tb = std::min({next_road_knot(run_.model, run_.contact, opt.speed, t_, run_.start + run_.clock_rate * t_),
                                t_ + h_cap, run_.duration});
    const double h = tb - t_;
    exact_.step(h, x_, r_, rate_);
    if (!exact_.in_contact_after()) return false;  // a tyre leaves the linear regime in (t, tb]
    xb_ = exact_.state_after();
    fb_ = exact_.derivative_after();
    gb_ = exact_.acceleration_after();
    // The road from the step's end on (at a knot, the slope after it: what
    // a sample there reads).
    rate_before_ = rate_;
    r_before_ = r_;
    road_at(tb);
    const double tb_low = tb * (1 - 1e-14) - 1e-15;
    for (; k < run_.samples && run_.output_time(k) <= tb * (1 + 1e-14) + 1e-15; ++k)
      record(run_.output_time(k), t_, tb, tb_low);
    x_.swap(xb_);
    exact_time += h;
    t_ = tb;
    // The derivative at the step's end, with the next interval's slope.
    fa_.swap(fb_);
    ga_.swap(gb_);
    exact_.add_rate_change(rate_ - rate_before_, fa_, ga_);
    ++run_.summary.steps;
  }
  return true;
}

void ExactRun::run() {
  SimulationSummary& summary = run_.summary;
  set_up_linear_outputs();
  double exact_time = 0;
  std::size_t k = 1;
  summary.exact_until = run_.duration;
  while (k < run_.samples) {
    if (steps_in_contact(k, exact_time)) break;
    // Through the lift-off with dopri5 (it locates the contact changes by
    // its own steps), back to exact stepping once settled.
    if (summary.exact_handovers++ == 0) summary.exact_until = t_;
    full_state(x_, t_);
    contact_since_ = -1;
    const Dopri5Exit back =
        step_dopri5(run_, t_, yk_, k, [this](double tk, const Eigen::VectorXd& y) { return settled(tk, y); });
    if (!back.left) break;
    t_ = back.t;
    k = back.k_next;
    x_ = run_.last_output.head(N_) - offset_;
  }
  summary.solver = summary.exact_handovers > 0 ? "exact+dopri5" : "exact";
  summary.exact_share = std::min(1.0, exact_time / run_.duration);
}

}  // namespace

void step_exact(ConstantSpeedRun& run) {
  std::string why;
  if (!exact_stepping_applies(run.model, &why))
    throw InputError("", 0, "--solver",
                     "exact stepping needs a model that is linear while its tyres touch the road: " + why +
                         " (use dopri5)");
  if (!run.contact.element_bases.empty())
    throw InputError("", 0, "--solver",
                     "exact stepping follows the tyres' inputs only, not a rig's driven ground points: use dopri5");
  ExactRun(run).run();
}

}  // namespace roughride::detail
