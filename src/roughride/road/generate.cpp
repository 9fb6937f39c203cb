#include "roughride/road/generate.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <cmath>
#include <complex>
#include <iostream>
#include <random>

#include "roughride/error.hpp"
#include "roughride/warnings.hpp"
#include "roughride/limits.hpp"
#include "roughride/random.hpp"
#include "roughride/io/spec.hpp"
#include "roughride/signal/spectrum.hpp"

namespace roughride {
namespace {

using cpx = std::complex<double>;

using detail::PortableRandom;

std::size_t sample_count(double length, double dx) {
  if (!(dx > 0)) throw InputError("", 0, "dx", "sample interval must be positive");
  if (!(length > 0)) throw InputError("", 0, "length", "length must be positive");
  const double n = std::floor(length / dx + 1e-9) + 1.0;
  if (n < 2) throw InputError("", 0, "length", fmt::format("length {:.6g} m is shorter than one interval {:.6g} m", length, dx));
  check_sample_count(n, fmt::format("a road of {:g} m at {:g} m", length, dx), "", 0, "length");
  return std::size_t(n);
}

RoadProfile empty_profile(double dx, int tracks, const std::string& source) {
  if (tracks != 1 && tracks != 2) throw InputError("", 0, "tracks", fmt::format("{} tracks: use 1 or 2", tracks));
  RoadProfile road;
  road.source = source;
  road.dx = dx;
  road.x0 = 0.0;
  road.track_names = tracks == 1 ? std::vector<std::string>{"z"} : std::vector<std::string>{"left", "right"};
  road.tracks.assign(std::size_t(tracks), std::vector<double>());
  return road;
}

RoadProfile generate_fft(const RoadPsd& psd, const GenerateOptions& o) {
  const std::size_t n = sample_count(o.length, o.dx);
  RoadProfile road = empty_profile(o.dx, o.tracks, psd.spec);
  const std::size_t m = fft_fast_size(n);
  const double df = 1.0 / (double(m) * o.dx);
  const double nyquist = 0.5 / o.dx;
  double lo = o.n_min;
  if (lo < 0) lo = (psd.kind == PsdKind::iso8608 || psd.kind == PsdKind::powerlaw) ? 0.011 : 0.0;
  const double hi = o.n_max > 0 ? o.n_max : nyquist;
  if (hi > nyquist * (1 + 1e-12))
    throw InputError("", 0, "band", fmt::format("upper band edge {:.6g} cycles/m is above the Nyquist frequency {} of dx = {:.6g} m",
                                                hi, nyquist, o.dx));
  if (!(lo < hi)) throw InputError("", 0, "band", fmt::format("band {}:{} is empty", lo, hi));

  PortableRandom rng(o.seed);
  const std::size_t bins = m / 2;  // coefficients 0..m/2; DC and Nyquist stay zero
  // Phases for every bin, whether in the band or not, so that changing the
  // band does not reshuffle the realisation.
  std::vector<double> amplitude(bins + 1, 0.0);
  for (std::size_t k = 1; k < bins; ++k) {
    const double nk = double(k) * df;
    if (nk >= lo && nk <= hi) amplitude[k] = std::sqrt(2.0 * psd.gd(nk) * df);
  }
  const double scale = 0.5 * double(m);  // irfft convention: cosine amplitude A -> coefficient m·A/2
  std::vector<cpx> left(bins + 1, cpx(0.0, 0.0));
  for (std::size_t k = 1; k < bins; ++k) left[k] = std::polar(scale * amplitude[k], 2.0 * M_PI * rng.uniform());

  const bool two = o.tracks == 2;
  const auto kind = o.coherence.kind;
  std::vector<cpx> right;
  if (two && kind != CoherenceModel::Kind::full) {
    // Right track = H1·(left's noise) + H2·(independent noise), |H1|² = γ²,
    // |H2|² = 1 − γ², both real (zero phase): the auto-spectra are equal and
    // the cross-spectrum is γ·Gd, so the coherence is γ² (road synthesis).
    CoherenceModel coh = o.coherence;
    if (coh.kind == CoherenceModel::Kind::parametric && !coh.w_given) coh.w = psd.waviness();
    right.assign(bins + 1, cpx(0.0, 0.0));
    for (std::size_t k = 1; k < bins; ++k) {
      const double phase = 2.0 * M_PI * rng.uniform();
      const double g2 = std::clamp(coh.gamma2(double(k) * df), 0.0, 1.0);
      right[k] = std::sqrt(g2) * left[k] + std::sqrt(1.0 - g2) * std::polar(scale * amplitude[k], phase);
    }
  }
  amplitude.clear();
  amplitude.shrink_to_fit();
  // irfft works in its argument's buffer; release each spectrum as soon as
  // its track exists (peak: two spectra and one track, or one spectrum and
  // two tracks: 3 × the samples of one track).
  road.tracks[0] = irfft(std::move(left), m);
  std::vector<cpx>().swap(left);
  road.tracks[0].resize(n);
  if (two) {
    if (kind == CoherenceModel::Kind::full) {
      road.tracks[1] = road.tracks[0];
    } else {
      road.tracks[1] = irfft(std::move(right), m);
      std::vector<cpx>().swap(right);
      road.tracks[1].resize(n);
    }
  }
  return road;
}

// Square root of a covariance matrix that may be numerically singular
// (Cholesky would fail): V·sqrt(max(λ, 0)).
Eigen::MatrixXd covariance_root(const Eigen::MatrixXd& c) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (c + c.transpose()));
  const Eigen::VectorXd s = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return es.eigenvectors() * s.asDiagonal();
}

