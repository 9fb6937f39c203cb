// Roads: the RoadProfile as roughride.Road (its tracks are numpy views of the
// profile's own samples), read_profile, generate, iri, analyze
// (`roughride road generate | analyze`, verb_road.cpp).
#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "common.hpp"
#include "roughride/road/analysis_json.hpp"
#include "roughride/signal/spectrum.hpp"
#include "roughride/road/two_track.hpp"
#include "roughride/error.hpp"
#include "roughride/road/analysis.hpp"
#include "roughride/road/formats.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/road/iri.hpp"
#include "roughride/road/iri_file.hpp"
#include "roughride/road/iri_file_json.hpp"
#include "roughride/road/load.hpp"
#include "roughride/road/psd.hpp"

namespace roughride::python {

namespace {

// A track of `road` as an array over the profile's own samples, kept alive
// by the Road object `owner`.
py::array_t<double> track_view(const RoadProfile& road, std::size_t i, py::handle owner) {
  const auto& z = road.tracks[i];
  return py::array_t<double>({static_cast<py::ssize_t>(z.size())}, {static_cast<py::ssize_t>(sizeof(double))}, z.data(),
                             owner);
}

int track_arg(const RoadProfile& road, py::handle track) {
  if (track.is_none()) return 0;
  if (py::isinstance<py::str>(track)) {
    const std::string name = track.cast<std::string>();
    const int i = road.track_index(name);
    if (i < 0)
      throw InputError(road.source, 0, "track",
                       fmt::format("the road has no track '{}' (tracks: {})", name, fmt::join(road.track_names, ", ")));
    return i;
  }
  const int i = track.cast<int>();
  if (i < 0 || std::size_t(i) >= road.tracks.size())
    throw InputError(road.source, 0, "track", fmt::format("track {} out of range (0 to {})", i, road.tracks.size() - 1));
  return i;
}

RoadLoadOptions file_options(const std::string& units, bool strict, double resample_dx,
                             const std::vector<double>& offsets, int tracks, double track_width) {
  RoadLoadOptions o;
  o.units = units;
  o.strict = strict;
  o.resample_dx = resample_dx;
  o.lateral_offsets = offsets;
  o.tracks = offsets.empty() ? tracks : int(offsets.size());
  o.track_width = track_width;
  return o;
}

}  // namespace

void register_roads(py::module_& m) {
  py::class_<RoadProfile, std::shared_ptr<RoadProfile>>(
      m, "Road",
      "A road profile: elevations (m) on one track 'z' or two 'left', 'right', every dx m from x0. "
      "Road(z, dx, x0=0, names=None) makes one from an array (1-D, or tracks × samples); read_profile and "
      "generate return one. road['left'] / road.tracks are views of the profile's samples (no copy).")
      .def(py::init([](const ArrayIn& z, double dx, double x0, const std::vector<std::string>& names) {
             return std::make_shared<RoadProfile>(profile_from_array(z, dx, x0, names));
           }),
           py::arg("z"), py::arg("dx"), py::arg("x0") = 0.0, py::arg("names") = std::vector<std::string>{})
      .def_property_readonly("source", [](const RoadProfile& r) { return r.source; })
      .def_property_readonly("dx", [](const RoadProfile& r) { return r.dx; }, "m")
      .def_property_readonly("x0", [](const RoadProfile& r) { return r.x0; }, "m, distance of the first sample")
      .def_property_readonly("samples", &RoadProfile::samples)
      .def_property_readonly("length", &RoadProfile::length, "m covered by the samples")
      .def_property_readonly("track_names", [](const RoadProfile& r) { return r.track_names; })
      .def_property_readonly("track_offsets", [](const RoadProfile& r) { return r.track_offsets; },
                             "m, lateral position of each track where known")
      .def_property_readonly("x",
                             [](const RoadProfile& r) {
                               std::vector<double> x(r.samples());
                               for (std::size_t i = 0; i < x.size(); ++i) x[i] = r.x0 + double(i) * r.dx;
                               return owned_array(std::move(x));
                             },
                             "m, the distance of every sample")
      .def_property_readonly("tracks",
                             [](py::object self) {
                               const auto& r = self.cast<const RoadProfile&>();
                               py::list out;
                               for (std::size_t i = 0; i < r.tracks.size(); ++i) out.append(track_view(r, i, self));
                               return out;
                             },
                             "The tracks' elevations, m: arrays over the profile's samples")
      .def("__getitem__",
           [](py::object self, py::object track) {
             const auto& r = self.cast<const RoadProfile&>();
             return track_view(r, std::size_t(track_arg(r, track)), self);
           })
      .def("__len__", &RoadProfile::samples)
      .def(
          "write",
          [](const RoadProfile& r, py::object path, const std::string& units) {
            write_profile(r, py::module_::import("os").attr("fspath")(path).cast<std::string>(), units);
          },
          py::arg("path"), py::arg("units") = "m", "Writes the profile (.csv, .erd, .txt by extension).")
      .def("__repr__", [](const RoadProfile& r) {
        return fmt::format("<roughride.Road '{}': {} samples every {:g} m from {:g} m, tracks {}>", r.source,
                           r.samples(), r.dx, r.x0, fmt::join(r.track_names, ", "));
      });

  m.def(
      "read_profile",
      [](py::object path, const std::string& units, bool strict, double resample_dx,
         const std::vector<double>& offsets, int tracks, double track_width) {
        const std::string p = py::module_::import("os").attr("fspath")(path).cast<std::string>();
        const RoadLoadOptions o = file_options(units, strict, resample_dx, offsets, tracks, track_width);
        return with_python_warnings([&] { return std::make_shared<RoadProfile>(read_profile_file(p, o)); });
      },
      py::arg("path"), py::arg("units") = "", py::arg("strict") = false, py::arg("resample_dx") = 0.0,
      py::arg("offsets") = std::vector<double>{}, py::arg("tracks") = 1, py::arg("track_width") = kDefaultTrackWidth,
      "Reads a profile file (.csv, .erd, .crg, plain text).");

  m.def(
      "generate",
      [](py::object psd, double length, double dx, std::uint64_t seed, int tracks, const std::string& coherence,
         double track_width, const std::string& band, const std::string& method, const std::vector<std::string>& add) {
        RoadLoadOptions o;
        o.length = length;
        o.dx = dx;
        o.seed = seed;
        o.tracks = tracks;
        o.coherence = coherence;
        o.track_width = track_width;
        o.add_features = add;
        o.band = band;
        o.method = method;
        const std::string spec =
            generator_spec(psd.is_none() ? "" : py::module_::import("os").attr("fspath")(psd).cast<std::string>());
        if (spec == "flat" && !(length > 0)) throw InputError("", 0, "length", "length must be positive");
        return with_python_warnings([&] {
          py::gil_scoped_release unlocked;
          return std::make_shared<RoadProfile>(load_road(spec, o));
        });
      },
      py::arg("psd") = py::none(), py::arg("length") = 1000.0, py::arg("dx") = 0.05, py::arg("seed") = 1,
      py::arg("tracks") = 1, py::arg("coherence") = "none", py::arg("track_width") = kDefaultTrackWidth, py::arg("band") = "",
      py::arg("method") = "fft", py::arg("add") = std::vector<std::string>{},
      "`roughride road generate`: a synthetic profile from a PSD spec (None: flat, features only).");

  m.def(
      "load_road",
      [](const std::string& spec, double length, double dx, std::uint64_t seed, int tracks,
         const std::string& coherence, double track_width, const std::string& units, bool strict, double resample_dx,
         const std::vector<double>& offsets, const std::vector<std::string>& add) {
        RoadLoadOptions o = file_options(units, strict, resample_dx, offsets, tracks, track_width);
        o.length = length;
        o.dx = dx;
        o.seed = seed;
        o.coherence = coherence;
        o.add_features = add;
        return with_python_warnings([&] {
          py::gil_scoped_release unlocked;
          return std::make_shared<RoadProfile>(load_road(spec, o));
        });
      },
      py::arg("spec"), py::arg("length") = 0.0, py::arg("dx") = 0.05, py::arg("seed") = 1, py::arg("tracks") = 1,
      py::arg("coherence") = "none", py::arg("track_width") = kDefaultTrackWidth, py::arg("units") = "", py::arg("strict") = false,
      py::arg("resample_dx") = 0.0, py::arg("offsets") = std::vector<double>{},
      py::arg("add") = std::vector<std::string>{},
      "A ROAD as the CLI's --road takes it: a profile file or a generator spec.");

  m.def(
      "iri",
      [](py::object road, py::object track, double dx, double segment) -> py::object {
        std::optional<RoadProfile> storage;
        const RoadProfile* r = nullptr;
        std::span<const double> z;
        double x0 = 0;
        if (py::isinstance<RoadProfile>(road)) {
          r = road.cast<const RoadProfile*>();
          const auto& t = r->tracks[std::size_t(track_arg(*r, track))];
          z = t;
          dx = r->dx;
          x0 = r->x0;
        } else {
          // An array: read in place.
          const ArrayIn a = road.cast<ArrayIn>();
          z = span_of(a, "road");
          if (!(dx > 0)) throw InputError("", 0, "dx", "an array needs its sample interval dx (m)");
          if (segment > 0) {
            const auto segs = iri_segments(z, dx, segment, 0.0);
            py::dict out;
            std::vector<double> s, e, v;
            for (const auto& g : segs) s.push_back(g.start_m), e.push_back(g.end_m), v.push_back(g.iri);
            out["start_m"] = owned_array(std::move(s));
            out["end_m"] = owned_array(std::move(e));
            out["iri"] = owned_array(std::move(v));
            return out;
          }
          return py::float_(roughride::iri(z, dx));
        }
        if (segment > 0) {
          const auto segs = iri_segments(z, dx, segment, x0);
          py::dict out;
          std::vector<double> s, e, v;
          for (const auto& g : segs) s.push_back(g.start_m), e.push_back(g.end_m), v.push_back(g.iri);
          out["start_m"] = owned_array(std::move(s));
          out["end_m"] = owned_array(std::move(e));
          out["iri"] = owned_array(std::move(v));
          return out;
        }
        return py::float_(roughride::iri(z, dx));
      },
      py::arg("road"), py::arg("track") = py::none(), py::arg("dx") = 0.0, py::arg("segment") = 0.0,
      "IRI (ASTM E1926), m/km, of a Road's track or of an array sampled every dx m; with segment > 0 per "
      "segment: {start_m, end_m, iri} arrays.");

  m.def(
      "iri_file",
      [](py::object path, double segment, const std::string& units, int jobs) {
        if (jobs < 0) throw InputError("", 0, "jobs", "the number of jobs must be at least 1 (0: all hardware threads)");
        IriFileOptions o;
        o.segment_length = segment;
        o.read.units = units;
        o.jobs = jobs;
        const std::string file = py::module_::import("os").attr("fspath")(path).cast<std::string>();
        const IriReport report = with_python_warnings([&] {
          py::gil_scoped_release release;
          return iri_of_file(file, o);
        });
        return to_python(iri_report_json(report));
      },
      py::arg("path"), py::arg("segment") = IriFileOptions{}.segment_length,
      py::arg("units") = IriFileOptions{}.read.units, py::arg("jobs") = IriFileOptions{}.jobs,
      "The IRI alone (ASTM E1926, m/km) of a profile file read in one pass, as `roughride road iri --json`: "
      "{source, samples, x0_m, dx_m, length_m, tracks: {name: {iri}}, mri and hri for two tracks, segments: "
      "[{start_m, end_m, iri: {name}, hri}] with segment > 0 (m)}. A CSV or plain-text file streams through a "
      "parallel parse in bounded memory and must be uniformly spaced; ERD and OpenCRG files are read whole.");

  m.def(
      "analyze",
      [](py::object road, double segment, bool detrend, double dx) {
        WarningCollector collected;  // the reader's and the IRI's, as Python warnings at the end
        std::optional<RoadProfile> storage;
        const RoadProfile* r = nullptr;
        if (py::isinstance<RoadProfile>(road))
          r = road.cast<const RoadProfile*>();
        else if (py::isinstance<py::str>(road) || py::hasattr(road, "__fspath__")) {
          RoadLoadOptions o;
          storage = load_road(py::module_::import("os").attr("fspath")(road).cast<std::string>(), o);
          r = &*storage;
        } else {
          storage = profile_from_array(road.cast<ArrayIn>(), dx, 0.0, {});
          r = &*storage;
        }
        if (segment < 0) throw InputError("", 0, "segment", "segment length must be positive");
        AnalyzeOptions ao;
        ao.segment_length = segment;
        ao.detrend = detrend;
        ProfileAnalysis a;
        {
          py::gil_scoped_release unlocked;
          a = analyze_profile(*r, ao);
        }
        emit_python_warnings(collected.take());
        return to_python(profile_analysis_json(a, r->source, ao.detrend));
      },
      py::arg("road"), py::arg("segment") = 0.0, py::arg("detrend") = true, py::arg("dx") = 0.0,
      "`roughride road analyze --json`: IRI, statistics, ISO 8608 class per track, MRI/HRI, segments.");

  m.def(
      "track_coherence",
      [](const RoadProfile& road, std::size_t segment, std::optional<std::string> target, double track_width) {
        if (road.tracks.size() < 2)
          throw InputError(road.source, 0, "tracks", "the coherence needs a profile of two tracks (left, right)");
        if (track_width == 0) track_width = kDefaultTrackWidth;
        if (!(track_width > 0) || !std::isfinite(track_width))
          throw InputError("", 0, "track_width", "track width must be a positive number of metres");
        const std::size_t seg = segment > 0 ? segment : default_coherence_segment(road.samples(), road.dx);
        std::optional<CoherenceModel> model;
        if (target) model = parse_coherence(*target, track_width);
        Spectrum c;
        {
          py::gil_scoped_release unlocked;
          c = roughride::track_coherence(road, seg);
        }
        py::dict out;
        if (model) {
          std::vector<double> g;
          g.reserve(c.frequency.size());
          for (double n : c.frequency) g.push_back(model->gamma2(n));
          out["target"] = owned_array(std::move(g));
        } else {
          out["target"] = py::none();
        }
        out["n"] = owned_array(std::move(c.frequency));
        out["coherence"] = owned_array(std::move(c.value));
        out["segment"] = seg;
        return out;
      },
      py::arg("road"), py::arg("segment") = 0, py::arg("target") = py::none(), py::arg("track_width") = 0.0,
      "`roughride road coherence`: the Welch magnitude-squared coherence of the left and right tracks against "
      "spatial frequency n (cycles/m), with `target` (a coherence spec: paper-fit, parametric:class=C, …) "
      "evaluated on the same n; segment in samples (0: automatic).");
}

}  // namespace roughride::python
