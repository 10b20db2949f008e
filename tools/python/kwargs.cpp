#include "kwargs.hpp"

#include <pybind11/numpy.h>

#include <cstdio>
#include <vector>

namespace granpack::python {

namespace py = pybind11;

void relax_table(CLI::App& t, RelaxKeywords& k) {
  t.add_option("--pressure", k.pressure)->required()->check(CLI::PositiveNumber);
  t.add_option("--mu", k.mu)->check(CLI::NonNegativeNumber);
  cli::add_solver_option(&t, k.solver, "");
  cli::add_quasistatic_options(&t, k.relax.newton, k.relax.automatic, k.relax.minimize,
                               k.quasistatic);
  t.add_option("--dilate", k.dilate)->check(CLI::Range(0.0, 0.2));
  t.add_option("--agitate", k.agitate)->check(CLI::Range(0.0, 1e4));
  t.add_option("--seed", k.seed);
  cli::add_dem_options(&t, k.relax.dem, 1e-3);
  t.add_option("--imax-contraction", k.relax.dem.inertia_max_contraction)
      ->check(CLI::Range(0.0, 1.0));
}

void prepare_table(CLI::App& t, PrepareKeywords& k) {
  PreparationOptions& p = k.prep;
  t.add_option("--protocol", k.protocol)
      ->check(CLI::IsMember({"A", "B", "C", "D", "a", "b", "c", "d"}));
  t.add_option("--n", p.gas.n)->check(CLI::Range(2, 100000000));
  t.add_option("--seed", p.gas.seed);
  t.add_option("--pressure", p.pressure)->check(CLI::PositiveNumber);
  t.add_option("--phi0", p.gas.solid_fraction)->check(CLI::Range(0.01, kMaxGasSolidFraction));
  t.add_option("--gas-agitation", p.gas_agitation)->check(CLI::Range(0.0, 1e4));
  t.add_option("--diameter", p.gas.diameter)->check(CLI::PositiveNumber);
  t.add_option("--polydispersity", p.gas.polydispersity)->check(CLI::Range(0.0, 0.9));
  Material& m = p.gas.material;
  t.add_option("--young", m.young);
  t.add_option("--poisson", m.poisson);
  t.add_option("--mu", m.friction);
  t.add_option("--mu0", p.friction_b)->check(CLI::NonNegativeNumber);
  t.add_option("--taps", p.vibration.taps)->check(CLI::Range(1, 1000000));
  t.add_option("--dilation", p.vibration.dilation)->check(CLI::Range(1e-9, 0.2));
  t.add_option("--agitation", p.vibration.agitation)->check(CLI::Range(0.0, 1e4));
  t.add_option("--agitation-time", p.vibration.agitation_time)->check(CLI::Range(0.0, 1e6));
  t.add_option("--tap-mu", p.vibration.friction)->check(CLI::NonNegativeNumber);
  t.add_option("--density", m.density);
  t.add_option("--damping", m.damping);
  cli::add_dem_options(&t, p.dem, 1e-2);
}

void cycle_table(CLI::App& t, CycleKeywords& k) {
  CycleOptions& c = k.run.cycle;
  t.add_option("--pmax", c.max_pressure)->check(CLI::PositiveNumber);
  t.add_option("--pmin", c.initial_pressure)->check(CLI::PositiveNumber);
  t.add_option("--factor", c.factor)->check(CLI::Range(1.000001, 1e6));
  t.add_option("--imax-up", c.inertia_up)->check(CLI::Range(1e-12, 1.0));
  t.add_option("--imax-down", c.inertia_down)->check(CLI::Range(1e-12, 1.0));
  t.add_option("--imax-down-contraction", c.inertia_down_contraction)->check(CLI::Range(0.0, 1.0));
  t.add_option("--mu", c.friction)->check(CLI::NonNegativeNumber);
  cli::add_solver_option(&t, k.solver, "");
  t.add_flag("!--fixed-switch-tol", c.carry_switch_tolerance);
  t.add_option("--collapse-ratio", k.run.collapse_stress_ratio)->check(CLI::Range(0.0, 1.0));
  t.add_option("--out", k.run.out_dir)->required();
  t.add_flag("--vtu", k.run.vtu);
  cli::add_quasistatic_options(&t, c.newton, c.automatic, c.minimize, k.quasistatic);
  cli::add_dem_options(&t, c.dem, 1e-3);
  t.remove_option(t.get_option("--imax"));  // --imax-up / --imax-down instead
}

void analyze_table(CLI::App& t, AnalyzeKeywords& k) {
  t.add_option("--pressure", k.pressure)->check(CLI::PositiveNumber);
  t.add_option("--tol-force", k.analysis.criteria.tol_force)->check(CLI::PositiveNumber);
  t.add_option("--tol-energy", k.analysis.criteria.tol_energy)->check(CLI::PositiveNumber);
  t.add_flag("--rigidity", k.rigidity);
}

void predict_table(CLI::App& t, PredictKeywords& k) {
  t.add_option("--phi", k.phi)->check(CLI::Range(1e-6, 1.0));
  t.add_option("--pressure", k.pressure)->check(CLI::PositiveNumber);
}

namespace {
// One command-line word for a Python value: numbers with 17 digits (the same double).
std::string word(const py::handle& v, const std::string& name) {
  if (py::isinstance<py::bool_>(v))
    throw py::type_error(name + ": a boolean for an option that takes a value");
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (py::isinstance<py::float_>(v)) return cli::exact_number(v.cast<double>());
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::hasattr(v, "__float__")) return cli::exact_number(v.cast<double>());  // numpy
  throw py::type_error(name + ": a number or a string, not " +
                       py::str(v.get_type().attr("__name__")).cast<std::string>());
}
}  // namespace

void apply_keywords(CLI::App& table, const py::dict& kwargs, const std::string& function) {
  std::vector<std::string> words;
  for (const auto& [key, value] : kwargs) {
    const std::string keyword = key.cast<std::string>();
    std::string name = "--" + keyword;
    for (char& c : name) c = c == '_' ? '-' : c;
    const CLI::Option* option = table.get_option_no_throw(name);
    if (!option)
      throw py::type_error(function + "() got an unexpected keyword argument '" + keyword +
                           "' (no option " + name + ")");
    if (option->get_expected_min() == 0) {  // a flag
      if (!py::isinstance<py::bool_>(value))
        throw py::type_error(function + "(): " + keyword + " is a flag: True or False");
      if (value.cast<bool>()) words.push_back(name);
      continue;
    }
    const bool array = py::isinstance<py::array>(value) && value.attr("ndim").cast<int>() > 0;
    if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value) || array) {
      for (const py::handle item : py::iter(value)) {
        words.push_back(name);
        words.push_back(word(item, keyword));
      }
      continue;
    }
    words.push_back(name);
    words.push_back(word(value, keyword));
  }
  std::vector<std::string> reversed(words.rbegin(), words.rend());  // CLI11's order
  try {
    table.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw py::value_error(function + "(): " + e.what());
  }
}

}  // namespace granpack::python
