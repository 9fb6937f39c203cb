// Frequency-domain ride analysis against independent results:
// closed-form white-noise integrals for the quarter car, the time-domain
// steady state on a sine road, a simulation over a generated random road, a
// hand calculation of the wheelbase filter and of the track coherence, and the
// ISO 8041-1 weighting table.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "roughride/assess/weighting.hpp"
#include "roughride/error.hpp"
#include "roughride/model/model.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/solve/linearize.hpp"
#include "roughride/solve/simulate.hpp"
#include "roughride/solve/spectral.hpp"
#include "test_util.hpp"

using namespace roughride;
using cpx = std::complex<double>;

namespace {

// ∫_{-∞}^{∞} |B(jω)/A(jω)|² dω for B = B0 + B1 s + B2 s² + B3 s³ and
// A = A0 + … + A4 s⁴ (stable): the n = 4 entry of the classical table of
// integrals (James, Nichols & Phillips; Newland, Random Vibrations, App. 1).
// Its coefficients were checked against numerical quadrature (scipy) when this
// test was written.
double i4(const double b[4], const double a[5]) {
  const double num = b[0] * b[0] * (a[2] * a[3] - a[1] * a[4]) / a[0] + (b[1] * b[1] - 2 * b[0] * b[2]) * a[3] +
                     (b[2] * b[2] - 2 * b[1] * b[3]) * a[1] + b[3] * b[3] * (a[1] * a[2] - a[0] * a[3]) / a[4];
  const double den = a[1] * (a[2] * a[3] - a[1] * a[4]) - a[0] * a[3] * a[3];
  return M_PI * num / den;
}

const ChannelSpectrum& find(const SpectralResult& r, const std::string& name) {
  for (const auto& c : r.channels)
    if (c.name == name) return c;
  throw std::runtime_error("no channel " + name);
}

RoadInput road_of(const std::string& spec, const std::string& coherence = "none", double width = 1.8) {
  RoadInput r;
  r.psd = parse_psd_spec(spec);
  r.coherence = parse_coherence(coherence, width);
  return r;
}

// Symmetric two-axle pitch-plane car: bounce responds equally to both axles.
const char* kHalfCar = R"(
name: half-car
description: symmetric two-axle pitch-plane test model
bodies:
  body:  {mass: 1200, inertia: {pitch: 1500}, position: [0, 0, 0.6], dofs: [z, pitch]}
  front: {mass: 50, position: [1.25, 0, 0.3], dofs: [z]}
  rear:  {mass: 50, position: [-1.25, 0, 0.3], dofs: [z]}
points:
  cg: {body: body, position: [0, 0, 0.6]}
  bf: {body: body, position: [1.25, 0, 0.6]}
  br: {body: body, position: [-1.25, 0, 0.6]}
  wf: {body: front, position: [1.25, 0, 0.3]}
  wr: {body: rear, position: [-1.25, 0, 0.3]}
elements:
  sf: {type: spring_damper, from: bf, to: wf, axis: z, stiffness: 20000, damping: 1500}
  sr: {type: spring_damper, from: br, to: wr, axis: z, stiffness: 20000, damping: 1500}
tires:
  tf: {point: wf, stiffness: 200000, damping: 100}
  tr: {point: wr, stiffness: 200000, damping: 100}
channels:
  cg.az:      {quantity: acceleration, point: cg, axis: z}
  body.pitch: {quantity: acceleration, body: body, dof: pitch}
  sf.travel:  {quantity: deflection, element: sf}
)";

// One axle, two tracks: bounce and roll.
const char* kRollAxle = R"(
name: roll-axle
description: symmetric one-axle roll-plane test model
bodies:
  body: {mass: 800, inertia: {roll: 300}, position: [0, 0, 0.6], dofs: [z, roll]}
  wl:   {mass: 40, position: [0, 0.8, 0.3], dofs: [z]}
  wr:   {mass: 40, position: [0, -0.8, 0.3], dofs: [z]}
points:
  cg: {body: body, position: [0, 0, 0.6]}
  bl: {body: body, position: [0, 0.8, 0.6]}
  br: {body: body, position: [0, -0.8, 0.6]}
  pl: {body: wl, position: [0, 0.8, 0.3]}
  pr: {body: wr, position: [0, -0.8, 0.3]}
