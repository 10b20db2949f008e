// granpack.moduli: the elastic tensor and stability certificate of `granpack moduli` on a
// State (solvers/moduli), its keywords ModuliOptions' field list, its result the --json.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "calls.hpp"
#include "moduli/elastic_moduli.hpp"
#include "protocol/result_json.hpp"

namespace granpack::python {

namespace py = pybind11;

namespace {
// granpack moduli STATE --json: the same keys and values. A state that is not rigid is a
// result (rigid False, the tensor and K, G None), as the CLI's exit status 3 is; a state
// out of equilibrium gives the CLI's warning as a RuntimeWarning.
py::object moduli_of(py::object state_object, py::kwargs kw) {
  if (!py::isinstance<Packing>(state_object))
    throw py::type_error("moduli(): state is a granpack.State, not " +
                         py::str(state_object.get_type().attr("__name__")).cast<std::string>());
  ModuliCall c;
  Keywords k(kw, "moduli");
  take_moduli(k, c);
  k.finish();
  c.moduli.validate();
  const Packing state = state_object.cast<const Packing&>();  // a copy: no GIL below
  ElasticModuli m;
  {
    py::gil_scoped_release released;
    m = elastic_moduli(state, c.moduli);
  }
  const std::string warning = not_in_equilibrium_warning(m.residual);
  if (!warning.empty() && PyErr_WarnEx(PyExc_RuntimeWarning, warning.c_str(), 1) != 0)
    throw py::error_already_set();
  return to_python(moduli_result_json(m, c.moduli.contacts));
}
}  // namespace

void bind_moduli(py::module_& m) {
  m.def("moduli", &moduli_of, py::arg("state"),
        "The dict of `granpack moduli --json`: the elastic tensor (stiffness_tensor, 6 lists "
        "of 6, Pa, Voigt xx yy zz yz xz xy), bulk_modulus, shear_modulus, their Voigt values, "
        "rigid and the stability certificate; keywords contacts (\"stick\", \"sliding\", "
        "\"frictionless\"), eigenvalues, rattler_threshold, eigen_tolerance "
        "(keywords(\"moduli\")).");
}

}  // namespace granpack::python
