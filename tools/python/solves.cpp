// granpack.prepare, relax and cycle: the solves run without the GIL (solve_hooks.hpp).
#include <pybind11/pybind11.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <utility>

#include "bindings.hpp"
#include "io/state_io.hpp"
#include "kwargs.hpp"
#include "model/errors.hpp"
#include "protocol/result_json.hpp"
#include "solve_hooks.hpp"

namespace granpack::python {

namespace py = pybind11;

namespace {
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The progress keywords (not options of the CLI) taken out of kwargs.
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

// granpack relax STATE --json with the keywords as options; `state` ends in the relaxed
// state (or the state at the interruption).
py::object relax_state(Packing& state, py::kwargs kw) {
  const auto t0 = Clock::now();
  py::dict kwargs(kw);
  SolveHooks hooks = take_hooks(kwargs);
  RelaxKeywords k;
  CLI::App table;
  relax_table(table, k);
  apply_keywords(table, kwargs, "relax");
  Packing p = state;
  if (k.mu >= 0.0) p.material.friction = k.mu;
  if (k.agitate > 0.0 && k.dilate <= 0.0)
    throw InputError("relax: agitate needs dilate (the grains are shaken in a dilated cell)");
  if (k.dilate > 0.0) dilate_and_agitate(p, k.dilate, k.agitate, k.pressure, k.seed);
  RelaxOptions o = k.relax;
  o.solver = solver_kind_from_string(k.solver);
  cli::apply_quasistatic_args(k.quasistatic, o.newton, o.minimize);
  o.dem.pressure = k.pressure;
  hooks.attach(o.dem);
  RelaxSummary s;
  {
    py::gil_scoped_release released;
    s = relax(p, o);
  }
  state = std::move(p);
  hooks.rethrow();
  const StateReport r = analyze_state(state, o.dem.pressure, {}, &s.residual);
  return to_python(relax_result_json(r, s, seconds_since(t0)));
}

// granpack prepare --json: (state, result).
py::tuple prepare_state(py::kwargs kw) {
  const auto t0 = Clock::now();
  py::dict kwargs(kw);
  SolveHooks hooks = take_hooks(kwargs);
  PrepareKeywords k;
  CLI::App table;
  prepare_table(table, k);
  apply_keywords(table, kwargs, "prepare");
  PreparationOptions prep = k.prep;
  prep.protocol = protocol_from_string(k.protocol);
  prep.inertia_max = prep.dem.inertia_max;
  hooks.attach(prep.dem);
  PreparationResult r;
  {
    py::gil_scoped_release released;
    r = prepare(prep);
  }
  hooks.rethrow();
  const StateReport rep = analyze_state(r.packing, prep.pressure, {}, &r.summary.residual);
  py::object result = to_python(dem_result_json(rep, &r.summary, seconds_since(t0)));
  return py::make_tuple(py::cast(std::move(r.packing)), result);
}

// granpack cycle STATE --out DIR --json: DIR/summary.json as a dict. The state is written
// to DIR/input.gps first (the cycle's input, whose digest a resume checks).
py::object cycle_state(const Packing& state, py::kwargs kw) {
  py::dict kwargs(kw);
  SolveHooks hooks = take_hooks(kwargs);
  CycleKeywords k;
  CLI::App table;
  cycle_table(table, k);
  apply_keywords(table, kwargs, "cycle");
  CycleRunOptions run = k.run;
  run.cycle.solver = solver_kind_from_string(k.solver);
  cli::apply_quasistatic_args(k.quasistatic, run.cycle.newton, run.cycle.minimize);
  std::filesystem::create_directories(run.out_dir);
  run.input = run.out_dir + "/input.gps";
  if (!std::filesystem::exists(run.input)) write_state(state, run.input);
  hooks.attach(run.cycle.dem);
  {
    py::gil_scoped_release released;
    run_cycle(run);
  }
  hooks.rethrow();
  std::ifstream in(run.out_dir + "/summary.json");
  return to_python(nlohmann::json::parse(in));
}
}  // namespace

void bind_solves(py::module_& m) {
  m.def("relax", &relax_state, py::arg("state"),
        "Relaxes `state` in place to equilibrium at pressure=P (Pa) with the keywords of "
        "`granpack relax` (solver, mu, imax, tol_force, newton_tol, ...); returns the dict of "
        "`relax --json`. progress=callable(dict), progress_seconds=s.");
  m.def("prepare", &prepare_state,
        "A state by protocol A, B, C or D with the keywords of `granpack prepare` (protocol, n, "
        "seed, pressure, ...); returns (State, dict of `prepare --json`).");
  m.def("cycle", &cycle_state, py::arg("state"),
        "The pressure cycle of `granpack cycle` from `state` into out=DIR (pmax, pmin, solver, "
        "...); returns DIR/summary.json as a dict.");
}

}  // namespace granpack::python
