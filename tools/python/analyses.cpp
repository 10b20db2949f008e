// granpack.analyze, rigidity and predict: the measurements of `granpack analyze` and
// `granpack predict` on a State.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <chrono>

#include "analysis/backbone.hpp"
#include "analysis/elastic_energy.hpp"
#include "bindings.hpp"
#include "calls.hpp"
#include "model/errors.hpp"
#include "network/rigidity.hpp"
#include "predict/homogeneous_strain.hpp"
#include "protocol/result_json.hpp"
#include "state_arrays.hpp"

namespace granpack::python {

namespace py = pybind11;

namespace {
// granpack analyze STATE --json (and --rigidity): the same keys and values.
py::object analyze(const Packing& p, py::kwargs kw) {
  const auto t0 = std::chrono::steady_clock::now();
  AnalyzeCall k;
  Keywords keywords(kw, "analyze");
  take_analyze(keywords, k);
  keywords.finish();
  const ContactForces forces = compute_static_forces(p);
  const StateReport r = analyze_state(p, forces, k.pressure, k.analysis);
  const Backbone backbone = find_backbone(p, forces, k.analysis.backbone);
  const ElasticEnergy energy = elastic_energy(p, forces, backbone);
  RigidityReport rig;
  if (k.rigidity) {
    RigidityOptions o;
    o.backbone = k.analysis.backbone;
    rig = rigidity(p, forces, o);
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json j = dem_result_json(r, nullptr, wall);
  j["w_tilde"] = energy.w_tilde;
  j["Z53_tilde"] = energy.Z53_tilde;
  if (k.rigidity) j["rigidity"] = rigidity_json(rig);
  return to_python(j);
}

py::object rigidity_of(const Packing& p) {
  const ContactForces forces = compute_static_forces(p);
  return to_python(rigidity_json(rigidity(p, forces, RigidityOptions{})));
}

// A list of numbers (or one number) inside `range`; InputError naming `name` otherwise.
std::vector<double> targets(const py::handle& value, const char* name, const FieldRange& range) {
  std::vector<double> v;
  if (!value || value.is_none()) return v;
  const bool one = PyFloat_Check(value.ptr()) || PyLong_Check(value.ptr());
  for (const py::handle x : one ? py::iter(py::make_tuple(value)) : py::iter(value)) {
    v.push_back(x.cast<double>());
    if (!range.contains(v.back()))
      throw InputError(std::string("predict(): ") + name + " = " + shortest_number(v.back()) +
                       ". Violated constraint: " + range.describe(name) + ".");
  }
  return v;
}

// granpack predict STATE --phi ... --pressure ...: the CSV's columns as arrays, one row
// per target (the phi targets first).
py::dict predict(const Packing& p, py::object phi, py::object pressure) {
  struct {
    std::vector<double> phi, pressure;
    HomogeneousStrainOptions options;
  } k;
  k.phi = targets(phi, "phi", closed_range(1e-9, 0.999999));  // predict's --phi, --pressure
  k.pressure = targets(pressure, "pressure", above(0.0));
  if (k.phi.empty() && k.pressure.empty())
    throw InputError("predict(): give the targets, phi and/or pressure");
  HomogeneousStrainPredictor pred(p, k.options);
  std::vector<StrainPrediction> rows;
  py::list target;
  for (double phi : k.phi) rows.push_back(pred.at_phi(phi)), target.append("phi");
  for (double P : k.pressure) rows.push_back(pred.at_pressure(P)), target.append("pressure");
  auto column = [&rows](auto get) {
    std::vector<double> v;
    for (const StrainPrediction& s : rows) v.push_back(static_cast<double>(get(s)));
    return scalars_array(v);
  };
  py::dict d;
  d["target"] = target;
  d["phi"] = column([](const StrainPrediction& s) { return s.phi; });
  d["pressure"] = column([](const StrainPrediction& s) { return s.pressure; });
  d["kappa"] = column([](const StrainPrediction& s) { return s.kappa; });
  d["lambda"] = column([](const StrainPrediction& s) { return s.lambda; });
  d["z"] = column([](const StrainPrediction& s) { return s.z; });
  d["contacts"] = column([](const StrainPrediction& s) { return s.contacts; });
  d["closed"] = column([](const StrainPrediction& s) { return s.closed; });
  d["opened"] = column([](const StrainPrediction& s) { return s.opened; });
  d["mean_normal_force"] = column([](const StrainPrediction& s) { return s.mean_normal_force; });
  d["reference_phi"] = pred.reference_phi();
  return d;
}
}  // namespace

void bind_analyses(py::module_& m) {
  m.def("analyze", &analyze, py::arg("state"),
        "The dict of `granpack analyze --json`: keywords pressure, rigidity (bool), tol_force, "
        "tol_energy (keywords(\"analyze\")).");
  m.def("rigidity", &rigidity_of, py::arg("state"),
        "The backbone's force indeterminacy and mechanisms (analyze --rigidity's \"rigidity\").");
  m.def("predict", &predict, py::arg("state"), py::arg("phi") = py::none(),
        py::arg("pressure") = py::none(),
        "Homogeneous-strain predictions from `state` at phi=[...] and/or pressure=[...] (Pa): a "
        "dict of arrays with the columns of `granpack predict`.");
}

}  // namespace granpack::python
