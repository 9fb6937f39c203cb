#include "roughride/solve/linearize.hpp"

#include <Eigen/Dense>
#include <fmt/format.h>

#include "roughride/solve/forces.hpp"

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

  // Tangent stiffness/damping of each element at static equilibrium.
  const Eigen::Index ne = Eigen::Index(model.elements.size());
  Eigen::VectorXd kd = Eigen::VectorXd::Zero(ne), cd = Eigen::VectorXd::Zero(ne);
  for (Eigen::Index i = 0; i < ne; ++i) {
    const ForceElement& e = model.elements[std::size_t(i)];
    const double d = st.element_deflection[i];
    switch (e.law) {
      case ForceLaw::linear:
        kd[i] = e.stiffness;
        cd[i] = e.damping;
        break;
      case ForceLaw::curve: {
        double slope = 0;
        if (e.curve_d_count) {
          interpolate_table(&model.curve_x[e.curve_d_begin], &model.curve_f[e.curve_d_begin], e.curve_d_count, d, &slope);
          kd[i] = slope;
        }
        if (e.curve_v_count) {
          interpolate_table(&model.curve_x[e.curve_v_begin], &model.curve_f[e.curve_v_begin], e.curve_v_count, 0.0, &slope);
          cd[i] = slope;
        }
        break;
      }
      case ForceLaw::bump_stop: {
        const double penetration = e.side > 0 ? d - e.gap : -d - e.gap;
        if (penetration > 0) kd[i] = e.stiffness, cd[i] = e.damping;
        break;
      }
      case ForceLaw::friction:
        lin.ignored.push_back(fmt::format("friction element '{}'", model.element_names[std::size_t(i)]));
        break;
      case ForceLaw::series:
        break;
    }
  }
  Eigen::VectorXd kt(nt), ct(nt);
  for (int i = 0; i < nt; ++i) kt[i] = model.tires[std::size_t(i)].stiffness, ct[i] = model.tires[std::size_t(i)].damping;
  if (nt) lin.ignored.push_back("tyre lift-off");

  const auto& E = model.element_rows;
  const auto& T = model.tire_rows;
  lin.stiffness = E.transpose() * kd.asDiagonal() * E + T.transpose() * kt.asDiagonal() * T;
  lin.damping = E.transpose() * cd.asDiagonal() * E + T.transpose() * ct.asDiagonal() * T;

  // Series elements: F = k(d − s), s' = F/c.
  Eigen::MatrixXd k_series_zz = Eigen::MatrixXd::Zero(n, n), k_series_zs = Eigen::MatrixXd::Zero(n, ni);
  Eigen::MatrixXd s_from_z = Eigen::MatrixXd::Zero(ni, n);
  Eigen::VectorXd s_from_s = Eigen::VectorXd::Zero(ni);
  for (Eigen::Index i = 0; i < ne; ++i) {
    const ForceElement& e = model.elements[std::size_t(i)];
    if (e.law != ForceLaw::series) continue;
    const Eigen::RowVectorXd row = E.row(i);
    k_series_zz += e.stiffness * row.transpose() * row;
    k_series_zs.col(e.internal_state) -= e.stiffness * row.transpose();
    s_from_z.row(e.internal_state) = e.stiffness / e.damping * row;
    s_from_s[e.internal_state] = -e.stiffness / e.damping;
  }

  const Eigen::MatrixXd& minv = model.mass_inverse;
  lin.a = Eigen::MatrixXd::Zero(ns, ns);
  lin.a.block(0, n, n, n).setIdentity();
  lin.a.block(n, 0, n, n) = -minv * (lin.stiffness + k_series_zz);
  lin.a.block(n, n, n, n) = -minv * lin.damping;
  if (ni) {
    lin.a.block(n, 2 * n, n, ni) = -minv * k_series_zs;
    lin.a.block(2 * n, 0, ni, n) = s_from_z;
    lin.a.block(2 * n, 2 * n, ni, ni) = s_from_s.asDiagonal();
  }
  lin.b_road = Eigen::MatrixXd::Zero(ns, nt);
  lin.b_rate = Eigen::MatrixXd::Zero(ns, nt);
  lin.b_road.block(n, 0, n, nt) = minv * T.transpose() * kt.asDiagonal();
  lin.b_rate.block(n, 0, n, nt) = minv * T.transpose() * ct.asDiagonal();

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
        } else if (e.law == ForceLaw::series) {
          r.state.head(n) = e.stiffness * E.row(i);
          r.state[2 * n + e.internal_state] = -e.stiffness;
        } else {
          r.state.head(n) = kd[i] * E.row(i);
          r.state.segment(n, n) = cd[i] * E.row(i);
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
