#pragma once
// Checks an assembled stiffness K~ = -df~/dq~ (network_model.hpp) against central finite
// differences of the generalised forces f~ (STYLE.md 9 and 18, after Ceres's
// gradient_checker.h): the tests call it block by block on small packings, and
// `relax --check-stiffness` calls it along a few directions on the relaxed state.
//
// Differences are taken from the model's current configuration q~ = 0 (the reference the
// stiffness was assembled at): f~(t dq~) is evaluated after NetworkModel::apply_step and
// mapped back to that reference (the translation rows of f~ are (1 + e) o F, where the
// re-referenced model reports F), then the configuration is restored. Central differences
// have a truncation error O(t^2) and a round-off error O(ulp(f) / t): the default step,
// 1e-4 of the mean overlap, keeps both near 1e-8 relative on Hertz contacts.
#include <Eigen/Dense>
#include <vector>

#include "model/packing.hpp"
#include "quasistatic/network_model.hpp"

namespace granpack {

// How far K~ dq~ is from the finite differences along one direction, by block of rows:
// translations (f_y), rotations (f_theta / a; empty for mu = 0), the cell (f_e / L).
struct StiffnessProbe {
  double relative_error = 0.0;  // |fd - K~ dq~|_2 / |K~ dq~|_2 over every row
  double translation_error = 0.0, rotation_error = 0.0, cell_error = 0.0;  // the same per block
  Eigen::Index worst_dof = -1;  // row of the largest |fd - K~ dq~|
  double worst_finite_difference = 0.0, worst_stiffness = 0.0;  // the two values there, N
};

struct StiffnessCheckReport {
  std::vector<StiffnessProbe> probes;  // one per direction, in the order checked
  double max_relative_error = 0.0;     // the largest relative_error of the probes
  int dofs = 0;
};

class StiffnessChecker {
 public:
  // relative_step: the step t along dq~ is relative_step * mean overlap / max |dq~_i|.
  explicit StiffnessChecker(double relative_step = 1e-4) : relative_step_(relative_step) {}

  // -df~/dq~ along dq~ (the generalised-force change per unit step), N/m. The model and
  // packing are left at their configuration, with the model evaluated there (no stiffness).
  Eigen::VectorXd finite_difference(NetworkModel& model, Packing& packing,
                                    const Eigen::VectorXd& dq) const;
  // Every column of -df~/dq~ (2 dofs() evaluations: small systems).
  Eigen::MatrixXd finite_difference_matrix(NetworkModel& model, Packing& packing) const;

  // `stiffness` (assembled at the model's configuration) along dq~ against the differences.
  StiffnessProbe probe(NetworkModel& model, Packing& packing, const SparseMatrix& stiffness,
                       const Eigen::VectorXd& dq) const;
  // Along `random_directions` random directions (components uniform in [-1, 1], from
  // `seed`) and the three cell columns.
  StiffnessCheckReport check(NetworkModel& model, Packing& packing, const SparseMatrix& stiffness,
                             int random_directions, unsigned seed = 1) const;

 private:
  // The step t along dq~, m (relative_step_ mean overlaps on its largest component).
  double step_along(const NetworkModel& model, const Packing& packing,
                    const Eigen::VectorXd& dq) const;
  // -df~/dq~ along dq~ without the final evaluation at the reference.
  Eigen::VectorXd difference(NetworkModel& model, Packing& packing, const Eigen::VectorXd& dq) const;
  // f~ at t dq~ from the current reference, in that reference's rows.
  Eigen::VectorXd forces_at(NetworkModel& model, Packing& packing, const Eigen::VectorXd& dq,
                            double t) const;
  double relative_step_;
};

}  // namespace granpack
