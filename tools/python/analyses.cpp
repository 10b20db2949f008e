// granpack.analyze, rigidity and predict: the measurements of `granpack analyze` and
// `granpack predict` on a State.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <chrono>

#include "analysis/backbone.hpp"
#include "analysis/elastic_energy.hpp"
#include "bindings.hpp"
#include "kwargs.hpp"
#include "network/rigidity.hpp"
#include "protocol/result_json.hpp"
#include "state_arrays.hpp"

namespace granpack::python {

namespace py = pybind11;

namespace {
// granpack analyze STATE --json (and --rigidity): the same keys and values.
py::object analyze(const Packing& p, py::kwargs kw) {
  const auto t0 = std::chrono::steady_clock::now();
  AnalyzeKeywords k;
  CLI::App table;
  analyze_table(table, k);
  apply_keywords(table, kw, "analyze");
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

// granpack predict STATE --phi ... --pressure ...: the CSV's columns as arrays, one row
// per target (the phi targets first).
py::dict predict(const Packing& p, py::kwargs kw) {
  PredictKeywords k;
  CLI::App table;
  predict_table(table, k);
  apply_keywords(table, kw, "predict");
  if (k.phi.empty() && k.pressure.empty())
    throw py::value_error("predict(): give the targets, phi and/or pressure");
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
        "The dict of `granpack analyze --json`: keywords pressure, tol_force, tol_energy, "
        "rigidity (bool).");
  m.def("rigidity", &rigidity_of, py::arg("state"),
        "The backbone's force indeterminacy and mechanisms (analyze --rigidity's \"rigidity\").");
  m.def("predict", &predict, py::arg("state"),
        "Homogeneous-strain predictions from `state` at phi=[...] and/or pressure=[...] (Pa): a "
        "dict of arrays with the columns of `granpack predict`.");
}

}  // namespace granpack::python
