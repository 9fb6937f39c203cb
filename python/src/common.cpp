#include "common.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "roughride/io/option_values.hpp"
#include "roughride/model/channel_lookup.hpp"
#include "roughride/study/run_inputs.hpp"
#include "roughride/error.hpp"
#include "roughride/signal/compare_json.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/road/load.hpp"
#include "roughride/road/two_track.hpp"
#include "roughride/solve/spectral.hpp"

namespace roughride::python {

std::span<const double> span_of(const ArrayIn& a, const std::string& field) {
  if (a.ndim() != 1)
    throw InputError("", 0, field, fmt::format("expected a one-dimensional array, got {} dimensions", a.ndim()));
  const std::span<const double> values{a.data(), static_cast<std::size_t>(a.shape(0))};
  // The command line's readers refuse NaN and inf in every file; an array
  // from Python meets the same rule here, once for every binding.
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw InputError("", 0, field,
                       fmt::format("element {} is {}: every value must be finite (NaN and inf are not data)", i,
                                   values[i]));
  return values;
}

std::span<const double> optional_span(const std::optional<ArrayIn>& a, const std::string& field) {
  return a ? span_of(*a, field) : std::span<const double>{};
}

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const auto& v : j) out.append(to_python(v));
      return out;
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (auto it = j.begin(); it != j.end(); ++it) out[py::str(it.key())] = to_python(it.value());
      return out;
    }
    default: return py::none();
  }
}

namespace {
std::string number_text(py::handle value) {
  // The shortest text that reads back as the same double: the CLI's parser
  // sees exactly the number given.
  return fmt::format("{}", value.cast<double>());
}
bool is_sequence(py::handle h) { return py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h); }
}  // namespace

double parse_speed_arg(py::handle speed, const std::string& field) {
  if (py::isinstance<py::str>(speed)) return parse_speed(speed.cast<std::string>(), field);
  if (is_sequence(speed)) throw InputError("", 0, field, "one speed expected here, got a sequence");
  return parse_speed(number_text(speed), field);
}

std::vector<double> parse_speed_list_arg(py::handle speed, const std::string& field) {
  if (py::isinstance<py::str>(speed)) return parse_speed_list(speed.cast<std::string>(), field);
  if (is_sequence(speed) || py::isinstance<py::array>(speed)) {
    std::vector<double> out;
    for (py::handle v : speed) out.push_back(parse_speed_arg(v, field));
    if (out.empty()) throw InputError("", 0, field, "no speed given");
    return out;
  }
  return {parse_speed_arg(speed, field)};
}

std::pair<double, double> parse_band_arg(py::handle band, const std::string& field) {
  if (py::isinstance<py::str>(band)) return parse_range(band.cast<std::string>(), field);
  if (!is_sequence(band) || py::len(band) != 2) throw InputError("", 0, field, "expected (min, max) or 'min:max'");
  const auto seq = py::reinterpret_borrow<py::sequence>(band);
  return parse_range(number_text(seq[0]) + ":" + number_text(seq[1]), field);
}

std::string duration_text_arg(py::handle value) {
  return py::isinstance<py::str>(value) ? value.cast<std::string>() : number_text(value);
}

ImpactRequest impact_request_arg(py::handle exposure, double rate, const std::string& solver,
                                 const std::string& longitudinal, double bsfc, double damage_exponent,
                                 double sn_exponent) {
  ImpactRequest request;
  request.command_line = false;
  request.exposure = duration_text_arg(exposure);
  request.rate = rate;
  request.solver = solver;
  request.forward.longitudinal = longitudinal;
  request.forward.bsfc = bsfc;
  request.report.damage_exponent = damage_exponent;
  request.report.sn_exponent = sn_exponent;
  return request;
}

double parse_duration_arg(py::handle value, const std::string& field) {
  return parse_duration(duration_text_arg(value), field);
}

std::vector<int> channel_indices(const Model& model, py::handle channels, const std::string& field) {
  std::vector<std::string> names;
  if (channels.is_none()) return {};
  if (py::isinstance<py::str>(channels))
    names = split_list(channels.cast<std::string>());
  else
    for (py::handle c : channels) names.push_back(c.cast<std::string>());
  return require_channels(model, names, field);
}

nlohmann::json stats_json(const Statistics& s) { return statistics_json(s); }

RoadProfile profile_from_array(const ArrayIn& z, double dx, double x0, const std::vector<std::string>& names) {
  if (!(dx > 0) || !std::isfinite(dx)) throw InputError("", 0, "dx", "the sample interval of an array road must be positive");
  if (z.ndim() != 1 && z.ndim() != 2)
    throw InputError("", 0, "road", fmt::format("an array road has one track (1-D) or tracks × samples (2-D), got {} dimensions", z.ndim()));
  RoadProfile road;
  road.source = "<array>";
  road.dx = dx;
  road.x0 = x0;
  const std::size_t tracks = z.ndim() == 1 ? 1 : std::size_t(z.shape(0));
  const std::size_t n = z.ndim() == 1 ? std::size_t(z.shape(0)) : std::size_t(z.shape(1));
  if (tracks < 1 || tracks > 2) throw InputError("", 0, "road", fmt::format("an array road has 1 or 2 tracks, got {}", tracks));
  if (n < 2) throw InputError("", 0, "road", "an array road needs at least 2 samples");
  if (!names.empty() && names.size() != tracks)
    throw InputError("", 0, "names", fmt::format("{} track names for {} tracks", names.size(), tracks));
  road.track_names = names.empty() ? (tracks == 1 ? std::vector<std::string>{"z"} : std::vector<std::string>{"left", "right"})
                                   : names;
  const double* p = z.data();
  for (std::size_t t = 0; t < tracks; ++t) {
    // The profile owns its samples (RoadProfile::tracks are std::vector): the
    // one copy of an array road.
    road.tracks.emplace_back(p + t * n, p + (t + 1) * n);
    for (double v : road.tracks.back())
      if (!std::isfinite(v)) throw InputError("", 0, "road", "the array holds a value that is not finite");
  }
  return road;
}

