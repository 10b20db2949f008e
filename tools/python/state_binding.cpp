// granpack.State (a Packing), granpack.load and State.save.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cerrno>
#include <filesystem>

#include "bindings.hpp"
#include "io/state_io.hpp"
#include "model/errors.hpp"
#include "state_arrays.hpp"

namespace granpack::python {

namespace py = pybind11;

namespace {
// A missing file is an OSError (FileNotFoundError) before the reader says so in its words.
Packing load(const std::string& path) {
  if (!std::filesystem::exists(path)) {
    PyErr_SetObject(PyExc_FileNotFoundError,
                    py::make_tuple(ENOENT, "cannot open " + path + ": no such file", path).ptr());
    throw py::error_already_set();
  }
  return read_state(path);
}

void save(const Packing& p, const std::string& path) {
  try {
    write_state(p, path);
  } catch (const FileError&) {
    throw;
  } catch (const InputError& e) {  // "cannot write PATH: reason"
    PyErr_SetString(PyExc_OSError, e.what());
    throw py::error_already_set();
  }
}

void set_positions(Packing& p, const py::array_t<double>& a) {
  std::vector<Vec3> x = vectors_from(a, p.size(), "set_positions");
  for (Vec3& v : x) v = p.cell.wrap(v);
  p.position = std::move(x);
  p.position_fine.clear();
}

void set_cell_lengths(Packing& p, const py::array_t<double>& a) {
  p.cell.length = vec3_from(a, "set_cell_lengths");
  p.cell.length_fine = Vec3::Zero();
  p.validate();
}
}  // namespace

void bind_state(py::module_& m) {
  py::class_<Packing>(m, "State",
                      "A packing: grains, periodic cell, material, contact history. Arrays "
                      "are copies; write back with the set_* methods.")
      .def(py::init([](const Packing& p) { return p; }), py::arg("other"), "A copy.")
      .def("copy", [](const Packing& p) { return p; }, "A copy of the state.")
      .def("save", &save, py::arg("path"),
           "Writes the state; the format follows the extension (.gps, .xyz, .data, .dump, .vtu).")
      .def_property_readonly("n", &Packing::size, "Number of grains.")
      .def_property_readonly("positions", &positions_array, "n x 3 centres, m (a copy).")
      .def_property_readonly("radii", [](const Packing& p) { return scalars_array(p.radius); },
                             "n radii, m (a copy).")
      .def_property_readonly("velocities",
                             [](const Packing& p) { return vectors_array(p.velocity); },
                             "n x 3 fluctuating velocities, m/s (a copy).")
      .def_property_readonly("angular_velocities",
                             [](const Packing& p) { return vectors_array(p.angular_velocity); },
                             "n x 3 angular velocities, rad/s (a copy).")
      .def_property_readonly("cell_lengths",
                             [](const Packing& p) { return vec3_array(p.cell.length); },
                             "L_1, L_2, L_3, m (a copy).")
      .def_property_readonly("strain_rate",
                             [](const Packing& p) { return vec3_array(p.cell.strain_rate); },
                             "Cell strain rates L_a'/L_a, 1/s (a copy).")
      .def_property_readonly("solid_fraction", &Packing::solid_fraction, "Phi.")
      .def_property_readonly("contacts", &contacts_dict,
                             "The touching pairs and their elastic forces, a dict of arrays.")
      .def_readwrite("pressure", &Packing::pressure, "Target pressure of the last relaxation, Pa.")
      .def_property(
          "mu", [](const Packing& p) { return p.material.friction; },
          [](Packing& p, double v) {
            p.material.friction = v;
            p.material.validate();
          },
          "Friction coefficient.")
      .def_property_readonly("young", [](const Packing& p) { return p.material.young; }, "E, Pa.")
      .def_property_readonly("poisson", [](const Packing& p) { return p.material.poisson; }, "nu.")
      .def_property_readonly("density", [](const Packing& p) { return p.material.density; },
                             "kg/m^3.")
      .def("set_positions", &set_positions, py::arg("positions"),
           "Sets the centres (n x 3, m; folded into the cell).")
      .def("set_radii",
           [](Packing& p, const py::array_t<double>& a) {
             p.radius = scalars_from(a, p.size(), "set_radii");
             p.validate();
           },
           py::arg("radii"))
      .def("set_velocities",
           [](Packing& p, const py::array_t<double>& a) {
             p.velocity = vectors_from(a, p.size(), "set_velocities");
           },
           py::arg("velocities"))
      .def("set_angular_velocities",
           [](Packing& p, const py::array_t<double>& a) {
             p.angular_velocity = vectors_from(a, p.size(), "set_angular_velocities");
           },
           py::arg("angular_velocities"))
      .def("set_cell_lengths", &set_cell_lengths, py::arg("lengths"))
      .def("set_strain_rate",
           [](Packing& p, const py::array_t<double>& a) {
             p.cell.strain_rate = vec3_from(a, "set_strain_rate");
           },
           py::arg("strain_rate"))
      .def("__repr__", [](const Packing& p) {
        return "<granpack.State n=" + std::to_string(p.size()) +
               " phi=" + std::to_string(p.solid_fraction()) + ">";
      });
  m.def("load", &load, py::arg("path"),
        "Reads a state; the format follows the extension (.gps, .xyz, .data, .dump).");
}

}  // namespace granpack::python
