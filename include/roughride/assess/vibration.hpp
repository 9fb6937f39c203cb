// Whole-body vibration per ISO 2631-1 as pure
// functions: accelerations in, numbers out, so simulated and measured data are
// judged by the same code. Translational accelerations in m/s², rotational in
// rad/s², rates in Hz, durations in s.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "roughride/assess/weighting.hpp"

namespace roughride {

// --- Quantities of one weighted signal a_w(t) ---------------------------------

// Running sums of one weighted signal for its r.m.s. and VDV, sample by
// sample and mergeable in record order (long double: hours of record at
// kilohertz rates lose nothing). weighted_rms and vibration_dose_value are
// these sums over a whole record; a streaming assessment keeps them per
// segment.
struct WeightedSums {
  long double a2 = 0, a4 = 0;  // Σa², Σa⁴
  std::size_t n = 0;
  void add(double a) {
    const long double v2 = (long double)a * a;
    a2 += v2;
    a4 += v2 * v2;
    ++n;
  }
  void merge(const WeightedSums& later) {
    a2 += later.a2;
    a4 += later.a4;
    n += later.n;
  }
  // √(Σa²/n); 0 without samples.
  double rms() const;
  // (Σa⁴/fs)^¼ at the sampling rate fs (Hz).
  double vdv(double fs) const;
};

// r.m.s. over the record, unit of a_w.
double weighted_rms(std::span<const double> aw);
// Vibration dose value (∫ a_w⁴ dt)^¼, m/s^1.75 for a_w in m/s².
double vibration_dose_value(std::span<const double> aw, double fs);
// Motion sickness dose (∫ a_wf² dt)^½, m/s^1.5; a_wf weighted with Wf.
double motion_sickness_dose(std::span<const double> awf, double fs);

// Running r.m.s. with integration time tau (s), one value per sample.
// Linear: √(1/τ ∫_{t-τ}^{t} a_w² dt) — before the record starts a_w is taken
// as 0, so the first τ seconds read low (never high) and MTVV is unaffected.
std::vector<double> running_rms_linear(std::span<const double> aw, double fs, double tau_s = 1.0);
// Exponential: √(1/τ ∫_{-∞}^{t} a_w²(ξ) e^{(ξ-t)/τ} dξ), from rest.
std::vector<double> running_rms_exponential(std::span<const double> aw, double fs, double tau_s = 1.0);

struct AxisVibration {
  std::string axis;              // "x", "y", "z", "rx", "ry", "rz"
  Weighting weighting = Weighting::Wk;
  double aw = 0;                 // weighted r.m.s.
  double vdv = 0;                // over the record
  double mtvv = 0;               // max of the linear running r.m.s. (τ)
  double mtvv_exponential = 0;   // max of the exponential running r.m.s. (τ)
  double peak = 0;               // max |a_w|
  double crest_factor = 0;       // peak / aw
  double mtvv_ratio = 0;         // mtvv / aw
  double vdv_ratio = 0;          // vdv / (aw · T^¼)
  bool mtvv_flag = false;        // mtvv_ratio > 1.5: use the additional method
  bool vdv_flag = false;         // vdv_ratio > 1.75: use the additional method
  bool crest_flag = false;       // crest factor > 9: the basic method may underestimate
};

// Evaluates an already weighted signal.
AxisVibration evaluate_weighted(std::span<const double> aw, double fs, double tau_s = 1.0);

// --- Whole body ----------------------------------------------------------------

struct WholeBodyInput {
  double fs = 0;  // Hz, shared by all channels
  // Seat-surface accelerations (m/s²) and rotations (rad/s²); an empty span
  // is an axis not measured. All given channels have the same length.
  std::span<const double> x, y, z, rx, ry, rz;
};

enum class A8Form { highest_axis, vibration_total_value };
// "highest-axis" / "vibration-total-value" (CLI and JSON spelling).
const char* a8_form_name(A8Form form);

struct VibrationOptions {
  double exposure_s = 8 * 3600.0;  // daily exposure the record stands for
  double tau_s = 1.0;              // running r.m.s. integration time
  WeightingMethod method = WeightingMethod::fft;
  bool remove_mean = true;         // see apply_weighting
  Weighting z_weighting = Weighting::Wk;  // Wb for BS 6841 work
  // Which A(8) is reported and checked against the EU action and limit
  // values: the directive's highest-axis form max(1.4 a_wx, 1.4 a_wy, a_wz)
  // (default), or the vibration-total-value form a_v·√(T/8 h) with the
  // health a_v (k = 1.4, 1.4, 1) used in off-road studies.
  A8Form a8_form = A8Form::highest_axis;
};

// EU Directive 2002/44/EC, whole body.
struct EuDirectiveCheck {
  static constexpr double kActionA8 = 0.5, kLimitA8 = 1.15;    // m/s²
  static constexpr double kActionVdv = 9.1, kLimitVdv = 21.0;  // m/s^1.75
  double a8 = 0;               // max(1.4 a_wx, 1.4 a_wy, a_wz) · √(T/8 h)
  double vdv = 0;              // max(1.4 VDV_x, 1.4 VDV_y, VDV_z) scaled to T by (T/T_rec)^¼
  std::string dominant_axis;   // the axis that sets a8
  bool action_exceeded = false, limit_exceeded = false;
  bool vdv_action_exceeded = false, vdv_limit_exceeded = false;
};

struct WholeBodyVibration {
  std::vector<AxisVibration> axes;  // in the order x, y, z, rx, ry, rz (given ones)
  double duration_s = 0;            // record length
  double exposure_s = 0;
  double av_health = 0;   // √Σ(k a_w)², k = 1.4, 1.4, 1 (x, y, z)
  double av_comfort = 0;  // k = 1 translational; 0.63, 0.4, 0.2 m/rad rotational
  double a8 = 0;          // = eu.a8, in the form options.a8_form asked for
  A8Form a8_form = A8Form::highest_axis;
  double a8_highest_axis = 0;           // max(1.4 a_wx, 1.4 a_wy, a_wz)·√(T/8 h)
  double a8_vibration_total_value = 0;  // av_health·√(T/8 h)
  EuDirectiveCheck eu;    // action/limit verdicts from the chosen A(8) form; VDV as the directive
  // Health guidance caution zone (4–8 h daily): dominant k·a_w vs 0.45–0.9 m/s².
  double health_aw = 0;
  std::string health_zone;      // "below", "caution", "above"
  std::optional<double> msdv_z;  // Wf-weighted z, m/s^1.5 over the record
  std::string comfort;           // comfort_label(av_comfort)
  std::vector<std::string> comfort_reactions;
  std::vector<std::string> warnings;
};

// The least data a verdict is given from (InputError below either): a rate
// past the weightings' 4–8 Hz peak, and one period of their lowest band
// edge (0.5 Hz). Records under 60 s and rates under 250 Hz are evaluated
// with a warning.
inline constexpr double kMinVerdictRate = 20.0;    // Hz
inline constexpr double kMinVerdictSeconds = 2.0;  // s

// Every reported number is checked finite: accelerations so large that the
// sums overflow throw NumericalError instead of giving a verdict.
WholeBodyVibration evaluate_whole_body(const WholeBodyInput& in, const VibrationOptions& opt = {});

// --- Small pure helpers (also used by evaluate_whole_body) ---------------------

// A(8) = a · √(T / 8 h).
double daily_exposure_a8(double a, double exposure_s);
// VDV of a longer exposure to the same (stationary) vibration: VDV·(T/T_rec)^¼.
double scale_vdv(double vdv, double record_s, double exposure_s);
// √(Σ (k_i a_i)²).
double vibration_total_value(std::span<const double> k, std::span<const double> a);
// EU check from per-axis a_w and VDV (NaN or 0 for an axis not measured;
// an infinite value throws NumericalError).
EuDirectiveCheck eu_directive_check(double awx, double awy, double awz, double vdvx, double vdvy,
                                    double vdvz, double record_s, double exposure_s);
// ISO 2631-1 comfort reactions (overlapping on purpose), all that apply to a_v:
// "not uncomfortable" < 0.315; "a little uncomfortable" 0.315–0.63; "fairly
// uncomfortable" 0.5–1; "uncomfortable" 0.8–1.6; "very uncomfortable" 1.25–2.5;
// "extremely uncomfortable" > 2 (m/s²). Intervals include their lower bound.
std::vector<std::string> comfort_reactions(double av);
// The reactions joined by " to ", e.g. "a little uncomfortable to fairly uncomfortable".
std::string comfort_label(double av);

}  // namespace roughride
