// Profile analysis: statistics, displacement PSD (Welch),
// ISO 8608 classification, IRI per track and segment, MRI and HRI.
// Implementation: src/roughride/road/analysis.cpp.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "roughride/road/iri.hpp"
#include "roughride/road/profile.hpp"
#include "roughride/signal/density.hpp"
#include "roughride/signal/spectrum.hpp"
#include "roughride/signal/statistics.hpp"

namespace roughride {

// Statistics of a profile track. With detrend, of the residual about the
// least-squares straight line (a measured profile's grade is real but it is
// not roughness); computed in place, without a copy of the samples.
Statistics profile_statistics(std::span<const double> z, bool detrend);

// Welch displacement PSD of a track: Hann, 50 % overlap, a linear trend (or
// only the mean) removed per segment. segment_samples = 0 picks the power of
// two nearest to 256 m of profile (clipped to the record), which resolves the
// ISO band's lower end. Frequencies in cycles/m, values in m³ (one-sided).
Spectrum profile_psd(std::span<const double> z, double dx, std::size_t segment_samples = 0,
                     bool detrend = true);

struct Iso8608Fit {
  char cls = '?';             // class letter from gd_n0
  double gd_n0 = 0;           // m³, least-squares Gd(n0) with w fixed at 2
  double w_fitted = 0;        // free fit exponent
  double gd_n0_fitted = 0;    // m³, free fit Gd(n0)
  double n_min = 0, n_max = 0;  // cycles/m, band actually fitted
  std::size_t points = 0;     // third-octave band points used
};

// Least-squares fit of log Gd against log(n/n0), n0 = 0.1 cycles/m, over
// [n_min, n_max] ∩ the PSD's resolved range (lowest bin excluded). The PSD is
// first averaged in third-octave bands so every part of the log-frequency
// axis weighs the same (a raw fit would be dominated by the many
// high-frequency bins). Throws InputError if fewer than 2 bands remain.
Iso8608Fit classify_iso8608(const Spectrum& psd, double n_min = 0.011, double n_max = 2.83);

struct TrackAnalysis {
  std::string name;
  double iri = 0;  // m/km
  Statistics stats;
  Iso8608Fit iso8608;
  bool iso8608_valid = false;
  // With AnalyzeOptions::density: the amplitude density of the elevations
  // (the residual about the least-squares line when detrending, so it
  // describes the same samples as `stats`), x in m, density in 1/m, on the
  // bins shared by all tracks (ProfileAnalysis::density_bins).
  DensityEstimate density;
};

struct ProfileAnalysis {
  double length_m = 0, dx_m = 0, x0_m = 0;
  std::size_t samples = 0;
  std::vector<TrackAnalysis> tracks;
  bool has_pair = false;  // two tracks: mri and hri valid
  double mri = 0, hri = 0;
  struct Segment {
    double start_m, end_m;
    std::vector<double> iri;  // per track, m/km
    double hri = 0;
  };
  std::vector<Segment> segments;
  bool has_density = false;
  DensityBins density_bins;  // m; one set for every track, so left and right compare bin by bin
};

struct AnalyzeOptions {
  double segment_length = 0;  // m; 0: no segments
  bool detrend = true;        // statistics and PSD about the least-squares line
  IriOptions iri;
  // Threads for the independent parts (per track: IRI, statistics, PSD;
  // HRI; segment IRIs): 0 = as the machine has, 1 = the caller's only. Each
  // part is computed alone, so the result is the same for any count.
  int jobs = 0;
  // Amplitude density of each track's elevations (opt-in: it copies a track
  // when detrending). Bins as in shared_bins, pooled over all tracks:
  // density_bins of them (0: Freedman–Diaconis) over density_range (m; none:
  // the pooled extremes).
  bool density = false;
  std::size_t density_bins = 0;
  std::optional<std::pair<double, double>> density_range;
};

ProfileAnalysis analyze_profile(const RoadProfile& road, const AnalyzeOptions& options = {});

}  // namespace roughride
