// Force and moment inputs (solve/excitation.hpp) against closed forms: the
// quarter car shaken at 60 Hz reaches the steady state of its 2 × 2 complex
// dynamic stiffness; a moment pitches a symmetric body by M/(2·k·a²) and a
// force at the nose heaves and pitches it by the lever rule; a force on a
// road run adds to the road's response (the model is linear). And the
// refusals, each naming what is wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <vector>

#include "roughride/error.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/solve/excitation.hpp"
#include "roughride/solve/forces.hpp"
#include "roughride/solve/simulate.hpp"
#include "roughride/solve/spectral.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {

constexpr double kMs = 250, kMu = 35, kKs = 16000, kCs = 1000, kKt = 160000;

const char* kQuarterCar = R"(
name: forced-quarter-car
bodies:
  body:  {mass: 250, position: [0, 0, 0.6], dofs: [z]}
  wheel: {mass: 35, position: [0, 0, 0.3], dofs: [z]}
points:
  body_mount:   {body: body, position: [0, 0, 0.6]}
  wheel_centre: {body: wheel, position: [0, 0, 0.3]}
elements:
  susp: {type: spring_damper, from: body_mount, to: wheel_centre, axis: z, stiffness: 16000, damping: 1000}
tires:
  tire: {point: wheel_centre, stiffness: 160000}
channels:
  body.az: {quantity: acceleration, point: body_mount, axis: z}
  body.z:  {quantity: displacement, body: body, dof: z}
)";

// A body 2a long on two equal tyres at ±a, heaving and pitching.
const char* kPitchPlane = R"(
name: pitch-plane
bodies:
  body: {mass: 1000, inertia: {pitch: 1500}, position: [0, 0, 0.5], dofs: [z, pitch]}
points:
  front: {body: body, position: [1.2, 0, 0.5]}
  rear:  {body: body, position: [-1.2, 0, 0.5]}
  nose:  {body: body, position: [2.0, 0, 0.5]}
tires:
  tf: {point: front, stiffness: 100000, damping: 8000}
  tr: {point: rear, stiffness: 100000, damping: 8000}
channels:
  z:     {quantity: displacement, body: body, dof: z}
  pitch: {quantity: displacement, body: body, dof: pitch}
)";

// Least-squares sine and cosine coefficients of x at f over the samples
// from index `from` on (a whole number of periods).
std::pair<double, double> harmonic_fit(const std::vector<double>& x, double rate, double f, std::size_t from) {
  double s = 0, c = 0, ss = 0, cc = 0;
  for (std::size_t k = from; k < x.size(); ++k) {
    const double w = 2 * std::numbers::pi * f * double(k) / rate;
    s += x[k] * std::sin(w), c += x[k] * std::cos(w);
    ss += std::sin(w) * std::sin(w), cc += std::cos(w) * std::cos(w);
  }
  return {s / ss, c / cc};
}

std::vector<double> channel(const Model& m, const RoadProfile* road, const SimulationOptions& o, const char* name) {
  SimulationOptions opt = o;
  opt.channels = {m.find_channel(name)};
  std::vector<double> out;
  simulate(m, road, opt, [&](double, double, std::span<const double> v) { out.push_back(v[0]); });
  return out;
}

ForceInput harmonic(const char* at, int axis, double amplitude, double f) {
  ForceInput in;
  in.at = at;
  in.axis = axis;
  in.amplitude = amplitude;
  in.frequency = f;
  return in;
}

// The quarter car's body acceleration per newton on its body at f (Hz):
// X = (K − ω²M + iωC)⁻¹·F solved by hand, a = −ω²·X1.
std::complex<double> body_per_newton(double f) {
  using C = std::complex<double>;
  const double w = 2 * std::numbers::pi * f;
  const C a11 = kKs - w * w * kMs + C(0, w * kCs), a12 = -kKs - C(0, w * kCs);
  const C a22 = kKs + kKt - w * w * kMu + C(0, w * kCs);
  return -w * w * a22 / (a11 * a22 - a12 * a12);
}

