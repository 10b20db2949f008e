#pragma once
// The contact network of a packing as a nonlinear system for Newton's method: unknowns,
// residual (out-of-balance generalised forces) and its exact Jacobian (the stiffness).
//
// Unknowns, relative to the current configuration (re-referenced after every step):
//   y_k      displacement of active grain k, m           (3 per active grain; the pinned
//                                                         grain's are fixed: translations)
//   theta_k  rotation of active grain k, rad             (3 per active grain, mu > 0 only)
//   e_a      cell strain, x -> (1 + e) o (x + y), L_a -> (1 + e_a) L_a   (3)
// Residual: the generalised forces f = -dH/dq for mu = 0 (H = W_el + P Omega):
//   f_y,k = (1 + e) o F_k,  f_theta,k = M_k,  f_e,a = Omega (sigma_aa - P) / (1 + e_a),
// with F_k, M_k the net contact force and moment on k and sigma the static stress
// (eq. (5) without kinetic term: a quasistatic state has no velocities). The same
// definition serves mu > 0 (then f is no gradient and the stiffness is unsymmetric).
// Stiffness K = -df/dq at q = 0, i.e. the normal (K_N n n), geometric (-N/d P_n),
// tangential stick/slip (contact_linearization.hpp) and cell coupling terms.
//
// Scaling (units, and the conditioning of the linear solves): the solver works with
//   q~ = (y, a theta, L_a e_a)   (all lengths, m),   f~ = (f_y, f_theta / a, f_e,a / L_a)
// (all forces, N), K~ = -df~/dq~ = S^-1 K S^-1, which keeps K~ symmetric when K is.
//
// Friction is incremental (contact_linearization.hpp): begin_increment() freezes the
// history (T0, n0, h0, r0) of every touching contact and zeroes the grain rotations;
// statuses stay fixed until update_statuses(); commit() writes the tangential forces,
// normals and overlaps of the current state into packing.contacts, so that analyze and a
// following DEM run see the same forces.
#include <Eigen/Sparse>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "analysis/equilibrium.hpp"
#include "common/iteration_summary.hpp"
#include "contact/neighbor_list.hpp"
#include "contact/static_forces.hpp"
#include "model/packing.hpp"
#include "contact/contact_linearization.hpp"
#include "quasistatic/preconditioner_matrix.hpp"
#include "quasistatic/stiffness_pattern.hpp"

namespace granpack {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

class NetworkModel {
 public:
  // skin: neighbour-search skin, in mean diameters.
  NetworkModel(const Packing& packing, double pressure, double skin);

  void set_pressure(double pressure) { pressure_ = pressure; }
  // Return mapping at every evaluation (StatusRule::ReturnMapping) instead of fixed
  // statuses; the statuses found are stored, so update_statuses() then reports 0.
  void set_return_mapping(bool on) { status_rule_ = on ? StatusRule::ReturnMapping : StatusRule::Fixed; }
  double pressure() const { return pressure_; }
  // Contact geometry from the double-double positions (Packing::overlap; default) or from
  // the rounded ones (h to ~ulp(2R), a third cheaper): the minimisers, which stop far
  // above that floor and move plain doubles, use the latter.
  void set_precise_geometry(bool on) { precise_ = on; }
  bool frictional() const { return frictional_; }

  // Freezes the history at the current configuration (see above). Statuses: slip for
  // contacts whose stored force is on the Coulomb cone (|T| >= (1 - 1e-9) mu N).
  void begin_increment(const Packing& packing);

  // Unknowns: grains with active[k] != 0; `pinned` (an active grain) keeps its
  // translations fixed (removes the 3 translation modes). Inactive grains follow the
  // affine map of the cell.
  void set_active(const std::vector<char>& active, int pinned);
  const std::vector<char>& active() const { return active_; }
  int dofs() const { return n_dofs_; }
  // First dof of y_k / theta_k (-1 when fixed or absent), first cell dof (= dofs() - 3).
  int translation_dof(int k) const { return ydof_[k]; }
  int rotation_dof(int k) const { return tdof_[k]; }
  int cell_dof() const { return edof_; }