elements:
  sl: {type: spring_damper, from: bl, to: pl, axis: z, stiffness: 20000, damping: 1500}
  sr: {type: spring_damper, from: br, to: pr, axis: z, stiffness: 20000, damping: 1500}
tires:
  tl: {point: pl, track: left, stiffness: 200000}
  tr: {point: pr, track: right, stiffness: 200000}
channels:
  cg.az:     {quantity: acceleration, point: cg, axis: z}
  body.roll: {quantity: acceleration, body: body, dof: roll}
  cg.ay:     {quantity: acceleration, point: cg, axis: y}
)";

}  // namespace

// σ of the quarter car on a w = 2 road: the road velocity is white noise of
// one-sided PSD Gv = (2π·n0)²·Gd(n0)·v, so σ² = Gv/(4π)·∫|H_v(jω)|² dω over
// all ω, with H_v the transfer function from road velocity, written here from
// the quarter car's equations of motion as polynomials.
TEST(Spectral, QuarterCarMatchesClosedFormWhiteVelocityIntegrals) {
  constexpr double ms = 250, mu = 35, ks = 16000, cs = 1000, kt = 160000;  // quarter-car.yaml
  const Model m = load_model("quarter-car");
  const double v = 20.0, gd0 = 256e-6, n0 = 0.1;
  const double gv = std::pow(2 * M_PI * n0, 2) * gd0 * v;
  // Δ(s) = ms·mu·s⁴ + cs(ms+mu)s³ + (ks(ms+mu) + kt·ms)s² + cs·kt·s + ks·kt.
  const double a[5] = {ks * kt, cs * kt, ks * (ms + mu) + kt * ms, cs * (ms + mu), ms * mu};
  // Per road velocity: body acceleration s·kt(cs·s + ks)/Δ, suspension travel
  // −kt·ms·s/Δ, tyre deflection −s(ms·mu·s² + cs(ms+mu)s + ks(ms+mu))/Δ.
  const double b_acc[4] = {0, kt * ks, kt * cs, 0};
  const double b_susp[4] = {0, -kt * ms, 0, 0};
  const double b_tyre[4] = {0, -ks * (ms + mu), -cs * (ms + mu), -ms * mu};

  SpectralOptions o;
  o.speed = v;
  o.f_min = 1e-3;
  o.f_max = 1e4;
  o.points = 20000;
  const SpectralResult r = spectral_analysis(m, road_of("iso8608:Gd=256e-6"), o);
  const double f_max = o.f_max;
  // Outside the band only the tyre deflection has a tail worth counting: its
  // |H_v| → 1/ω, so ∫_{fmax}^{∞} Gv/(2πf)² df = Gv/(4π²·fmax) (0.03 % of σ²).
  const double tail_tyre = gv / (4 * M_PI * M_PI * f_max);
  const double s_acc = std::sqrt(gv / (4 * M_PI) * i4(b_acc, a));
  const double s_susp = std::sqrt(gv / (4 * M_PI) * i4(b_susp, a));
  const double s_tyre = std::sqrt(gv / (4 * M_PI) * i4(b_tyre, a) - tail_tyre);
  EXPECT_NEAR(find(r, "body.az").rms, s_acc, 1e-4 * s_acc);
  EXPECT_NEAR(find(r, "susp.travel").rms, s_susp, 1e-4 * s_susp);
  EXPECT_NEAR(find(r, "tire.deflection").rms, s_tyre, 1e-4 * s_tyre);
  // The integrals give plausible magnitudes for a class-C road at 72 km/h.
  EXPECT_GT(s_acc, 0.5);
  EXPECT_LT(s_acc, 3.0);
}

