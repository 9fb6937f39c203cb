// infer_road: `roughride road infer` from Python (docs/inverse.md). The record
// is a CSV path or a dict of arrays; either way it goes through the library's
// record checks (read_drive_record, drive_record_from_columns), so a bad one
// is refused with the same field the CLI names.
#include <memory>

#include "cli_common.hpp"
#include "common.hpp"
#include "roughride/error.hpp"
#include "roughride/io/units.hpp"
#include "roughride/study/road_inference.hpp"

namespace roughride::python {

namespace {

std::vector<std::string> channel_names(py::handle channels) {
  if (channels.is_none()) return {};
  // "a,b" as the CLI's --channels takes it, or a sequence of names.
  if (py::isinstance<py::str>(channels)) return cli::split_list(channels.cast<std::string>());
  std::vector<std::string> out;
  try {
    for (py::handle c : channels) out.push_back(c.cast<std::string>());
  } catch (const py::cast_error&) {
    throw InputError("", 0, "channels", "expected a channel name or a list of channel names");
  } catch (const py::error_already_set&) {
    throw InputError("", 0, "channels", "expected a channel name or a list of channel names");
  }
  return out;
}

std::vector<std::pair<std::string, double>> noise_of(py::handle noise) {
  std::vector<std::pair<std::string, double>> out;
  if (noise.is_none()) return out;
  if (!py::isinstance<py::dict>(noise))
    throw InputError("", 0, "noise", "expected a dict {channel: sigma} in the record's units");
  for (auto kv : py::reinterpret_borrow<py::dict>(noise)) {
    const std::string name = py::str(kv.first);
    try {
      out.emplace_back(name, kv.second.cast<double>());
    } catch (const py::cast_error&) {
      throw InputError("", 0, "noise", "the noise σ of '" + name + "' is not a number");
    }
  }
  return out;
}

// A record given as {name: 1-D array}: its columns, copied once into the
// table the library checks (the record owns its samples).
DriveRecord record_from_dict(const py::dict& d, const Model& model, const DriveRecordOptions& o) {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  for (auto kv : d) {
    const std::string name = py::str(kv.first);
    ArrayIn a;
    try {
      a = kv.second.cast<ArrayIn>();
    } catch (const py::cast_error&) {
      throw InputError("<dict>", 0, name, "expected an array of numbers");
    }
    const auto s = span_of(a, name);
    names.push_back(name);
    columns.emplace_back(s.begin(), s.end());
  }
  return drive_record_from_columns("<dict>", std::move(names), std::move(columns), model, o);
}

py::dict interval_dict(const IriInterval& i) {
  py::dict d;
  d["iri"] = i.iri;
  d["iri_lo"] = i.lo;
  d["iri_hi"] = i.hi;
  d["iri_of_profile"] = i.of_profile;
  return d;
}

py::dict segments_dict(const std::vector<IriInterval>& segs) {
  std::vector<double> start, end, iri, lo, hi, of_profile;
  for (const IriInterval& s : segs) {
    start.push_back(s.start_m);
    end.push_back(s.end_m);
    iri.push_back(s.iri);
    lo.push_back(s.lo);
    hi.push_back(s.hi);
    of_profile.push_back(s.of_profile);
  }
  py::dict d;
  d["start_m"] = owned_array(std::move(start));
  d["end_m"] = owned_array(std::move(end));
  d["iri"] = owned_array(std::move(iri));
  d["iri_lo"] = owned_array(std::move(lo));
  d["iri_hi"] = owned_array(std::move(hi));
  d["iri_of_profile"] = owned_array(std::move(of_profile));
  return d;
}

}  // namespace

void register_infer(py::module_& m) {
  m.def(
      "infer_road",
      [](py::object model_arg, py::object record_arg, py::object channels, py::object speed,
         const std::string& input_units, py::object noise, const std::string& prior, double segment, double dx,
         double highpass, double lag, int draws, std::uint64_t seed) {
        const py::object fspath = py::module_::import("os").attr("fspath");
        std::shared_ptr<const Model> model;
        if (py::isinstance<Model>(model_arg)) {
          model = model_arg.cast<std::shared_ptr<Model>>();
        } else if (py::isinstance<py::str>(model_arg) || py::hasattr(model_arg, "__fspath__")) {
          const std::string name = fspath(model_arg).cast<std::string>();
          py::gil_scoped_release unlocked;
          model = std::make_shared<Model>(load_model(name));
        } else {
          throw InputError("", 0, "model", "expected a Model, a built-in model name or a model file");
        }

        DriveRecordOptions ro;
        ro.channels = channel_names(channels);
        ro.input_g = parse_output_units(input_units, "input_units") == OutputUnits::g;
        if (!speed.is_none()) {
          // m/s, as everywhere in the library; the CLI's --speed takes km/h.
          if (py::isinstance<py::str>(speed)) throw InputError("", 0, "speed", "expected a number of m/s");
          try {
            ro.speed = speed.cast<double>();
          } catch (const py::cast_error&) {
            throw InputError("", 0, "speed", "expected a number of m/s");
          }
        }
        DriveRecord record;
        if (py::isinstance<py::dict>(record_arg)) {
          record = record_from_dict(record_arg.cast<py::dict>(), *model, ro);
        } else if (py::isinstance<py::str>(record_arg) || py::hasattr(record_arg, "__fspath__")) {
          const std::string path = fspath(record_arg).cast<std::string>();
          py::gil_scoped_release unlocked;
          record = read_drive_record(path, *model, ro);
        } else {
          throw InputError("", 0, "record", "expected a CSV path or a dict of arrays {\"t\": ..., channel: ...}");
        }

        RoadInferenceOptions o;
        o.noise = noise_of(noise);
        o.prior = prior;
        o.segment = segment;
        o.dx = dx;
        o.highpass = highpass;
        o.lag = lag;
        o.draws = draws;
        o.seed = seed;
        RoadInferenceResult r;
        {
          py::gil_scoped_release unlocked;
          r = infer_road(*model, record, o);
        }

        py::dict out;
        out["summary"] = to_python(road_inference_json(r));
        out["warnings"] = r.warnings;
        out["track_names"] = r.profile.track_names;
        py::dict sd, iri, segments;
        for (std::size_t t = 0; t < r.profile.tracks.size(); ++t) {
          const py::str name(r.profile.track_names[t]);
          sd[name] = owned_array(std::move(r.sd[t]));
          iri[name] = interval_dict(r.iri[t]);
          segments[name] = segments_dict(r.segments[t]);
        }
        out["sd"] = sd;
        out["iri"] = iri;
        out["segments"] = segments;
        out["mri"] = r.mri ? py::object(interval_dict(*r.mri)) : py::object(py::none());
        out["profile"] = std::make_shared<RoadProfile>(std::move(r.profile));
        return out;
      },
      py::arg("model"), py::arg("record"), py::arg("channels"), py::arg("speed") = py::none(),
      py::arg("input_units") = "si", py::arg("noise") = py::none(), py::arg("prior") = "",
      py::arg("segment") = 100.0, py::arg("dx") = 0.0, py::arg("highpass") = 91.0, py::arg("lag") = 0.0,
      py::arg("draws") = 64, py::arg("seed") = 1,
      "`roughride road infer`: the road under each track estimated from a record of the vehicle's response "
      "(speed in m/s); a dict: summary (the --json object), warnings, track_names, sd, iri, segments, mri, "
      "profile (a Road).");
}

}  // namespace roughride::python
