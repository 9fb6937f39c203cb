#include "roughride/assess/weighting.hpp"

#include <fmt/format.h>
#include <kissfft.hh>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <numeric>

#include "roughride/error.hpp"

namespace roughride {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
const double kQ12 = 1.0 / std::sqrt(2.0);  // Q1 = Q2 = 1/√2

// ISO 2631-1 Annex A, ISO 8041-1 table, verbatim.
const std::array<WeightingDefinition, 7> kDefinitions = {{
    {Weighting::Wk, "Wk", "z seat, feet", 0.4, 100, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1},
    {Weighting::Wd, "Wd", "x, y seat", 0.4, 100, 2, 2, 0.63, kInf, 0, kInf, 0, 1},
    {Weighting::Wf, "Wf", "motion sickness", 0.08, 0.63, kInf, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80, 1},
    {Weighting::Wc, "Wc", "x seat-back", 0.4, 100, 8, 8, 0.63, kInf, 0, kInf, 0, 1},
    {Weighting::We, "We", "rotational", 0.4, 100, 1, 1, 0.63, kInf, 0, kInf, 0, 1},
    {Weighting::Wj, "Wj", "head (recumbent)", 0.4, 100, kInf, kInf, 0, 3.75, 0.91, 5.32, 0.91, 1},
    {Weighting::Wb, "Wb", "z (BS 6841)", 0.4, 100, 16, 16, 0.55, 2.5, 0.9, 4, 0.95, 1.024},
}};

const std::array<Weighting, 7> kAll = {Weighting::Wk, Weighting::Wd, Weighting::Wf, Weighting::Wc,
                                       Weighting::We, Weighting::Wj, Weighting::Wb};

// One factor of W as an analog biquad (b2 s² + b1 s + b0) / (a2 s² + a1 s + a0)
// with the frequency at which its bilinear transform is pre-warped.
struct AnalogBiquad {
  double b2, b1, b0, a2, a1, a0;
  double prewarp_hz;
};

std::vector<AnalogBiquad> analog_factors(const WeightingDefinition& d) {
  std::vector<AnalogBiquad> f;
  const double w1 = 2 * kPi * d.f1;
  f.push_back({1, 0, 0, 1, w1 / kQ12, w1 * w1, d.f1});  // Hh = s² / (s² + ω1 s/Q1 + ω1²)
  if (std::isfinite(d.f2)) {
    const double w2 = 2 * kPi * d.f2;
    f.push_back({0, 0, w2 * w2, 1, w2 / kQ12, w2 * w2, d.f2});  // Hl
  }
  if (std::isfinite(d.f4)) {
    const double w4 = 2 * kPi * d.f4;
    // Ht = (1 + s/ω3) / (1 + s/(Q4 ω4) + (s/ω4)²), multiplied through by ω4².
    const double b1 = std::isfinite(d.f3) ? w4 * w4 / (2 * kPi * d.f3) : 0.0;
    f.push_back({0, b1, w4 * w4, 1, w4 / d.q4, w4 * w4, d.f4});
  }
  if (std::isfinite(d.f5)) {
    const double w5 = 2 * kPi * d.f5, w6 = 2 * kPi * d.f6;
    // Hs = (s² + ω5 s/Q5 + ω5²)/(s² + ω6 s/Q6 + ω6²) · (ω6/ω5)² · (ω5/ω6)²: the two
    // gains cancel once both polynomials are made monic.
    f.push_back({1, w5 / d.q5, w5 * w5, 1, w6 / d.q6, w6 * w6, std::sqrt(d.f5 * d.f6)});
  }
  return f;
}

// W(j2πf) with the factors built once: the FFT method evaluates it at every
// bin of records of millions of samples.
class Response {
 public:
  explicit Response(Weighting w) : k_(weighting_definition(w).k), f_(analog_factors(weighting_definition(w))) {}
  std::complex<double> operator()(double f_hz) const {
    const std::complex<double> s(0.0, 2 * kPi * f_hz);
    const std::complex<double> s2 = s * s;
    std::complex<double> num = k_, den = 1.0;
    for (const auto& b : f_) {
      num *= b.b2 * s2 + b.b1 * s + b.b0;
      den *= b.a2 * s2 + b.a1 * s + b.a0;
    }
    return num / den;
  }