// σ of the quarter car's dynamic tyre force, with tyre damping, against a
// numerical integral of |H_F|²·G over the band. H_F = (kt + jω·ct)(Zu − Y)/Y
// comes from the quarter car's two equations of motion solved here with
// complex arithmetic, G(f) = Gd(f/v)/v with Gd = 256e-6·(n/0.1)^-2 written
// out; midpoint rule in log f with 200 000 points. Measured agreement with
// the library's default 2000-point grid: 2e-8; tolerance 1e-6.
TEST(Spectral, QuarterCarTyreForceSigmaMatchesIntegralOfHandFrf) {
  constexpr double ms = 250, mu = 35, ks = 16000, cs = 1000, kt = 160000, ct = 300;
  const Model m = load_model("quarter-car", {{"ct", ct}});
  const double v = 20.0, f_lo = 0.3, f_hi = 50.0;
  const auto g_of = [&](double f) { return 256e-6 * std::pow(f / v / 0.1, -2.0) / v; };
  const auto h_force = [&](double f) {
    const double w = 2 * M_PI * f;
    const cpx jw(0, w);
    const cpx a11 = -ms * w * w + jw * cs + ks, a12 = -(jw * cs + ks), a22 = -mu * w * w + jw * (cs + ct) + ks + kt;
    const cpx zu = a11 * (kt + jw * ct) / (a11 * a22 - a12 * a12);  // per unit road displacement
    return (kt + jw * ct) * (zu - 1.0);
  };
  const int steps = 200000;
  double var = 0;
  for (int i = 0; i < steps; ++i) {
    const double f = f_lo * std::pow(f_hi / f_lo, (i + 0.5) / steps);
    const double df = f * std::log(f_hi / f_lo) / steps;
    var += std::norm(h_force(f)) * g_of(f) * df;
  }
  const double sigma = std::sqrt(var);
  SpectralOptions o;
  o.speed = v;
  o.f_min = f_lo;
  o.f_max = f_hi;
  const SpectralResult r = spectral_analysis(m, road_of("iso8608:Gd=256e-6"), o);
  EXPECT_NEAR(find(r, "tire.force").rms, sigma, 1e-6 * sigma);
  ASSERT_EQ(r.tyres.size(), 1u);
  EXPECT_NEAR(r.tyres[0].dynamic_rms, sigma, 1e-6 * sigma);
  const double weight = (ms + mu) * m.gravity;
  EXPECT_NEAR(r.tyres[0].static_load, weight, 1e-9 * weight);
  const double p = 0.5 * std::erfc(weight / (sigma * std::sqrt(2.0)));
  EXPECT_NEAR(r.tyres[0].lift_off_probability, p, 1e-3 * p + 1e-15);
}

TEST(Spectral, EngineMatchesLuFrequencyResponse) {
  const Model m = load_model("truck-trailer-9dof");
  const LinearModel lin = linearize(m);
  const FrequencyResponseEngine e(lin, m);
  ASSERT_EQ(e.channels(), int(m.channels.size()));
  ASSERT_EQ(e.outputs(), int(m.channels.size() + m.tires.size()));
  for (double f : {0.05, 0.9, 1.7, 3.3, 8.0, 11.0, 40.0, 200.0}) {
    const Eigen::MatrixXcd ref = frequency_response(lin, 2 * M_PI * f);
    const Eigen::MatrixXcd h = e.tyre_response(2 * M_PI * f);
    EXPECT_LT((h.topRows(ref.rows()) - ref).norm(), 1e-9 * ref.norm()) << f;
    // The extra rows are the dynamic tyre forces, equal to the tireN.force channels.
    for (int t = 0; t < 4; ++t) {
      const int ch = m.find_channel("tire" + std::to_string(t + 1) + ".force");
      EXPECT_LT((h.row(e.channels() + t) - ref.row(ch)).norm(), 1e-9 * ref.row(ch).norm() + 1e-9) << f;
    }
  }
}

// Drive the truck over a long sine road; after the transient the response
// at ω is a sine whose complex amplitude (least-squares fit) must equal the
// road amplitude times Σ_i H_i·e^(−jωτ_i): the FRF and the delay convention.
TEST(Spectral, TruckFrfMatchesTimeDomainSteadyState) {
  const Model m = load_model("truck-trailer-9dof");
  const double v = 20.0, wavelength = 8.0, amp = 0.004;  // 2.5 Hz
  const double w = 2 * M_PI * v / wavelength;
  const RoadProfile road = test::make_road(800.0, 0.02, [&](double s) { return amp * std::sin(2 * M_PI * s / wavelength); });
  SimulationOptions opt;
  opt.speed = v;
  opt.rate = 500;
  opt.rtol = 1e-7;
  opt.atol = 1e-10;
  opt.duration = 38.0;
  const std::vector<std::string> names = {"seat.az", "susp3.travel", "tire4.force", "tire1.deflection"};
  std::vector<int> ids;
  for (const auto& n : names) ids.push_back(m.find_channel(n));
  opt.channels = ids;
  // Normal equations of y ≈ c1·sin ωt + c2·cos ωt over t in [18, 38] s.
  std::vector<Eigen::Matrix2d> ata(ids.size(), Eigen::Matrix2d::Zero());
  std::vector<Eigen::Vector2d> aty(ids.size(), Eigen::Vector2d::Zero());
  simulate(m, &road, opt, [&](double t, double, std::span<const double> y) {
    if (t < 18.0) return;
    const Eigen::Vector2d basis(std::sin(w * t), std::cos(w * t));
    for (std::size_t k = 0; k < ids.size(); ++k) {
      ata[k] += basis * basis.transpose();
      aty[k] += basis * y[k];
    }
  });
  const double f = w / (2 * M_PI);
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const Eigen::Vector2d c = ata[k].ldlt().solve(aty[k]);
    const cpx measured(c[0], c[1]);  // y = Im(A·H·e^{jωt}) = |AH| sin(ωt + arg H)
    const FrfCurve frf = channel_frf(m, ids[k], -1, v, std::vector<double>{f});
    const cpx expected = amp * frf.response[0];
    EXPECT_LT(std::abs(measured - expected), 2e-3 * std::abs(expected)) << names[k];
  }
}

