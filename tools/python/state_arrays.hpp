#pragma once
// The packing seen from Python: numpy copies out, explicit write-back in (docs/python.md).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <vector>

#include "model/packing.hpp"

namespace granpack::python {

// n x 3 copy of a list of vectors.
pybind11::array_t<double> vectors_array(const std::vector<Vec3>& v);
// n x 3 copy of the positions, rounded to double: position + position_fine.
pybind11::array_t<double> positions_array(const Packing& p);
pybind11::array_t<double> scalars_array(const std::vector<double>& v);
pybind11::array_t<double> vec3_array(const Vec3& v);

// Checked copies back: n x 3 (n = the grain count) or n; ValueError otherwise, naming `what`.
std::vector<Vec3> vectors_from(const pybind11::array_t<double>& a, int n, const char* what);
std::vector<double> scalars_from(const pybind11::array_t<double>& a, int n, const char* what);
Vec3 vec3_from(const pybind11::array_t<double>& a, const char* what);

// The contacts of the static analysis (compute_static_forces) as a dict of arrays:
// i, j (int), N (N), T (n x 3, N), normal (n x 3), overlap (m), branch (n x 3, m), sliding
// (bool: |T| >= (1 - 1e-6) mu N, the rigidity analysis's rule), mobilization |T|/(mu N).
pybind11::dict contacts_dict(const Packing& p);

}  // namespace granpack::python