// A continuous linear system in distance, ẋ = A x + B w, driven by
// independent white noises w of unit two-sided density; each row of C is one
// output track.
struct LinearSystem {
  Eigen::MatrixXd a, b, c;
};

template <int K>
void sample_loop(const Eigen::MatrixXd& phi_in, const Eigen::MatrixXd& lq_in, const Eigen::MatrixXd& lp_in,
                 const Eigen::MatrixXd& c, std::size_t n, PortableRandom& rng, std::vector<std::vector<double>*>& out) {
  using Mat = Eigen::Matrix<double, K, K>;
  using Vec = Eigen::Matrix<double, K, 1>;
  const Mat phi = phi_in, lq = lq_in, lp = lp_in;
  const Eigen::Index k = phi_in.rows();
  std::vector<Vec> rows(out.size());
  for (std::size_t t = 0; t < out.size(); ++t) rows[t] = c.row(Eigen::Index(t)).transpose();
  Vec v;
  v.resize(k);
  const auto normals = [&]() -> const Vec& {
    for (Eigen::Index i = 0; i < k; ++i) v(i) = rng.normal();
    return v;
  };
  for (auto* z : out) z->resize(n);
  // Start in the stationary distribution: no settling transient.
  Vec x = lp * normals();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t t = 0; t < out.size(); ++t) (*out[t])[i] = rows[t].dot(x);
    x = phi * x + lq * normals();
  }
}

// Samples the outputs at x = 0, dx, … exactly (no discretisation error: the
// sampled state sequence has the continuous process's covariance).
void sample_system(const LinearSystem& sys, double dx, std::size_t n, PortableRandom& rng,
                   std::vector<std::vector<double>*> out) {
  const Eigen::Index k = sys.a.rows();
  // White noise of unit two-sided density in the convention variance = ∫S dΩ
  // has autocorrelation 2π·δ(ξ): intensity q = 2π.
  const Eigen::MatrixXd qbb = 2.0 * M_PI * sys.b * sys.b.transpose();
  // Van Loan: exp([[-A, qBBᵀ], [0, Aᵀ]]·dx) yields Φ = exp(A·dx) and the
  // exact covariance of the noise accumulated over one interval.
  Eigen::MatrixXd vl = Eigen::MatrixXd::Zero(2 * k, 2 * k);
  vl.topLeftCorner(k, k) = -sys.a;
  vl.topRightCorner(k, k) = qbb;
  vl.bottomRightCorner(k, k) = sys.a.transpose();
  const Eigen::MatrixXd e = (vl * dx).exp();
  const Eigen::MatrixXd phi = e.bottomRightCorner(k, k).transpose();
  const Eigen::MatrixXd qd = phi * e.topRightCorner(k, k);
  // Stationary covariance: A P + P Aᵀ + qBBᵀ = 0, solved as a k²×k² system.
  Eigen::MatrixXd kron = Eigen::MatrixXd::Zero(k * k, k * k);
  const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(k, k);
  for (Eigen::Index i = 0; i < k; ++i)
    for (Eigen::Index j = 0; j < k; ++j) {
      kron.block(k * i, k * j, k, k) += id(i, j) * sys.a;
      kron.block(k * i, k * j, k, k) += sys.a(i, j) * id;
    }
  const Eigen::MatrixXd rhs = -qbb;
  const Eigen::VectorXd vecp = kron.fullPivLu().solve(Eigen::Map<const Eigen::VectorXd>(rhs.data(), k * k));
  const Eigen::MatrixXd p = Eigen::Map<const Eigen::MatrixXd>(vecp.data(), k, k);
  const Eigen::MatrixXd lp = covariance_root(p), lq = covariance_root(qd);

  // The per-sample loop is the hot part: fixed-size matrices for the
  // state counts used (3: one track, 8: two with the rational coherence).
  if (k == 3)
    sample_loop<3>(phi, lq, lp, sys.c, n, rng, out);
  else if (k == 8)
    sample_loop<8>(phi, lq, lp, sys.c, n, rng, out);
  else
    sample_loop<Eigen::Dynamic>(phi, lq, lp, sys.c, n, rng, out);
}

// The hac shaping filter G in controllable canonical form (3 states; input
// enters the last state, output row c).
Eigen::Matrix3d hac_a(const HacShapingFilter& f) {
  Eigen::Matrix3d a;
  a << 0, 1, 0, 0, 0, 1, -f.a0, -f.a1, -f.a2;
  return a;
}
Eigen::RowVector3d hac_c(const HacShapingFilter& f) { return {f.b0, f.b1, f.b2}; }