  // Contacts, residual f~ and (when asked) K~ at the current configuration.
  void evaluate(const Packing& packing, bool with_stiffness);
  const Eigen::VectorXd& residual() const { return residual_; }
  const SparseMatrix& stiffness() const { return stiffness_; }
  // mu > 0: the matrix whose symmetric part is the GMRES preconditioner of
  // bordered_solver.hpp (PreconditionerMatrix), assembled with the stiffness: set it before
  // the first evaluate(p, true) (a change takes effect at the next one).
  void set_preconditioner_matrix(PreconditionerMatrix kind) { pc_kind_ = kind; }
  const SparseMatrix& preconditioner_stiffness() const {
    return pc_kind_ != PreconditionerMatrix::Stiffness && frictional_ ? preconditioner_stiffness_
                                                                        : stiffness_;
  }
  // Residuals of the paper's criteria over all grains (velocities taken as zero), in
  // P a^2, P a^3 and relative stress; kinetic energy 0.
  const EquilibriumReport& report() const { return report_; }
  double mean_stress() const { return stress_.trace() / 3.0; }
  double mean_overlap() const { return mean_overlap_; }
  // Elastic energy W_el = sum_c (2/5) N_c h_c of the normal forces (Hertz), J.
  double elastic_energy() const { return elastic_energy_; }
  // Round-off floor of the force residual, P a^2: positions are double-double
  // (Packing::position_fine) and overlaps are formed without cancellation
  // (Packing::overlap), so each overlap is known to ~ulp(h) and each normal force to
  // dN = N (3/2 ulp(h)/h + 2 ulp(1)); mu > 0 adds dT = K_T eps (R_i + R_j) (the tangential
  // displacement is still a difference of two vectors of length ~2R). The floor is the
  // largest grain's sqrt(sum (dN + dT)^2) / (P a^2): a few 1e-16 for mu = 0, ~1e-11 at
  // 10 kPa with friction. (With plain double positions and h = R_i + R_j - |r| it was
  // (3/2) N ulp(L) / h: ~2e-10 at 10 kPa, n = 4000; docs/solvers.md.)
  double round_off_floor() const { return round_off_floor_; }
  int touching() const { return touching_; }
  int sliding() const { return sliding_; }
  // The current touching contacts as ContactForces rows (for find_backbone).
  ContactForces contact_forces() const;

  // q~ += scale * dq~ (sizes: dofs()). Rotations accumulate in the increment.
  void apply_step(Packing& packing, const Eigen::VectorXd& dq, double scale);
  // Affine strain of every grain and of the cell: x -> (1 + e) o x, L -> (1 + e) o L.
  void apply_affine(Packing& packing, const Vec3& strain);
  // Affine predictor of a pressure change: evaluates the current mean stress P_c and
  // mean overlap h, then strains isotropically by -dh/a with dh = h ((P/P_c)^(2/3) - 1)
  // (Hertz: the mean overlap scales as P^(2/3)). Nothing when no contact carries load.
  void predict_pressure(Packing& packing, double pressure);
  // Snapshot of what apply_step changes (line search). Restoring also forgets contacts
  // that closed after the snapshot: a rejected trial step must not fix their r0.
  struct Snapshot {
    std::vector<Vec3> position, position_fine, rotation;
    Vec3 length, length_fine;
    std::size_t starts = 0;
  };
  void save(const Packing& packing, Snapshot& s) const;
  void restore(Packing& packing, const Snapshot& s);

  // Moves grain k, which must not be active, out of contact with its neighbours (a
  // rattler carries no force). Returns false, with the grain where it was, if it could
  // not be freed.
  bool free_grain(Packing& packing, int k, double margin);

  // Return mapping between passes: stick -> slip where |T_tr| > mu N, slip -> stick where
  // |T_tr| < mu N. Uses the last evaluate(). Returns the number of changes.
  int update_statuses();
  // Over the last evaluate(): min |T_tr| / (mu N) of slip contacts, max of stick ones.
  void status_margins(double& slip_min, double& stick_max) const;

  // The grain with the largest force (or, `moment`, moment) residual component in the last
  // evaluate(), for the trace: where a stalled run is stuck. Contacts: touching ones;
  // sliding: of them, on the slip branch; -1 grain when there is none.
  using WorstGrain = granpack::WorstGrain;  // common/iteration_summary.hpp
  WorstGrain worst_grain(bool moment) const;

  // Writes the history of the current state into packing.contacts (rows sorted by
  // (i, j)), zeroes velocities and the strain rate, folds positions into the cell.
  void commit(Packing& packing);

