#include "roughride/solve/modal.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <algorithm>
#include <complex>
#include <limits>
#include <map>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "roughride/error.hpp"
#include "roughride/model/element_law.hpp"
#include "roughride/solve/linearize.hpp"
#include "roughride/model/slip_springs.hpp"

namespace roughride {

namespace {

// Modes that share their dominant coordinate (a pair of wheels on an axle:
// both rear wheels' bounce and tramp read "wheel_rl.z") are told apart by
// the next coordinate's share and phase: "wheel_rl.z + wheel_rr.z" (in
// phase) against "wheel_rl.z − wheel_rr.z" (in opposition).
void label_alike_modes(const Model& model, std::vector<Mode>& modes) {
  std::map<std::string, int> count;
  for (const Mode& m : modes) ++count[m.dominant];
  for (Mode& m : modes) {
    if (count[m.dominant] < 2) continue;
    const Eigen::ArrayXd energy = model.full_inertia.array() * m.shape.array().square();
    Eigen::Index first, second = -1;
    energy.maxCoeff(&first);
    double best = 0;
    for (Eigen::Index k = 0; k < energy.size(); ++k)
      if (k != first && energy[k] > best) best = energy[k], second = k;
    if (second < 0 || !(best > 0.05 * energy[first])) continue;
    const bool same_phase = m.shape[first] * m.shape[second] > 0;
    m.dominant = fmt::format("{} {} {}", model.full_dof_names[std::size_t(first)], same_phase ? "+" : "−",
                             model.full_dof_names[std::size_t(second)]);
  }
}

}  // namespace

ModalResult modal_analysis(const Model& model) {
  const LinearModel lin = linearize(model);
  const int n = model.dof();
  ModalResult result;
  result.ignored = lin.ignored;

  // Undamped modes see a series spring–damper with its damper locked: its
  // spring's direct tangent ∂F/∂d from the law (friction stays out, as in A).
  Eigen::MatrixXd k = lin.stiffness;
  for (std::size_t i = 0; i < model.elements.size(); ++i) {
    const ForceElement& e = model.elements[i];
    if (e.internal_state < 0 || !law_is_linearizable(e.law)) continue;
    const Eigen::Index r = Eigen::Index(i);
    const double kd = element_response<true>(model, e, model.static_state.element_deflection[r], 0.0,
                                             model.static_state.internal[e.internal_state]).dforce_dd;
    k += kd * model.element_rows.row(r).transpose() * model.element_rows.row(r);
  }
  add_slip_springs(model, k);  // a tyre's slip force is a series spring–damper too
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> undamped(k, model.mass);
  if (undamped.info() != Eigen::Success) throw NumericalError("the undamped eigenproblem did not converge");

  Eigen::EigenSolver<Eigen::MatrixXd> damped(lin.a);
  if (damped.info() != Eigen::Success) throw NumericalError("the state-matrix eigenproblem did not converge");
  const Eigen::VectorXcd lambda = damped.eigenvalues();
  const Eigen::MatrixXcd vectors = damped.eigenvectors();
  std::vector<bool> used(std::size_t(lambda.size()), false);
  const Eigen::MatrixXcd mass_c = model.mass.cast<std::complex<double>>();

  // Mode shapes and labels from the undamped problem.
  std::vector<Eigen::VectorXd> phis;
  for (int i = 0; i < n; ++i) {
    Mode m;
    m.index = i + 1;
    m.undamped_hz = std::sqrt(std::max(undamped.eigenvalues()[i], 0.0)) / (2 * M_PI);
    phis.push_back(undamped.eigenvectors().col(i));
    m.shape = model.coordinate_map * phis.back();
    Eigen::Index dom;
    (model.full_inertia.array() * m.shape.array().square()).maxCoeff(&dom);
    m.dominant = model.full_dof_names[std::size_t(dom)];
    result.modes.push_back(std::move(m));
  }

  // Pair each undamped mode with an oscillatory state-matrix eigenvalue: the
  // mass-weighted modal assurance criterion (MAC) of the shapes, discounted by
  // the distance between |λ| and ω, matched greedily best-first over all
  // pairs. Heavy, non-proportional damping rotates the damped shapes, so a
  // mode-by-mode choice would steal partners.
  // Repeated frequencies (identical wheels, the rings of 22 tyres) make the
  // shapes within their cluster arbitrary combinations, so a damped shape is
  // matched against the cluster's subspace: the MAC summed over the
  // cluster's (mass-orthogonal) shapes, its projection onto the subspace.
  std::vector<int> cluster_begin(static_cast<std::size_t>(n)), cluster_end(static_cast<std::size_t>(n));
  for (int i = 0; i < n;) {
    const double wi = result.modes[std::size_t(i)].undamped_hz;
    int j = i + 1;
    while (j < n && std::abs(result.modes[std::size_t(j)].undamped_hz - wi) <= 1e-6 * std::max(wi, 1e-9)) ++j;
    for (int k = i; k < j; ++k) cluster_begin[std::size_t(k)] = i, cluster_end[std::size_t(k)] = j;
    i = j;
  }
  struct Candidate { double score; int mode; Eigen::Index eig; };
  std::vector<Candidate> candidates;
  for (int i = 0; i < n; ++i) {
    const double w = 2 * M_PI * result.modes[std::size_t(i)].undamped_hz;
    for (Eigen::Index kk = 0; kk < lambda.size(); ++kk) {
      if (lambda[kk].imag() <= 1e-9 * std::abs(lambda[kk])) continue;
      const Eigen::VectorXcd v = vectors.col(kk).head(n);
      const double vv = std::real(v.dot(mass_c * v));
      double mac = 0;
      for (int j = cluster_begin[std::size_t(i)]; j < cluster_end[std::size_t(i)]; ++j) {
        const Eigen::VectorXcd phic = phis[std::size_t(j)].cast<std::complex<double>>();
        const double den = std::real(phic.dot(mass_c * phic)) * vv;
        if (den > 0) mac += std::norm(phic.dot(mass_c * v)) / den;
      }
      if (mac < 0.3) continue;
      const double ratio = w > 0 ? std::abs(std::log(std::abs(lambda[kk]) / w)) : 0.0;
      candidates.push_back({mac * std::exp(-2.0 * ratio), i, kk});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  std::vector<bool> mode_done(std::size_t(n), false);
  for (const Candidate& c : candidates) {
    if (mode_done[std::size_t(c.mode)] || used[std::size_t(c.eig)]) continue;
    mode_done[std::size_t(c.mode)] = true;
    used[std::size_t(c.eig)] = true;
    const std::complex<double> l = lambda[c.eig];
    result.modes[std::size_t(c.mode)].damped_hz = l.imag() / (2 * M_PI);
    result.modes[std::size_t(c.mode)].damping_ratio = -l.real() / std::abs(l);
  }
  for (int i = 0; i < n; ++i) {
    if (mode_done[std::size_t(i)]) continue;
    // Overdamped: no oscillatory eigenvalue of this shape. Report the modal
    // (proportional-damping) estimate, at least 1.
    const Eigen::VectorXd& phi = phis[std::size_t(i)];
    const double w = 2 * M_PI * result.modes[std::size_t(i)].undamped_hz;
    const double zeta = w > 0 ? phi.dot(lin.damping * phi) / (2 * w * phi.dot(model.mass * phi)) : 1.0;
    result.modes[std::size_t(i)].damped_hz = 0;
    result.modes[std::size_t(i)].damping_ratio = std::max(zeta, 1.0);
  }
  label_alike_modes(model, result.modes);
  return result;
}

std::vector<std::string> modal_notes(const ModalResult& result) {
  std::vector<std::string> notes;
  std::vector<std::string> growing;
  for (const Mode& m : result.modes)
    if (m.damping_ratio < 0) growing.push_back(fmt::format("{} (damping ratio {:.2f})", m.index, m.damping_ratio));
  if (!growing.empty())
    notes.push_back(fmt::format("mode{} {} grow{} instead of decaying: the linearisation is unstable (a negative "
                                "slope, damping or stiffness feeds energy in), so the frequency-domain verbs refuse "
                                "this model",
                                growing.size() > 1 ? "s" : "", fmt::join(growing, ", "), growing.size() > 1 ? "" : "s"));
  std::vector<std::string> above;
  for (const Mode& m : result.modes)
    if (m.damped_hz > m.undamped_hz * (1 + 1e-6))
      above.push_back(fmt::format("{} ({:.4f} against {:.4f} Hz)", m.index, m.damped_hz, m.undamped_hz));
  if (!above.empty())
    notes.push_back(fmt::format("the damped frequency exceeds the undamped one in mode{} {}: the dampers are not "
                                "proportional to the masses and springs, so they couple the modes, and the coupled, "
                                "damped motion can be faster than the mode alone; the undamped frequency is the "
                                "mode's without dampers",
                                above.size() > 1 ? "s" : "", fmt::join(above, ", ")));
  return notes;
}

double slowest_decay_rate(const Model& model, double speed) {
  const LinearModel lin = linearize(model, speed);
  if (lin.a.rows() == 0) return 0;
  const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(lin.a, false).eigenvalues();
  double slowest = std::numeric_limits<double>::infinity();
  for (const auto& l : lambda) slowest = std::min(slowest, -l.real());
  return std::isfinite(slowest) ? slowest : 0.0;
}

}  // namespace roughride
