#include "roughride/solve/linearize.hpp"

#include <Eigen/Dense>
#include <fmt/format.h>

#include <cmath>
#include <complex>

#include "roughride/error.hpp"

#include "roughride/model/element_law.hpp"
#include "roughride/tire/contact.hpp"
#include "roughride/tire/kinds.hpp"
#include "roughride/tire/slip.hpp"

namespace roughride {

LinearModel linearize(const Model& model, double speed) {
  const int n = model.dof();
  const int ni = model.internal_states;
  const int ns = 2 * n + ni;
  const int nt = int(model.tires.size());
  const StaticState& st = model.static_state;
  LinearModel lin;
  lin.dof = n;
  lin.internal = ni;
  lin.mass = model.mass;

  // Each element's tangent at static equilibrium, from its own law: ∂F/∂d,
  // ∂F/∂v and, for laws with an internal state, ∂F/∂s and the state's rate.
  const Eigen::Index ne = Eigen::Index(model.elements.size());
  const auto& E = model.element_rows;
  const auto& T = model.tire_rows;
  Eigen::VectorXd kd = Eigen::VectorXd::Zero(ne), cd = Eigen::VectorXd::Zero(ne);
  std::vector<ElementResponse> tangent(static_cast<std::size_t>(ne));
  Eigen::MatrixXd force_from_state = Eigen::MatrixXd::Zero(n, ni);  // ∂Q/∂s
  Eigen::MatrixXd state_rate = Eigen::MatrixXd::Zero(ni, ns);       // ∂s'/∂x
  Eigen::MatrixXd k_state_laws = Eigen::MatrixXd::Zero(n, n), c_state_laws = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < ne; ++i) {
    const ForceElement& e = model.elements[std::size_t(i)];
    if (!law_is_linearizable(e.law)) {
      lin.ignored.push_back(fmt::format("friction element '{}'", model.element_names[std::size_t(i)]));
      continue;
    }
    const double s0 = e.internal_state >= 0 ? st.internal[e.internal_state] : 0.0;
    const ElementResponse r = element_response<true>(model, e, st.element_deflection[i], 0.0, s0);
    tangent[std::size_t(i)] = r;
    kd[i] = r.dforce_dd;
    cd[i] = r.dforce_dv;
    if (e.internal_state < 0) continue;
    // Laws with memory act through their state: their direct tangent goes
    // into A only (LinearModel::stiffness/damping hold the memoryless ones).
    k_state_laws += r.dforce_dd * E.row(i).transpose() * E.row(i);
    c_state_laws += r.dforce_dv * E.row(i).transpose() * E.row(i);
    force_from_state.col(e.internal_state) = -r.dforce_ds * E.row(i).transpose();
    state_rate.block(e.internal_state, 0, 1, n) = r.drate_dd * E.row(i);
    state_rate.block(e.internal_state, n, 1, n) = r.drate_dv * E.row(i);
    state_rate(e.internal_state, 2 * n + e.internal_state) = r.drate_ds;
  }
  // Tyres taken in contact, at their static deflection: each law's tangent
  // (a footprint tyre's 2Kα grows with its load).
  Eigen::VectorXd kt(nt), ct(nt);
  for (int i = 0; i < nt; ++i) {
    const StaticContact r = contact_tangent(model.tires[std::size_t(i)], st.tire_deflection[i]);
    kt[i] = -r.tangent;
    ct[i] = -r.damping;
  }
  lin.tire_stiffness = kt;
  lin.tire_damping = ct;
  if (nt) lin.ignored.push_back("tyre lift-off");
  for (int i = 0; i < nt; ++i)
    if (const char* ignores = tire_kind_traits(model.tires[std::size_t(i)].kind).linearisation_ignores)
      lin.ignored.push_back(fmt::format(fmt::runtime(ignores), model.tire_names[std::size_t(i)]));

  Eigen::VectorXd kd_memoryless = kd, cd_memoryless = cd;
  for (Eigen::Index i = 0; i < ne; ++i)
    if (model.elements[std::size_t(i)].internal_state >= 0) kd_memoryless[i] = cd_memoryless[i] = 0;
  lin.stiffness = E.transpose() * kd_memoryless.asDiagonal() * E + T.transpose() * kt.asDiagonal() * T;
  lin.damping = E.transpose() * cd_memoryless.asDiagonal() * E + T.transpose() * ct.asDiagonal() * T;

