// Road displacement PSD models (ISO 8608, the two-slope power law, the off-road rational PSD) and their parsing from
// PSD specs (docs/roads.md): `iso8608:C`, `iso8608:Gd=2.56e-4[,w=2]`,
// `powerlaw:G0=..,n0=..,w1=..[,w2=..]`, `powerlaw:C=..,w=..`,
// `powerlaw:class=C`, `hac:mu1=..,mu2=..,mu3=..,mu4=..,mu5=..`, a CSV file of
// `n,gd` (or `table:FILE`). Implementation: src/roughride/road/psd.cpp.
#pragma once

#include <string>
#include <vector>

namespace roughride {

enum class PsdKind { iso8608, powerlaw, hac, table };

struct RoadPsd {
  PsdKind kind = PsdKind::iso8608;
  std::string spec;  // as given, for messages
  // iso8608 and powerlaw: Gd(n) = g0·(n/n0)^-w1 for n <= n0, g0·(n/n0)^-w2 above.
  double g0 = 256e-6;  // m³, one-sided Gd(n0)
  double n0 = 0.1;     // cycles/m
  double w1 = 2.0;
  double w2 = 2.0;
  // hac (the off-road rational PSD): mu1..mu3 in rad/m, mu4, mu5 in m².
  double mu[5] = {0.19, 2.00, 0.76, 0.2, 0.003};
  // table: n (cycles/m, increasing) and Gd (m³), log-log interpolated, zero outside.
  std::vector<double> table_n, table_gd;

  // One-sided displacement PSD Gd(n), m³ (m²/(cycles/m)), n in cycles/m.
  double gd(double n) const;
  // The waviness used by the parametric coherence model (w for ISO/power
  // law, 2 otherwise).
  double waviness() const { return kind == PsdKind::iso8608 ? w1 : 2.0; }
};

// Parses a PSD spec; throws InputError(field = the key) on a malformed one.
RoadPsd parse_psd_spec(const std::string& spec);

// True if `spec` names a PSD generator (`iso8608:`, `powerlaw:`, `hac:`, `table:`).
bool is_psd_spec(const std::string& spec);

// ISO 8608 class letter ('A'..'H') whose bounds contain Gd(n0) (m³, n0 = 0.1
// cycles/m, w = 2; ISO 8608 table), and a class's geometric mean.
char iso8608_class(double gd_n0);
double iso8608_class_mean(char cls);  // m³; throws InputError for a letter outside A..H

// Two-slope power law class means G0 (the older ISO draft), m³, n0 = 1/(2π) cycles/m.
double powerlaw_class_mean(char cls);  // A..G

// Off-road rational PSD in spatial terms (the published off-road spectrum with ω = U·Ω, which makes
// the speed drop out): two-sided S(Ω) in m²/(rad/m), ∫_{-∞}^{∞} S dΩ = mu4 + mu5.
double hac_two_sided(const double mu[5], double omega_spatial);

// The minimum-phase third-order shaping filter of the hac PSD in distance:
// H(s) = (b2 s² + b1 s + b0) / (s³ + a2 s² + a1 s + a0), s in rad/m, with
// |H(iΩ)|² = hac_two_sided(Ω) (spectral factorisation of numerator and denominator).
struct HacShapingFilter {
  double b0, b1, b2;  // numerator
  double a0, a1, a2;  // denominator (monic)
};
HacShapingFilter hac_shaping_filter(const double mu[5]);

// Minimum-phase spectral factor of a quadratic in u = Ω²: the polynomial
// β2 s² + β1 s + β0 with all β >= 0 (zeros in the closed left half-plane)
// whose |·|² at s = iΩ is c2 u² + c1 u + c0. Needs c2, c0 >= 0 and
// c1 >= −2√(c0 c2), i.e. the quadratic >= 0 for u >= 0; rounding just below
// that is clamped.
struct Quadratic {
  double c0, c1, c2;  // coefficients of s⁰, s¹, s²
};
Quadratic min_phase_quadratic(double c2, double c1, double c0);

}  // namespace roughride
