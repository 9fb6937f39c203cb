#include "roughride/solve/linearize.hpp"

#include <Eigen/Dense>
#include <fmt/format.h>

#include "roughride/model/element_law.hpp"
#include "roughride/tire/point.hpp"

namespace roughride {

LinearModel linearize(const Model& model) {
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
  // Tyres taken in contact: the point law's contact tangent.
  Eigen::VectorXd kt(nt), ct(nt);
  for (int i = 0; i < nt; ++i) {
    const TireResponse r = point_tire_contact_tangent(model.tires[std::size_t(i)]);
    kt[i] = -r.dload_dh;
    ct[i] = -r.dload_dhdot;
  }
  if (nt) lin.ignored.push_back("tyre lift-off");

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

}  // namespace roughride
