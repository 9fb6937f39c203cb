// Two-track coherence models: parsing, γ²(n), and the
// spectral factorisation of the paper's rational fit into stable filters
// for the shaping-filter synthesis.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "roughride/error.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/io/spec.hpp"

namespace roughride {
namespace {

// A polynomial in u = ω² (temporal): c2 u² + c1 u + c0.
struct PolyU {
  double c0, c1, c2;
  double operator()(double u) const { return (c2 * u + c1) * u + c0; }
};

// |q2 s² + q1 s + q0|² at s = iω as a polynomial in u = ω².
PolyU squared_magnitude(const double q[3]) {
  return {q[0] * q[0], q[1] * q[1] - 2.0 * q[2] * q[0], q[2] * q[2]};
}

// sup over u >= 0 of N(u)/D(u), D > 0 there: the value at 0, the limit at
// infinity, and the stationary points, where N'D − ND' = 0 is a quadratic.
double max_ratio(const PolyU& n, const PolyU& d) {
  if (d.c2 == 0 && n.c2 > 0) return HUGE_VAL;
  if (d.c2 == 0 && d.c1 == 0 && n.c1 > 0) return HUGE_VAL;
  double best = n.c0 / d.c0;
  if (d.c2 > 0) best = std::max(best, n.c2 / d.c2);
  else if (d.c1 > 0) best = std::max(best, n.c1 / d.c1);
  const double a = n.c2 * d.c1 - n.c1 * d.c2, b = 2.0 * (n.c2 * d.c0 - n.c0 * d.c2), c = n.c1 * d.c0 - n.c0 * d.c1;
  std::vector<double> roots;
  if (a != 0) {
    const double disc = b * b - 4.0 * a * c;
    if (disc >= 0) {
      roots.push_back((-b + std::sqrt(disc)) / (2.0 * a));
      roots.push_back((-b - std::sqrt(disc)) / (2.0 * a));
    }
  } else if (b != 0) {
    roots.push_back(-c / b);
  }
  for (double u : roots)
    if (u > 0 && std::isfinite(u)) best = std::max(best, n(u) / d(u));
  return best;
}

// "5" (km/h), "5kmh", "5km/h", "1.39m/s" -> m/s.
double parse_design_speed(const std::string& text) {
  std::string t = text;
  double scale = 1.0 / 3.6;
  for (const auto& [suffix, factor] : {std::pair{"km/h", 1.0 / 3.6}, {"kmh", 1.0 / 3.6}, {"m/s", 1.0}}) {
    const std::string s(suffix);
    if (t.size() > s.size() && t.compare(t.size() - s.size(), s.size(), s) == 0) {
      t.resize(t.size() - s.size());
      scale = factor;
      break;
    }
  }
  const double v = parse_number(t, "speed") * scale;
  if (!(v > 0)) throw InputError("", 0, "speed", fmt::format("design speed '{}' must be positive", text));
  return v;
}

void parse_rational(const KeyValueSpec& kv, CoherenceModel& m, bool paper) {
  if (paper) {
    kv.allow_only({"speed", "units"});
  } else {
    kv.allow_only({"e0", "e1", "e2", "d0", "d1", "d2", "speed", "units"});
    for (const char* k : {"e0", "e1", "e2", "d0", "d1", "d2"})
      if (!kv.has(k))
        throw InputError("", 0, k, fmt::format("rational coherence needs e0, e1, e2, d0, d1, d2; '{}' is missing", k));
    for (int i = 0; i < 3; ++i) {
      m.e[i] = kv.number("e" + std::to_string(i), 0);
      m.d[i] = kv.number("d" + std::to_string(i), 0);
    }
  }
  m.kind = CoherenceModel::Kind::rational;
  if (kv.has("speed")) m.design_speed = parse_design_speed(kv.text("speed"));
  const std::string units = kv.text("units", "rad/s");
  if (units != "rad/s" && units != "hz" && units != "Hz")
    throw InputError("", 0, "units", fmt::format("units '{}': the fit's variable is in rad/s or hz", units));
  m.fit_in_hz = units != "rad/s";
  if (m.d[0] == 0) throw InputError("", 0, "d0", "d0 must not be zero (|H1|² at zero frequency is e0²/d0²)");
  // d2 s² + d1 s + d0 with roots on the imaginary axis: |H1|² has a pole at a real frequency.
  if (m.d[1] == 0 && m.d[2] * m.d[0] > 0)
    throw InputError("", 0, "d1", "d1 = 0 with d0·d2 > 0 puts a pole of |H1|² at a real frequency");
  if (!std::isfinite(max_ratio(squared_magnitude(m.e), squared_magnitude(m.d))))
    throw InputError("", 0, "e2", "|H1|² grows without bound: the numerator has a higher degree than the denominator");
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
    case Kind::rational: {
      const double om = fit_scale() * 2.0 * M_PI * n;  // the fit's variable at the design speed
      return std::clamp(squared_magnitude(e)(om * om) / squared_magnitude(d)(om * om), 0.0, 1.0);
    }
  }
  return 0.0;
}

RationalCoherenceFilter rational_coherence_filter(const CoherenceModel& m) {
  const PolyU num = squared_magnitude(m.e), den = squared_magnitude(m.d);
  RationalCoherenceFilter f;
  f.max_gamma2 = max_ratio(num, den);
  // 1 − |H1|² = (D − N)/D must be >= 0 to be a squared magnitude. The paper's
  // fit satisfies it (D − N = 0.0364u² + 3.9948u, max γ² = 1 at u = 0); a fit
  // that exceeds 1 somewhere is scaled down to touch 1 at its maximum, the
  // nearest rational coherence of the same shape.
  double k = 1.0;
  if (f.max_gamma2 > 1.0 + 1e-12) {
    k = 1.0 / f.max_gamma2;
    f.scaled = true;
  }
  const Quadratic h1t = min_phase_quadratic(k * num.c2, k * num.c1, k * num.c0);
  const Quadratic h2t = min_phase_quadratic(den.c2 - k * num.c2, den.c1 - k * num.c1, den.c0 - k * num.c0);
  const Quadratic dt = min_phase_quadratic(den.c2, den.c1, den.c0);
  // Temporal s_t = U·s (U/(2π) for a fit in Hz): the coefficient of s^j takes U^j.
  const double u = m.fit_scale();
  const auto spatial = [u](const Quadratic& q) { return Quadratic{q.c0, q.c1 * u, q.c2 * u * u}; };
  f.h1 = spatial(h1t);
  f.h2 = spatial(h2t);
  f.den = spatial(dt);
  return f;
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
    kv.allow_only({"n1", "f1", "speed"});
    m.kind = CoherenceModel::Kind::piecewise;
    if (kv.has("f1")) {
      // Published in temporal frequency at the design speed: n1 = f1/v.
      if (kv.has("n1")) throw InputError("", 0, "f1", "give n1 or f1 (with speed), not both");
      if (!kv.has("speed")) throw InputError("", 0, "speed", "piecewise f1=… needs the design speed=… (n1 = f1/v)");
      const double f1 = kv.number("f1", 0);
      if (!(f1 > 0)) throw InputError("", 0, "f1", "f1 must be positive");
      m.n1 = f1 / parse_design_speed(kv.text("speed"));
    } else {
      if (!kv.has("n1")) throw InputError("", 0, "n1", "piecewise coherence needs n1=… (cycles/m; n1 = f1/v)");
      if (kv.has("speed")) throw InputError("", 0, "speed", "speed=… goes with f1=…, not n1");
      m.n1 = kv.number("n1", 0);
    }
    if (!(m.n1 > 0)) throw InputError("", 0, "n1", "n1 must be positive");
  } else if (kv.kind == "parametric") {
    kv.allow_only({"", "class", "omega_p", "p", "a", "w"});
    m.kind = CoherenceModel::Kind::parametric;
    const std::string cls = kv.text("class", kv.text(""));
    if (!cls.empty()) {
      // (Ωp, p) per class (road synthesis).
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
  } else if (kv.kind == "paper-fit" || kv.kind == "rational") {
    parse_rational(kv, m, kv.kind == "paper-fit");
  } else {
    throw InputError("", 0, "coherence",
                     fmt::format("unknown coherence '{}' (none, full, piecewise:n1=…, parametric:class=…, paper-fit, "
                                 "rational:e0=…,…,d2=…)",
                                 spec));
  }
  return m;
}

}  // namespace roughride
