// One-third-octave bands (base 10) and the ISO 2631 (1978) boundary curves
// (ISO 2631 (1978)), for judging acceleration spectra band by band.
#pragma once

#include <optional>
#include <span>
#include <vector>

namespace roughride {

struct ThirdOctaveBand {
  int index;          // k: exact centre 10^(k/10) Hz (k = 0 is 1 Hz, k = 10 is 10 Hz)
  double center_hz;   // exact centre 10^(k/10)
  double nominal_hz;  // preferred (nominal) value: 0.5, 0.63, 0.8, 1, 1.25, ... 80
  double lower_hz;    // centre·10^(-1/20)
  double upper_hz;    // centre·10^(+1/20)
};

ThirdOctaveBand third_octave_band(int index);
// Index of the band containing f (nearest centre on a log scale), f > 0.
int third_octave_index(double f_hz);
// The bands whose centres lie in [f_min, f_max]; a bound given as a nominal
// value (0.5, 80) counts as that band's centre.
std::vector<ThirdOctaveBand> third_octave_bands(double f_min_hz, double f_max_hz);
// Preferred number for band `index` (R10 series: 1, 1.25, 1.6, 2, 2.5, 3.15,
// 4, 5, 6.3, 8 × 10^m).
double nominal_frequency(int index);

// r.m.s. in [f_lo, f_hi] from a one-sided PSD: √(∫ PSD df), the PSD taken as
// piecewise linear between its points (partial bins at the edges counted by
// their share). frequency in Hz ascending, psd in unit²/Hz; result in unit.
double band_rms(std::span<const double> frequency, std::span<const double> psd, double f_lo_hz,
                double f_hi_hz);
// band_rms for each band.
std::vector<double> third_octave_rms(std::span<const double> frequency, std::span<const double> psd,
                                     std::span<const ThirdOctaveBand> bands);

// ISO 2631 (1978) boundaries, r.m.s. acceleration per one-third-octave band
// in m/s², vertical (z) and horizontal (x, y). Data-driven from ISO 2631
// (1978) (not verified against the printed standard).
enum class Boundary1978 {
  fatigue_decreased_proficiency,  // the table
  reduced_comfort,                // table / 3.15
  exposure_limit,                 // table × 2
};
struct Boundary1978Point {
  double nominal_hz;
  double fdp_8h;  // m/s², fatigue-decreased proficiency boundary for 8 h
};
enum class Boundary1978Direction { vertical, horizontal };
// The 8 h table, 1 … 80 Hz.
std::span<const Boundary1978Point> iso2631_1978_table(
    Boundary1978Direction direction = Boundary1978Direction::vertical);
// The exposure times the standard tabulates, in hours (1 min, 16 min, 25 min,
// 1, 2.5, 4, 8, 16, 24 h), with the flat 4–8 Hz level of the
// fatigue-decreased proficiency boundary (m/s²): 1 h 1.18, 8 h 0.315, ….
struct Boundary1978Duration {
  double hours;
  double flat_level;
};
std::span<const Boundary1978Duration> iso2631_1978_durations();
// Boundary at a band (nominal or exact centre, matched within 3 %) for an
// exposure of `exposure_h` hours, 1/60 to 24 (between the tabulated times the
// flat level is interpolated log–log, as read off the standard's
// exposure-time figure; outside, InputError). nullopt for bands outside 1–80 Hz.
std::optional<double> iso2631_1978_boundary(double band_hz, double exposure_h,
                                            Boundary1978 kind = Boundary1978::fatigue_decreased_proficiency,
                                            Boundary1978Direction direction = Boundary1978Direction::vertical);

}  // namespace roughride
