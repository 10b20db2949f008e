#pragma once
// What a solve cost (DESIGN.md, the speed-and-accuracy rule: every solver reports how far
// from equilibrium its result is and what it cost). The summaries of Newton, the
// minimisers, relax and a cycle level, and the iteration summary handed to progress
// callbacks, are SolveCosts: each fills the counts of the work it does and leaves the
// others 0. The counts' names are the cycle table's cost columns and the JSON keys of
// relax --json (docs/cycle.md, docs/cli.md). The DEM's own summary counts its steps as
// DemSummary::steps.
namespace granpack {

struct SolveCost {
  long dem_steps = 0;          // DEM steps (auto: of every DEM stage)
  long iterations = 0;         // Newton iterations; L-BFGS evaluations, FIRE steps
  long factorizations = 0;     // sparse Cholesky / LU factorisations (all attempts)
  long krylov_iterations = 0;  // GMRES iterations of Newton's solves (mu > 0)
  long newton_attempts = 0;    // auto: Newton runs (a failed one hands back to DEM)
  double wall_seconds = 0.0;

  // The counts, in the cycle table's column order: visit(name, count).
  template <class Self, class Visit>
  static void for_each_count(Self& c, Visit&& visit) {
    visit("dem_steps", c.dem_steps);
    visit("iterations", c.iterations);
    visit("factorizations", c.factorizations);
    visit("krylov_iterations", c.krylov_iterations);
    visit("newton_attempts", c.newton_attempts);
  }
};

}  // namespace granpack
