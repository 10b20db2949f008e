// The granpack Python module (docs/python.md): the library's states, solvers and analyses,
// with the CLI's option names as keywords and its --json keys as result keys.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "model/errors.hpp"

namespace granpack::python {

namespace py = pybind11;

py::object to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

}  // namespace granpack::python

PYBIND11_MODULE(_granpack, m) {
  namespace py = pybind11;
  using namespace granpack::python;
  m.doc() = "granpack: equilibrium states of frictional sphere packings (docs/python.md)";
  // Errors at the edge: a malformed or unreadable file is an OSError, any other bad input
  // a ValueError, both with the C++ message.
  py::register_exception_translator([](std::exception_ptr e) {
    try {
      if (e) std::rethrow_exception(e);
    } catch (const granpack::FileError& x) {
      PyErr_SetString(PyExc_OSError, x.what());
    } catch (const granpack::InputError& x) {
      PyErr_SetString(PyExc_ValueError, x.what());
    }
  });
  bind_state(m);
  bind_solves(m);
  bind_analyses(m);
  bind_moduli(m);
}
