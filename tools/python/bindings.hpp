#pragma once
// The parts of the module, registered by module.cpp.
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

namespace granpack::python {

void bind_state(pybind11::module_& m);   // State, load (state_binding.cpp)
void bind_solves(pybind11::module_& m);  // prepare, relax, cycle (solves.cpp)
void bind_analyses(pybind11::module_& m);  // analyze, rigidity, predict (analyses.cpp)
// granpack.moduli(state), once `granpack moduli` (issue 25) is on main: a bind_moduli here
// and in moduli.cpp, its keywords from the moduli Options' field list (calls.hpp's
// pattern, a MODULI entry in keywords()), its result the command's --json object.

// A JSON object as Python values (dict, list, float, int, str, None), through Python's
// json module so that every number is the double the CLI prints.
pybind11::object to_python(const nlohmann::json& j);

}  // namespace granpack::python