// A standing vehicle (speed 0, no road) for `duration` s, at tight tolerances.
SimulationOptions standing(double duration, double rate, std::vector<ForceInput> forces) {
  SimulationOptions o;
  o.speed = 0;
  o.duration = duration;
  o.rate = rate;
  o.rtol = 1e-9;
  o.atol = 1e-12;
  o.forces = std::move(forces);
  return o;
}

}  // namespace

TEST(ForceInputs, QuarterCarShakenAt60HzReachesTheClosedFormSteadyState) {
  // F0·sin(ωt) on the body of a standing quarter car: X = (K − ω²M + iωC)⁻¹·F,
  // and the body's acceleration −ω²·(Re X1·sin ωt + Im X1·cos ωt).
  const Model m = test::model_from_yaml(kQuarterCar);
  const double f = 60, f0 = 450;
  const std::complex<double> a60 = f0 * body_per_newton(f);
  SimulationOptions o = standing(8, 2400, {harmonic("body_mount", 2, f0, f)});
  const std::vector<double> a = channel(m, nullptr, o, "body.az");
  ASSERT_EQ(a.size(), 8u * 2400 + 1);
  // The body mode (1.2 Hz, decay 2.3 /s) has died out to 1e-7 after 7 s;
  // a = Im(A·e^{jωt}) = Re A·sin ωt + Im A·cos ωt.
  const auto [s, c] = harmonic_fit(a, o.rate, f, 7 * 2400);
  const double amplitude = std::abs(a60);
  EXPECT_NEAR(s, a60.real(), 1e-4 * amplitude);
  EXPECT_NEAR(c, a60.imag(), 1e-4 * amplitude);
  // Above both modes the body moves as a free mass, nearly: |a| ≈ F0/ms.
  EXPECT_NEAR(amplitude, f0 / kMs, 0.05 * f0 / kMs);
  // The same through the implicit solver and rk4 (their own steps, the same law).
  o.solver = SolverKind::implicit;
  o.rtol = 1e-8;
  o.atol = 1e-10;
  const auto [si, ci] = harmonic_fit(channel(m, nullptr, o, "body.az"), o.rate, f, 7 * 2400);
  EXPECT_NEAR(si, s, 2e-3 * amplitude);
  EXPECT_NEAR(ci, c, 2e-3 * amplitude);
  o.solver = SolverKind::rk4;
  const auto [sr, cr] = harmonic_fit(channel(m, nullptr, o, "body.az"), o.rate, f, 7 * 2400);
  EXPECT_NEAR(sr, s, 1e-3 * amplitude);
  EXPECT_NEAR(cr, c, 1e-3 * amplitude);
}

TEST(ForceInputs, AMomentPitchesAndAForceAtTheNoseHeavesAndPitchesByTheLeverRule) {
  // Tyres k at ±a: a moment M about +y (right-handed: nose down) settles at
  // pitch −M/(2k·a²) (pitch is nose-up) and no heave; a force F up at the
  // nose, x = d, at heave F/(2k) and pitch F·d/(2k·a²). Histories held
  // beyond their last sample: steps after a ramp.
  const Model m = test::model_from_yaml(kPitchPlane);
  const double k = 100000, a = 1.2, d = 2.0;
  ForceInput moment;
  moment.at = "body";
  moment.moment = true;
  moment.axis = 1;
  moment.t = {0, 0.5};
  moment.value = {0, 3000};
  SimulationOptions o;
  o.speed = 0;
  o.duration = 12;
  o.rate = 100;
  o.rtol = 1e-10;
  o.atol = 1e-13;
  o.forces = {moment};
  EXPECT_NEAR(channel(m, nullptr, o, "pitch").back(), -3000 / (2 * k * a * a), 1e-9);
  EXPECT_NEAR(channel(m, nullptr, o, "z").back(), 0.0, 1e-12);
  ForceInput lift = moment;
  lift.at = "nose";
  lift.moment = false;
  lift.axis = 2;
  lift.value = {0, 2000};
  o.forces = {lift};
  EXPECT_NEAR(channel(m, nullptr, o, "z").back(), 2000 / (2 * k), 1e-9);
  EXPECT_NEAR(channel(m, nullptr, o, "pitch").back(), 2000 * d / (2 * k * a * a), 1e-9);
}