// σ from the spectrum against σ of a simulation over a long road generated
// with the same PSD. The generator's sinusoids have fixed amplitudes and
// random phases, so σ² over the record differs from the spectral value only
// by the cross terms between components that the finite record does not
// average out, and by the start-up transient (skipped). Over seeds 1–8 the
// worst difference was 0.6 %; 2 % allows three times that.
TEST(Spectral, QuarterCarSigmaMatchesSimulationOnGeneratedRoad) {
  const Model m = load_model("quarter-car");
  const double v = 20.0;
  GenerateOptions g;
  g.length = 4000;
  g.dx = 0.05;
  g.seed = 3;
  const RoadPsd psd = parse_psd_spec("iso8608:B");
  const RoadProfile road = generate_profile(psd, g);
  const std::vector<std::string> names = {"body.az", "susp.travel", "tire.deflection"};
  SimulationOptions opt;
  opt.speed = v;
  opt.rate = 400;
  for (const auto& n : names) opt.channels.push_back(m.find_channel(n));
  std::vector<double> sum(names.size(), 0.0), sum2(names.size(), 0.0);
  double count = 0;
  simulate(m, &road, opt, [&](double t, double, std::span<const double> y) {
    if (t < 5.0) return;
    count += 1;
    for (std::size_t k = 0; k < names.size(); ++k) sum[k] += y[k], sum2[k] += y[k] * y[k];
  });
  SpectralOptions o;
  o.speed = v;
  o.f_min = 0.011 * v;         // the generator's default band, in time frequency
  o.f_max = 0.5 / g.dx * v;    // its Nyquist
  const SpectralResult r = spectral_analysis(m, RoadInput{psd, {}}, o);
  for (std::size_t k = 0; k < names.size(); ++k) {
    const double mean = sum[k] / count;
    const double sim = std::sqrt(sum2[k] / count - mean * mean);
    const double spec = find(r, names[k]).rms;
    EXPECT_NEAR(sim, spec, 0.02 * spec) << names[k];
  }
}

