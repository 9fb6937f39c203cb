// Pieces shared by the roughride._core binding files: numpy arrays in and out
// without copies, JSON-shaped results as Python objects, the CLI's parsers
// applied to Python arguments. The binding holds no physics: every number
// comes from the library (include/roughride/).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <complex>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "roughride/model/model.hpp"
#include "roughride/road/profile.hpp"
#include "roughride/signal/statistics.hpp"
#include "roughride/study/run_inputs.hpp"
#include "roughride/warnings.hpp"

namespace py = pybind11;

namespace roughride::python {

// A numpy array in: float64, C-contiguous; anything else (a list, float32,
// a strided view) is converted once by numpy, a float64 contiguous array is
// used in place.
using ArrayIn = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A numpy array that takes over `values` (moved onto the heap, freed when the
// array is): the C++ buffer is the array's memory, nothing is copied.
template <class T>
py::array_t<T> owned_array(std::vector<T>&& values) {
  auto* v = new std::vector<T>(std::move(values));
  py::capsule owner(v, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>({static_cast<py::ssize_t>(v->size())}, {static_cast<py::ssize_t>(sizeof(T))}, v->data(),
                        owner);
}

// The samples of a one-dimensional array, in place. Throws InputError naming
// `field` for any other shape.
std::span<const double> span_of(const ArrayIn& a, const std::string& field);
// As span_of, or an empty span for None.
std::span<const double> optional_span(const std::optional<ArrayIn>& a, const std::string& field);

// A JSON value (as the CLI prints it with --json) as Python objects: dicts,
// lists, floats, ints, bools, str, None.
py::object to_python(const nlohmann::json& j);

// A speed argument as the CLI's --speed takes it: a number (km/h) or a string
// such as "90", "90kmh", "25m/s"; m/s out. A list or tuple gives several.
double parse_speed_arg(py::handle speed, const std::string& field = "speed");
std::vector<double> parse_speed_list_arg(py::handle speed, const std::string& field = "speed");
// A band (lo, hi) or "lo:hi" -> (lo, hi), checked as the CLI's parse_range.
std::pair<double, double> parse_band_arg(py::handle band, const std::string& field);
// A duration: seconds as a number, or "8h", "30min", "90s".
double parse_duration_arg(py::handle value, const std::string& field);
// A duration argument as text (a number: seconds), for an option struct that keeps it as written.
std::string duration_text_arg(py::handle value);
// The keyword arguments impact and sweep share, as the library's request
// (errors name the keywords).
ImpactRequest impact_request_arg(py::handle exposure, double rate, const std::string& solver,
                                 const std::string& longitudinal, double bsfc, double damage_exponent,
                                 double sn_exponent);
// Channel names (a str "a,b" or a sequence) -> model channel indices.
std::vector<int> channel_indices(const Model& model, py::handle channels, const std::string& field);

nlohmann::json stats_json(const Statistics& s);
// A `set` argument: None or {name: number} -> overrides (InputError otherwise).
// {name: number} as (name, value) pairs, in the dict's order; None: none.
// InputError naming `field` for another type or a value that is no number
// ("<what> of '<name>' is not a number").
std::vector<std::pair<std::string, double>> named_numbers(py::handle dict, const char* field, const char* expected,
                                                          const char* what);
ParameterOverrides overrides_from(py::handle set);

// The ROAD of a run of `model`, as the CLI's --road and its options make it:
// a generator spec or a profile path (str or os.PathLike), a Road, or an
// array of elevations (one track, or rows left, right) sampled every `dx` m.
// The road keywords every run takes, as the library's RoadRequest (its road
// set by road_for_model).
RoadRequest road_args(double length, double dx, std::uint64_t seed, int tracks, const std::string& coherence,
                      double track_width, const std::string& units, bool strict, bool same_track,
                      const std::vector<std::string>& add);
// Returns the profile to use; `storage` holds it unless a Road object is used
// as it is.
// The library's load_road_for, its warnings printed on stderr as the
// command line prints them.
RoadProfile load_road_warned(const Model& model, const RoadRequest& request);

// Each of the library's warnings as a Python warning (UserWarning); the GIL held.
void emit_python_warnings(const std::vector<std::string>& warnings);
// f() with the library's warnings on this thread collected, then given to
// Python (emit_python_warnings). A call whose work the library spreads over
// threads has its workers' warnings on stderr, as the command line's.
template <class F>
auto with_python_warnings(F&& f) -> decltype(f()) {
  WarningCollector collector;
  if constexpr (std::is_void_v<decltype(f())>) {
    f();
    emit_python_warnings(collector.take());
  } else {
    auto result = f();
    emit_python_warnings(collector.take());
    return result;
  }
}

const RoadProfile& road_for_model(const Model& model, py::handle road, RoadRequest args,
                                  std::optional<RoadProfile>& storage);
// A profile from an array: 1-D (one track "z") or 2-D (tracks × samples; two
// tracks are "left", "right").
RoadProfile profile_from_array(const ArrayIn& z, double dx, double x0, const std::vector<std::string>& names);

void register_errors(py::module_& m);
void register_models(py::module_& m);
void register_simulate(py::module_& m);
void register_spectral(py::module_& m);
void register_roads(py::module_& m);
void register_signals(py::module_& m);
void register_sweep(py::module_& m);
void register_infer(py::module_& m);
void register_files(py::module_& m);

}  // namespace roughride::python