TEST(ForceInputs, AForceOnARoadRunAddsToTheRoadsResponse) {
  // The quarter car is linear while its tyre stays on the road: the run over
  // the road with the 60 Hz force is the run over the road plus the run on
  // a flat road with the force (the same speed, the same output grid).
  const Model m = test::model_from_yaml(kQuarterCar);
  GenerateOptions g;
  g.length = 300;
  g.seed = 5;
  const RoadProfile road = generate_profile(parse_psd_spec("iso8608:B"), g);
  SimulationOptions o;
  o.speed = 20;
  o.rtol = 1e-10;
  o.atol = 1e-13;
  const std::vector<double> road_only = channel(m, &road, o, "body.az");
  o.forces = {harmonic("body", 2, 300, 60)};
  const std::vector<double> both = channel(m, &road, o, "body.az");
  RoadProfile flat = road;
  for (auto& track : flat.tracks) std::fill(track.begin(), track.end(), 0.0);
  const std::vector<double> force_only = channel(m, &flat, o, "body.az");
  ASSERT_EQ(both.size(), road_only.size());
  ASSERT_EQ(both.size(), force_only.size());
  double worst = 0, scale = 0;
  for (std::size_t k = 0; k < both.size(); ++k) {
    worst = std::max(worst, std::abs(both[k] - road_only[k] - force_only[k]));
    scale = std::max(scale, std::abs(force_only[k]));
  }
  EXPECT_GT(scale, 0.5);  // the force shows (about F/ms = 1.2 m/s²)
  EXPECT_LT(worst, 1e-6 * scale);
}

