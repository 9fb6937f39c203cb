// The output rule of the C++ side for files the Python package writes
// (figures, HTML reports): one writer, io/atomic_file.hpp, in both languages.
// A regular file or a new name is written through a temporary renamed over
// it (mode kept), a symbolic link is followed, a FIFO or a device is written
// straight through, and a temporary is removed on failure and on the
// terminating signals.
#include <string>

#include "common.hpp"
#include "roughride/io/atomic_file.hpp"

namespace roughride::python {

void register_files(py::module_& m) {
  m.def(
      "write_file",
      [](const std::string& path, const py::bytes& data) {
        // A view of the bytes object's buffer, valid while it lives.
        char* buffer = nullptr;
        Py_ssize_t size = 0;
        if (PyBytes_AsStringAndSize(data.ptr(), &buffer, &size) != 0) throw py::error_already_set();
        py::gil_scoped_release unlocked;
        AtomicOutputFile out(path);
        out.stream().write(buffer, std::streamsize(size));
        out.commit();
      },
      py::arg("path"), py::arg("data"),
      "Writes `data` (bytes) to `path` as the command line writes its outputs: through a temporary renamed over a "
      "regular file (its mode kept; a symbolic link followed), straight into a FIFO or device; nothing is left "
      "behind on failure. InputError for a folder or an unwritable place.");
}

}  // namespace roughride::python