  const Eigen::MatrixXd& minv = model.mass_inverse;
  lin.a = Eigen::MatrixXd::Zero(ns, ns);
  lin.a.block(0, n, n, n).setIdentity();
  lin.a.block(n, 0, n, n) = -minv * (lin.stiffness + k_state_laws);
  lin.a.block(n, n, n, n) = -minv * (lin.damping + c_state_laws);
  if (ni) {
    lin.a.block(n, 2 * n, n, ni) = minv * force_from_state;
    lin.a.block(2 * n, 0, ni, ns) = state_rate;
  }
  lin.b_road = Eigen::MatrixXd::Zero(ns, nt);
  lin.b_rate = Eigen::MatrixXd::Zero(ns, nt);
  if (nt) {
    lin.b_road.block(n, 0, n, nt) = minv * T.transpose() * kt.asDiagonal();
    lin.b_rate.block(n, 0, n, nt) = minv * T.transpose() * ct.asDiagonal();
  }
  // Horizontal contact forces. A footprint or enveloping tyre pushes along
  // the normal of its contact plane: f_x = −W·tan γ ≈ −W·r'/U for a road of
  // slope r'/U under a static load W. Slip forces: F' = −(C/σ)·v − (U/σ)·F.
  const auto& TX = model.tire_longitudinal_rows;
  for (int i = 0; i < nt; ++i) {
    const Tire& t = model.tires[std::size_t(i)];
    if (tire_kind_traits(t.kind).horizontal_contact && speed > 0)
      lin.b_rate.block(n, i, n, 1) += minv * TX.row(i).transpose() * (-st.tire_load[i] / speed);
    for (auto [f, rows] : {std::pair{&t.lateral, &model.tire_lateral_rows}, std::pair{&t.longitudinal, &TX}}) {
      if (!f->active()) continue;
      const int col = 2 * n + f->internal_state;
      lin.a.block(n, col, n, 1) = minv * rows->row(i).transpose();
      lin.a.block(col, n, 1, n) = -slip_spring(*f) * rows->row(i);
      lin.a(col, col) = -speed / f->relaxation_length;
    }
  }

  for (const Channel& ch : model.channels) {
    ChannelRow r{Eigen::RowVectorXd::Zero(ns), Eigen::RowVectorXd::Zero(ns), Eigen::RowVectorXd::Zero(nt),
                 Eigen::RowVectorXd::Zero(nt)};
    const Eigen::Index i = ch.index;
    switch (ch.source) {
      case ChannelSource::kinematic:
        if (ch.quantity == ChannelQuantity::displacement) r.state.head(n) = model.kinematic_rows.row(i);
        else if (ch.quantity == ChannelQuantity::velocity) r.state.segment(n, n) = model.kinematic_rows.row(i);
        else r.state_rate.segment(n, n) = model.kinematic_rows.row(i);
        break;
      case ChannelSource::element: {
        const ForceElement& e = model.elements[std::size_t(i)];
        if (ch.quantity == ChannelQuantity::deflection) {
          r.state.head(n) = E.row(i);
        } else if (ch.quantity == ChannelQuantity::deflection_rate) {
          r.state.segment(n, n) = E.row(i);
        } else {
          r.state.head(n) = kd[i] * E.row(i);
          r.state.segment(n, n) = cd[i] * E.row(i);
          if (e.internal_state >= 0) r.state[2 * n + e.internal_state] = tangent[std::size_t(i)].dforce_ds;
        }
        break;
      }
      case ChannelSource::tire:
        if (ch.quantity == ChannelQuantity::deflection) {
          r.state.head(n) = T.row(i);
          r.road[i] = -1;
        } else {
          // Dynamic force k·h + c·h' (total force = static − that).
          const double sign = ch.quantity == ChannelQuantity::force ? -1.0 : 1.0;
          r.state.head(n) = sign * kt[i] * T.row(i);
          r.state.segment(n, n) = sign * ct[i] * T.row(i);
          r.road[i] = -sign * kt[i];
          r.road_rate[i] = -sign * ct[i];
        }
        break;
      case ChannelSource::total_tire:
        for (int t = 0; t < nt; ++t) {
          r.state.head(n) -= kt[t] * T.row(t);
          r.state.segment(n, n) -= ct[t] * T.row(t);
          r.road[t] = kt[t];
          r.road_rate[t] = ct[t];
        }
        break;
    }
    lin.channels.push_back(std::move(r));
  }
  return lin;
}

