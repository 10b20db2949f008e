#include "moduli/elastic_moduli.hpp"

#include <chrono>
#include <cstdio>

#include "model/errors.hpp"
#include "moduli/stability.hpp"
#include "moduli/strain_columns.hpp"
#include "quasistatic/backbone_stiffness.hpp"
#include "quasistatic/network_model.hpp"
#include "quasistatic/sparse_solver.hpp"
#include "quasistatic/unknowns.hpp"

namespace granpack {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Matrix6 volume_change(const Eigen::Matrix<double, 6, 1>& sigma) {
  Matrix6 t = Matrix6::Zero();  // sigma_m delta_n: d Omega / Omega = tr(d eps), Pa
  for (int n = 0; n < 3; ++n) t.col(n) = sigma;
  return t;
}

}  // namespace

int set_backbone_unknowns(NetworkModel& model, Packing& q, double threshold) {
  model.evaluate(q, false);
  // The layer's rule (quasistatic/unknowns.hpp, as prepare_backbone): every rattler of the
  // count left out, loaded or not; here they are also moved out of contact.
  Unknowns u = select_unknowns(model.contact_forces(), q.size(), q.material.friction, threshold,
                               1e300);
  if (u.pinned < 0) return -1;
  // Unlike free_rattlers (Newton's), a caged rattler that cannot be pushed free stays out
  // of the unknowns: made an unknown again, its few weak contacts would be a floppy mode of
  // K~ (seen on a DEM-made D state at n = 4000); left out, it moves affinely with the cell.
  const double margin = 1e-6 * std::max(model.mean_overlap(), 1e-12 * q.mean_diameter());
  for (int k = 0; k < q.size(); ++k)
    if (!u.active[k] && u.degree[k] > 0) model.free_grain(q, k, margin);
  model.set_active(u.active, u.pinned);
  return u.rattlers;
}

int stiffen_trivial_mechanisms(const NetworkModel& model, const Packing& q, double stiffness,
                               Eigen::SparseMatrix<double>& K) {
  if (!model.frictional()) return 0;
  const int n = q.size();
  std::vector<int> count(n, 0);
  std::vector<Vec3> point(2 * n, Vec3::Zero());  // contact points relative to the centre, m
  for (const NetworkModel::ContactBlock& b : model.contact_blocks(q)) {
    const Vec3& nrm = b.state.normal;  // i -> j
    const int g[2] = {b.i, b.j};
    const Vec3 c[2] = {(q.radius[b.i] - 0.5 * b.state.overlap) * nrm, -(q.radius[b.j] - 0.5 * b.state.overlap) * nrm};
    for (int s = 0; s < 2; ++s)
      if (++count[g[s]] <= 2) point[2 * g[s] + count[g[s]] - 1] = c[s];
  }
  const double a = q.mean_diameter();
  int found = 0;
  for (int k = 0; k < n; ++k) {
    const int y = model.translation_dof(k), t = model.rotation_dof(k);
    if (count[k] != 2 || y < 0 || t < 0) continue;
    const Vec3 line = point[2 * k + 1] - point[2 * k];
    if (line.norm() <= 1e-9 * a) continue;
    const Vec3 u = line.normalized();
    Eigen::Matrix<double, 6, 1> v;
    v << u.cross(-point[2 * k]), a * u;  // centre moves by u x (0 - c1); q~ = a theta
    v.normalize();
    const int dof[6] = {y, y + 1, y + 2, t, t + 1, t + 2};
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) K.coeffRef(dof[r], dof[c]) += stiffness * v[r] * v[c];
    ++found;
  }
  return found;
}

double isotropic_bulk(const Matrix6& C) {
  const Matrix6 S = 0.5 * (C + C.transpose());
  return (S(0, 0) + S(1, 1) + S(2, 2) + 2.0 * (S(0, 1) + S(0, 2) + S(1, 2))) / 9.0;
}

double isotropic_shear(const Matrix6& C) {
  const Matrix6 S = 0.5 * (C + C.transpose());
  return ((S(0, 0) + S(1, 1) + S(2, 2)) - (S(0, 1) + S(0, 2) + S(1, 2)) +
          3.0 * (S(3, 3) + S(4, 4) + S(5, 5))) / 15.0;
}