RoadProfile load_road_warned(const Model& model, const RoadRequest& request) {
  std::vector<std::string> warnings;
  RoadProfile road = load_road_for(model, request, &warnings);
  for (const auto& w : warnings) std::cerr << "roughride: warning: " << w << "\n";
  return road;
}

RoadRequest road_args(double length, double dx, std::uint64_t seed, int tracks, const std::string& coherence,
                      double track_width, const std::string& units, bool strict, bool same_track,
                      const std::vector<std::string>& add) {
  RoadRequest r;
  r.length = length;
  r.dx = dx;
  r.seed = seed;
  r.tracks = tracks;
  r.coherence = coherence;
  r.track_width = track_width;
  r.units = units;
  r.strict = strict;
  r.same_track = same_track;
  r.add = add;
  return r;
}

void emit_python_warnings(const std::vector<std::string>& warnings) {
  if (warnings.empty()) return;
  const py::object warn = py::module_::import("warnings").attr("warn");
  for (const std::string& w : warnings) warn(w);
}

const RoadProfile& road_for_model(const Model& model, py::handle road, RoadRequest args,
                                  std::optional<RoadProfile>& storage) {
  RoadRequest& o = args;
  const py::object fspath = py::module_::import("os").attr("fspath");
  if (py::isinstance<py::str>(road) || py::hasattr(road, "__fspath__")) {
    o.road = fspath(road).cast<std::string>();
    std::vector<std::string> warnings;
    storage = with_python_warnings([&] { return load_road_for(model, o, &warnings); });
    emit_python_warnings(warnings);
    return *storage;
  }
  // A profile already in memory (a Road, or an array): the checks and
  // placement load_road_for applies to a file, without reading one.
  const RoadProfile* given = nullptr;
  if (py::isinstance<RoadProfile>(road)) {
    given = road.cast<const RoadProfile*>();
    if (!args.add.empty()) {
      storage = *given;
      given = &*storage;
    }
  } else {
    storage = profile_from_array(road.cast<ArrayIn>(), args.dx, 0.0, {});
    given = &*storage;
  }
  if (!args.add.empty())
    for (const auto& spec : args.add) apply_feature(*storage, parse_feature(spec));
  o.command_line = false;
  if (model_has_surface_tyres(model)) {
    if (!storage) {
      storage = *given;
      given = &*storage;
    }
    place_road_for(model, o, *storage);
  }
  std::vector<std::string> warnings;
  check_road_for(model, o, *given, &warnings);
  for (const std::string& w : warnings) py::module_::import("warnings").attr("warn")(w);
  return *given;
}

namespace {
PyObject* input_error_type = nullptr;
PyObject* numerical_error_type = nullptr;

// The CLI's option names ("--speed", "--seat-z") as the Python keywords
// that carry them ("speed", "seat_z"); model-file fields are kept.
std::string python_field(const std::string& field) {
  if (field.rfind("--", 0) != 0) return field;
  std::string out = field.substr(2);
  std::replace(out.begin(), out.end(), '-', '_');
  return out;
}
}  // namespace

void register_errors(py::module_& m) {
  input_error_type = PyErr_NewExceptionWithDoc(
      "roughride.InputError",
      "Bad input (model file, profile, argument). Attributes: file (str, '' when none), line (int, 1-based, 0 "
      "when unknown), field (str: a dotted model-file path such as 'elements.susp.stiffness', or the keyword "
      "argument), detail (the message without its location).",
      PyExc_ValueError, nullptr);
  numerical_error_type = PyErr_NewExceptionWithDoc(
      "roughride.NumericalError",
      "The input parsed but the numbers cannot be trusted (a diverging integration, a singular matrix).",
      PyExc_ArithmeticError, nullptr);
  m.attr("InputError") = py::handle(input_error_type);
  m.attr("NumericalError") = py::handle(numerical_error_type);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      const std::string field = python_field(e.field());
      // The message with the Python field name, as InputError formats it.
      const InputError renamed(e.file(), e.line(), field, e.detail());
      py::object exc = py::reinterpret_borrow<py::object>(input_error_type)(renamed.what());
      exc.attr("file") = e.file();
      exc.attr("line") = e.line();
      exc.attr("field") = field;
      exc.attr("detail") = e.detail();
      PyErr_SetObject(input_error_type, exc.ptr());
    } catch (const NumericalError& e) {
      PyErr_SetString(numerical_error_type, e.what());
    }
  });
}

}  // namespace roughride::python
