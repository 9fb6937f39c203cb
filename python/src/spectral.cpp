// spectral and frf: `roughride spectral` / `roughride frf` (verb_spectral.cpp)
// with the frequency grid, PSDs and responses as numpy arrays.
#include <fmt/format.h>

#include <cmath>

#include "roughride/io/option_values.hpp"
#include "roughride/study/run_inputs.hpp"
#include "common.hpp"
#include "roughride/solve/spectral_json.hpp"
#include "roughride/error.hpp"
#include "roughride/solve/linearize.hpp"
#include "roughride/solve/spectral.hpp"

namespace roughride::python {

namespace {

int check_points(double points) {
  check_count(points, "points", "frequencies");
  if (points < 2 || points != std::floor(points))
    throw InputError("", 0, "points", fmt::format("'{}' is not a whole number of at least 2", points));
  return int(points);
}

int find_channel_or_throw(const Model& m, const std::string& name, const std::string& field) {
  return channel_indices(m, py::str(name), field).front();
}


}  // namespace

void register_spectral(py::module_& m) {
  m.def(
      "spectral",
      [](const Model& model, const std::string& road_psd, py::object speed, py::object band, double points,
         const std::string& coherence, double track_width, py::object channels, py::object seat, bool keep_psd) {
        const std::vector<double> speeds = parse_speed_list_arg(speed);
        const auto [f_min, f_max] = parse_band_arg(band, "band");
        const bool two = model_reads_two_tracks(model);
        std::vector<std::string> warnings;
        const RoadInput road = spectral_road_for(model, road_psd, coherence, track_width, &warnings);
        const double width = road.track_width;
        for (const std::string& w : warnings) py::module_::import("warnings").attr("warn")(w);
        SpectralOptions opt;
        opt.f_min = f_min;
        opt.f_max = f_max;
        opt.points = check_points(points);
        opt.channels = channel_indices(model, channels, "channels");
        opt.weightings = acceleration_weightings(model);
        if (!seat.is_none()) {
          const std::string s = seat.cast<std::string>();
          opt.seat_channel = s == "none" ? -2 : find_channel_or_throw(model, s, "seat");
        }
        opt.keep_psd = keep_psd;
        py::list runs;
        for (double v : speeds) {
          opt.speed = v;
          SpectralResult r;
          std::vector<std::string> ignored;
          {
            py::gil_scoped_release unlocked;
            const LinearModel lin = linearize(model, v);
            const FrequencyResponseEngine engine(lin, model);
            r = spectral_analysis(model, lin, engine, road, opt);
          }
          py::dict out = to_python(spectral_result_json(model, r, road_psd, coherence, width, two));
          py::dict chans = out["channels"];
          for (ChannelSpectrum& c : r.channels)
            if (keep_psd) chans[py::str(c.name)]["psd"] = owned_array(std::move(c.psd));
          out["frequency_hz"] = owned_array(std::move(r.frequency));
          runs.append(out);
        }
        return runs;
      },
      py::arg("model"), py::arg("road_psd"), py::arg("speed"), py::arg("band") = "0.1:80",
      py::arg("points") = 2000.0, py::arg("coherence") = "none", py::arg("track_width") = 0.0,
      py::arg("channels") = py::none(), py::arg("seat") = py::none(), py::arg("keep_psd") = true,
      "`roughride spectral`: one dict per speed, the CLI's --json object plus frequency_hz and each channel's psd.");

  m.def(
      "frf",
      [](const Model& model, const std::string& channel_name, const std::string& input, py::object speed_arg,
         py::object band, double points) {
        const int channel = find_channel_or_throw(model, channel_name, "channel");
        int tyre = -1;
        double speed = 0;
        if (input == "road") {
          if (speed_arg.is_none()) throw InputError("", 0, "speed", "input='road' needs a speed");
          speed = parse_speed_arg(speed_arg);
        } else {
          tyre = model.find_tire(input);
          if (tyre < 0) {
            std::string names;
            for (const auto& t : model.tire_names) names += (names.empty() ? "" : ", ") + t;
            throw InputError("", 0, "input",
                             fmt::format("model '{}' has no tyre '{}' (tyres: {}; or 'road')", model.name, input, names));
          }
        }
        const auto [f_min, f_max] = parse_band_arg(band, "band");
        const int n = check_points(points);
        FrfCurve curve;
        {
          py::gil_scoped_release unlocked;
          curve = channel_frf(model, channel, tyre, speed, f_min, f_max, n);
        }
        std::vector<double> mag, ph;
        for (const auto& h : curve.response) mag.push_back(std::abs(h)), ph.push_back(std::arg(h) * 180.0 / M_PI);
        std::size_t peak = 0;
        for (std::size_t i = 0; i < mag.size(); ++i)
          if (mag[i] > mag[peak]) peak = i;
        const Channel& ch = model.channels[std::size_t(channel)];
        py::dict out;
        out["model"] = model.name;
        out["input"] = input;
        out["channel"] = ch.name;
        out["unit"] = fmt::format("{}/m", ch.unit.empty() ? "1" : ch.unit);
        out["band_hz"] = py::make_tuple(f_min, f_max);
        py::dict pk;
        pk["f"] = curve.frequency[peak];
        pk["magnitude"] = mag[peak];
        pk["phase_deg"] = ph[peak];
        out["peak"] = pk;
        if (tyre < 0) out["speed_kmh"] = speed * 3.6;
        out["frequency_hz"] = owned_array(std::move(curve.frequency));
        out["response"] = owned_array(std::move(curve.response));
        out["magnitude"] = owned_array(std::move(mag));
        out["phase_deg"] = owned_array(std::move(ph));
        return out;
      },
      py::arg("model"), py::arg("channel"), py::arg("input"), py::arg("speed") = py::none(),
      py::arg("band") = "0.1:80", py::arg("points") = 2000.0,
      "`roughride frf`: the response of `channel` per metre of road at tyre `input`, or 'road' (every tyre, "
      "delayed at `speed`).");
}

}  // namespace roughride::python
