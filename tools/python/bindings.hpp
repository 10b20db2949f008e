#pragma once
// The parts of the module, registered by module.cpp.
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

namespace granpack::python {

void bind_state(pybind11::module_& m);   // State, load (state_binding.cpp)
void bind_solves(pybind11::module_& m);  // prepare, relax, cycle (solves.cpp)
void bind_analyses(pybind11::module_& m);  // analyze, push_rattlers, rigidity, predict
void bind_moduli(pybind11::module_& m);    // moduli (moduli.cpp)

// A JSON object as Python values (dict, list, float, int, str, None), through Python's
// json module so that every number is the double the CLI prints.
pybind11::object to_python(const nlohmann::json& j);

}  // namespace granpack::python