// Symmetric two-axle car at v with wheelbase L: bounce at the CG is
// H·(1 + e^(−jωL/v)), which vanishes at f = v/(2L); pitch doubles there.
TEST(Spectral, WheelbaseFilterZeroMatchesHandCalculation) {
  const Model m = test::model_from_yaml(kHalfCar);
  const double v = 20.0, wheelbase = 2.5, gd0 = 64e-6;
  ASSERT_NEAR(m.tires[1].offset, wheelbase, 1e-12);
  const LinearModel lin = linearize(m);
  const int bounce = m.find_channel("cg.az"), pitch = m.find_channel("body.pitch");
  const auto g_of = [&](double f) { return gd0 * std::pow(f / v / 0.1, -2.0) / v; };  // G(f) = Gd(n)/v
  const auto psd_at = [&](int ch, double f) {
    SpectralOptions o;
    o.speed = v;
    o.f_min = f;
    o.f_max = f * 1.001;
    o.points = 2;
    o.channels = {ch};
    return spectral_analysis(m, road_of("iso8608:Gd=64e-6"), o).channels[0].psd[0];
  };
  const double f0 = v / (2 * wheelbase);  // 4 Hz
  const Eigen::MatrixXcd h0 = frequency_response(lin, 2 * M_PI * f0);
  // Bounce: zero up to rounding, against the single-axle level |H_f|²·G.
  EXPECT_LT(psd_at(bounce, f0), 1e-12 * std::norm(h0(bounce, 0)) * g_of(f0));
  EXPECT_GT(std::norm(h0(bounce, 0)) * g_of(f0), 0.0);
  // Pitch: the rear input is the front one delayed by half a period and the
  // pitch response to the rear axle is −H_f, so the two add: |2·H_f|²·G.
  EXPECT_NEAR(psd_at(pitch, f0), 4 * std::norm(h0(pitch, 0)) * g_of(f0), 1e-9 * 4 * std::norm(h0(pitch, 0)) * g_of(f0));
  // At an arbitrary frequency: G·(|H1|² + |H2|² + 2·Re(H1·conj(H2)·e^{jωτ})).
  for (double f : {1.3, 2.7, 9.1}) {
    const double w = 2 * M_PI * f, tau = wheelbase / v;
    const Eigen::MatrixXcd h = frequency_response(lin, w);
    for (int ch : {bounce, pitch, m.find_channel("sf.travel")}) {
      const cpx h1 = h(ch, 0), h2 = h(ch, 1);
      const double expected =
          g_of(f) * (std::norm(h1) + std::norm(h2) + 2 * std::real(h1 * std::conj(h2) * std::polar(1.0, w * tau)));
      EXPECT_NEAR(psd_at(ch, f), expected, 1e-9 * expected) << f << " " << ch;
    }
  }
}

// Two tracks: S_rr = G·[[1, γ], [γ, 1]] with γ = √γ²(n); bounce sees
// G|H|²(2 + 2γ), roll G|H_roll|²(2 − 2γ) for the symmetric axle.
TEST(Spectral, TrackCoherenceMatchesHandCalculation) {
  const Model m = test::model_from_yaml(kRollAxle);
  const double v = 15.0, n1 = 0.2;
  const RoadInput road = road_of("iso8608:C", "piecewise:n1=0.2");
  const LinearModel lin = linearize(m);
  const int bounce = m.find_channel("cg.az"), roll = m.find_channel("body.roll");
  for (double f : {0.7, 1.9, 2.9, 6.0}) {
    const double n = f / v;
    const double gamma = std::sqrt(n <= n1 ? 1 - 0.9 * n / n1 : 0.1);  // piecewise coherence
    const double g = 256e-6 * std::pow(n / 0.1, -2.0) / v;
    const Eigen::MatrixXcd h = frequency_response(lin, 2 * M_PI * f);
    SpectralOptions o;
    o.speed = v;
    o.f_min = f;
    o.f_max = f * 1.001;
    o.points = 2;
    const SpectralResult r = spectral_analysis(m, road, o);
    const double eb = g * std::norm(h(bounce, 0)) * (2 + 2 * gamma);
    const double er = g * std::norm(h(roll, 0)) * (2 - 2 * gamma);
    EXPECT_NEAR(find(r, "cg.az").psd[0], eb, 1e-9 * eb) << f;
    EXPECT_NEAR(find(r, "body.roll").psd[0], er, 1e-9 * er) << f;
    // And the general form H·S·Hᴴ with the library's input spectral matrix.
    const Eigen::MatrixXcd s = road_input_spectrum(m, road, v, f);
    EXPECT_NEAR(std::abs(s(0, 1)), g * gamma, 1e-12 * g);
    const double hsh = (h.row(bounce) * s * h.row(bounce).adjoint())(0, 0).real();
    EXPECT_NEAR(hsh, eb, 1e-9 * eb);
  }
  // Weightings from the compiled channels' directions: vertical Wk, lateral
  // Wd, roll We; the track width from the compiled tyre positions.
  const auto w = acceleration_weightings(m);
  EXPECT_EQ(w[std::size_t(bounce)], Weighting::Wk);
  EXPECT_EQ(w[std::size_t(roll)], Weighting::We);
  EXPECT_EQ(w[std::size_t(m.find_channel("cg.ay"))], Weighting::Wd);
  EXPECT_NEAR(model_track_width(m), 1.6, 1e-12);
}