  // One touching contact of the last evaluate(): grains, branch r = x_j - x_i (m), its
  // state and the 9x9 Jacobian of contact_linearization.hpp (for the strain columns of
  // the elastic moduli, moduli/strain_columns.hpp).
  struct ContactBlock {
    int i = -1, j = -1;
    Vec3 branch = Vec3::Zero();
    ContactState state;
    ContactJacobian jacobian = ContactJacobian::Zero();
  };
  std::vector<ContactBlock> contact_blocks(const Packing& packing) const;
  // Every contact of the current increment on one status (Stick: the elastic response
  // of paper III; Slip: at the Coulomb limit), loading branch; takes effect at the next
  // evaluate(). No effect for mu = 0.
  void set_statuses(SlipStatus status);

 private:
  void rebuild_if_needed(const Packing& packing);
  IncrementStart& start_of(int i, int j, const Vec3& r, const Vec3& n);

  // The steps of evaluate(): sums and assembly target, then per candidate pair c its
  // contact (false: not touching; r its branch vector), its loads and its stiffness block,
  // then residual and the cell's stiffness terms.
  struct Evaluation;
  using LocalMatrix = Eigen::Matrix<double, 15, 15>;  // d(generalised forces)/d(local unknowns)
  Evaluation begin_evaluation(const Packing& packing, bool with_stiffness);
  bool evaluate_pair(const Packing& packing, std::size_t c, ContactJacobian* jac, Vec3& r);
  void add_pair_loads(const Packing& packing, std::size_t c, const Vec3& r, Evaluation& ev);
  void add_pair_stiffness(const Packing& packing, std::size_t c, const Vec3& r,
                          ContactJacobian& jac, Evaluation& ev);
  // 2/3 (the secant N/h) for a contact that opens, else 1.
  double opening_secant_scale(std::size_t c) const;
  template <class Add>
  void write_local_block(std::size_t c, const LocalMatrix& D, const Evaluation& ev,
                         Add&& add) const;
  void finish_loads(const Packing& packing, const Evaluation& ev);
  void finish_stiffness(const Packing& packing, const Evaluation& ev);

  double pressure_;
  double skin_;           // m
  double diameter_;       // mean diameter a, m
  double max_radius_;
  bool frictional_;
  bool precise_ = true;
  PairParams law_;  // the material's constants; eff_radius set per contact
  StatusRule status_rule_ = StatusRule::Fixed;

  NeighborList list_;
  std::vector<Vec3> build_position_;
  Vec3 build_length_;
  std::vector<int> adj_start_, adj_;  // candidate pairs of each grain (CSR, pair indices)

  std::unordered_map<std::uint64_t, int> start_index_;
  std::vector<IncrementStart> starts_;
  std::vector<std::uint64_t> start_keys_;
  std::vector<Vec3> rotation_;  // Theta_k since the increment start, rad

  std::vector<char> active_;
  std::vector<int> ydof_, tdof_;  // first dof of y_k / theta_k, -1 when fixed
  int edof_ = 0;
  int n_dofs_ = 0;

  // per candidate pair, last evaluation
  std::vector<ContactState> state_;
  std::vector<int> pair_start_;  // index into starts_ (-1: not touching)
  std::vector<Vec3> force_, moment_;
  Mat3 stress_ = Mat3::Zero();
  Eigen::VectorXd residual_;
  SparseMatrix stiffness_;  // values written in place into pattern_'s structure
  PreconditionerMatrix pc_kind_ = PreconditionerMatrix::Stiffness;
  SparseMatrix preconditioner_stiffness_;  // K~ -+ slip_terms_ (same structure)
  bool preconditioner_pattern_stale_ = true;  // pattern_ rebuilt since the structure was copied
  std::vector<std::pair<int, double>> slip_terms_;  // (stored entry of K~, value)
  StiffnessPattern pattern_;
  bool pattern_valid_ = false;  // false after set_active() and a neighbour-list rebuild
  std::vector<int> first_, size_;  // per grain: first unknown and count (0, 3 or 6)
  std::vector<double> opening_h_;  // per candidate pair: h at the last stiffness evaluation, m
  EquilibriumReport report_;
  double mean_overlap_ = 0.0;
  double elastic_energy_ = 0.0;
  double round_off_floor_ = 0.0;
  std::vector<double> floor_sq_;  // per grain, sum of dN^2
  int touching_ = 0, sliding_ = 0;
};

}  // namespace granpack