// Two tracks with the rational coherence: left = G·w1, right = G·(H1·w1 +
// H2·w2), H1 and H2 sharing the denominator (8 states: G left, the second-
// order coherence filter, G right). Equal auto-spectra because |H1|² + |H2|²
// = 1; coherence |H1|².
LinearSystem rational_two_track(const HacShapingFilter& g, const RationalCoherenceFilter& h) {
  LinearSystem s;
  s.a = Eigen::MatrixXd::Zero(8, 8);
  s.b = Eigen::MatrixXd::Zero(8, 2);
  s.c = Eigen::MatrixXd::Zero(2, 8);
  s.a.block<3, 3>(0, 0) = hac_a(g);
  s.a.block<3, 3>(5, 5) = hac_a(g);
  s.c.block<1, 3>(0, 0) = hac_c(g);
  s.c.block<1, 3>(1, 5) = hac_c(g);
  s.b(2, 0) = 1.0;  // w1 drives the left G
  // v = H1 w1 + H2 w2 in observable canonical form: with the monic
  // denominator s² + δ1 s + δ0, N(s) = n2·den + (n1 − n2δ1)s + (n0 − n2δ0),
  // so v = Cv xv + n2·w (direct feed-through) and the remainder is strictly proper.
  const double d1 = h.den.c1 / h.den.c2, d0 = h.den.c0 / h.den.c2;
  s.a.block(3, 3, 2, 2) << 0, -d0, 1, -d1;
  const Quadratic* num[2] = {&h.h1, &h.h2};
  Eigen::RowVector2d feed;
  for (int j = 0; j < 2; ++j) {
    const double n2 = num[j]->c2 / h.den.c2, n1 = num[j]->c1 / h.den.c2, n0 = num[j]->c0 / h.den.c2;
    s.b(3, j) = n0 - n2 * d0;
    s.b(4, j) = n1 - n2 * d1;
    feed(j) = n2;
  }
  // v = xv[1] + feed·w enters the right G's last state.
  s.a(7, 4) += 1.0;
  s.b.row(7) += feed;
  return s;
}

RoadProfile generate_filter(const RoadPsd& psd, const GenerateOptions& o) {
  if (psd.kind != PsdKind::hac)
    throw InputError("", 0, "method", "method 'filter' needs the rational off-road PSD (hac:…)");
  if (o.n_min >= 0 || o.n_max > 0)
    throw InputError("", 0, "band", "a band does not apply to method 'filter' (the shaping filter has none)");
  using K = CoherenceModel::Kind;
  const auto kind = o.coherence.kind;
  if (o.tracks == 2 && kind != K::none && kind != K::full && kind != K::rational)
    throw InputError("", 0, "coherence",
                     "method 'filter' supports coherence none, full, paper-fit or rational:…; use method fft");
  const std::size_t n = sample_count(o.length, o.dx);
  RoadProfile road = empty_profile(o.dx, o.tracks, psd.spec);
  const HacShapingFilter f = hac_shaping_filter(psd.mu);
  PortableRandom rng(o.seed);
  if (o.tracks == 2 && kind == K::rational) {
    const RationalCoherenceFilter h = rational_coherence_filter(o.coherence);
    if (!(h.den.c2 > 0))
      throw InputError("", 0, "d2", "method 'filter' needs a second-order denominator (d2 ≠ 0); use method fft");
    if (h.scaled)
      warn(fmt::format("the rational coherence reaches {:.4g} > 1; method 'filter' "
                               "scales H1 by 1/sqrt({:.4g}) so that 1 - |H1|^2 >= 0",
                               h.max_gamma2, h.max_gamma2));
    sample_system(rational_two_track(f, h), o.dx, n, rng, {&road.tracks[0], &road.tracks[1]});
    return road;
  }
  LinearSystem g{hac_a(f), Eigen::Vector3d(0, 0, 1), hac_c(f)};
  // Independent tracks: the second record continues the same random stream.
  const std::size_t runs = (o.tracks == 2 && kind == K::none) ? 2 : 1;
  for (std::size_t t = 0; t < runs; ++t) sample_system(g, o.dx, n, rng, {&road.tracks[t]});
  if (o.tracks == 2 && runs == 1) road.tracks[1] = road.tracks[0];
  return road;
}

}  // namespace

RoadProfile generate_profile(const RoadPsd& psd, const GenerateOptions& options) {
  if (options.tracks != 1 && options.tracks != 2)
    throw InputError("", 0, "tracks", fmt::format("{} tracks: use 1 or 2", options.tracks));
  if (options.method == "fft") return generate_fft(psd, options);
  if (options.method == "filter") return generate_filter(psd, options);
  throw InputError("", 0, "method", fmt::format("unknown method '{}' (fft or filter)", options.method));
}

RoadProfile flat_profile(double length, double dx, int tracks) {
  const std::size_t n = sample_count(length, dx);
  RoadProfile road = empty_profile(dx, tracks, "flat");
  for (auto& t : road.tracks) t.assign(n, 0.0);
  return road;
}

}  // namespace roughride
