#include "moduli/strain_columns.hpp"

namespace granpack {

void voigt_pair(int m, int& p, int& q) {
  static const int pq[6][2] = {{0, 0}, {1, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}};
  p = pq[m][0];
  q = pq[m][1];
}

namespace {

// dr / deps_m = E_m r, m.
Vec3 branch_change(int m, const Vec3& r) {
  int p, q;
  voigt_pair(m, p, q);
  Vec3 dr = Vec3::Zero();
  if (p == q) {
    dr[p] = r[p];
  } else {
    dr[p] = 0.5 * r[q];
    dr[q] = 0.5 * r[p];
  }
  return dr;
}

// Symmetrised dyad (u_p v_q + u_q v_p) / 2 in Voigt order.
Eigen::Matrix<double, 6, 1> sym_dyad(const Vec3& u, const Vec3& v) {
  Eigen::Matrix<double, 6, 1> s;
  for (int m = 0; m < 6; ++m) {
    int p, q;
    voigt_pair(m, p, q);
    s[m] = 0.5 * (u[p] * v[q] + u[q] * v[p]);
  }
  return s;
}

}  // namespace

StrainColumns strain_columns(const NetworkModel& model, const Packing& p) {
  const int dofs = model.dofs() - 3;
  const double a = p.mean_diameter();
  StrainColumns out;
  out.force.setZero(dofs, 6);
  out.stress.setZero(6, dofs);
  for (const NetworkModel::ContactBlock& b : model.contact_blocks(p)) {
    const Vec3& r = b.branch;
    const Vec3& F = b.state.force;  // on j; -F on i
    const ContactJacobian& J = b.jacobian;  // d[F, M_i, M_j] / d[r, theta_i, theta_j]
    const int y[2] = {model.translation_dof(b.i), model.translation_dof(b.j)};
    const int t[2] = {model.rotation_dof(b.i), model.rotation_dof(b.j)};
    const double sign[2] = {-1.0, 1.0};
    out.stress_volume += sym_dyad(F, r);
    out.mean_k_normal += b.state.k_normal;
    ++out.contacts;
    for (int m = 0; m < 6; ++m) {
      const Vec3 dr = branch_change(m, r);
      const Eigen::Matrix<double, 9, 1> w = J.leftCols<3>() * dr;  // d[F, M_i, M_j]/deps_m
      // Affine stress: d(F (x) r) = dF (x) r + F (x) dr.
      out.affine.col(m) += sym_dyad(w.head<3>(), r) + sym_dyad(F, dr);
      // Generalised forces f~ = (-F on y_i, F on y_j, M_i / a, M_j / a).
      for (int g = 0; g < 2; ++g) {
        if (y[g] >= 0) out.force.block<3, 1>(y[g], m) += sign[g] * w.head<3>();
        if (t[g] >= 0) out.force.block<3, 1>(t[g], m) += w.segment<3>(3 + 3 * g) / a;
      }
    }
    // Stress against the grain unknowns: dr = dy_j - dy_i, q~ = a theta.
    for (int g = 0; g < 2; ++g) {
      for (int c = 0; c < 3; ++c) {
        const Vec3 e = Vec3::Unit(c);
        if (y[g] >= 0)
          out.stress.col(y[g] + c) +=
              sign[g] * (sym_dyad(J.block<3, 1>(0, c), r) + sym_dyad(F, e));
        if (t[g] >= 0)
          out.stress.col(t[g] + c) += sym_dyad(J.block<3, 1>(0, 3 + 3 * g + c), r) / a;
      }
    }
  }
  if (out.contacts) out.mean_k_normal /= out.contacts;
  return out;
}

Eigen::Matrix<double, 6, 1> stress_volume(const NetworkModel& model, const Packing& p) {
  Eigen::Matrix<double, 6, 1> s = Eigen::Matrix<double, 6, 1>::Zero();
  for (const NetworkModel::ContactBlock& b : model.contact_blocks(p)) s += sym_dyad(b.state.force, b.branch);
  return s;
}

}  // namespace granpack
