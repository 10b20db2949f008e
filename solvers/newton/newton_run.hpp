#pragma once
// One run of NewtonSolver (newton_solver.hpp): the state it carries and the pieces of its
// loop. newton_solver.cpp holds the main loop and the stop rules, newton_step.cpp the step
// (assembly, shifted solves, step bound, line search). Private to solvers/newton.
#include <chrono>
#include <cmath>
#include <string>

#include "common/solve_target.hpp"
#include "newton/newton_solver.hpp"
#include "quasistatic/bordered_solver.hpp"
#include "quasistatic/network_model.hpp"
#include "quasistatic/unknowns.hpp"

namespace granpack {

// Halvings of the line search per Levenberg-Marquardt shift below the largest (t >= 1/32).
constexpr int kShortBacktracks = 5;
// Largest Levenberg-Marquardt shift, relative to mean |diag K~|.
constexpr double kMaxShift = 1e-2;
// Largest forcing term of the inexact Newton. Eisenstat-Walker's 0.1 doubled the Newton
// iterations of a frictional n = 4000 state (23 against 10, each a factorisation); 1e-3
// keeps 10 and cuts GMRES iterations 8x against solving to 1e-10 (docs/solvers.md).
constexpr double kMaxForcing = 1e-3;
// Fraction of the stopping tolerance left to the last step's linear residual (the rest
// is the margin for the step's nonlinear remainder).
constexpr double kTerminalForcing = 0.1;

// What one pressure increment carries from iteration to iteration.
struct IncrementState {
  int index = 0;                 // 1-based
  double pressure = 0.0;         // its target, Pa
  int iterations = 0;            // Newton iterations of the increment (all status passes)
  long passes = 0;               // return-mapping passes that changed some status
  double start_residual = -1.0;  // force residual at the increment's first iterate
  bool frozen = false;           // statuses frozen after a semi-smooth stall
  double best = INFINITY;        // lowest force residual of the increment so far
  int since_best = 0;            // iterations since it was halved
  double last_step = 1.0;        // accepted line-search step of the last iteration
  double fnorm_prev = -1.0;      // |f~| of the last assembly (< 0: forcing terms restart)
};

// The Newton step of one iteration, as the line search left it.
struct StepOutcome {
  bool accepted = false;    // a shifted step decreased the merit
  bool factorized = false;  // some shifted matrix could be solved
  double length = 0.0;      // accepted t
  double cap = 0.0;         // the step bound's t for the accepted shift
  double shift = 0.0;       // accepted Levenberg-Marquardt shift
  bool rotation_bounded = false;
  double linear_residual = 0.0;  // |K~ dq~ - f~| / |f~| (only with an iteration callback)
  double forcing_term = 0.0;
  long krylov_iterations = 0, factorizations = 0;  // of this iteration's solves
};

class NewtonRun {
 public:
  NewtonRun(const NewtonOptions& options, const SolveTarget& target, Packing& packing);
  NewtonSummary run();

 private:
  using Clock = std::chrono::steady_clock;

  // newton_solver.cpp: the loop.
  void begin_increment(int index);
  bool iterate_and_check_can_continue();
  void end_increment();
  void evaluate_iterate();
  bool update_unknowns();
  bool update_statuses_if_due(bool converged_here);
  void report_iteration() const;
  void record_progress();
  bool stop(Termination t, const std::string& message);
  bool stop_not_settled();
  // Stop rules (each true when it ends the run; it then sets the summary).
  bool interrupted();
  bool non_finite();
  bool statuses_unsettled();
  bool at_round_off_floor();
  bool stalled();
  bool not_settled();
  bool diverging();
  bool out_of_iterations();
  bool declined_unsettled_start(const StepOutcome& step);
  bool no_descent_step(const StepOutcome& step);
  bool first_iteration() const;
  void finish();

  // newton_step.cpp: one iteration's step.
  bool take_step();
  void assemble();
  void set_forcing_term(StepOutcome& step);
  StepOutcome shifted_newton_step();
  bool solve_shifted(double shift);
  double step_bound(bool& rotation_bounded);
  bool line_search(double shift, double cap, StepOutcome& step);
  bool sufficient_decrease(double t) const;
  void adapt_shift(const StepOutcome& step);

  const NewtonOptions& opt_;
  const SolveTarget& target_;
  const Clock::time_point t0_;
  Packing& p_;
  NewtonSummary sum_;
  NetworkModel model_;
  BorderedSolver solver_;
  bool frictional_ = false;
  bool symmetric_ = false;  // mu = 0: the enthalpy Hessian
  double diameter_ = 0.0;   // a, m
  double start_pressure_ = 0.0;  // P0: the mean stress at the start, Pa
  int increments_ = 1;
  IncrementState inc_;
  EquilibriumReport rep_;  // the current iterate's residuals
  double lm_ = 0.0;        // Levenberg-Marquardt shift carried across iterations
  bool failed_ = false;
  // The current iteration's linear algebra and merit.
  Eigen::VectorXd f_, dq_;
  NetworkModel::Snapshot snap_;
  bool enthalpy_merit_ = false;
  double merit0_ = 0.0, enthalpy_tol_ = 0.0, diag_scale_ = 0.0, hbar_ = 0.0;
  StepOutcome last_step_;  // of the iteration that led to the current iterate
};

}  // namespace granpack
