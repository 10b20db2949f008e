// Kernel benchmarks: one Hertz-Mindlin contact step, the neighbour-list build, a DEM
// step on a dense state, and the preconditioner of Newton's frictional systems: one solve,
// one factorisation, a first factorisation (analysis included), each in double (CHOLMOD)
// and single precision. Run:
//   GRANPACK_BENCH_STATE=file.gps build/granpack_bench_kernels
// (the preconditioner benchmarks need a packing with contacts: a .gps state).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <random>

#include "contact/hertz_mindlin.hpp"
#include "contact/neighbor_list.hpp"
#include "dem/dem_solver.hpp"
#include "io/state_io.hpp"
#include "quasistatic/network_model.hpp"
#include "quasistatic/sparse_solver.hpp"
#include "protocol/granular_gas.hpp"

using namespace granpack;

static void BM_HertzMindlinStep(benchmark::State& state) {
  const Material m;
  const PairParams p = PairParams::make(m, 5e-4, 5e-4, 1.3e-6, 1.3e-6);
  Vec3 t(1e-4, 0, 0), n(0, 0, 1);
  double h_old = 1e-7;
  ContactKinematics k{Vec3(0, 0.001, 1).normalized(), 1.01e-7, Vec3(1e-6, 2e-6, -1e-7), 0.3};
  for (auto _ : state) {
    ContactResponse c = hertz_mindlin_step(p, k, 1e-8, t, n, h_old);
    benchmark::DoNotOptimize(c);
    h_old = 1e-7;
  }
}
BENCHMARK(BM_HertzMindlinStep);

static Packing bench_state() {
  if (const char* f = std::getenv("GRANPACK_BENCH_STATE")) return read_state(f);
  GasOptions g;
  g.n = 4000;
  return make_granular_gas(g);
}

static void BM_NeighborListBuild(benchmark::State& state) {
  const Packing p = bench_state();
  NeighborList list;
  for (auto _ : state) {
    list.build(p.position, p.radius, p.cell, 0.05e-3);
    benchmark::DoNotOptimize(list.size());
  }
  state.SetItemsProcessed(state.iterations() * p.size());
}
BENCHMARK(BM_NeighborListBuild)->Unit(benchmark::kMillisecond);

static void BM_DemStep(benchmark::State& state) {
  Packing p = bench_state();
  DemOptions o;
  o.pressure = p.pressure > 0 ? p.pressure : 1e4;
  o.cell_control = CellControl::Fixed;
  o.max_steps = 1000;
  DemSolver dem(o);
  for (auto _ : state) benchmark::DoNotOptimize(dem.run(p).steps);
  state.SetItemsProcessed(state.iterations() * o.max_steps * p.size());  // particle-steps
}
BENCHMARK(BM_DemStep)->Unit(benchmark::kMillisecond);

// The matrix GMRES's preconditioner factorises (bordered_solver.hpp): S = sym(grain block
// of the preconditioner matrix) + 1e-6 mean|diag|, at the state's own pressure.
static SparseMatrix preconditioner_matrix() {
  Packing p = bench_state();
  NetworkModel m(p, p.pressure > 0 ? p.pressure : 1e4, 0.05);
  m.begin_increment(p);
  m.evaluate(p, true);
  const int na = m.dofs() - 3;
  const SparseMatrix A = m.preconditioner_stiffness().topLeftCorner(na, na);
  SparseMatrix S = 0.5 * (A + SparseMatrix(A.transpose()));
  const double shift = 1e-6 * S.diagonal().cwiseAbs().mean();
  for (int q = 0; q < na; ++q) S.coeffRef(q, q) += shift;
  S.makeCompressed();
  return S;
}

// Factorises S, in single precision when the benchmark's argument is 1; false (and the
// benchmark skipped) when S is not positive definite.
static bool factorize_for(benchmark::State& state, SparseSolver& solver, const SparseMatrix& S) {
  solver.set_single_precision_solves(state.range(0) == 1);
  if (solver.factorize(S, true)) return true;
  state.SkipWithError("the shifted matrix is not positive definite");
  return false;
}

// One application of GMRES's preconditioner, x = S^-1 b. Arg 0: CHOLMOD's double solve;
// 1: the single-precision factor (single_precision_factor.hpp).
static void BM_PreconditionerSolve(benchmark::State& state) {
  const SparseMatrix S = preconditioner_matrix();
  SparseSolver solver(LinearSolverKind::Cholmod);
  if (!factorize_for(state, solver, S)) return;
  const Eigen::VectorXd b = Eigen::VectorXd::Random(S.rows());
  Eigen::VectorXd x;
  for (auto _ : state) {
    solver.solve(b, x);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["unknowns"] = S.rows();
}
BENCHMARK(BM_PreconditionerSolve)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// One numeric factorisation of S with its pattern analysed once (the ordering is not
// timed). Arg 0: CHOLMOD, double; 1: in single precision (single_precision_factor.hpp).
static void BM_PreconditionerFactorize(benchmark::State& state) {
  const SparseMatrix S = preconditioner_matrix();
  SparseSolver solver(LinearSolverKind::Cholmod);
  if (!factorize_for(state, solver, S)) return;
  for (auto _ : state) benchmark::DoNotOptimize(solver.factorize(S, true));
  state.counters["unknowns"] = S.rows();
}
BENCHMARK(BM_PreconditionerFactorize)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// What a Newton run's first factorisation costs: a fresh solver, so CHOLMOD's symbolic
// analysis (fill-reducing ordering, supernodes) and the first touch of fresh memory, then
// the numeric factorisation. Arg as above.
static void BM_PreconditionerFirstFactorize(benchmark::State& state) {
  const SparseMatrix S = preconditioner_matrix();
  for (auto _ : state) {
    SparseSolver solver(LinearSolverKind::Cholmod);
    if (!factorize_for(state, solver, S)) return;
  }
  state.counters["unknowns"] = S.rows();
}
BENCHMARK(BM_PreconditionerFirstFactorize)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
