#pragma once
// The admissible force networks of a frozen contact network (the rigid limit; DESIGN.md,
// solvers/network), and the two kinds of convex program over them that force_bounds.hpp
// and min_energy_forces.hpp solve.
//
// With the backbone's geometry fixed, a force network f (N and, with friction, T of every
// backbone contact) is admissible when it
//   - balances every backbone grain (G f = 0, rigidity.hpp's equilibrium matrix),
//   - gives the pressure the cell imposes on each axis: (1/Omega) sum_c (f_c)_a (r_c)_a = P
//     for a = 1, 2, 3 (eq. 5 without the kinetic part; the cell is diagonal, so the shear
//     stresses are free),
//   - respects the contact laws' signs: N >= 0 and, with friction, |T| <= mu N.
// The set is convex and holds the state's own forces (to its equilibrium tolerance). P is
// the pressure of the backbone's own normal forces, (1/(3 Omega)) sum_c N_c |r_c| (the trace
// of eq. 5; tangential forces add nothing to it).
//
// Unknowns are x = f / <N> (<N> over the backbone contacts), per contact N, T1, T2 along
// n, t1, t2 of rigidity.hpp's tangent_basis (N only when mu = 0). The equality rows are G
// without the last grain's three force rows (the translations), then the three pressure
// rows, minus the rows SuiteSparseQR finds dependent (one per further mechanism): Ipopt
// needs independent rows. The cone is mu^2 N - |T|^2 / N >= 0 with N >= 0 (concave, a
// gradient at the apex; admissible_forces.cpp says why not the squared form).
#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "analysis/backbone.hpp"
#include "contact/static_forces.hpp"
#include "model/packing.hpp"

namespace granpack {

// Ipopt's stopping rule for one solve.
struct AdmissibleSolveOptions {
  double tolerance = 1e-8;   // Ipopt's tol (its scaled error measure). Range (0, 1e-2].
  int max_iterations = 500;  // per solve. Range [1, 1e5].
  // Checked at every Ipopt iteration: true stops the solve (AdmissibleSolution::interrupted).
  std::function<bool()> interrupted;
  // extremum(): one line per attempt (the cone's form, iterations, value, certificate,
  // violation, seconds); empty: none.
  std::function<void(const std::string&)> log;
};

struct AdmissibleSolution {
  Eigen::VectorXd x;  // the optimum, in <N> (layout of AdmissibleForces::column)
  // extremum(): x is admissible (violation <= 1e-7 <N>) and meets dual_bound to 1e-5 <N>.
  // minimum_energy(): Ipopt converged.
  bool solved = false;
  double violation = 0.0;    // of x: equality rows, N >= 0, |T| <= mu N, in <N>
  int iterations = 0;        // Ipopt's, over the attempts
  int attempts = 0;          // Ipopt solves (the cone's forms tried in turn)
  bool interrupted = false;  // stopped by AdmissibleSolveOptions::interrupted
  // extremum(): a certified lower bound of the minimised objective sign x[column] (weak
  // duality from Ipopt's multipliers, admissible_forces.cpp), the best over the attempts:
  // valid whether or not Ipopt converged, within [0, 3 / w] of the trivial bound. NaN for
  // minimum_energy().
  double dual_bound = std::numeric_limits<double>::quiet_NaN();
};

class AdmissibleForces {
 public:
  // Builds the rows. `who` prefixes the error messages ("force bounds", ...). Throws
  // InputError on an empty backbone, a state without pressure, a network with more
  // equations than force unknowns (z* below 4 with friction, 6 without), or a build
  // without SuiteSparse.
  AdmissibleForces(const Packing& packing, const ContactForces& forces,
                   const BackboneOptions& backbone, const std::string& who);
  ~AdmissibleForces();
  AdmissibleForces(const AdmissibleForces&) = delete;
  AdmissibleForces& operator=(const AdmissibleForces&) = delete;

  int contacts() const;     // backbone contacts N_c
  int per_contact() const;  // 1 (mu = 0) or 3 unknowns per contact
  // Per ContactForces row: the index of its N in x (T1, T2 follow), -1 off the backbone.
  const std::vector<int>& column() const;
  double mean_force() const;              // <N>, N
  double pressure() const;                // P, Pa
  const Eigen::VectorXd& actual() const;  // the state's own forces, in <N>
  // max_k |A x - b|_k over the equality rows (0 for an exactly admissible x), in the rows'
  // scale: grain balances in <N>, pressure rows relative to P.
  double equality_residual(const Eigen::VectorXd& x) const;

  // min (sign = +1) or max (sign = -1) of x[column], Ipopt from the state's forces.
  // Throws InputError in a build without Ipopt.
  AdmissibleSolution extremum(int column, double sign, const AdmissibleSolveOptions& options);
  // min sum_c [ wn_c (3/5) |N_c|^{5/3} + wt_c |T_c|^2 / 2 ] (weights per backbone contact, in
  // the order of the columns; wt ignored when mu = 0), from the state's forces.
  AdmissibleSolution minimum_energy(const Eigen::VectorXd& wn, const Eigen::VectorXd& wt,
                                    const AdmissibleSolveOptions& options);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The objective of minimum_energy(): sum_c wn_c (3/5) |N_c|^{5/3} + wt_c |T_c|^2 / 2 of
// the n values of x, per (1 or 3) a contact in column order (N_c, then T1_c, T2_c).
double scaled_complementary_energy(const double* x, Eigen::Index n, int per,
                                   const Eigen::VectorXd& wn, const Eigen::VectorXd& wt);

}  // namespace granpack