// The same wheelbase delays on one track: a two-axle road input matrix is
// rank one and carries the phase e^(−jωτ).
TEST(Spectral, InputSpectralMatrixHasWheelbaseDelayPhase) {
  const Model m = test::model_from_yaml(kHalfCar);
  const double v = 25.0, f = 3.0;
  const Eigen::MatrixXcd s = road_input_spectrum(m, road_of("iso8608:A"), v, f);
  const double g = 16e-6 * std::pow(f / v / 0.1, -2.0) / v;
  EXPECT_NEAR(s(0, 0).real(), g, 1e-12 * g);
  const cpx expected = g * std::polar(1.0, 2 * M_PI * f * 2.5 / v);  // S_fr = G·e^{−jω(τf − τr)}
  EXPECT_LT(std::abs(s(0, 1) - expected), 1e-12 * g);
}

TEST(Spectral, DefaultGridIsConverged) {
  const Model m = load_model("truck-trailer-9dof");
  const RoadInput road = road_of("powerlaw:class=B");
  SpectralOptions o;
  o.speed = 90 / 3.6;
  const SpectralResult coarse = spectral_analysis(m, road, o);
  o.points = 20000;
  const SpectralResult fine = spectral_analysis(m, road, o);
  ASSERT_EQ(coarse.channels.size(), fine.channels.size());
  for (std::size_t c = 0; c < coarse.channels.size(); ++c) {
    EXPECT_NEAR(coarse.channels[c].rms, fine.channels[c].rms, 1e-4 * fine.channels[c].rms) << coarse.channels[c].name;
    EXPECT_NEAR(coarse.channels[c].aw, fine.channels[c].aw, 1e-4 * fine.channels[c].aw + 1e-15);
  }
}

// One-third-octave bands that tile the analysis band add up to σ².
TEST(Spectral, ThirdOctaveBandsTileTheBand) {
  const Model m = load_model("truck-trailer-9dof");
  SpectralOptions o;
  o.speed = 75 / 3.6;
  o.f_min = std::pow(10.0, 0.0 / 10) / std::pow(10.0, 1.0 / 20);   // lower edge of the 1 Hz band
  o.f_max = std::pow(10.0, 10.0 / 10) * std::pow(10.0, 1.0 / 20);  // upper edge of the 10 Hz band
  const SpectralResult r = spectral_analysis(m, road_of("powerlaw:class=C"), o);
  for (const ChannelSpectrum& c : r.channels) {
    ASSERT_EQ(c.third_octave.size(), 11u) << c.name;
    EXPECT_DOUBLE_EQ(c.third_octave.front().nominal_hz, 1.0);
    EXPECT_DOUBLE_EQ(c.third_octave.back().nominal_hz, 10.0);
    double sum = 0;
    for (const auto& b : c.third_octave) sum += b.rms * b.rms;
    EXPECT_NEAR(std::sqrt(sum), c.rms, 1e-4 * c.rms) << c.name;
  }
}

// In a narrow band at 7.943 Hz, aw/σ is |Wk| there: 1.037 (ISO 8041-1 Annex B).
TEST(Spectral, WeightedRmsUsesIsoWeighting) {
  const Model m = load_model("quarter-car");
  SpectralOptions o;
  o.speed = 20;
  o.f_min = 7.943 * 0.999;
  o.f_max = 7.943 * 1.001;
  o.points = 50;
  const SpectralResult r = spectral_analysis(m, road_of("iso8608:C"), o);
  const ChannelSpectrum& acc = find(r, "body.az");
  ASSERT_TRUE(acc.weighting.has_value());
  EXPECT_EQ(*acc.weighting, Weighting::Wk);
  EXPECT_NEAR(acc.aw / acc.rms, 1.037, 0.002);
  EXPECT_FALSE(find(r, "susp.travel").weighting.has_value());
}

