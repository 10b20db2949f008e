// granpack.prepare, relax and cycle: the solves run without the GIL (solve_hooks.hpp),
// their keywords are the CLI's (calls.hpp), their results the CLI's --json objects.
#include <pybind11/pybind11.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <utility>

#include "analysis/contact_stress.hpp"
#include "bindings.hpp"
#include "calls.hpp"
#include "io/directory_lock.hpp"
#include "io/state_io.hpp"
#include "model/errors.hpp"
#include "protocol/cycle_moduli.hpp"
#include "protocol/result_json.hpp"
#include "relax/strained_relax.hpp"
#include "solve_hooks.hpp"

namespace granpack::python {

namespace py = pybind11;

namespace {
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The progress keywords (the module's own, not the CLI's), taken out of kwargs.
SolveHooks take_hooks(py::dict& kwargs) {
  py::object callback = py::none();
  double every = 1.0;
  if (kwargs.contains("progress")) callback = kwargs.attr("pop")("progress");
  if (kwargs.contains("progress_seconds"))
    every = kwargs.attr("pop")("progress_seconds").cast<double>();
  if (!callback.is_none() && !PyCallable_Check(callback.ptr()))
    throw py::type_error("progress: a callable taking one dict, or None");
  return SolveHooks(std::move(callback), every);
}

// The warning relax and cycle print on stderr, as a Python RuntimeWarning.
void warn(const std::string& text) {
  if (text.empty()) return;
  if (PyErr_WarnEx(PyExc_RuntimeWarning, text.c_str(), 1) != 0) throw py::error_already_set();
}

// granpack relax STATE --json with the keywords as options (strain: relax --strain, the
// result's "strain" and "stress_voigt" besides); `state` ends in the relaxed state, or the
// state at the interruption. A numerical failure leaves it as it was (the
// CLI does not write OUT) and says so in the result's termination and message.
py::object relax_state(py::object state_object, py::kwargs kw) {
  const auto t0 = Clock::now();
  if (!py::isinstance<Packing>(state_object))
    throw py::type_error("relax(): state is a granpack.State, not " +
                         py::str(state_object.get_type().attr("__name__")).cast<std::string>());
  py::dict kwargs(kw);
  SolveHooks hooks = take_hooks(kwargs);
  RelaxCall c;
  Keywords k(kwargs, "relax");
  take_relax(k, c);
  k.finish();
  if (c.pressure <= 0.0) throw InputError("relax(): pressure is required (the target P, Pa)");
  if (c.agitate > 0.0 && c.dilate <= 0.0)
    throw InputError("relax(): agitate needs dilate (the grains are shaken in a dilated cell)");
  Packing& state = state_object.cast<Packing&>();
  Packing p = state;
  if (c.mu >= 0.0) p.material.friction = c.mu;
  if (c.dilate > 0.0) dilate_and_agitate(p, c.dilate, c.agitate, c.pressure, c.seed);
  RelaxOptions o = c.relax;  // as `granpack relax` sets it up (tools/cli/cmd_relax.cpp)
  o.minimize.tol_force = o.newton.tol_force;  // share_newton_target
  o.target.pressure = c.pressure;
  o.target.criteria = o.dem.criteria;
  hooks.attach(o);
  RelaxSummary s;
  StrainedRelaxResult strained;
  {
    py::gil_scoped_release released;
    if (c.strain.empty()) {
      s = relax(p, o);
    } else {  // relax --strain (tools/cli/relax_strain.cpp)
      FixedStrainOptions f = c.strained;
      f.strain = Vec3(c.strain[0], c.strain[1], c.strain[2]);
      strained = relax_strained(p, o, f);
      s = strained.summary;
    }
  }
  if (s.termination != Termination::NumericalFailure) state = std::move(p);
  hooks.rethrow(state_object);
  const StateReport r = analyze_state(state, o.target.pressure, {}, &s.residual);
  warn(elastic_limit_warning(state, r.contact_stress));
  nlohmann::json j = relax_result_json(r, s, seconds_since(t0));
  if (!c.strain.empty())
    add_strained_cell_json(Vec3(c.strain[0], c.strain[1], c.strain[2]), strained.stress, j);
  return to_python(j);
}

// granpack prepare --json: (state, result). Interrupted, the KeyboardInterrupt's `state`
// is the state reached.
py::tuple prepare_state(py::kwargs kw) {
  const auto t0 = Clock::now();
  py::dict kwargs(kw);
  SolveHooks hooks = take_hooks(kwargs);
  PrepareCall c;
  Keywords k(kwargs, "prepare");
  take_prepare(k, c);
  k.finish();
  PreparationOptions prep = c.prep;
  hooks.attach(prep.dem);
  PreparationResult r;
  {
    py::gil_scoped_release released;
    r = prepare(prep);
  }
  const StateReport rep = analyze_state(r.packing, prep.pressure, {}, &r.summary.residual);
  py::object state = py::cast(std::move(r.packing));
  hooks.rethrow(state);
  return py::make_tuple(state, to_python(dem_result_json(rep, &r.summary, seconds_since(t0))));
}

// granpack cycle STATE --out DIR --json: DIR/summary.json as a dict. The state is written
// to DIR/input.gps first (the cycle's input, whose digest a resume checks): the same call
// again resumes after the last finished level. moduli=True is --moduli: DIR/moduli.csv of
// the levels done, written as the CLI writes it, also after an interruption.
py::object cycle_state(const Packing& state, const std::string& out, py::kwargs kw) {
  py::dict kwargs(kw);
  SolveHooks hooks = take_hooks(kwargs);
  CycleCall c;
  Keywords k(kwargs, "cycle");
  take_cycle(k, c);
  k.finish();
  CycleRunOptions run = c.run;
  run.out_dir = out;
  run.cycle.minimize.tol_force = run.cycle.newton.tol_force;  // share_newton_target
  std::filesystem::create_directories(run.out_dir);
  const DirectoryLock lock(DirectoryLock::file_in(run.out_dir), "cycle");
  run.input = run.out_dir + "/input.gps";
  if (!std::filesystem::exists(run.input)) write_state(state, run.input);
  hooks.attach(run.cycle);
  {
    py::gil_scoped_release released;
    run.on_warning = [](const std::string& w) {  // warnings as errors: not a stop
      py::gil_scoped_acquire gil;
      if (PyErr_WarnEx(PyExc_RuntimeWarning, w.c_str(), 1) != 0) PyErr_Clear();
    };
    const CycleRunResult r = run_cycle(run);
    if (c.moduli) write_cycle_moduli(run.out_dir, r.levels_done, c.moduli_options);
  }
  hooks.rethrow(py::handle());
  std::ifstream in(run.out_dir + "/summary.json");
  return to_python(nlohmann::json::parse(in));
}

// The keywords `function` takes: name, meaning, group, default and range of each.
py::list keywords_of(const std::string& function) {
  Keywords k(py::dict(), function);
  RelaxCall relax;
  PrepareCall prep;
  CycleCall cycle;
  AnalyzeCall analyze;
  ModuliCall moduli;
  PushCall push;
  if (function == "relax") take_relax(k, relax);
  else if (function == "prepare") take_prepare(k, prep);
  else if (function == "cycle") take_cycle(k, cycle);
  else if (function == "analyze") take_analyze(k, analyze);
  else if (function == "moduli") take_moduli(k, moduli);
  else if (function == "push_rattlers") take_push(k, push);
  else
    throw InputError("keywords(): function = '" + function + "'. Violated constraint: one of "
                     "relax, prepare, cycle, analyze, moduli, push_rattlers.");
  py::list list;
  for (const KeywordInfo& i : k.seen()) {
    py::dict d;
    d["name"] = i.name;
    d["meaning"] = i.meaning;
    d["group"] = i.group;
    d["default"] = i.default_text;
    d["range"] = i.range;
    list.append(d);
  }
  return list;
}
}  // namespace

void bind_solves(py::module_& m) {
  m.def("relax", &relax_state, py::arg("state"),
        "Relaxes `state` in place to equilibrium at pressure=P (Pa) with the keywords of "
        "`granpack relax` (solver, mu, imax, tol_force, newton_tol, strain, ...: "
        "keywords(\"relax\")); returns the dict of `relax --json`. progress=callable(dict), "
        "progress_seconds=s.");
  m.def("prepare", &prepare_state,
        "A state by protocol A, B, C or D with the keywords of `granpack prepare` (protocol, n, "
        "seed, pressure, ...: keywords(\"prepare\")); returns (State, dict of `prepare --json`).");
  m.def("cycle", &cycle_state, py::arg("state"), py::arg("out"),
        "The pressure cycle of `granpack cycle` from `state` into the directory `out` (pmax, "
        "pmin, solver, vtu, moduli, contacts, ...: keywords(\"cycle\")); returns "
        "DIR/summary.json as a dict.");
  m.def("keywords", &keywords_of, py::arg("function"),
        "The keywords of relax, prepare, cycle, analyze, moduli or push_rattlers, from the "
        "Options structs' field lists: a list of dicts (name, meaning, group, default, range).");
}

}  // namespace granpack::python