 private:
  double k_;
  std::vector<AnalogBiquad> f_;
};

// Slowest decay rate (1/s) of the poles of a monic s² + a1 s + a0.
double pole_decay_rate(double a1, double a0) {
  const double disc = a1 * a1 / 4 - a0;
  if (disc <= 0) return a1 / 2;                // complex pair: Re = -a1/2
  return a1 / 2 - std::sqrt(disc);             // real poles: the slower one
}

// Smallest n >= target whose only prime factors are 2, 3 and 5 (KissFFT's
// fast radices).
std::size_t next_fast_size(std::size_t target) {
  std::size_t best = std::numeric_limits<std::size_t>::max();
  for (std::size_t p2 = 1; p2 < 2 * target + 2; p2 *= 2)
    for (std::size_t p3 = p2; p3 < 2 * target + 2; p3 *= 3)
      for (std::size_t p5 = p3; p5 < 2 * target + 2; p5 *= 5)
        if (p5 >= target && p5 < best) best = p5;
  return best;
}

double mean_of(std::span<const double> x) {
  if (x.empty()) return 0.0;
  long double s = 0;
  for (double v : x) s += v;
  return double(s / (long double)x.size());
}

}  // namespace

const WeightingDefinition& weighting_definition(Weighting w) {
  for (const auto& d : kDefinitions)
    if (d.id == w) return d;
  throw std::logic_error("unknown weighting");
}

std::string_view weighting_name(Weighting w) { return weighting_definition(w).name; }

std::span<const Weighting> all_weightings() { return kAll; }

Weighting parse_weighting(std::string_view text, const std::string& field) {
  std::string t;
  for (char c : text) t += char(std::tolower(static_cast<unsigned char>(c)));
  if (t.size() == 2 && t[0] == 'w') t = t.substr(1);
  for (const auto& d : kDefinitions)
    if (t.size() == 1 && std::tolower(static_cast<unsigned char>(d.name[1])) == t[0]) return d.id;
  throw InputError("", 0, field,
                   fmt::format("unknown weighting '{}' (use Wk, Wd, Wf, Wc, We, Wj or Wb)", text));
}

std::complex<double> weighting_response(Weighting w, double f_hz) { return Response(w)(f_hz); }

double weighting_magnitude(Weighting w, double f_hz) { return std::abs(weighting_response(w, f_hz)); }

double weighting_settling_time(Weighting w) {
  double slowest = std::numeric_limits<double>::infinity();
  for (const auto& b : analog_factors(weighting_definition(w)))
    slowest = std::min(slowest, pole_decay_rate(b.a1 / b.a2, b.a0 / b.a2));
  return 18.0 / slowest;
}

