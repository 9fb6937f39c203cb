// roughride._core: the C++ library bound for Python (python/roughride wraps it).
#include "common.hpp"
#include "roughride/version.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "roughride's C++ library (ride dynamics over road profiles); use the roughride package.";
  namespace rp = roughride::python;
  rp::register_errors(m);
  rp::register_models(m);
  rp::register_roads(m);
  rp::register_simulate(m);
  rp::register_spectral(m);
  rp::register_signals(m);
  rp::register_sweep(m);
  rp::register_infer(m);
  rp::register_files(m);
  m.attr("__version__") = roughride::kVersion;
}
