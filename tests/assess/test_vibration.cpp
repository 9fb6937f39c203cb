// ISO 2631-1 evaluation: analytic a_w, VDV, running r.m.s. of sines, a shock
// transient, vibration total values, A(8), EU 2002/44/EC, comfort labels, MSDV.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "roughride/assess/vibration.hpp"
#include "roughride/error.hpp"

using namespace roughride;

namespace {

std::vector<double> sine(double A, double f, double fs, double T) {
  std::vector<double> x(std::size_t(std::lround(T * fs)));
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = A * std::sin(2 * M_PI * f * double(i) / fs);
  return x;
}

}  // namespace

TEST(Vibration, QuantitiesOfAnExactSine) {
  // Already-weighted sine over whole periods: a_w = A/√2, VDV = (3/8 A⁴ T)^¼,
  // crest factor √2, linear running r.m.s. = a_w once τ has passed.
  const double A = 1.7, f = 5, fs = 1000, T = 60;
  const auto x = sine(A, f, fs, T);
  const AxisVibration r = evaluate_weighted(x, fs);
  EXPECT_NEAR(r.aw, A / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(r.vdv, std::pow(3.0 / 8.0 * std::pow(A, 4) * T, 0.25), 1e-9);
  EXPECT_NEAR(r.crest_factor, std::sqrt(2.0), 1e-3);
  EXPECT_NEAR(r.mtvv, A / std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(r.vdv_ratio, std::pow(3.0 / 8.0, 0.25) * std::sqrt(2.0), 1e-6);
  EXPECT_FALSE(r.mtvv_flag);
  EXPECT_FALSE(r.vdv_flag);
  EXPECT_FALSE(r.crest_flag);
}

TEST(Vibration, WeightedSineHasAnalyticAwAndVdv) {
  // Through the weighting: amplitude A|W(f)|. The start transient (filters
  // from rest) costs well under 0.5 % over 200 s.
  const double fs = 500, T = 200;
  for (double f : {1.0, 4.0, 8.0, 16.0}) {
    const double A = 2.0;
    const auto z = sine(A, f, fs, T);
    WholeBodyInput in;
    in.fs = fs;
    in.z = z;
    const auto r = evaluate_whole_body(in);
    ASSERT_EQ(r.axes.size(), 1u);
    const double Aw = A * weighting_magnitude(Weighting::Wk, f);
    EXPECT_NEAR(r.axes[0].aw / (Aw / std::sqrt(2.0)), 1.0, 0.005) << f;
    EXPECT_NEAR(r.axes[0].vdv / std::pow(3.0 / 8.0 * std::pow(Aw, 4) * T, 0.25), 1.0, 0.005) << f;
    EXPECT_NEAR(r.av_health, r.axes[0].aw, 1e-12);
    EXPECT_FALSE(r.axes[0].mtvv_flag);
    EXPECT_FALSE(r.axes[0].vdv_flag);
  }
}

TEST(Vibration, RunningRmsLinearAndExponentialOfAStep) {
  // a² = c switched on at t = 0: linear window ramps to c over τ, the
  // exponential one follows c(1 − e^{−t/τ}) exactly in its discrete form.
  const double fs = 100, c = 4.0;
  std::vector<double> a(500, std::sqrt(c));
  const auto lin = running_rms_linear(a, fs, 1.0);
  const auto ex = running_rms_exponential(a, fs, 1.0);
  EXPECT_NEAR(lin[49], std::sqrt(c * 0.5), 1e-12);
  EXPECT_NEAR(lin[99], std::sqrt(c), 1e-12);
  EXPECT_NEAR(lin[400], std::sqrt(c), 1e-12);
  const double alpha = std::exp(-1.0 / fs);
  EXPECT_NEAR(ex[299], std::sqrt(c * (1 - std::pow(alpha, 300))), 1e-12);
  EXPECT_NEAR(ex[299], std::sqrt(c * (1 - std::exp(-3.0))), 1e-12);
}

TEST(Vibration, ShockTriggersTheAdditionalMethod) {
  // 60 s of a 0.1 m/s² sine with a 20 ms half-sine shock of 10 m/s² at 30 s
  // (background gated off during the shock so the sums are exact):
  // a_w² = (0.1²/2·59.98 + P²d/2)/60, VDV⁴ = 3/8·0.1⁴·59.98 + 3/8·P⁴·d.
  const double fs = 1000, T = 60, P = 10, d = 0.02, b = 0.1;
  auto a = sine(b, 5, fs, T);
  const std::size_t i0 = 30000, m = std::size_t(d * fs);
  for (std::size_t k = 0; k < m; ++k) a[i0 + k] = P * std::sin(M_PI * double(k) / double(m));
  const AxisVibration r = evaluate_weighted(a, fs);
  const double Tb = T - d;  // background duration (whole periods of 5 Hz ± one sample)
  const double aw = std::sqrt((b * b / 2 * Tb + P * P * d / 2) / T);
  const double vdv = std::pow(3.0 / 8.0 * std::pow(b, 4) * Tb + 3.0 / 8.0 * std::pow(P, 4) * d, 0.25);
  EXPECT_NEAR(r.aw / aw, 1.0, 1e-3);
  EXPECT_NEAR(r.vdv / vdv, 1.0, 1e-3);
  EXPECT_NEAR(r.peak, P, 1e-9);
  EXPECT_NEAR(r.crest_factor, P / aw, 1e-2 * P / aw);
  // Running r.m.s. over the 1 s holding the shock.
  const double mtvv = std::sqrt(P * P * d / 2 + b * b / 2 * (1 - d));
  EXPECT_NEAR(r.mtvv / mtvv, 1.0, 0.01);
  EXPECT_TRUE(r.crest_flag);
  EXPECT_TRUE(r.mtvv_flag);
  EXPECT_TRUE(r.vdv_flag);
  // The same through the Wk weighting: the flags survive.
  WholeBodyInput in;
  in.fs = fs;
  in.z = a;
  const auto w = evaluate_whole_body(in);
  EXPECT_TRUE(w.axes[0].mtvv_flag);
  EXPECT_TRUE(w.axes[0].vdv_flag);
  EXPECT_GT(w.axes[0].crest_factor, 9.0);
}

TEST(Vibration, TotalValuesUseTheIsoFactors) {
  const double fs = 400, T = 120;
  const auto x = sine(1.0, 1.0, fs, T), y = sine(0.5, 2.0, fs, T), z = sine(1.0, 6.0, fs, T),
             rx = sine(1.0, 1.0, fs, T);
  WholeBodyInput in;
  in.fs = fs;
  in.x = x;
  in.y = y;
  in.z = z;
  in.rx = rx;
  const auto r = evaluate_whole_body(in);
  ASSERT_EQ(r.axes.size(), 4u);
  EXPECT_EQ(r.axes[0].weighting, Weighting::Wd);
  EXPECT_EQ(r.axes[2].weighting, Weighting::Wk);
  EXPECT_EQ(r.axes[3].weighting, Weighting::We);
  const double ax = r.axes[0].aw, ay = r.axes[1].aw, az = r.axes[2].aw, arx = r.axes[3].aw;
  EXPECT_NEAR(ax / (weighting_magnitude(Weighting::Wd, 1.0) / std::sqrt(2.0)), 1.0, 0.005);
  EXPECT_NEAR(arx / (weighting_magnitude(Weighting::We, 1.0) / std::sqrt(2.0)), 1.0, 0.005);
  EXPECT_NEAR(r.av_health, std::sqrt(1.96 * ax * ax + 1.96 * ay * ay + az * az), 1e-12);
  EXPECT_NEAR(r.av_comfort, std::sqrt(ax * ax + ay * ay + az * az + 0.63 * 0.63 * arx * arx), 1e-12);
  // EU: A(8) from the largest of 1.4 a_wx, 1.4 a_wy, a_wz.
  const double dom = std::max({1.4 * ax, 1.4 * ay, az});
  EXPECT_NEAR(r.a8, dom, 1e-12);  // exposure 8 h by default
  EXPECT_EQ(r.eu.dominant_axis, 1.4 * ax > az ? "x" : "z");
}

TEST(Vibration, DailyExposureAndEuThresholds) {
  EXPECT_NEAR(daily_exposure_a8(1.0, 2 * 3600), 0.5, 1e-12);
  EXPECT_NEAR(daily_exposure_a8(0.8, 8 * 3600), 0.8, 1e-12);
  EXPECT_NEAR(scale_vdv(5.0, 3600, 16 * 3600), 10.0, 1e-12);
  // 1.4·0.3 = 0.42 > 0.4: x dominates, below the action value.
  auto c = eu_directive_check(0.3, 0.1, 0.4, 1, 1, 1, 3600, 8 * 3600);
  EXPECT_EQ(c.dominant_axis, "x");
  EXPECT_NEAR(c.a8, 0.42, 1e-12);
  EXPECT_FALSE(c.action_exceeded);
  c = eu_directive_check(0.0, 0.0, 0.6, 0, 0, 6.0, 3600, 8 * 3600);
  EXPECT_TRUE(c.action_exceeded);
  EXPECT_FALSE(c.limit_exceeded);
  EXPECT_NEAR(c.vdv, 6.0 * std::pow(8.0, 0.25), 1e-12);  // 10.09 > 9.1
  EXPECT_TRUE(c.vdv_action_exceeded);
  EXPECT_FALSE(c.vdv_limit_exceeded);
  c = eu_directive_check(0.9, 0.0, 0.6, 16, 0, 0, 8 * 3600, 8 * 3600);
  EXPECT_NEAR(c.a8, 1.26, 1e-12);
  EXPECT_TRUE(c.limit_exceeded);
  EXPECT_TRUE(c.vdv_limit_exceeded);  // 1.4·16 = 22.4 > 21
  // Half the exposure: √½ of A(8).
  c = eu_directive_check(0, 0, 1.0, 0, 0, 0, 3600, 4 * 3600);
  EXPECT_NEAR(c.a8, std::sqrt(0.5), 1e-12);
}

TEST(Vibration, ComfortLabelsOverlapAsTheStandardSays) {
  EXPECT_EQ(comfort_label(0.2), "not uncomfortable");
  EXPECT_EQ(comfort_label(0.315), "a little uncomfortable");
  EXPECT_EQ(comfort_label(0.55), "a little uncomfortable to fairly uncomfortable");
  EXPECT_EQ(comfort_label(0.9), "fairly uncomfortable to uncomfortable");
  EXPECT_EQ(comfort_label(1.3), "uncomfortable to very uncomfortable");
  EXPECT_EQ(comfort_label(2.2), "very uncomfortable to extremely uncomfortable");
  EXPECT_EQ(comfort_label(3.0), "extremely uncomfortable");
  EXPECT_EQ(comfort_reactions(0.7).size(), 1u);
}

TEST(Vibration, MotionSicknessDoseOfALowSine) {
  // MSDV = A|Wf(f)|·√(T/2) for a steady sine; 20 min at 0.16 Hz.
  const double fs = 50, T = 1200, f = 0.16, A = 0.5;
  const auto z = sine(A, f, fs, T);
  const auto awf = apply_weighting(z, fs, Weighting::Wf);
  const double expect = A * weighting_magnitude(Weighting::Wf, f) * std::sqrt(T / 2);
  EXPECT_NEAR(motion_sickness_dose(awf, fs) / expect, 1.0, 0.01);
  WholeBodyInput in;
  in.fs = fs;
  in.z = z;
  const auto r = evaluate_whole_body(in);
  ASSERT_TRUE(r.msdv_z.has_value());
  EXPECT_NEAR(*r.msdv_z / expect, 1.0, 0.01);
  EXPECT_FALSE(r.warnings.empty());  // 50 Hz is below the 250 Hz the band needs
}

TEST(Vibration, BadInputIsReported) {
  WholeBodyInput in;
  in.fs = 100;
  EXPECT_THROW(evaluate_whole_body(in), InputError);
  std::vector<double> a(100, 0.0), b(50, 0.0);
  in.z = a;
  in.x = b;
  EXPECT_THROW(evaluate_whole_body(in), InputError);
  in.x = {};
  VibrationOptions o;
  o.exposure_s = 0;
  EXPECT_THROW(evaluate_whole_body(in, o), InputError);
}

// A(8) in the vibration-total-value form, beside the directive's
// highest-axis form; no verdict from sums that overflow.
TEST(Vibration, A8FormsFromClosedFormAxisLevels) {
  // Sines whose weighted r.m.s. is chosen: a_wx = 0.3, a_wy = 0.4, a_wz = 0.5
  // m/s² (amplitude √2·a/|W(f)|, whole periods, FFT weighting is exact).
  const double fs = 1000, T = 120;
  const auto axis = [&](double aw, Weighting w, double f) {
    return sine(std::sqrt(2.0) * aw / weighting_magnitude(w, f), f, fs, T);
  };
  const auto x = axis(0.3, Weighting::Wd, 2), y = axis(0.4, Weighting::Wd, 1), z = axis(0.5, Weighting::Wk, 8);
  WholeBodyInput in;
  in.fs = fs;
  in.x = x;
  in.y = y;
  in.z = z;
  VibrationOptions o;
  o.exposure_s = 2 * 3600;  // √(2/8) = 1/2
  const auto h = evaluate_whole_body(in, o);
  // a_v = √(0.42² + 0.56² + 0.5²) = √0.74; highest axis 1.4·0.4 = 0.56.
  EXPECT_NEAR(h.a8_vibration_total_value, std::sqrt(0.74) / 2, 0.003);
  EXPECT_NEAR(h.a8_highest_axis, 0.28, 0.002);
  EXPECT_EQ(h.a8_form, A8Form::highest_axis);
  EXPECT_DOUBLE_EQ(h.a8, h.a8_highest_axis);
  EXPECT_EQ(h.eu.dominant_axis, "y");
  EXPECT_FALSE(h.eu.action_exceeded);  // 0.28 < 0.5
  o.a8_form = A8Form::vibration_total_value;
  const auto v = evaluate_whole_body(in, o);
  EXPECT_DOUBLE_EQ(v.a8, v.a8_vibration_total_value);
  EXPECT_DOUBLE_EQ(v.eu.a8, v.a8);
  EXPECT_FALSE(v.eu.action_exceeded);  // 0.43 < 0.5
  // 4 h (√(4/8) = 0.707): the form changes the verdict, 0.608 above the
  // action value against 0.396 below it.
  o.exposure_s = 4 * 3600;
  EXPECT_TRUE(evaluate_whole_body(in, o).eu.action_exceeded);
  o.a8_form = A8Form::highest_axis;
  EXPECT_FALSE(evaluate_whole_body(in, o).eu.action_exceeded);
  EXPECT_STREQ(a8_form_name(A8Form::vibration_total_value), "vibration-total-value");
}

TEST(Vibration, OverflowingSumsThrowInsteadOfAVerdict) {
  // Finite samples whose fourth powers (VDV) and squares overflow.
  const auto z = sine(1e200, 5, 500, 10);
  WholeBodyInput in;
  in.fs = 500;
  in.z = z;
  EXPECT_THROW(evaluate_whole_body(in), NumericalError);
  EXPECT_THROW(eu_directive_check(INFINITY, 0, 0, 0, 0, 0, 10, 3600), NumericalError);
}

TEST(WholeBody, WarningsSayWhatTheyTest) {
  // 30 s of a 10 Hz sine at 500 Hz: the short-record warning names the 60 s
  // it tests; the IIR method warns below the 2 kHz where it meets 0.5 % of
  // Annex B (a 1.2 % error at 500 Hz), the FFT method does not.
  const double fs = 500;
  std::vector<double> z(std::size_t(30 * fs));
  for (std::size_t i = 0; i < z.size(); ++i) z[i] = std::sin(2 * M_PI * 10 * double(i) / fs);
  WholeBodyInput in;
  in.fs = fs;
  in.z = z;
  const auto has = [](const WholeBodyVibration& r, const std::string& text) {
    for (const auto& w : r.warnings)
      if (w.find(text) != std::string::npos) return true;
    return false;
  };
  VibrationOptions opt;
  const WholeBodyVibration fft = evaluate_whole_body(in, opt);
  EXPECT_TRUE(has(fft, "shorter than 60 s"));
  EXPECT_FALSE(has(fft, "IIR"));
  opt.method = WeightingMethod::iir;
  EXPECT_TRUE(has(evaluate_whole_body(in, opt), "IIR weighting at 500 Hz"));
  std::vector<double> z2(std::size_t(30 * 2000));
  for (std::size_t i = 0; i < z2.size(); ++i) z2[i] = std::sin(2 * M_PI * 10 * double(i) / 2000);
  in.fs = 2000;
  in.z = z2;
  EXPECT_FALSE(has(evaluate_whole_body(in, opt), "IIR"));
}