void apply_weighting_pair(std::span<const double> a, Weighting wa, std::span<const double> b,
                          Weighting wb, double fs, std::vector<double>& out_a,
                          std::vector<double>& out_b, bool remove_mean) {
  check_sampling_rate(fs);
  if (!a.empty() && !b.empty() && a.size() != b.size())
    throw InputError("", 0, "", "signals weighted together must have the same length");
  const std::size_t n = std::max(a.size(), b.size());
  out_a.clear();
  out_b.clear();
  if (n == 0) return;
  // Zero padding past the impulse-response decay turns the FFT's circular
  // convolution into the linear one of a filter starting from rest.
  double settle = 0;
  if (!a.empty()) settle = std::max(settle, weighting_settling_time(wa));
  if (!b.empty()) settle = std::max(settle, weighting_settling_time(wb));
  const std::size_t pad = std::size_t(std::ceil(settle * fs)) + 16;
  const std::size_t N = next_fast_size(n + pad);

  const double ma = remove_mean ? mean_of(a) : 0.0, mb = remove_mean ? mean_of(b) : 0.0;
  std::vector<std::complex<double>> z(N, {0.0, 0.0});
  for (std::size_t i = 0; i < n; ++i)
    z[i] = {a.empty() ? 0.0 : a[i] - ma, b.empty() ? 0.0 : b[i] - mb};

  kissfft<double> fft(N, false);
  std::vector<std::complex<double>> Z(N);
  fft.transform(z.data(), Z.data());

  // Two real signals share one complex transform: X_a = (Z_k + Z*_{N-k})/2,
  // X_b = (Z_k - Z*_{N-k})/(2j). Each is weighted by its own Hermitian W, and
  // Y_a + jY_b transforms back to y_a + j y_b.
  const std::complex<double> j(0.0, 1.0);
  const Response resp_a(wa), resp_b(wb);
  for (std::size_t k = 0; k <= N / 2; ++k) {
    const std::size_t kn = (N - k) % N;
    const std::complex<double> Zk = Z[k], Zn = Z[kn];
    const std::complex<double> Xa = 0.5 * (Zk + std::conj(Zn));
    const std::complex<double> Xb = -0.5 * j * (Zk - std::conj(Zn));
    const double f = double(k) * fs / double(N);
    std::complex<double> Ha = a.empty() ? 0.0 : resp_a(f);
    std::complex<double> Hb = b.empty() ? 0.0 : resp_b(f);
    if (k == 0 || 2 * k == N) {  // self-conjugate bins must stay real
      Ha = Ha.real();
      Hb = Hb.real();
    }
    const std::complex<double> Ya = Ha * Xa, Yb = Hb * Xb;
    Z[k] = Ya + j * Yb;
    Z[kn] = std::conj(Ya) + j * std::conj(Yb);
  }
  // Inverse by conjugation: ifft(Z) = conj(fft(conj(Z))) / N; saves a second
  // twiddle table of N entries.
  for (auto& v : Z) v = std::conj(v);
  fft.transform(Z.data(), z.data());
  const double scale = 1.0 / double(N);
  if (!a.empty()) {
    out_a.resize(n);
    for (std::size_t i = 0; i < n; ++i) out_a[i] = z[i].real() * scale;
  }
  if (!b.empty()) {
    out_b.resize(n);
    for (std::size_t i = 0; i < n; ++i) out_b[i] = -z[i].imag() * scale;  // conj flips the sign
  }
}

std::vector<double> apply_weighting(std::span<const double> a, double fs, Weighting w,
                                    WeightingMethod method, bool remove_mean) {
  check_sampling_rate(fs);
  if (method == WeightingMethod::fft) {
    std::vector<double> out, unused;
    apply_weighting_pair(a, w, {}, w, fs, out, unused, remove_mean);
    return out;
  }
  const double m = remove_mean ? mean_of(a) : 0.0;
  WeightingFilter filter(w, fs);
  std::vector<double> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out[i] = filter.process(a[i] - m);
  return out;
}

void check_sampling_rate(double fs_hz) {
  if (!(fs_hz > 0) || !std::isfinite(fs_hz))
    throw InputError("", 0, "rate", fmt::format("sampling rate must be positive (got {})", fs_hz));
}

void check_weighting_rate(double rate_hz, const std::string& field) {
  if (!(rate_hz >= kMinWeightingRate))
    throw InputError("", 0, field, fmt::format("ISO 2631-1 weighting needs a rate of at least {:g} Hz", kMinWeightingRate));
}

SosFilter weighting_sos(Weighting w, double fs) {
  check_sampling_rate(fs);
  const auto& d = weighting_definition(w);
  SosFilter sos;
  bool first = true;
  for (const auto& b : analog_factors(d)) {
    // Each factor's own corner maps exactly; corners too close to Nyquist
    // (only possible below the 250 Hz this is meant for) fall back to c = 2 fs.
    auto section = bilinear_section(b.b2, b.b1, b.b0, b.a2, b.a1, b.a0, b.prewarp_hz, fs);
    const double g = first ? d.k : 1.0;
    first = false;
    for (int j = 0; j < 3; ++j) section[std::size_t(j)] *= g;
    sos.sections.push_back(section);
  }
  return sos;
}

WeightingFilter::WeightingFilter(Weighting w, double fs) : stream_(weighting_sos(w, fs)) {}

}  // namespace roughride