namespace {

// C = -(A + G K~^-1 Xi) / Omega + sigma delta (elastic_moduli.hpp): one factorisation of
// K~, six solves. False (m.message set) when K~ cannot be factorised.
bool condense(const Eigen::SparseMatrix<double>& K, bool symmetric, const StrainColumns& sc,
              double volume, ElasticModuli& m) {
  auto t0 = std::chrono::steady_clock::now();
  SparseSolver solver(LinearSolverKind::Auto);
  const bool factorised = K.rows() == 0 || solver.factorize(K, symmetric);
  m.factorization_seconds = seconds_since(t0);
  if (!factorised) {
    m.message = "not rigid: the backbone stiffness (" + std::to_string(K.rows()) +
                " unknowns, one grain pinned) is singular or not positive definite: floppy "
                "or unstable modes";
    return false;
  }
  t0 = std::chrono::steady_clock::now();
  Matrix6 relaxed = Matrix6::Zero();
  for (int c = 0; c < 6 && K.rows() > 0; ++c) {
    Eigen::VectorXd x;
    if (!solver.solve(sc.force.col(c), x)) {
      m.message = "not rigid: the solve of strain column " + std::to_string(c) + " failed";
      return false;
    }
    relaxed.col(c) = sc.stress * x;  // G K~^-1 Xi, J
  }
  m.stiffness = -(sc.affine + relaxed) / volume + volume_change(m.stress);
  m.solve_seconds = seconds_since(t0);
  return true;
}

// Stability certificate (stability.hpp); rigid iff positive definite with the lowest
// eigenvalue above eigen_tolerance <K_N>.
void certify(const Eigen::SparseMatrix<double>& K, const ModuliOptions& o, bool condensed,
             ElasticModuli& m) {
  const auto t0 = std::chrono::steady_clock::now();
  const StabilityCertificate cert = stability_certificate(K, o.eigenvalues);
  m.eigen_seconds = seconds_since(t0);
  m.positive_definite = cert.positive_definite;
  m.eigenvalues = cert.eigenvalues;
  const double floor = o.eigen_tolerance * m.mean_contact_stiffness;
  const bool low = !m.eigenvalues.empty() && m.eigenvalues.front() <= floor;
  m.rigid = condensed && K.rows() > 0 && m.positive_definite && !low;
  if (m.rigid || !condensed) return;
  const std::string lowest = m.eigenvalues.empty()
                                 ? std::string("unknown")
                                 : format_number(m.eigenvalues.front() / m.mean_contact_stiffness);
  m.message = "not rigid: the backbone stiffness is not positive definite (lowest eigenvalue " +
              lowest + " <K_N>): floppy or unstable modes";
}

}  // namespace

ElasticModuli elastic_moduli(const Packing& packing, const ModuliOptions& o) {
  o.validate();
  ElasticModuli m;
  const auto t0 = std::chrono::steady_clock::now();
  Packing q = packing;  // rattlers are moved out of contact in this copy
  if (o.contacts == ContactTreatment::Frictionless) q.material.friction = 0.0;
  NetworkModel model(q, packing.pressure > 0.0 ? packing.pressure : 1.0, o.skin);
  model.begin_increment(q);
  if (o.contacts == ContactTreatment::Stick) model.set_statuses(SlipStatus::Stick);
  if (!(packing.pressure > 0.0)) {
    model.evaluate(q, false);
    model.set_pressure(model.mean_stress());
  }
  m.rattlers = set_backbone_unknowns(model, q, o.rattler_threshold);
  if (m.rattlers < 0) {
    m.rattlers = q.size();
    m.message = "not rigid: no backbone (every grain is a rattler: a loose cluster)";
    return m;
  }
  model.evaluate(q, true);  // the one assembly of K~ (the quasistatic layer's)
  const BackboneStiffness backbone = backbone_stiffness(model, q, m.rattlers);
  m.residual = model.report();
  m.contacts = model.touching();
  const StrainColumns sc = strain_columns(model, q);
  const double volume = q.cell.volume();
  m.stress = sc.stress_volume / volume;
  m.mean_contact_stiffness = sc.mean_k_normal;
  m.affine = -sc.affine / volume + volume_change(m.stress);
  m.unknowns = backbone.cell_dof;
  SparseMatrix K = backbone.grain_block();  // K_gg: the cell held fixed
  m.trivial_mechanisms = stiffen_trivial_mechanisms(model, q, sc.mean_k_normal, K);
  m.assembly_seconds = seconds_since(t0);
  const bool condensed = condense(K, backbone.symmetric, sc, volume, m);
  certify(K, o, condensed, m);
  if (m.rigid) {
    m.bulk = isotropic_bulk(m.stiffness);
    m.shear = isotropic_shear(m.stiffness);
  }
  m.bulk_voigt = isotropic_bulk(m.affine);
  m.shear_voigt = isotropic_shear(m.affine);
  return m;
}

std::string not_in_equilibrium_warning(const EquilibriumReport& r) {
  constexpr double eps = 1e-4;
  if (r.max_force_residual < eps && r.max_moment_residual < eps && r.stress_error < eps) return "";
  char text[400];
  std::snprintf(text, sizeof text,
                "the state is not in equilibrium (force residual %.3g P a^2, moment residual "
                "%.3g P a^3, stress error %.3g; criterion %.0e): the tensor is the tangent at a "
                "state that is not balanced (relax it first)",
                r.max_force_residual, r.max_moment_residual, r.stress_error, eps);
  return text;
}

}  // namespace granpack
