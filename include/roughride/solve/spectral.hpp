// Frequency-domain ride analysis of a linearised model on a random road
// (the 9-DOF truck-with-trailer study, ISO 8608 and the road synthesis, ISO 2631-1, ISO 2631 (1978)):
// transfer functions from every tyre's road input to every channel, the
// road's input spectral matrix with wheelbase delays and track coherence,
// output PSDs, their standard deviations, one-third-octave band r.m.s., ISO
// 2631-1 weighted r.m.s. and the 1978 boundaries. Method and design choices:
// docs/frequency-domain.md.
//
// Units: frequencies f in Hz, ω in rad/s, speeds in m/s, road displacement in
// m; a channel's PSD in unit²/Hz (one-sided), its r.m.s. in its unit.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "roughride/assess/weighting.hpp"
#include "roughride/model/channel_lookup.hpp"  // acceleration_weightings, seat_channel
#include "roughride/model/model.hpp"
#include "roughride/model/tracks.hpp"  // model_track_width
#include "roughride/solve/excitation.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/solve/linearize.hpp"

namespace roughride {

// ---- Frequency grid ---------------------------------------------------------

// `points` (≥ 2) log-spaced frequencies from f_min to f_max (Hz), both included.
// Throws InputError unless 0 < f_min < f_max.
std::vector<double> log_frequency_grid(double f_min, double f_max, int points);
// ∫ y df over a grid of increasing f by the trapezoid rule in ln f
// (∫ y·f d(ln f)): exact for power laws y ∝ f^-1, and on a log grid the same
// relative resolution at every frequency.
double integrate_log_trapezoid(std::span<const double> f, std::span<const double> y);

// ---- Transfer functions -----------------------------------------------------

// Evaluates the LinearModel's frequency responses in O(n²) per frequency
// instead of the O(n³) LU of frequency_response(): A = Q·H·Qᵀ (orthogonal
// Hessenberg reduction, once), then (jωI − H) is Hessenberg and solved by
// Gaussian elimination with partial pivoting in O(n²). Unlike an eigenvector
// basis this stays accurate for defective or nearly defective A.
// Both constructors refuse an unstable linearisation (InputError from
// check_linear_stability): its response has no steady state.
class FrequencyResponseEngine {
 public:
  // Outputs: the LinearModel's channels, in order. `model` (optional) names
  // the file and the coordinates in the message about an unstable mode.
  explicit FrequencyResponseEngine(const LinearModel& lin, const Model* model = nullptr);
  // Outputs: the channels, then the dynamic force k·h + c·h' of every tyre
  // (h = wheel minus road), whether or not the model has such channels.
  FrequencyResponseEngine(const LinearModel& lin, const Model& model);

  int channels() const { return channels_; }
  int outputs() const { return outputs_; }
  bool has_tyre_forces() const { return outputs_ > channels_; }
  int tyres() const { return tyres_; }

  // H(output, tyre) at ω (rad/s): output per metre of road displacement at
  // that tyre alone (as frequency_response(), plus any tyre-force rows).
  Eigen::MatrixXcd tyre_response(double omega) const;
  // Output responses to combined inputs: column k of `weights` (tyres × m)
  // gives each tyre's complex road amplitude; out (outputs × m) = H·weights.
  // `rate_weights` (same shape, optional): separate weights for the road
  // rate's part of the input (B_rate, and the outputs' direct rate terms),
  // for tyres whose patch filters the road's height and its slope
  // differently (tire/contact.hpp contact_patch_gain); default `weights`.
  void combined_response(double omega, const Eigen::MatrixXcd& weights, Eigen::MatrixXcd& out,
                         const Eigen::MatrixXcd* rate_weights = nullptr) const;