TEST(ForceInputs, TheCommandLineFormParsesAndBadInputIsNamed) {
  ForceInput f = parse_force_input("engine:z=450@60,90");
  EXPECT_EQ(f.at, "engine");
  EXPECT_FALSE(f.moment);
  EXPECT_EQ(f.axis, 2);
  EXPECT_DOUBLE_EQ(f.amplitude, 450);
  EXPECT_DOUBLE_EQ(f.frequency, 60);
  EXPECT_NEAR(f.phase, std::numbers::pi / 2, 1e-15);
  f = parse_force_input("cab.cg:ry=1.5e3@2.5");
  EXPECT_EQ(f.at, "cab.cg");
  EXPECT_TRUE(f.moment);
  EXPECT_EQ(f.axis, 1);
  const auto message = [](const std::string& spec) {
    try {
      parse_force_input(spec);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("engine:w=450@60").find("unknown axis 'w'"), std::string::npos);
  EXPECT_NE(message("engine:z=4x0@60").find("amplitude '4x0'"), std::string::npos);
  EXPECT_NE(message("engine=450@60").find("AT:AXIS="), std::string::npos);
  EXPECT_NE(message("engine:z=450@-60").find("frequency"), std::string::npos);
  EXPECT_NE(message("engine:z=/no/such/file.csv").find("cannot open"), std::string::npos);

  // A history's file names its line and column.
  const std::filesystem::path p = std::filesystem::temp_directory_path() / "roughride_force_history.csv";
  {
    std::ofstream out(p);
    out << "t,force\n0,0\n0.5,100\n0.4,200\n";
  }
  EXPECT_NE(message("body:z=" + p.string()).find(":4"), std::string::npos) << message("body:z=" + p.string());
  EXPECT_NE(message("body:rz=" + p.string()).find("unknown column 'force'"), std::string::npos);
  std::filesystem::remove(p);

  // Resolved against the model: an unknown point, a direction the body
  // cannot move in; the run refuses exact stepping, a coastdown, and a
  // standing vehicle without a duration.
  const Model m = test::model_from_yaml(kQuarterCar);
  EXPECT_THROW(Excitation(m, {harmonic("engine", 2, 1, 60)}), InputError);
  EXPECT_THROW(Excitation(m, {harmonic("body", 0, 1, 60)}), InputError);  // no x freedom
  EXPECT_EQ(Excitation(m, {harmonic("body", 2, 1, 60)}).rows().col(0).sum(), 1.0);
  SimulationOptions o;
  o.speed = 0;
  o.forces = {harmonic("body", 2, 1, 60)};
  EXPECT_THROW(simulate(m, nullptr, o), InputError);  // no duration
  o.duration = 1;
  o.solver = SolverKind::exact;
  EXPECT_THROW(simulate(m, nullptr, o), InputError);
  o.solver = SolverKind::automatic;
  EXPECT_EQ(simulate(m, nullptr, o).solver, "dopri5");
  o.speed = 10;
  o.longitudinal = LongitudinalMode::coastdown;
  EXPECT_THROW(simulate(m, nullptr, o), InputError);
}

TEST(ForceInputs, SevenPostRigsAeroActuatorsLoadTheTyresByTheLeverRule) {
  // A seven-post rig: the four posts hold still and the body actuators are
  // force inputs. 1 000 N pulled down at the whole-vehicle CG of the Mini
  // Baja (x = 0) settles as 1 000 N more on the posts, split between the
  // axles by the lever rule: b/(a + b) on the front.
  const Model m = load_model("mini-baja");
  RoadProfile posts;
  posts.source = "posts";
  posts.dx = 0.01;
  for (const std::string& t : m.tire_names) {
    posts.track_names.push_back(t);
    posts.tracks.push_back(std::vector<double>(801, 0.0));
  }
  ForceInput aero;
  aero.at = "cg";
  aero.axis = 2;
  aero.t = {0, 1};
  aero.value = {0, -1000};
  SimulationOptions o;
  o.rig = true;
  o.rtol = 1e-9;
  o.atol = 1e-12;
  o.forces = {aero};
  Eigen::VectorXd loads;
  const SimulationSummary s = simulate_detailed(m, &posts, o, [&](double, double, std::span<const double>, const Workspace& ws) {
    loads = ws.tire_load;
  });
  EXPECT_EQ(s.solver, "dopri5");
  const Eigen::VectorXd extra = loads - m.static_state.tire_load;
  const double a = 0.872, b = 0.653;
  EXPECT_NEAR(extra.sum(), 1000, 1e-3);
  const double front = extra[m.find_tire("tire_fl")] + extra[m.find_tire("tire_fr")];
  EXPECT_NEAR(front, 1000 * b / (a + b), 1e-3);
  EXPECT_NEAR(extra[m.find_tire("tire_fl")], extra[m.find_tire("tire_fr")], 1e-6);
}

TEST(ForceInputs, TheForcesFrequencyResponseIsTheClosedFormAndTheTimeDomainsSteadyState) {
  // force_frf: the quarter car's body acceleration per newton on its body,
  // −ω²·a22/(a11·a22 − a12²), at 2, 11 and 60 Hz; and at 60 Hz the
  // standing run's steady state of the first test, per newton.
  const Model m = test::model_from_yaml(kQuarterCar);
  const std::vector<double> f = {2.0, 11.0, 60.0};
  const FrfCurve h = force_frf(m, m.find_channel("body.az"), harmonic("body", 2, 1, 0), 0.0, f);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const std::complex<double> expected = body_per_newton(f[i]);
    EXPECT_NEAR(std::abs(h.response[i] - expected), 0.0, 1e-10 * std::abs(expected)) << f[i];
  }
  const SimulationOptions o = standing(8, 2400, {harmonic("body_mount", 2, 450, 60)});
  const auto [s, c] = harmonic_fit(channel(m, nullptr, o, "body.az"), o.rate, 60, 7 * 2400);
  // a = Im(H·F0·e^{jωt}) = F0·(Re H·sin ωt + Im H·cos ωt)
  EXPECT_NEAR(s, 450 * h.response[2].real(), 1e-4 * 450 * std::abs(h.response[2]));
  EXPECT_NEAR(c, 450 * h.response[2].imag(), 1e-4 * 450 * std::abs(h.response[2]));
}