Eigen::MatrixXcd frequency_response(const LinearModel& lin, double omega) {
  using C = std::complex<double>;
  const C jw(0.0, omega);
  Eigen::MatrixXcd sys = -lin.a.cast<C>();
  sys.diagonal().array() += jw;
  const Eigen::MatrixXcd input = lin.b_road.cast<C>() + jw * lin.b_rate.cast<C>();
  const Eigen::MatrixXcd x = sys.partialPivLu().solve(input);  // ns × tyres
  Eigen::MatrixXcd h(Eigen::Index(lin.channels.size()), input.cols());
  for (std::size_t c = 0; c < lin.channels.size(); ++c) {
    const ChannelRow& r = lin.channels[c];
    const Eigen::RowVectorXcd on_x = r.state.cast<C>() + jw * r.state_rate.cast<C>();
    h.row(Eigen::Index(c)) = on_x * x + r.road.cast<C>() + jw * r.road_rate.cast<C>();
  }
  return h;
}

void check_linear_stability(const LinearModel& lin, const Model* model, const std::string& what) {
  static const std::vector<std::string> none;
  const std::vector<std::string>& coordinates = model ? model->dof_names : none;
  const Eigen::Index ns = lin.a.rows();
  if (ns == 0) return;
  // The fastest-growing eigenvalue beyond rounding (rigid-body and
  // integrator modes sit at λ = 0), or −1.
  const auto fastest_growing = [](const Eigen::VectorXcd& lambda) {
    double radius = 0;
    for (const auto& l : lambda) radius = std::max(radius, std::abs(l));
    const double tolerance = 1e-8 * (1.0 + radius);
    Eigen::Index worst = -1;
    for (Eigen::Index i = 0; i < lambda.size(); ++i)
      if (lambda[i].real() > tolerance && (worst < 0 || lambda[i].real() > lambda[worst].real())) worst = i;
    return worst;
  };
  // Eigenvalues only; the eigenvectors, which name the growing mode, only
  // when there is one.
  Eigen::EigenSolver<Eigen::MatrixXd> solver(lin.a, false);
  if (solver.info() != Eigen::Success) throw NumericalError("the state-matrix eigenproblem did not converge");
  if (fastest_growing(solver.eigenvalues()) < 0) return;
  solver.compute(lin.a, true);
  const Eigen::VectorXcd lambda = solver.eigenvalues();
  const Eigen::Index worst = fastest_growing(lambda);
  if (worst < 0) return;
  // The coordinate holding most of the growing motion's kinetic energy.
  const Eigen::VectorXcd v = solver.eigenvectors().col(worst);
  std::string dominant = "an internal state";
  double best = -1;
  for (Eigen::Index q = 0; q < lin.dof; ++q) {
    const double energy = std::norm(v[q]) * (q < lin.mass.rows() ? std::abs(lin.mass(q, q)) : 1.0);
    if (energy > best) {
      best = energy;
      dominant = std::size_t(q) < coordinates.size() ? coordinates[std::size_t(q)] : fmt::format("coordinate {}", q + 1);
    }
  }
  const std::complex<double> l = lambda[worst];
  const double hz = std::abs(l.imag()) / (2 * M_PI);
  const std::string motion =
      hz > 0 ? fmt::format("an oscillation at {:.3g} Hz with damping ratio {:.2f}", hz, -l.real() / std::abs(l))
             : std::string("a motion without oscillation");
  throw InputError(model ? model->source : "", 0, "model", fmt::format(
      "the linearisation about static equilibrium is unstable: {} dominated by {} grows at {:.3g} 1/s (an "
      "eigenvalue of the state matrix with a positive real part); a negative slope of a force–velocity or "
      "force–deflection curve, or a negative damping or stiffness, feeds energy in, so there is no steady "
      "state for {} to describe (`modes` lists the modes; `simulate` shows the motion in time)",
      motion, dominant, l.real(), what));
}

}  // namespace roughride
