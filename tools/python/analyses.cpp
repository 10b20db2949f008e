// granpack.analyze, rigidity and predict: the measurements of `granpack analyze` and
// `granpack predict` on a State.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <chrono>

#include "analysis/backbone.hpp"
#include "analysis/bond_order.hpp"
#include "analysis/elastic_energy.hpp"
#include "analysis_tables.hpp"
#include "bindings.hpp"
#include "calls.hpp"
#include "model/errors.hpp"
#include "network/force_bounds.hpp"
#include "network/min_energy_forces.hpp"
#include "network/rigidity.hpp"
#include "predict/homogeneous_strain.hpp"
#include "protocol/result_json.hpp"
#include "state_arrays.hpp"

namespace granpack::python {

namespace py = pybind11;

namespace {
// The distributions and bond order `k` asks for, as analyze --pf, --gr, --zh and
// --bond-order compute them: their tables into `tables` (arrays), the keys they add to
// analyze --json (pushed_*, bond_order) into `j`.
void add_tables(const AnalyzeCall& k, const Packing& p, const ContactForces& forces,
                const Backbone& backbone, py::dict& tables, nlohmann::json& j) {
  if (k.pf)
    tables["pf"] = force_distribution_table(force_distribution(forces, backbone, k.pf_options));
  if (k.gr) {
    PairCorrelationOptions o = k.gr_options;
    o.phi0 = k.phi0;
    tables["gr"] = pair_correlation_table(pair_correlation(p, o));
  }
  if (k.zh) {
    GapCoordinationOptions o = k.zh_options;
    o.phi0 = k.phi0;
    const RattlerPushResult pushed = push_rattlers(p, backbone, k.push);
    tables["zh"] = gap_coordination_table(gap_coordination(p, o),
                                          gap_coordination(pushed.packing, o), o.phi0 > 0.0);
    j["pushed_rattlers"] = pushed.n_rattlers;
    j["pushed_stable"] = pushed.n_stable;
    j["pushed_unsettled"] = pushed.n_unsettled;
  }
  if (k.bond_order) {
    const BondOrder bo = bond_order(p, k.bonds);
    j["bond_order"] = bond_order_json(bo);
    tables["bond_order_grains"] = bond_order_table(bo);
  }
}

// analyze --force-bounds K and --min-energy(-csv): their JSON objects into `j`, the
// minimum-energy network per backbone contact into `tables` (the CSV's columns). Ctrl-C
// stops Ipopt (the solvers' interrupt hook, GIL held) and raises KeyboardInterrupt.
void add_force_networks(const AnalyzeCall& k, const Packing& p, const ContactForces& forces,
                        const Backbone& backbone, py::dict& tables, nlohmann::json& j) {
  bool stop = false;
  const auto interrupted = [&stop] { return stop = stop || PyErr_CheckSignals() != 0; };
  if (k.force_bounds > 0) {
    ForceBoundsOptions o;
    o.backbone = k.analysis.backbone;
    o.interrupted = interrupted;
    const std::vector<int> pick = spread_backbone_contacts(backbone, k.force_bounds);
    j["force_bounds"] = force_bounds_json(contact_force_bounds(p, forces, pick, o), forces);
  }
  if (k.min_energy && !stop) {
    MinEnergyForcesOptions o;
    o.backbone = k.analysis.backbone;
    o.interrupted = interrupted;
    const MinEnergyForces me = min_energy_forces(p, forces, o);
    j["min_energy"] = min_energy_json(me);
    tables["min_energy_contacts"] = min_energy_table(me, forces);
  }
  if (stop) throw py::error_already_set();
}

// granpack analyze STATE --json (and --rigidity, --bond-order, --force-bounds,
// --min-energy): the same keys and values, and the tables asked for as arrays.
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
  nlohmann::json j;
  py::dict tables;
  add_tables(k, p, forces, backbone, tables, j);
  RigidityReport rig;
  if (k.rigidity) {
    RigidityOptions o;
    o.backbone = k.analysis.backbone;
    rig = rigidity(p, forces, o);
  }
  add_force_networks(k, p, forces, backbone, tables, j);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  j.update(dem_result_json(r, nullptr, wall));
  j["w_tilde"] = energy.w_tilde;
  j["Z53_tilde"] = energy.Z53_tilde;
  if (k.rigidity) j["rigidity"] = rigidity_json(rig);
  py::dict result = to_python(j);
  for (const auto& item : tables) result[item.first] = item.second;
  return result;
}

// analyze --push-rattlers FILE: (the state with every rattler pushed against the
// backbone in a random direction, the z^II configuration; a dict of the counts).
py::tuple push_rattlers_of(const Packing& p, py::kwargs kw) {
  PushCall c;
  Keywords keywords(kw, "push_rattlers");
  take_push(keywords, c);
  keywords.finish();
  const ContactForces forces = compute_static_forces(p);
  RattlerPushResult r = push_rattlers(p, find_backbone(p, forces, c.backbone), c.push);
  py::dict d;
  d["pushed_rattlers"] = r.n_rattlers;
  d["pushed_stable"] = r.n_stable;
  d["pushed_unsettled"] = r.n_unsettled;
  d["rattler_contacts"] = r.n_rattler_contacts;
  return py::make_tuple(py::cast(std::move(r.packing)), d);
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
        "The dict of `granpack analyze --json`: keywords pressure, rigidity, tol_force, "
        "tol_energy, force_threshold, min_contacts; pf, gr, zh, bond_order, min_energy (True: "
        "the tables as arrays), force_bounds=K and their fields (keywords(\"analyze\")).");
  m.def("push_rattlers", &push_rattlers_of, py::arg("state"),
        "analyze --push-rattlers: (State with every rattler pushed against the backbone, dict "
        "pushed_rattlers, pushed_stable, pushed_unsettled, rattler_contacts); keywords "
        "push_seed, ..., force_threshold, min_contacts (keywords(\"push_rattlers\")).");
  m.def("rigidity", &rigidity_of, py::arg("state"),
        "The backbone's force indeterminacy and mechanisms (analyze --rigidity's \"rigidity\").");
  m.def("predict", &predict, py::arg("state"), py::arg("phi") = py::none(),
        py::arg("pressure") = py::none(),
        "Homogeneous-strain predictions from `state` at phi=[...] and/or pressure=[...] (Pa): a "
        "dict of arrays with the columns of `granpack predict`.");
}

}  // namespace granpack::python