 private:
  void build(const LinearModel& lin, const std::vector<ChannelRow>& rows);
  // Row-major dense arrays: the per-frequency loops are hand-written (see the
  // .cpp), and contiguous rows keep them simple and fast.
  int states_ = 0, tyres_ = 0, outputs_ = 0, channels_ = 0;
  std::vector<double> h_;                  // states²: upper Hessenberg form of A
  std::vector<double> b_road_, b_rate_;    // states × tyres: Qᵀ·B_road, Qᵀ·B_rate
  std::vector<double> c_state_, c_rate_;   // outputs × states: output rows on x and x', times Q
  std::vector<double> d_road_, d_rate_;    // outputs × tyres: direct feed-through of r and r'
  mutable std::vector<std::complex<double>> work_, rhs_;  // scratch (not thread-safe: one engine per thread)
};

// ---- Road input --------------------------------------------------------------

struct RoadInput {
  RoadPsd psd;                // the road displacement PSD Gd(n)
  // Coherence between the two tracks. A model's tyres on track "" or "left"
  // read the first track, "right" the second, "surface" a blend by their
  // lateral position; a one-track model ignores it.
  // Parametric coherence takes its waviness from the PSD unless w was given.
  CoherenceModel coherence;
  // m, where the two tracks lie (±track_width/2) for `surface` tyres, which
  // read the surface between them; 0: model_track_width.
  double track_width = 0;
};

// Each tyre's input delay offset/speed (s), behind the front-most tyre.
std::vector<double> tyre_delays(const Model& model, double speed);

// Input spectral matrix S_rr(f) (tyres × tyres, Hermitian, one-sided m²/Hz)
// at time frequency f for a vehicle at `speed`: S_ik = G(f)·c_ik·e^(−jω(τi − τk)),
// G(f) = Gd(f/v)/v, c_ik = 1 on the same track and √γ²(f/v) between tracks
// (the coherence function taken real: no phase between the tracks at equal
// distance, as roughride's road generator realises it).
Eigen::MatrixXcd road_input_spectrum(const Model& model, const RoadInput& road, double speed, double f_hz);

// ---- Spectral analysis ---------------------------------------------------------

struct SpectralOptions {
  double speed = 0;              // m/s (> 0)
  double f_min = 0.1, f_max = 80.0;  // Hz, the band σ is integrated over
  int points = 2000;             // log-spaced frequencies in the band
  std::vector<int> channels;     // indices into Model::channels; empty = all
  // Per Model::channels entry, the ISO 2631-1 weighting of an acceleration
  // channel (nullopt: none). Empty = acceleration_weightings(model).
  std::vector<std::optional<Weighting>> weightings;
  // Channel compared with the ISO 2631 (1978) boundaries: index into
  // Model::channels; -1 = automatic (seat_channel()), -2 = none.
  int seat_channel = -1;
  bool keep_psd = true;          // store each channel's PSD in the result
};

struct ThirdOctaveValue {
  double nominal_hz = 0;  // preferred band name (0.5, 0.63, …, 80)
  double center_hz = 0;   // exact centre 10^(k/10)
  double rms = 0;         // unit; the part of the band inside [f_min, f_max]
};

struct ChannelSpectrum {
  int channel = -1;  // index into Model::channels
  std::string name, unit;
  ChannelQuantity quantity = ChannelQuantity::displacement;
  std::vector<double> psd;  // unit²/Hz at SpectralResult::frequency (if keep_psd)
  double rms = 0;           // σ = √∫ PSD df over the band
  std::vector<ThirdOctaveValue> third_octave;
  std::optional<Weighting> weighting;  // acceleration channels
  double aw = 0;            // ISO 2631-1 weighted r.m.s. √∫ |W|²·PSD df over the band
};

// One-third-octave r.m.s. of the seat against the ISO 2631 (1978)
// fatigue-decreased proficiency boundary for 1 h and 8 h (bands 1–80 Hz
// inside the analysis band).
struct Boundary1978Comparison {
  int channel = -1;
  std::string name;
  struct Band {
    double nominal_hz = 0, rms = 0;   // m/s²
    double limit_1h = 0, limit_8h = 0;  // m/s²
  };
  std::vector<Band> bands;
  double ratio_1h = 0, ratio_8h = 0;  // max over bands of rms / limit
  double worst_band_hz = 0;           // band of the largest ratio
  bool exceeded_1h = false, exceeded_8h = false;
};

// Gaussian estimate of tyre lift-off: the dynamic tyre force (k·h + c·h')
// exceeds the static load with probability ½·erfc(F_static / (σ·√2)).
struct TyreLoadEstimate {
  std::string name;
  double static_load = 0;       // N
  double dynamic_rms = 0;       // N, σ of k·h + c·h' over the band
  double lift_off_probability = 0;
};

struct SpectralResult {
  double speed = 0;                    // m/s
  double f_min = 0, f_max = 0;         // Hz
  std::vector<double> frequency;       // Hz, the grid
  std::vector<ChannelSpectrum> channels;
  std::optional<Boundary1978Comparison> iso2631_1978;
  std::vector<TyreLoadEstimate> tyres;
  std::vector<std::string> ignored;    // nonlinearities the linearisation left out
};

// Full analysis. Throws InputError for bad options (speed, band, channel).
SpectralResult spectral_analysis(const Model& model, const RoadInput& road, const SpectralOptions& options);
// The same with a linearisation and engine computed once (speed sweeps);
// `engine` must be FrequencyResponseEngine(lin, model) for the tyre estimates.
SpectralResult spectral_analysis(const Model& model, const LinearModel& lin, const FrequencyResponseEngine& engine,
                                 const RoadInput& road, const SpectralOptions& options);

// A sweep of independent analyses (load cases × speeds), `jobs` at once (0:
// every hardware thread). Each result is the plain spectral_analysis of its
// case, in the cases' order, whatever the thread count; the first case that
// fails (in that order) throws its error.
struct SpectralCase {
  const Model* model = nullptr;
  RoadInput road;
  SpectralOptions options;  // options.speed: the case's speed
};
std::vector<SpectralResult> spectral_sweep(std::span<const SpectralCase> cases, int jobs = 0);




// ---- Single frequency response function ------------------------------------------

struct FrfCurve {
  std::vector<double> frequency;              // Hz
  std::vector<std::complex<double>> response; // channel unit per m of road
};
// Response of `channel` to a unit road displacement at tyre `tyre` alone; or,
// with tyre = -1, to one road under every tyre with the delays offset/speed
// (the wheelbase filter included; both tracks identical).
FrfCurve channel_frf(const Model& model, int channel, int tyre, double speed, double f_min, double f_max,
                     int points);
// The same at given frequencies (Hz, > 0).
FrfCurve channel_frf(const Model& model, int channel, int tyre, double speed, std::span<const double> frequencies);
// Response of `channel` to a unit force (N) or moment (N·m) input
// (solve/excitation.hpp; its time law is ignored) with every tyre on a
// still road, linearised at `speed`: the frequency domain of simulate
// --force, H = (c + jω·c')·(jωI − A)⁻¹·b with b = [0; M⁻¹·row; 0].
FrfCurve force_frf(const Model& model, int channel, const ForceInput& input, double speed,
                   std::span<const double> frequencies);

}  // namespace roughride