// The 9-DOF truck's channels; σ of each, and of each tyre's dynamic
// force, against an integral written here: H·S·Hᴴ with the LU frequency
// response and the one-track input matrix S_ij = G·e^(−jω(τi − τj)),
// τi = offset_i/v, midpoint rule in log f over 0.1–80 Hz with 20 000 points
// (measured agreement 1.3e-7; tolerance 1e-5).
TEST(Spectral, TruckChannelsWithModelsMdNamesMatchIntegralOfInputMatrix) {
  const Model m = load_model("truck-trailer-9dof");
  SpectralOptions o;
  o.speed = 90 / 3.6;
  const SpectralResult r = spectral_analysis(m, road_of("powerlaw:class=B"), o);
  std::vector<std::string> expected = {"seat.az"};
  for (const char* kind : {"susp%.travel", "tire%.deflection", "tire%.force"})
    for (int i = 1; i <= 4; ++i) {
      std::string s(kind);
      s.replace(s.find('%'), 1, std::to_string(i));
      expected.push_back(s);
    }
  ASSERT_EQ(r.channels.size(), expected.size());
  const LinearModel lin = linearize(m);
  const RoadPsd psd = parse_psd_spec("powerlaw:class=B");
  const int nt = int(m.tires.size());
  std::vector<double> var(m.channels.size(), 0.0);
  double seat_aw2 = 0;
  const int seat = m.find_channel("seat.az");
  const double f_lo = 0.1, f_hi = 80.0;
  const int steps = 20000;
  for (int i = 0; i < steps; ++i) {
    const double f = f_lo * std::pow(f_hi / f_lo, (i + 0.5) / steps);
    const double df = f * std::log(f_hi / f_lo) / steps, w = 2 * M_PI * f;
    const double g = psd.gd(f / o.speed) / o.speed;
    Eigen::MatrixXcd sm(nt, nt);
    for (int a = 0; a < nt; ++a)
      for (int b = 0; b < nt; ++b)
        sm(a, b) = g * std::polar(1.0, -w * (m.tires[std::size_t(a)].offset - m.tires[std::size_t(b)].offset) / o.speed);
    const Eigen::MatrixXcd h = frequency_response(lin, w);
    for (std::size_t c = 0; c < m.channels.size(); ++c) {
      const double p = (h.row(Eigen::Index(c)) * sm * h.row(Eigen::Index(c)).adjoint())(0, 0).real();
      var[c] += p * df;
      if (int(c) == seat) seat_aw2 += std::norm(weighting_response(Weighting::Wk, f)) * p * df;
    }
  }
  for (const auto& name : expected) {
    const ChannelSpectrum& c = find(r, name);
    const double sigma = std::sqrt(var[std::size_t(m.find_channel(name))]);
    EXPECT_NEAR(c.rms, sigma, 1e-5 * sigma) << name;
    EXPECT_FALSE(c.third_octave.empty()) << name;
  }
  EXPECT_EQ(find(r, "seat.az").weighting, Weighting::Wk);
  EXPECT_NEAR(find(r, "seat.az").aw, std::sqrt(seat_aw2), 1e-5 * std::sqrt(seat_aw2));
  ASSERT_TRUE(r.iso2631_1978.has_value());
  EXPECT_EQ(r.iso2631_1978->name, "seat.az");
  EXPECT_EQ(r.iso2631_1978->bands.front().nominal_hz, 1.0);
  EXPECT_EQ(r.iso2631_1978->bands.back().nominal_hz, 63.0);  // the 80 Hz band (71–89 Hz) is not inside 0.1–80 Hz
  ASSERT_EQ(r.tyres.size(), 4u);
  double static_sum = 0;
  for (std::size_t t = 0; t < 4; ++t) {
    // The estimate's force is k·h + c·h', the tireN.force channel of the LU response.
    const double sigma = std::sqrt(var[std::size_t(m.find_channel("tire" + std::to_string(t + 1) + ".force"))]);
    EXPECT_NEAR(r.tyres[t].dynamic_rms, sigma, 1e-5 * sigma) << t;
    EXPECT_NEAR(r.tyres[t].static_load, m.static_state.tire_load[Eigen::Index(t)], 1e-9 * r.tyres[t].static_load);
    static_sum += r.tyres[t].static_load;
  }
  EXPECT_NEAR(static_sum, m.total_mass * m.gravity, 1e-9 * static_sum);
  EXPECT_FALSE(r.ignored.empty());
}

TEST(Spectral, RejectsBadOptions) {
  const Model m = load_model("quarter-car");
  SpectralOptions o;
  o.speed = 20;
  o.f_min = 5;
  o.f_max = 1;
  EXPECT_THROW(spectral_analysis(m, road_of("iso8608:C"), o), InputError);
  o.f_min = 0.5;
  o.f_max = 10;
  o.speed = 0;
  EXPECT_THROW(spectral_analysis(m, road_of("iso8608:C"), o), InputError);
  o.speed = 20;
  o.channels = {99};
  EXPECT_THROW(spectral_analysis(m, road_of("iso8608:C"), o), InputError);
}
