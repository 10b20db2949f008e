#include "quasistatic/stiffness_checker.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace granpack {

Eigen::VectorXd StiffnessChecker::forces_at(NetworkModel& m, Packing& p, const Eigen::VectorXd& dq,
                                            double t) const {
  NetworkModel::Snapshot snap;
  m.save(p, snap);
  // The cell strain of the step, e_a = t dq~_e,a / L_a: f~_y = (1 + e) o F in the reference.
  Vec3 e;
  for (int q = 0; q < 3; ++q) e[q] = t * dq[m.cell_dof() + q] / p.cell.length[q];
  m.apply_step(p, dq, t);
  m.evaluate(p, false);
  Eigen::VectorXd f = m.residual();
  for (int k = 0; k < p.size(); ++k)
    if (m.translation_dof(k) >= 0)
      for (int q = 0; q < 3; ++q) f[m.translation_dof(k) + q] *= 1.0 + e[q];
  m.restore(p, snap);
  return f;
}

double StiffnessChecker::step_along(const NetworkModel& m, const Packing& p,
                                    const Eigen::VectorXd& dq) const {
  const double largest = dq.cwiseAbs().maxCoeff();
  return relative_step_ * std::max(m.mean_overlap(), 1e-12 * p.mean_diameter()) /
         std::max(largest, 1e-300);
}

Eigen::VectorXd StiffnessChecker::difference(NetworkModel& m, Packing& p,
                                             const Eigen::VectorXd& dq) const {
  const double t = step_along(m, p, dq);
  return -(forces_at(m, p, dq, t) - forces_at(m, p, dq, -t)) / (2.0 * t);
}

Eigen::VectorXd StiffnessChecker::finite_difference(NetworkModel& m, Packing& p,
                                                    const Eigen::VectorXd& dq) const {
  Eigen::VectorXd fd = difference(m, p, dq);
  m.evaluate(p, false);
  return fd;
}

Eigen::MatrixXd StiffnessChecker::finite_difference_matrix(NetworkModel& m, Packing& p) const {
  const int nd = m.dofs();
  Eigen::MatrixXd K(nd, nd);
  for (int c = 0; c < nd; ++c) K.col(c) = difference(m, p, Eigen::VectorXd::Unit(nd, c));
  m.evaluate(p, false);
  return K;
}

namespace {

double block_error(const Eigen::VectorXd& diff, const Eigen::VectorXd& ref,
                   const std::vector<int>& rows) {
  double d2 = 0.0, r2 = 0.0;
  for (int r : rows) {
    d2 += diff[r] * diff[r];
    r2 += ref[r] * ref[r];
  }
  return r2 > 0.0 ? std::sqrt(d2 / r2) : std::sqrt(d2);
}

}  // namespace

StiffnessProbe StiffnessChecker::probe(NetworkModel& m, Packing& p, const SparseMatrix& K,
                                       const Eigen::VectorXd& dq) const {
  const Eigen::VectorXd kd = K * dq;
  const Eigen::VectorXd fd = finite_difference(m, p, dq);
  const Eigen::VectorXd diff = fd - kd;
  std::vector<int> y, theta, e;
  for (int k = 0; k < p.size(); ++k)
    for (int q = 0; q < 3; ++q) {
      if (m.translation_dof(k) >= 0) y.push_back(m.translation_dof(k) + q);
      if (m.rotation_dof(k) >= 0) theta.push_back(m.rotation_dof(k) + q);
    }
  for (int q = 0; q < 3; ++q) e.push_back(m.cell_dof() + q);
  StiffnessProbe r;
  const double ref = kd.norm();
  r.relative_error = ref > 0.0 ? diff.norm() / ref : diff.norm();
  r.translation_error = block_error(diff, kd, y);
  r.rotation_error = block_error(diff, kd, theta);
  r.cell_error = block_error(diff, kd, e);
  diff.cwiseAbs().maxCoeff(&r.worst_dof);
  r.worst_finite_difference = fd[r.worst_dof];
  r.worst_stiffness = kd[r.worst_dof];
  return r;
}

StiffnessCheckReport StiffnessChecker::check(NetworkModel& m, Packing& p, const SparseMatrix& K,
                                             int random_directions, unsigned seed) const {
  // A copy: the caller may pass model.stiffness(), which the evaluations must not reach.
  const SparseMatrix stiffness = K;
  const int nd = m.dofs();
  StiffnessCheckReport report;
  report.dofs = nd;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int d = 0; d < random_directions + 3; ++d) {
    Eigen::VectorXd dq(nd);
    if (d < random_directions) {
      for (int q = 0; q < nd; ++q) dq[q] = u(rng);
    } else {
      dq = Eigen::VectorXd::Unit(nd, m.cell_dof() + d - random_directions);
    }
    report.probes.push_back(probe(m, p, stiffness, dq));
    report.max_relative_error = std::max(report.max_relative_error, report.probes.back().relative_error);
  }
  return report;
}

}  // namespace granpack
