// Signals: ISO 2631-1 weighting and evaluation (`roughride vibration`), Welch
// PSD (`roughride signal FILE psd`), statistics, and `roughride compare`.
// Arrays in are read in place (float64, contiguous); arrays out own their
// C++ buffers.
#include <fmt/format.h>

#include <cmath>

#include "roughride/io/option_values.hpp"
#include "roughride/study/run_inputs.hpp"
#include "common.hpp"
#include "roughride/assess/third_octave.hpp"
#include "roughride/assess/vibration.hpp"
#include "roughride/assess/shocks.hpp"
#include "roughride/assess/shocks_json.hpp"
#include "roughride/assess/vibration_json.hpp"
#include "roughride/assess/weighting.hpp"
#include "roughride/error.hpp"
#include "roughride/io/units.hpp"
#include "roughride/signal/compare.hpp"
#include "roughride/signal/compare_json.hpp"
#include "roughride/signal/density.hpp"
#include "roughride/signal/frf_estimate.hpp"
#include "roughride/signal/spectrum.hpp"
#include "roughride/signal/statistics.hpp"
#include "roughride/signal/align.hpp"
#include "roughride/signal/resample.hpp"

namespace roughride::python {

namespace {

void check_rate(double fs, const std::string& field) {
  if (!(fs > 0) || !std::isfinite(fs)) throw InputError("", 0, field, "the sample rate must be a positive number (Hz)");
}

WeightingMethod parse_method(const std::string& method) {
  if (method == "fft") return WeightingMethod::fft;
  if (method == "iir") return WeightingMethod::iir;
  throw InputError("", 0, "method", fmt::format("unknown method '{}' (fft or iir)", method));
}

// `signal … psd`'s segment: the CLI's default (about 8 segments, a power of
// two) or samples as a number or "1024", or seconds as "4s".
std::size_t segment_arg(py::handle segment, double fs, std::size_t n) {
  if (segment.is_none()) return segment_samples("", fs, n, "segment");
  const std::string text = py::isinstance<py::str>(segment) ? segment.cast<std::string>()
                                                            : fmt::format("{}", segment.cast<double>());
  return segment_samples(text, fs, n, "segment");
}

}  // namespace

void register_signals(py::module_& m) {
  m.def(
      "weighting",
      [](const ArrayIn& a, double fs, const std::string& w, const std::string& method, bool remove_mean) {
        check_rate(fs, "fs");
        const auto x = span_of(a, "a");
        const Weighting weighting = parse_weighting(w, "w");
        const WeightingMethod how = parse_method(method);
        std::vector<double> out;
        {
          py::gil_scoped_release unlocked;
          out = apply_weighting(x, fs, weighting, how, remove_mean);
        }
        return owned_array(std::move(out));
      },
      py::arg("a"), py::arg("fs"), py::arg("w") = "Wk", py::arg("method") = "fft", py::arg("remove_mean") = true,
      "ISO 2631-1 frequency-weighted signal (Wk, Wd, Wf, Wc, We, Wj, Wb), same length and rate.");

  m.def(
      "weighting_response",
      [](const std::string& w, const ArrayIn& f) {
        const Weighting weighting = parse_weighting(w, "w");
        const auto fr = span_of(f, "f");
        std::vector<std::complex<double>> out(fr.size());
        for (std::size_t i = 0; i < fr.size(); ++i) out[i] = weighting_response(weighting, fr[i]);
        return owned_array(std::move(out));
      },
      py::arg("w"), py::arg("f"), "The analog weighting W(j2πf) at frequencies f (Hz), complex.");

  m.def(
      "iso2631",
      [](const ArrayIn& z, double fs, std::optional<ArrayIn> x, std::optional<ArrayIn> y, std::optional<ArrayIn> rx,
         std::optional<ArrayIn> ry, std::optional<ArrayIn> rz, py::object exposure, double tau,
         const std::string& method, const std::string& z_weighting, const std::string& a8_form, bool keep_mean,
         const std::string& input_units, bool shocks, double start_age, int exposure_years, int days_per_year) {
        check_rate(fs, "fs");
        const OutputUnits units = parse_output_units(input_units, "input_units");
        VibrationOptions opt;
        opt.exposure_s = parse_duration_arg(exposure, "exposure");
        opt.tau_s = tau;
        opt.remove_mean = !keep_mean;
        opt.z_weighting = parse_weighting(z_weighting, "z_weighting");
        opt.method = parse_method(method);
        if (a8_form == "highest-axis")
          opt.a8_form = A8Form::highest_axis;
        else if (a8_form == "vibration-total-value")
          opt.a8_form = A8Form::vibration_total_value;
        else
          throw InputError("", 0, "a8_form",
                           fmt::format("unknown A(8) form '{}' (highest-axis or vibration-total-value)", a8_form));
        WholeBodyInput in;
        in.fs = fs;
        in.z = span_of(z, "z");
        in.x = optional_span(x, "x");
        in.y = optional_span(y, "y");
        // input_units="g": x, y and z in g, taken to m/s² (rotations stay rad/s²).
        std::vector<double> x_si, y_si, z_si;
        if (units != OutputUnits::si) {
          z_si = acceleration_to_si(in.z, units), in.z = z_si;
          if (!in.x.empty()) x_si = acceleration_to_si(in.x, units), in.x = x_si;
          if (!in.y.empty()) y_si = acceleration_to_si(in.y, units), in.y = y_si;
        }
        in.rx = optional_span(rx, "rx");
        in.ry = optional_span(ry, "ry");
        in.rz = optional_span(rz, "rz");
        for (const auto& [s, name] : {std::pair{in.x, "x"}, {in.y, "y"}, {in.rx, "rx"}, {in.ry, "ry"}, {in.rz, "rz"}})
          if (!s.empty() && s.size() != in.z.size())
            throw InputError("", 0, name, fmt::format("{} samples, z has {}", s.size(), in.z.size()));
        WholeBodyVibration r;
        {
          py::gil_scoped_release unlocked;
          r = evaluate_whole_body(in, opt);
        }
        nlohmann::json j = whole_body_vibration_json(r, in.z.size(), fs, method, opt.tau_s);
        j["input_units"] = input_units;
        if (shocks) {
          ShockExposure life;
          life.daily_exposure_s = opt.exposure_s;
          life.start_age_years = start_age;
          life.exposure_years = exposure_years;
          life.days_per_year = days_per_year;
          validate_shock_exposure(life);
          ShockDose2018 d2018;
          ShockDose2004 d2004;
          {
            py::gil_scoped_release unlocked;
            d2018 = evaluate_shocks_2018(in.z, fs, life);
            d2004 = evaluate_shocks_2004(in.x, in.y, in.z, fs, life);
          }
          j["iso2631_5"] = {{"exposure", shock_exposure_json(life)},
                            {"2018", shock_dose_2018_json(d2018)},
                            {"2004", shock_dose_2004_json(d2004)}};
        }
        return to_python(j);
      },
      py::arg("z"), py::arg("fs"), py::arg("x") = py::none(), py::arg("y") = py::none(), py::arg("rx") = py::none(),
      py::arg("ry") = py::none(), py::arg("rz") = py::none(), py::arg("exposure") = "8h", py::arg("tau") = 1.0,
      py::arg("method") = "fft", py::arg("z_weighting") = "Wk", py::arg("a8_form") = "highest-axis",
      py::arg("keep_mean") = false, py::arg("input_units") = "si", py::arg("shocks") = false,
      py::arg("start_age") = 20.0, py::arg("exposure_years") = 40, py::arg("days_per_year") = 240,
      "`roughride vibration --json`: whole-body vibration per ISO 2631-1 of seat accelerations at fs Hz "
      "(input_units='g': x, y, z in g); shocks=True adds ISO 2631-5 (2018, and 2004 as legacy) over the working "
      "life start_age, exposure_years, days_per_year, as `vibration --shocks`.");

  m.def(
      "iso2631_5_risk",
      [](double daily_dose, double start_age, int exposure_years, int days_per_year) {
        ShockExposure life;
        life.start_age_years = start_age;
        life.exposure_years = exposure_years;
        life.days_per_year = days_per_year;
        validate_shock_exposure(life);
        if (!(daily_dose >= 0) || !std::isfinite(daily_dose))
          throw InputError("", 0, "daily_dose", "the daily dose must be a finite number of m/s2, at least 0");
        nlohmann::json j = {{"daily_dose", daily_dose}, {"exposure", shock_exposure_json(life)}};
        for (auto [name, who] : {std::pair{"male", ShockOccupant::male}, std::pair{"female", ShockOccupant::female}}) {
          const SpinalRisk2018 r = spinal_risk_2018(daily_dose, who, life);
          j[name] = {{"sd_mpa", r.stress_mpa}, {"r", r.risk_factor}, {"probability", r.probability}, {"band", r.band}};
        }
        return to_python(j);
      },
      py::arg("daily_dose"), py::arg("start_age") = 20.0, py::arg("exposure_years") = 40,
      py::arg("days_per_year") = 240,
      "ISO 2631-5:2018 Annex C from a daily spinal dose D_zd (m/s2): the stress S_d, the risk factor R over the "
      "working life and the probability of injury, male and female (the risk part of iso2631(..., shocks=True)).");

  m.def(
      "psd",
      [](const ArrayIn& a, double fs, py::object segment) {
        check_rate(fs, "fs");
        const auto x = span_of(a, "x");
        const std::size_t seg = segment_arg(segment, fs, x.size());
        Spectrum s;
        {
          py::gil_scoped_release unlocked;
          s = welch_psd(x, fs, seg);
        }
        const double df = s.frequency.size() > 1 ? s.frequency[1] - s.frequency[0] : 0.0;
        py::dict out;
        out["segment"] = seg;
        out["window"] = "hann";
        out["overlap"] = 0.5;
        out["frequency_resolution_hz"] = df;
        out["peak_hz"] = spectral_peak(s.frequency, s.value, df * 0.5, fs / 2);
        out["rms"] = band_rms(s.frequency, s.value, 0.0, fs / 2);
        out["frequency_hz"] = owned_array(std::move(s.frequency));
        out["psd"] = owned_array(std::move(s.value));
        return out;
      },
      py::arg("x"), py::arg("fs"), py::arg("segment") = py::none(),
      "`roughride signal FILE psd --json`: Welch PSD (Hann, 50 % overlap), one-sided, unit²/Hz.");

  m.def(
      "cross_spectra",
      [](const ArrayIn& a, const ArrayIn& b, double fs, py::object segment, double confidence) {
        check_rate(fs, "fs");
        const auto x = span_of(a, "x"), y = span_of(b, "y");
        if (x.size() != y.size())
          throw InputError("", 0, "y", fmt::format("{} samples, x has {}", y.size(), x.size()));
        const std::size_t seg = segment_arg(segment, fs, x.size());
        CrossSpectra c;
        FrfEstimate e;
        {
          py::gil_scoped_release unlocked;
          c = welch_cross_spectra(x, y, fs, seg);
          e = estimate_frf(c, confidence);
        }
        py::dict out;
        out["segment"] = seg;
        out["segments"] = c.segments;
        out["equivalent_averages"] = c.equivalent_averages;
        out["window"] = "hann";
        out["overlap"] = 0.5;
        out["confidence"] = confidence;
        out["coherence_threshold"] = e.coherence_threshold;
        out["frequency_hz"] = owned_array(std::move(c.frequency));
        out["pxx"] = owned_array(std::move(c.pxx));
        out["pyy"] = owned_array(std::move(c.pyy));
        out["csd"] = owned_array(std::move(c.pxy));
        out["h1"] = owned_array(std::move(e.h1));
        out["h2"] = owned_array(std::move(e.h2));
        out["coherence"] = owned_array(std::move(e.coherence));
        out["coherence_lower"] = owned_array(std::move(e.coherence_lower));
        out["coherence_upper"] = owned_array(std::move(e.coherence_upper));
        out["magnitude_lower"] = owned_array(std::move(e.magnitude_lower));
        out["magnitude_upper"] = owned_array(std::move(e.magnitude_upper));
        out["phase_halfwidth_deg"] = owned_array(std::move(e.phase_halfwidth_deg));
        return out;
      },
      py::arg("x"), py::arg("y"), py::arg("fs"), py::arg("segment") = py::none(), py::arg("confidence") = 0.95,
      "`roughride signal FILE frf --input x --column y --json`: Welch auto- and cross-spectra (Hann, 50 % overlap; "
      "csd = conj(X)·Y as scipy.signal.csd), coherence, H1, H2 and Bendat & Piersol bounds at `confidence`.");

  m.def(
      "densities",
      [](const std::vector<ArrayIn>& arrays, std::size_t bins, std::optional<std::pair<double, double>> range) {
        std::vector<std::span<const double>> spans;
        for (std::size_t i = 0; i < arrays.size(); ++i) spans.push_back(span_of(arrays[i], fmt::format("signals[{}]", i)));
        if (spans.empty()) throw InputError("", 0, "signals", "no signal given");
        const DensityBins b = shared_bins(spans, bins, range);
        py::list series;
        std::vector<double> x;
        double width = 0;
        for (const auto& sp : spans) {
          DensityEstimate d = probability_density(sp, b);
          x = d.x;
          width = d.bin_width;
          py::dict e;
          e["mean"] = d.mean;
          e["std"] = d.std;
          e["max_cdf_difference"] = d.max_cdf_difference;
          e["outside"] = d.outside;
          e["density"] = owned_array(std::move(d.density));
          e["gaussian"] = owned_array(std::move(d.gaussian));
          e["cdf"] = owned_array(std::move(d.cdf));
          e["gaussian_cdf"] = owned_array(std::move(d.gaussian_cdf));
          series.append(e);
        }
        py::dict out;
        out["x"] = owned_array(std::move(x));
        out["bin_width"] = width;
        out["range"] = py::make_tuple(b.lo, b.hi);
        out["series"] = series;
        return out;
      },
      py::arg("signals"), py::arg("bins") = 0, py::arg("range") = py::none(),
      "`roughride signal FILE pdf --with ... --json`: histogram densities of several signals on shared bins "
      "(over `range` (lo, hi) or the pooled extremes; bins = 0: Freedman-Diaconis), each beside its Gaussian.");

  m.def(
      "resample_onto",
      [](const ArrayIn& axis, const std::vector<ArrayIn>& columns, const ArrayIn& onto, bool crop) {
        std::vector<std::span<const double>> spans;
        for (std::size_t i = 0; i < columns.size(); ++i) spans.push_back(span_of(columns[i], fmt::format("columns[{}]", i)));
        ResampledColumns r = resample_onto(span_of(axis, "axis"), spans, span_of(onto, "onto"), crop);
        py::list out;
        for (auto& c : r.columns) out.append(owned_array(std::move(c)));
        py::dict d;
        d["first"] = r.rows.first;
        d["last"] = r.rows.last;
        d["columns"] = out;
        return d;
      },
      py::arg("axis"), py::arg("columns"), py::arg("onto"), py::arg("crop") = false,
      "`roughride signal FILE resample --onto REF`: columns sampled at `axis` linearly onto `onto` (both "
      "increasing; no extrapolation: InputError unless crop, which keeps onto[first:last]). Returns {first, last, "
      "columns}.");

  m.def(
      "record_lag",
      [](const ArrayIn& reference, const ArrayIn& record, long max_lag) {
        const RecordLag l = record_lag(span_of(reference, "reference"), span_of(record, "record"), max_lag);
        py::dict d;
        d["lag"] = l.lag;
        d["correlation"] = l.correlation;
        d["at_limit"] = l.at_limit;
        return d;
      },
      py::arg("reference"), py::arg("record"), py::arg("max_lag"),
      "`roughride signal FILE lag --reference REF`: the lag in samples (sub-sample) of `record` against "
      "`reference` on the same sampling, by normalised cross-correlation within ±max_lag samples: "
      "record[i + lag] ≈ reference[i]. Returns {lag, correlation, at_limit}.");

  m.def(
      "stats",
      [](const ArrayIn& a) { return to_python(stats_json(compute_statistics(span_of(a, "x")))); }, py::arg("x"),
      "`roughride signal FILE stats`: mean, Ra, Rq, variance, std, RMS, skewness, kurtosis, min, max, range.");

  m.def(
      "compare",
      [](const ArrayIn& measured, const ArrayIn& simulated, double fs, py::object band, py::object segment) {
        check_rate(fs, "fs");
        const auto ms = span_of(measured, "measured"), ss = span_of(simulated, "simulated");
        if (ms.size() != ss.size())
          throw InputError("", 0, "simulated",
                           fmt::format("{} samples against {} measured (give signals on one time base)", ss.size(),
                                       ms.size()));
        CompareOptions copt;
        std::tie(copt.band_lo_hz, copt.band_hi_hz) = parse_band_arg(band, "band");
        if (!segment.is_none()) {
          const std::string text = py::isinstance<py::str>(segment) ? segment.cast<std::string>()
                                                                    : fmt::format("{}", segment.cast<double>());
          const SegmentSpec seg = parse_segment_spec(text, "segment");
          copt.segment_s = seg.seconds;
          copt.segment = seg.samples;
        }
        SignalComparison r;
        {
          py::gil_scoped_release unlocked;
          r = compare_pointwise(ms, ss);
          r.spectral = compare_spectra(ms, fs, ss, fs, copt);
        }
        return to_python(signal_comparison_json(r));
      },
      py::arg("measured"), py::arg("simulated"), py::arg("fs"), py::arg("band") = "0.5:30",
      py::arg("segment") = py::none(),
      "`roughride compare` of one channel on one time base: statistics, RMS difference, R², PSD bands, peaks.");

  m.def(
      "third_octave",
      [](const ArrayIn& frequency, const ArrayIn& psd, double f_min, double f_max) {
        const auto f = span_of(frequency, "frequency");
        const auto p = span_of(psd, "psd");
        if (f.size() != p.size() || f.size() < 2)
          throw InputError("", 0, "psd", "frequency and psd need the same length (at least 2)");
        for (std::size_t i = 1; i < f.size(); ++i)
          if (!(f[i] > f[i - 1])) throw InputError("", 0, "frequency", "frequencies must ascend");
        if (!(f_min > 0) || !(f_max > f_min)) throw InputError("", 0, "f_min", "need 0 < f_min < f_max (Hz)");
        const auto bands = third_octave_bands(f_min, f_max);
        std::vector<double> rms = third_octave_rms(f, p, bands);
        std::vector<double> centre, nominal, lower, upper;
        for (const auto& b : bands) {
          centre.push_back(b.center_hz);
          nominal.push_back(b.nominal_hz);
          lower.push_back(b.lower_hz);
          upper.push_back(b.upper_hz);
        }
        py::dict out;
        out["center_hz"] = owned_array(std::move(centre));
        out["nominal_hz"] = owned_array(std::move(nominal));
        out["lower_hz"] = owned_array(std::move(lower));
        out["upper_hz"] = owned_array(std::move(upper));
        out["rms"] = owned_array(std::move(rms));
        return out;
      },
      py::arg("frequency"), py::arg("psd"), py::arg("f_min") = 0.5, py::arg("f_max") = 80.0,
      "One-third-octave band r.m.s. (base-10 bands whose centres lie in [f_min, f_max], Hz) from a one-sided PSD "
      "(unit²/Hz on ascending frequencies, Hz; linear between points): center_hz, nominal_hz, lower_hz, upper_hz, "
      "rms (unit).");

  m.def(
      "iso2631_1978",
      [](double exposure_h, const std::string& kind, const std::string& direction) {
        Boundary1978Direction d;
        if (direction == "vertical" || direction == "z")
          d = Boundary1978Direction::vertical;
        else if (direction == "horizontal" || direction == "x" || direction == "y")
          d = Boundary1978Direction::horizontal;
        else
          throw InputError("", 0, "direction",
                           fmt::format("unknown direction '{}' (vertical, horizontal)", direction));
        Boundary1978 k;
        if (kind == "fatigue_decreased_proficiency" || kind == "fdp")
          k = Boundary1978::fatigue_decreased_proficiency;
        else if (kind == "reduced_comfort")
          k = Boundary1978::reduced_comfort;
        else if (kind == "exposure_limit")
          k = Boundary1978::exposure_limit;
        else
          throw InputError("", 0, "kind",
                           fmt::format("unknown boundary '{}' (fatigue_decreased_proficiency, reduced_comfort, "
                                       "exposure_limit)", kind));
        std::vector<double> f, v;
        for (const auto& p : iso2631_1978_table(d)) {
          f.push_back(p.nominal_hz);
          v.push_back(*iso2631_1978_boundary(p.nominal_hz, exposure_h, k, d));
        }
        py::dict out;
        out["nominal_hz"] = owned_array(std::move(f));
        out["rms"] = owned_array(std::move(v));
        out["exposure_h"] = exposure_h;
        out["kind"] = kind == "fdp" ? std::string("fatigue_decreased_proficiency") : kind;
        out["direction"] = d == Boundary1978Direction::vertical ? "vertical" : "horizontal";
        return out;
      },
      py::arg("exposure_h") = 8.0, py::arg("kind") = "fatigue_decreased_proficiency",
      py::arg("direction") = "vertical",
      "ISO 2631 (1978) boundary per one-third-octave band, 1–80 Hz: nominal_hz and rms (m/s²) for an "
      "exposure of exposure_h hours (1/60 … 24, interpolated between the tabulated times); kind "
      "fatigue_decreased_proficiency, reduced_comfort (÷3.15) or exposure_limit (×2); direction vertical (z) "
      "or horizontal (x, y). Data as in docs/human-vibration.md (not verified against the printed standard).");

  m.def(
      "iso2631_1978_durations",
      [] {
        std::vector<double> h;
        for (const auto& d : iso2631_1978_durations()) h.push_back(d.hours);
        return h;
      },
      "The exposure times (hours) the ISO 2631 (1978) boundaries are tabulated for: 1 min … 24 h.");
}

}  // namespace roughride::python
