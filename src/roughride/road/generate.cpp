#include "roughride/road/generate.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <cmath>
#include <complex>
#include <random>

#include "roughride/error.hpp"
#include "roughride/limits.hpp"
#include "roughride/road/spec.hpp"
#include "roughride/signal/spectrum.hpp"

namespace roughride {
namespace {

using cpx = std::complex<double>;

// Random numbers that are the same on every machine: mt19937_64's sequence is
// fixed by the C++ standard, but std::uniform_real_distribution and
// std::normal_distribution are implementation-defined, so the transforms are
// written out here.
class PortableRandom {
 public:
  explicit PortableRandom(std::uint64_t seed) : engine_(seed) {}
  // Uniform on [0, 1) with 53 random bits.
  double uniform() { return double(engine_() >> 11) * 0x1.0p-53; }
  // Standard normal by Box–Muller (both outputs used).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = (double(engine_() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]: log stays finite
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0;
};

std::size_t sample_count(double length, double dx) {
  if (!(dx > 0)) throw InputError("", 0, "dx", "sample interval must be positive");
  if (!(length > 0)) throw InputError("", 0, "length", "length must be positive");
  const double n = std::floor(length / dx + 1e-9) + 1.0;
  if (n < 2) throw InputError("", 0, "length", fmt::format("length {} m is shorter than one interval {} m", length, dx));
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
    throw InputError("", 0, "band", fmt::format("upper band edge {} cycles/m is above the Nyquist frequency {} of dx = {} m",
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
    // the cross-spectrum is γ·Gd, so the coherence is γ² (roads.md §3).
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
Eigen::Matrix3d covariance_root(const Eigen::Matrix3d& c) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (c + c.transpose()));
  const Eigen::Vector3d s = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return es.eigenvectors() * s.asDiagonal();
}

RoadProfile generate_filter(const RoadPsd& psd, const GenerateOptions& o) {
  if (psd.kind != PsdKind::hac)
    throw InputError("", 0, "method", "method 'filter' needs the rational off-road PSD (hac:…)");
  if (o.n_min >= 0 || o.n_max > 0)
    throw InputError("", 0, "band", "a band does not apply to method 'filter' (the shaping filter has none)");
  const auto kind = o.coherence.kind;
  if (o.tracks == 2 && kind != CoherenceModel::Kind::none && kind != CoherenceModel::Kind::full)
    throw InputError("", 0, "coherence", "method 'filter' supports coherence none or full; use method fft");
  const std::size_t n = sample_count(o.length, o.dx);
  RoadProfile road = empty_profile(o.dx, o.tracks, psd.spec);
  const HacShapingFilter f = hac_shaping_filter(psd.mu);
  Eigen::Matrix3d a;
  a << 0, 1, 0, 0, 0, 1, -f.a0, -f.a1, -f.a2;
  const Eigen::Vector3d b(0, 0, 1);
  const Eigen::RowVector3d c(f.b0, f.b1, f.b2);
  // White noise of unit two-sided density in the convention variance = ∫S dΩ
  // has autocorrelation 2π·δ(ξ): intensity q = 2π.
  const double q = 2.0 * M_PI;
  // Van Loan: exp([[-A, qBBᵀ], [0, Aᵀ]]·dx) yields Φ = exp(A·dx) and the
  // exact covariance of the noise accumulated over one interval.
  Eigen::Matrix<double, 6, 6> vl = Eigen::Matrix<double, 6, 6>::Zero();
  vl.block<3, 3>(0, 0) = -a;
  vl.block<3, 3>(0, 3) = q * b * b.transpose();
  vl.block<3, 3>(3, 3) = a.transpose();
  const Eigen::Matrix<double, 6, 6> e = (vl * o.dx).exp();
  const Eigen::Matrix3d phi = e.block<3, 3>(3, 3).transpose();
  const Eigen::Matrix3d qd = phi * e.block<3, 3>(0, 3);
  // Stationary covariance: A P + P Aᵀ + q B Bᵀ = 0, solved as a 9×9 system.
  Eigen::Matrix<double, 9, 9> kron = Eigen::Matrix<double, 9, 9>::Zero();
  const Eigen::Matrix3d id = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      kron.block<3, 3>(3 * i, 3 * j) += id(i, j) * a;
      kron.block<3, 3>(3 * i, 3 * j) += a(i, j) * id;
    }
  const Eigen::Matrix3d rhs = -q * b * b.transpose();
  const Eigen::Matrix<double, 9, 1> vecp =
      kron.fullPivLu().solve(Eigen::Map<const Eigen::Matrix<double, 9, 1>>(rhs.data()));
  const Eigen::Matrix3d p = Eigen::Map<const Eigen::Matrix3d>(vecp.data());
  const Eigen::Matrix3d lp = covariance_root(p), lq = covariance_root(qd);

  PortableRandom rng(o.seed);
  const std::size_t runs = (o.tracks == 2 && kind == CoherenceModel::Kind::none) ? 2 : 1;
  for (std::size_t t = 0; t < runs; ++t) {
    std::vector<double>& z = road.tracks[t];
    z.resize(n);
    // Start in the stationary distribution: no settling transient.
    Eigen::Vector3d x = lp * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    for (std::size_t i = 0; i < n; ++i) {
      z[i] = c * x;
      x = phi * x + lq * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    }
  }
  if (o.tracks == 2 && runs == 1) road.tracks[1] = road.tracks[0];
  return road;
}

}  // namespace

double CoherenceModel::gamma2(double n) const {
  switch (kind) {
    case Kind::none:
      return 0.0;
    case Kind::full:
      return 1.0;
    case Kind::piecewise:
      return n <= n1 ? 1.0 - 0.9 * n / n1 : 0.1;
    case Kind::parametric: {
      const double omega = 2.0 * M_PI * n;
      return std::pow(1.0 + std::pow(omega * std::pow(track_width, a) / omega_p, w), -p);
    }
  }
  return 0.0;
}

CoherenceModel parse_coherence(const std::string& spec, double track_width) {
  const KeyValueSpec kv = parse_key_values(spec.empty() ? "none" : spec);
  CoherenceModel m;
  m.track_width = track_width;
  if (kv.kind == "none" || kv.kind == "independent") {
    kv.allow_only({});
    m.kind = CoherenceModel::Kind::none;
  } else if (kv.kind == "full" || kv.kind == "identical") {
    kv.allow_only({});
    m.kind = CoherenceModel::Kind::full;
  } else if (kv.kind == "piecewise") {
    kv.allow_only({"n1"});
    m.kind = CoherenceModel::Kind::piecewise;
    if (!kv.has("n1")) throw InputError("", 0, "n1", "piecewise coherence needs n1=… (cycles/m; n1 = f1/v)");
    m.n1 = kv.number("n1", 0);
    if (!(m.n1 > 0)) throw InputError("", 0, "n1", "n1 must be positive");
  } else if (kv.kind == "parametric") {
    kv.allow_only({"", "class", "omega_p", "p", "a", "w"});
    m.kind = CoherenceModel::Kind::parametric;
    const std::string cls = kv.text("class", kv.text(""));
    if (!cls.empty()) {
      // (Ωp, p) per class (roads.md §3).
      static const double table[5][2] = {{8.5, 3.5}, {5.3, 2.2}, {3.0, 1.3}, {1.6, 0.8}, {0.8, 0.5}};
      const char c = cls.size() == 1 ? char(std::toupper(static_cast<unsigned char>(cls[0]))) : '?';
      if (c < 'A' || c > 'E')
        throw InputError("", 0, "class", fmt::format("parametric coherence has classes A..E, not '{}'", cls));
      m.omega_p = table[c - 'A'][0];
      m.p = table[c - 'A'][1];
    } else if (!kv.has("omega_p") || !kv.has("p")) {
      throw InputError("", 0, "class", "parametric coherence needs class=A..E or omega_p=…,p=…");
    }
    m.omega_p = kv.number("omega_p", m.omega_p);
    m.p = kv.number("p", m.p);
    m.a = kv.number("a", 1.0);
    m.w_given = kv.has("w");
    m.w = kv.number("w", 2.0);
    if (!(m.omega_p > 0) || !(m.p > 0)) throw InputError("", 0, "omega_p", "omega_p and p must be positive");
    if (!(track_width > 0)) throw InputError("", 0, "track-width", "track width must be positive");
  } else {
    throw InputError("", 0, "coherence",
                     fmt::format("unknown coherence '{}' (none, full, piecewise:n1=…, parametric:class=…)", spec));
  }
  return m;
}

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
