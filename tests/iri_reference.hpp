// An independent ASTM E1926 IRI for the tests, written from the standard's
// description (profile smoothing, the golden car) and sharing no code with
// src/roughride/road/iri.cpp: the 250 mm moving average is formed explicitly
// and differentiated, the state transition exp(A·dt) is a Taylor series with
// scaling and squaring (the library uses Eigen's Padé approximant on an
// augmented matrix), and the input vector is the standard's A⁻¹(ST − I)B,
// solved by Gaussian elimination.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace roughride::test {

using Mat4 = std::array<std::array<double, 4>, 4>;

inline Mat4 mat_mul(const Mat4& a, const Mat4& b) {
  Mat4 c{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) c[i][j] += a[i][k] * b[k][j];
  return c;
}

// exp(m): scale m by 2^-s until its max-row-sum norm is below 1/2, sum 30
// Taylor terms, square s times.
inline Mat4 mat_exp(Mat4 m) {
  double norm = 0;
  for (const auto& row : m) {
    double r = 0;
    for (double v : row) r += std::abs(v);
    norm = std::max(norm, r);
  }
  int s = 0;
  while (norm > 0.5) norm /= 2, ++s;
  for (auto& row : m)
    for (double& v : row) v = std::ldexp(v, -s);
  Mat4 sum{}, term{};
  for (int i = 0; i < 4; ++i) sum[i][i] = term[i][i] = 1.0;
  for (int k = 1; k <= 30; ++k) {
    term = mat_mul(term, m);
    for (auto& row : term)
      for (double& v : row) v /= k;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) sum[i][j] += term[i][j];
  }
  for (int i = 0; i < s; ++i) sum = mat_mul(sum, sum);
  return sum;
}

// Solves a·x = b (4×4, partial pivoting).
inline std::array<double, 4> solve4(Mat4 a, std::array<double, 4> b) {
  for (int c = 0; c < 4; ++c) {
    int p = c;
    for (int r = c + 1; r < 4; ++r)
      if (std::abs(a[r][c]) > std::abs(a[p][c])) p = r;
    std::swap(a[c], a[p]);
    std::swap(b[c], b[p]);
    for (int r = c + 1; r < 4; ++r) {
      const double f = a[r][c] / a[c][c];
      for (int k = c; k < 4; ++k) a[r][k] -= f * a[c][k];
      b[r] -= f * b[c];
    }
  }
  std::array<double, 4> x{};
  for (int r = 3; r >= 0; --r) {
    double s = b[r];
    for (int k = r + 1; k < 4; ++k) s -= a[r][k] * x[k];
    x[r] = s / a[r][r];
  }
  return x;
}

// IRI (m/km) of elevations z (m) sampled every dx (m): golden car per unit
// sprung mass at 80 km/h, 250 mm moving average, both masses started at the
// slope of the first 11 m, relative velocity 0.
inline double reference_iri(const std::vector<double>& z, double dx) {
  const double kt = 653, ks = 63.3, cs = 6, mu = 0.15, v = 80 / 3.6;
  const std::size_t k = std::max<long>(1, std::lround(0.25 / dx));
  if (z.size() < k + 1) throw std::invalid_argument("profile too short");
  // Smoothed profile: mean of k consecutive samples.
  std::vector<double> smooth(z.size() - k + 1);
  for (std::size_t i = 0; i < smooth.size(); ++i) {
    double s = 0;
    for (std::size_t j = 0; j < k; ++j) s += z[i + j];
    smooth[i] = s / double(k);
  }
  // State [zs, zs', zu, zu'] (as slopes); input the road slope.
  const Mat4 a = {{{0, 1, 0, 0}, {-ks, -cs, ks, cs}, {0, 0, 0, 1}, {ks / mu, cs / mu, -(ks + kt) / mu, -cs / mu}}};
  const std::array<double, 4> b = {0, 0, 0, kt / mu};
  const double dt = dx / v;
  Mat4 adt = a;
  for (auto& row : adt)
    for (double& e : row) e *= dt;
  const Mat4 st = mat_exp(adt);
  // PR = A⁻¹(ST − I)B.
  std::array<double, 4> rhs{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) rhs[i] += (st[i][j] - (i == j ? 1.0 : 0.0)) * b[j];
  const std::array<double, 4> pr = solve4(a, rhs);
  const std::size_t i11 = std::min<std::size_t>(std::size_t(std::lround(11.0 / dx)), z.size() - 1);
  const double y0 = (z[i11] - z[0]) / (double(i11) * dx);
  std::array<double, 4> x = {y0, 0, y0, 0};
  double sum = 0;
  for (std::size_t i = 0; i + 1 < smooth.size(); ++i) {
    const double u = (smooth[i + 1] - smooth[i]) / dx;
    std::array<double, 4> n{};
    for (int r = 0; r < 4; ++r) {
      n[r] = pr[r] * u;
      for (int c = 0; c < 4; ++c) n[r] += st[r][c] * x[c];
    }
    x = n;
    sum += std::abs(x[0] - x[2]);
  }
  return 1000.0 * sum / double(smooth.size() - 1);
}

}  // namespace roughride::test
