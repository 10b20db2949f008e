#include "quasistatic/network_model.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "contact/hertz_mindlin.hpp"
#include "contact/tangential_history.hpp"
#include "model/fine_position.hpp"

namespace granpack {

NetworkModel::NetworkModel(const Packing& p, double pressure, double skin)
    : pressure_(pressure) {
  diameter_ = p.mean_diameter();
  skin_ = skin * diameter_;
  max_radius_ = p.size() ? *std::max_element(p.radius.begin(), p.radius.end()) : 0.0;
  frictional_ = p.material.friction > 0.0;
  law_ = PairParams::of_material(p.material);
  rotation_.assign(p.size(), Vec3::Zero());
  force_.assign(p.size(), Vec3::Zero());
  moment_.assign(p.size(), Vec3::Zero());
  std::vector<char> all(p.size(), 1);
  set_active(all, p.size() ? 0 : -1);
}

void NetworkModel::rebuild_if_needed(const Packing& p) {
  const int n = p.size();
  bool rebuild = static_cast<int>(build_position_.size()) != n;
  if (!rebuild) {
    const Vec3 g = p.cell.length.cwiseQuotient(build_length_);
    const double strain = (g - Vec3::Ones()).cwiseAbs().maxCoeff();
    double disp2 = 0.0;
    for (int k = 0; k < n; ++k)
      disp2 = std::max(disp2, (p.position[k] - build_position_[k].cwiseProduct(g)).squaredNorm());
    rebuild = 2.0 * std::sqrt(disp2) + (2.0 * max_radius_ + skin_) * strain >= skin_;
  }
  if (!rebuild) return;
  list_.build(p.position, p.radius, p.cell, skin_);
  pattern_valid_ = false;
  opening_h_.assign(list_.size(), 0.0);  // pair indices changed
  build_position_ = p.position;
  build_length_ = p.cell.length;
  const std::size_t m = list_.size();
  state_.assign(m, ContactState{});
  pair_start_.assign(m, -1);
  adj_start_.assign(n + 1, 0);
  for (std::size_t c = 0; c < m; ++c) {
    ++adj_start_[list_.first()[c] + 1];
    ++adj_start_[list_.second()[c] + 1];
  }
  for (int k = 0; k < n; ++k) adj_start_[k + 1] += adj_start_[k];
  adj_.assign(2 * m, 0);
  std::vector<int> fill(adj_start_.begin(), adj_start_.end() - 1);
  for (std::size_t c = 0; c < m; ++c) {
    adj_[fill[list_.first()[c]]++] = static_cast<int>(c);
    adj_[fill[list_.second()[c]]++] = static_cast<int>(c);
  }
}

IncrementStart& NetworkModel::start_of(int i, int j, const Vec3& r, const Vec3& n) {
  const auto key = ContactStore::key(i, j);
  auto it = start_index_.find(key);
  if (it != start_index_.end()) return starts_[it->second];
  IncrementStart s;  // a contact closing during the increment: no force history yet
  s.n0 = n;
  s.r0 = r;
  start_index_.emplace(key, static_cast<int>(starts_.size()));
  starts_.push_back(s);
  start_keys_.push_back(key);
  return starts_.back();
}

void NetworkModel::begin_increment(const Packing& p) {
  starts_.clear();
  start_keys_.clear();
  start_index_.clear();
  std::fill(rotation_.begin(), rotation_.end(), Vec3::Zero());
  build_position_.clear();
  rebuild_if_needed(p);
  const TangentialHistory history(p.contacts);
  for (std::size_t c = 0; c < list_.size(); ++c) {
    const int a = list_.first()[c], b = list_.second()[c];
    Vec3 r;
    const double h = p.overlap(a, b, r);
    const double d = r.norm();
    if (h <= 0.0 || d == 0.0) continue;
    const Vec3 n = r / d;
    IncrementStart s;
    s.n0 = n;
    s.r0 = r;
    s.h0 = h;
    if (frictional_) {
      // The same rule as compute_static_forces: the increment starts from the forces
      // `analyze` sees.
      s.t0 = history.rotated(a, b, n);
      const double limit =
          law_.friction * hertz_normal_force(law_.modulus, effective_radius(p.radius[a], p.radius[b]), h);
      if (s.t0.norm() >= (1.0 - 1e-9) * limit) s.status = SlipStatus::Slip;
    }
    start_index_.emplace(ContactStore::key(a, b), static_cast<int>(starts_.size()));
    starts_.push_back(s);
    start_keys_.push_back(ContactStore::key(a, b));
  }
}

void NetworkModel::set_active(const std::vector<char>& active, int pinned) {
  const int n = static_cast<int>(active.size());
  active_ = active;
  ydof_.assign(n, -1);
  tdof_.assign(n, -1);
  int next = 0;
  for (int k = 0; k < n; ++k) {
    if (!active_[k]) continue;
    if (k != pinned) {
      ydof_[k] = next;
      next += 3;
    }
    if (frictional_) {
      tdof_[k] = next;
      next += 3;
    }
  }
  edof_ = next;
  n_dofs_ = next + 3;
  first_.assign(n, -1);
  size_.assign(n, 0);
  for (int k = 0; k < n; ++k) {
    first_[k] = ydof_[k] >= 0 ? ydof_[k] : tdof_[k];
    size_[k] = (ydof_[k] >= 0 ? 3 : 0) + (tdof_[k] >= 0 ? 3 : 0);
  }
  pattern_valid_ = false;
}

namespace {

// d(generalised forces)/d(local unknowns) of one contact, local unknowns [y_i, y_j,
// theta_i, theta_j, e], rows y_i (-F), y_j (F), theta_i (M_i), theta_j (M_j), e_a (F_a r_a):
// from J = d[F, M_i, M_j] / d[r, theta_i, theta_j] with dr = dy_j - dy_i + diag(r) de.
using LocalMatrix = Eigen::Matrix<double, 15, 15>;
void generalise(const ContactJacobian& J, const Vec3& r, LocalMatrix& D) {
  Eigen::Matrix<double, 9, 15> G;
  const auto Jr = J.block<9, 3>(0, 0);
  G.block<9, 3>(0, 0) = -Jr;
  G.block<9, 3>(0, 3) = Jr;
  G.block<9, 3>(0, 6) = J.block<9, 3>(0, 3);
  G.block<9, 3>(0, 9) = J.block<9, 3>(0, 6);
  G.block<9, 3>(0, 12) = Jr * r.asDiagonal();
  D.block<3, 15>(0, 0) = -G.topRows<3>();
  D.block<3, 15>(3, 0) = G.topRows<3>();
  D.block<3, 15>(6, 0) = G.middleRows<3>(3);
  D.block<3, 15>(9, 0) = G.bottomRows<3>();
  D.block<3, 15>(12, 0) = r.asDiagonal() * G.topRows<3>();
}

}  // namespace

// What one evaluate() sums over the contacts, and where its stiffness goes.
struct NetworkModel::Evaluation {
  Mat3 s = Mat3::Zero();  // sum F r^T, N m
  double hsum = 0.0;
  double energy = 0.0, energy_err = 0.0;  // W_el, compensated (TwoSum)
  // Stiffness: written into the pattern of the last contact set; a contact that opened or
  // closed since (the pattern's touching flags differ) means a new pattern and a second
  // pass (rare: the contact set of a Newton iteration is mostly that of the last one).
  bool with_stiffness = false;
  bool pattern_ok = false;
  // Preconditioner matrix (PreconditionerMatrix): the sliding contacts' terms are
  // collected as (entry of K~'s pattern, value) pairs (slip_terms_) and subtracted from or
  // added to a copy of K~ at the end.
  bool pc_terms = false;
  double* kval = nullptr;
  const int* kouter = nullptr;
  double scale[15];  // S^-1 of the local unknowns (K~ = S^-1 K S^-1)
};

void NetworkModel::evaluate(const Packing& p, bool with_stiffness) {
  rebuild_if_needed(p);
  Evaluation ev = begin_evaluation(p, with_stiffness);
  ContactJacobian J;
  for (std::size_t c = 0; c < list_.size(); ++c) {
    Vec3 r;
    if (!evaluate_pair(p, c, with_stiffness ? &J : nullptr, r)) continue;
    add_pair_loads(p, c, r, ev);
    if (with_stiffness) add_pair_stiffness(p, c, r, J, ev);
  }
  finish_loads(p, ev);
  if (with_stiffness && !ev.pattern_ok) {
    std::vector<char> touching(list_.size());
    for (std::size_t c = 0; c < list_.size(); ++c) touching[c] = state_[c].touching;
    pattern_.build(first_, size_, n_dofs_, list_.first(), list_.second(), touching, stiffness_);
    pattern_valid_ = true;
    preconditioner_pattern_stale_ = true;
    evaluate(p, true);  // the same configuration: the same contacts, now in the pattern
    return;
  }
  if (with_stiffness) finish_stiffness(p, ev);
  EquilibriumCriteria crit;
  report_ = check_equilibrium(p, force_, moment_, stress_, pressure_, crit);
  report_.kinetic_energy = 0.0;
}

NetworkModel::Evaluation NetworkModel::begin_evaluation(const Packing& p, bool with_stiffness) {
  std::fill(force_.begin(), force_.end(), Vec3::Zero());
  std::fill(moment_.begin(), moment_.end(), Vec3::Zero());
  touching_ = sliding_ = 0;
  // Round-off floor: every overlap is known to ~ulp(h) (Packing::overlap, from double-double
  // positions) and every force sum to a few ulp: dN ~ N (3/2 ulp(h)/h + 2 eps) (+ dT, below).
  floor_sq_.assign(p.size(), 0.0);
  Evaluation ev;
  ev.with_stiffness = with_stiffness;
  ev.pattern_ok = with_stiffness && pattern_valid_ && stiffness_.rows() == n_dofs_;
  ev.pc_terms = ev.pattern_ok && pc_kind_ != PreconditionerMatrix::Stiffness && frictional_;
  if (ev.pattern_ok) {
    ev.kval = stiffness_.valuePtr();
    ev.kouter = stiffness_.outerIndexPtr();
    std::fill(ev.kval, ev.kval + stiffness_.nonZeros(), 0.0);
    if (ev.pc_terms) slip_terms_.clear();
  }
  const Vec3 inv_len = p.cell.length.cwiseInverse();
  for (int q = 0; q < 3; ++q) ev.scale[q] = ev.scale[3 + q] = 1.0;
  for (int q = 6; q < 12; ++q) ev.scale[q] = 1.0 / diameter_;
  for (int q = 0; q < 3; ++q) ev.scale[12 + q] = inv_len[q];
  return ev;
}

bool NetworkModel::evaluate_pair(const Packing& p, std::size_t c, ContactJacobian* J, Vec3& r) {
  const int i = list_.first()[c], j = list_.second()[c];
  const double rs = p.radius[i] + p.radius[j];
  // Cheap rejection of the pairs apart on the rounded positions (their error ~ulp(L)
  // is far inside the 1e-9 margin); the double-double geometry only for the others.
  r = p.cell.minimum_image(p.position[j] - p.position[i]);
  if (r.squaredNorm() >= rs * rs * (1.0 + 1e-9)) {
    state_[c].touching = false;
    pair_start_[c] = -1;
    return false;
  }
  const double h = precise_ ? p.overlap(i, j, r) : rs - r.norm();
  const double d2 = r.squaredNorm();
  if (h <= 0.0 || d2 == 0.0) {
    state_[c].touching = false;
    pair_start_[c] = -1;
    return false;
  }
  // The pair's increment start, found once (hash lookup) and then kept by index.
  IncrementStart& st =
      pair_start_[c] >= 0 ? starts_[pair_start_[c]] : start_of(i, j, r, r / std::sqrt(d2));
  pair_start_[c] = static_cast<int>(&st - starts_.data());
  law_.eff_radius = effective_radius(p.radius[i], p.radius[j]);
  const ContactState& cs = state_[c] = evaluate_contact(
      law_, p.radius[i], p.radius[j], r, h, rotation_[i], rotation_[j], st, status_rule_, J);
  if (!cs.touching) {
    pair_start_[c] = -1;
    return false;
  }
  ++touching_;
  if (status_rule_ == StatusRule::ReturnMapping) {
    st.status = cs.sliding ? SlipStatus::Slip : SlipStatus::Stick;
    st.unloading = cs.unloading;
  }
  if (frictional_ && st.status == SlipStatus::Slip) ++sliding_;
  return true;
}

void NetworkModel::add_pair_loads(const Packing& p, std::size_t c, const Vec3& r, Evaluation& ev) {
  const int i = list_.first()[c], j = list_.second()[c];
  const ContactState& cs = state_[c];
  ev.hsum += cs.overlap;
  const double h_ulp = std::nextafter(cs.overlap, INFINITY) - cs.overlap;
  double dn = cs.normal_force * (1.5 * h_ulp / cs.overlap + 2.0 * DBL_EPSILON);
  // mu > 0: the elastic tangential displacement is formed from r and r0 (both ~2R) and
  // carries eps 2R: dT ~ K_T eps (R_i + R_j), the floor of friction (~1e-11 P a^2 at
  // 10 kPa, where K_T 2R / N ~ a / h).
  if (frictional_)
    dn += law_.tangential_ratio * cs.k_normal * DBL_EPSILON * (p.radius[i] + p.radius[j]);
  floor_sq_[i] += dn * dn;
  floor_sq_[j] += dn * dn;
  // Compensated (TwoSum) so that the minimisers' line searches see changes of W_el
  // down to ulp(W_el), not the rounding of thousands of terms.
  double sum, err;
  fine::two_sum(ev.energy, 0.4 * cs.normal_force * cs.overlap, sum, err);
  ev.energy = sum;
  ev.energy_err += err;
  force_[j] += cs.force;
  force_[i] -= cs.force;
  moment_[i] += cs.moment_i;
  moment_[j] += cs.moment_j;
  ev.s += stress_share(cs.force, r);
}

void NetworkModel::add_pair_stiffness(const Packing& p, std::size_t c, const Vec3& r,
                                      ContactJacobian& J, Evaluation& ev) {
  const int i = list_.first()[c], j = list_.second()[c];
  if (!ev.pattern_ok || !pattern_.touching()[c]) {
    ev.pattern_ok = false;  // the contact set changed: new pattern, second pass
    return;
  }
  const ContactState& cs = state_[c];
  const double jac_scale = opening_secant_scale(c);
  if (jac_scale != 1.0) J *= jac_scale;
  LocalMatrix D;
  generalise(J, r, D);
  for (int q = 0; q < 3; ++q) {  // + F_a dr_a / d(y_i, y_j, e_a)
    D(12 + q, q) -= cs.force[q];
    D(12 + q, 3 + q) += cs.force[q];
    D(12 + q, 12 + q) += cs.force[q] * r[q];
  }
  write_local_block(c, D, ev, [&ev](int pos, double x) { ev.kval[pos] += x; });
  if (ev.pc_terms && cs.sliding && cs.trial.squaredNorm() > 0.0) {
    // w: d[F, M_i, M_j] of a unit tangential force along t^ (moments -a n x t^);
    // SlipFree: the dropped mu dN t^ is J = -mu K_N w [n^T, 0, 0];
    // Completed: a spring (mu/2)^2 K_N along t^ at the contact point, J = -k w w^T (the
    // displacement of j's contact point relative to i's along t^ is w . [dr, dth_i, dth_j]).
    const Vec3 that = cs.trial.normalized();
    const Vec3 nxt = cs.normal.cross(that);
    Eigen::Matrix<double, 9, 1> w;
    w << that, -contact_arm(p.radius[i], cs.overlap) * nxt, -contact_arm(p.radius[j], cs.overlap) * nxt;
    const double mk = law_.friction * cs.k_normal * jac_scale;
    ContactJacobian Jslip;
    if (pc_kind_ == PreconditionerMatrix::SlipFree) {
      Jslip.setZero();
      Jslip.leftCols<3>() = -mk * w * cs.normal.transpose();
    } else {
      Jslip = (-0.25 * law_.friction * mk) * w * w.transpose();
    }
    generalise(Jslip, r, D);
    write_local_block(c, D, ev, [this](int pos, double x) { slip_terms_.emplace_back(pos, x); });
  }
}

double NetworkModel::opening_secant_scale(std::size_t c) const {
  // A contact that opens: Newton on N ~ h^(3/2) -> 0 with the tangent K_N = (3/2) N / h
  // goes to h / 3 per iteration (a root of multiplicity 3/2: linear convergence, ratio
  // 1/3 in h; A, n = 4000, 10 -> 31.6 MPa: 12 iterations, 9 with the secant, one contact
  // holding the residual). The secant N / h = (2/3) K_N predicts h -> 0 in one step.
  // Used where h fell below half its value at the last stiffness evaluation and below
  // half its increment start (any h, for a contact that was open at the start: h0 = 0,
  // closed during the increment): a quasi-Newton stiffness for that contact only (a
  // contact that stays closed then converges linearly, the line search guarding the step).
  const double h = state_[c].overlap;
  const double h0 = starts_[pair_start_[c]].h0;
  const double h_prev = c < opening_h_.size() ? opening_h_[c] : 0.0;
  const bool below_start = h0 <= 0.0 || h < 0.5 * h0;
  const bool opening = h_prev > 0.0 && h < 0.5 * h_prev && below_start;
  return opening ? 2.0 / 3.0 : 1.0;
}

template <class Add>
void NetworkModel::write_local_block(std::size_t c, const LocalMatrix& D, const Evaluation& ev,
                                     Add&& add) const {
  const int i = list_.first()[c], j = list_.second()[c];
  int idx[15];  // the unknown of each local one (-1: fixed)
  for (int q = 0; q < 3; ++q) {
    idx[q] = ydof_[i] < 0 ? -1 : ydof_[i] + q;
    idx[3 + q] = ydof_[j] < 0 ? -1 : ydof_[j] + q;
    idx[6 + q] = tdof_[i] < 0 ? -1 : tdof_[i] + q;
    idx[9 + q] = tdof_[j] < 0 ? -1 : tdof_[j] + q;
    idx[12 + q] = edof_ + q;
  }
  const int nloc = frictional_ ? 15 : 9;  // mu = 0: [y_i, y_j, e] only
  auto local = [&](int q) { return frictional_ || q < 6 ? q : q + 6; };
  // Owner of a local unknown: 0 grain i, 1 grain j (i when i == j: a self-image), 2 cell.
  const int gj = i == j ? 0 : 1;
  const int owner[15] = {0, 0, 0, gj, gj, gj, 0, 0, 0, gj, gj, gj, 2, 2, 2};
  const int grain[2] = {i, j};
  const auto& off = pattern_.pair_offsets(c);
  // add(pos, x) for each entry x of -S^-1 D S^-1 (K~ = -df~/dq~), pos its place in K~.
  for (int lc = 0; lc < nloc; ++lc) {
    const int col = local(lc);
    if (idx[col] < 0) continue;
    const int base = ev.kouter[idx[col]], gc = owner[col];
    const int cell_rows = gc == 2 ? 0 : base + pattern_.cell_row_offset(grain[gc]) - edof_;
    for (int lr = 0; lr < nloc; ++lr) {
      const int row = local(lr);
      if (idx[row] < 0) continue;
      const double v = D(row, col);
      if (v == 0.0) continue;
      const int gr = owner[row];
      int pos;
      if (gc == 2)
        pos = base + idx[row];  // dense cell column
      else if (gr == 2)
        pos = cell_rows + idx[row];
      else
        pos = base + off[2 * gc + gr] + idx[row] - first_[grain[gr]];
      add(pos, -v * ev.scale[row] * ev.scale[col]);
    }
  }
}

void NetworkModel::finish_loads(const Packing& p, const Evaluation& ev) {
  const int n = p.size();
  const double vol = p.cell.volume();
  stress_ = 0.5 * (ev.s + ev.s.transpose()) / vol;
  mean_overlap_ = touching_ ? ev.hsum / touching_ : 0.0;
  elastic_energy_ = ev.energy + ev.energy_err;
  round_off_floor_ = n ? std::sqrt(*std::max_element(floor_sq_.begin(), floor_sq_.end())) /
                             (pressure_ * diameter_ * diameter_)
                       : 0.0;
  residual_.setZero(n_dofs_);
  for (int k = 0; k < n; ++k) {
    if (ydof_[k] >= 0) residual_.segment<3>(ydof_[k]) = force_[k];
    if (tdof_[k] >= 0) residual_.segment<3>(tdof_[k]) = moment_[k] / diameter_;
  }
  for (int q = 0; q < 3; ++q)  // Omega (sigma_aa - P) / L_a, N
    residual_[edof_ + q] = vol * (stress_(q, q) - pressure_) * ev.scale[12 + q];
}

void NetworkModel::finish_stiffness(const Packing& p, const Evaluation& ev) {
  opening_h_.resize(list_.size());
  for (std::size_t c = 0; c < list_.size(); ++c) opening_h_[c] = state_[c].touching ? state_[c].overlap : 0.0;
  // d[(1 + e) o F_k]/de at e = 0, and d[Omega (sigma_aa - P) / (1 + e_a)]/de beyond the
  // contact terms: -P Omega (every b) - Omega (sigma_aa - P) (b = a).
  const double vol = p.cell.volume();
  const double* inv_len = ev.scale + 12;
  double* kval = ev.kval;
  const int* kouter = ev.kouter;
  for (int k = 0; k < p.size(); ++k) {
    if (ydof_[k] < 0) continue;
    for (int q = 0; q < 3; ++q) kval[kouter[edof_ + q] + ydof_[k] + q] -= force_[k][q] * inv_len[q];
  }
  for (int q = 0; q < 3; ++q) {
    const double fe = vol * (stress_(q, q) - pressure_);  // Omega (sigma_aa - P), N m
    for (int b = 0; b < 3; ++b)
      kval[kouter[edof_ + b] + edof_ + q] +=
          (pressure_ * vol + (q == b ? fe : 0.0)) * inv_len[q] * inv_len[b];
  }
  if (ev.pc_terms) {
    // Same structure as K: assigned once per pattern, then only the values are copied.
    if (preconditioner_pattern_stale_) preconditioner_stiffness_ = stiffness_;
    preconditioner_pattern_stale_ = false;
    double* pv = preconditioner_stiffness_.valuePtr();
    const double sign = pc_kind_ == PreconditionerMatrix::SlipFree ? -1.0 : 1.0;
    std::copy(kval, kval + stiffness_.nonZeros(), pv);
    for (const auto& [pos, x] : slip_terms_) pv[pos] += sign * x;
  }
}

ContactForces NetworkModel::contact_forces() const {
  ContactForces f;
  for (std::size_t c = 0; c < list_.size(); ++c) {
    const ContactState& s = state_[c];
    if (!s.touching) continue;
    f.i.push_back(list_.first()[c]);
    f.j.push_back(list_.second()[c]);
    f.normal.push_back(s.normal);
    f.overlap.push_back(s.overlap);
    f.branch.push_back(s.normal);  // direction only; not used by find_backbone
    f.normal_force.push_back(s.normal_force);
    f.tangential.push_back(s.tangential);
  }
  return f;
}

void NetworkModel::apply_step(Packing& p, const Eigen::VectorXd& dq, double t) {
  // x -> (1 + e) o (x + y), kept to double-double accuracy (model/fine_position.hpp):
  // the last decades of a tight equilibrium are sub-ulp moves of the grains.
  const double a = diameter_;
  Vec3 e;
  for (int q = 0; q < 3; ++q) e[q] = t * dq[edof_ + q] / p.cell.length[q];
  if (!p.has_fine_positions()) p.position_fine.assign(p.size(), Vec3::Zero());
  for (int k = 0; k < p.size(); ++k) {
    if (ydof_[k] >= 0) fine::add(p.position[k], p.position_fine[k], t * dq.segment<3>(ydof_[k]));
    if (tdof_[k] >= 0) rotation_[k] += (t / a) * dq.segment<3>(tdof_[k]);
    fine::scale(p.position[k], p.position_fine[k], e);
  }
  fine::scale(p.cell.length, p.cell.length_fine, e);
}

void NetworkModel::apply_affine(Packing& p, const Vec3& strain) {
  if (!p.has_fine_positions()) p.position_fine.assign(p.size(), Vec3::Zero());
  for (int k = 0; k < p.size(); ++k) fine::scale(p.position[k], p.position_fine[k], strain);
  fine::scale(p.cell.length, p.cell.length_fine, strain);
}

void NetworkModel::predict_pressure(Packing& p, double pressure) {
  evaluate(p, false);
  const double pc = mean_stress();
  if (!(pc > 0.0) || !(mean_overlap_ > 0.0)) return;
  const double dh = mean_overlap_ * (std::pow(pressure / pc, 2.0 / 3.0) - 1.0);
  apply_affine(p, Vec3::Constant(-dh / diameter_));
}

void NetworkModel::save(const Packing& p, Snapshot& s) const {
  s.position = p.position;
  s.position_fine = p.position_fine;
  s.rotation = rotation_;
  s.length = p.cell.length;
  s.length_fine = p.cell.length_fine;
  s.starts = starts_.size();
}

void NetworkModel::restore(Packing& p, const Snapshot& s) {
  p.position = s.position;
  p.position_fine = s.position_fine;
  rotation_ = s.rotation;
  p.cell.length = s.length;
  p.cell.length_fine = s.length_fine;
  for (std::size_t q = s.starts; q < starts_.size(); ++q) start_index_.erase(start_keys_[q]);
  for (int& ps : pair_start_)
    if (ps >= static_cast<int>(s.starts)) ps = -1;  // those starts are dropped below
  if (starts_.size() > s.starts) {
    starts_.resize(s.starts);
    start_keys_.resize(s.starts);
  }
}

bool NetworkModel::free_grain(Packing& p, int k, double margin) {
  rebuild_if_needed(p);
  // Where it was: a grain the push cannot free (caged, or pushed into other neighbours)
  // goes back there, with the contacts it had.
  const Vec3 x0 = p.position[k];
  const Vec3 x0_fine = p.has_fine_positions() ? p.position_fine[k] : Vec3(Vec3::Zero());
  for (int iter = 0; iter < 100; ++iter) {
    Vec3 move = Vec3::Zero();
    bool touching = false;
    for (int q = adj_start_[k]; q < adj_start_[k + 1]; ++q) {
      const int c = adj_[q];
      const int other = list_.first()[c] == k ? list_.second()[c] : list_.first()[c];
      const Vec3 r = p.separation(k, other);
      const double d = r.norm();
      const double h = p.radius[k] + p.radius[other] - d;
      if (h <= 0.0 || d == 0.0) continue;
      touching = true;
      move -= (h + margin) * r / d;
    }
    if (!touching) return true;
    if (p.has_fine_positions())
      fine::add(p.position[k], p.position_fine[k], move);
    else
      p.position[k] += move;
  }
  p.position[k] = x0;
  if (p.has_fine_positions()) p.position_fine[k] = x0_fine;
  return false;
}

int NetworkModel::update_statuses() {
  if (!frictional_ || status_rule_ == StatusRule::ReturnMapping) return 0;
  constexpr double eta = 1e-9;  // dead band: a contact exactly on the cone keeps its status
  int changed = 0;
  for (std::size_t c = 0; c < list_.size(); ++c) {
    if (pair_start_[c] < 0) continue;
    IncrementStart& st = starts_[pair_start_[c]];
    // K_T scaling branch: unloading when h < h0 (dead band relative to h0).
    if (st.h0 > 0.0) {
      const double h = state_[c].overlap;
      if (!st.unloading && h < (1.0 - eta) * st.h0) {
        st.unloading = true;
        ++changed;
      } else if (st.unloading && h > (1.0 + eta) * st.h0) {
        st.unloading = false;
        ++changed;
      }
    }
    const double trial = state_[c].trial.norm();
    const double limit = law_.friction * state_[c].normal_force;
    if (st.status == SlipStatus::Stick && trial > (1.0 + eta) * limit) {
      st.status = SlipStatus::Slip;
      ++changed;
    } else if (st.status == SlipStatus::Slip && trial < (1.0 - eta) * limit) {
      st.status = SlipStatus::Stick;
      ++changed;
    }
  }
  return changed;
}

void NetworkModel::status_margins(double& slip_min, double& stick_max) const {
  slip_min = INFINITY;
  stick_max = 0.0;
  for (std::size_t c = 0; c < list_.size(); ++c) {
    if (pair_start_[c] < 0) continue;
    const double ratio = state_[c].trial.norm() / (law_.friction * state_[c].normal_force);
    if (starts_[pair_start_[c]].status == SlipStatus::Slip)
      slip_min = std::min(slip_min, ratio);
    else
      stick_max = std::max(stick_max, ratio);
  }
}

NetworkModel::WorstGrain NetworkModel::worst_grain(bool moment) const {
  WorstGrain w;
  const std::vector<Vec3>& load = moment ? moment_ : force_;
  for (std::size_t k = 0; k < load.size(); ++k) {
    const double r = load[k].cwiseAbs().maxCoeff();
    if (r > w.residual) {
      w.residual = r;
      w.grain = static_cast<int>(k);
    }
  }
  if (w.grain < 0) return w;
  w.unknown = active_[w.grain] != 0;
  for (int q = adj_start_[w.grain]; q < adj_start_[w.grain + 1]; ++q) {
    const int c = adj_[q];
    if (!state_[c].touching) continue;
    ++w.contacts;
    if (state_[c].sliding) ++w.sliding;
  }
  return w;
}

void NetworkModel::commit(Packing& p) {
  p.contacts.clear();
  for (std::size_t c = 0; c < list_.size(); ++c) {
    const ContactState& s = state_[c];
    if (!s.touching) continue;
    p.contacts.push_back(list_.first()[c], list_.second()[c],
                         frictional_ ? s.tangential : Vec3(Vec3::Zero()), s.normal, s.overlap);
  }
  for (int k = 0; k < p.size(); ++k) {
    p.velocity[k].setZero();
    p.angular_velocity[k].setZero();
    if (p.has_fine_positions())
      fine::wrap(p.position[k], p.position_fine[k], p.cell.length, p.cell.length_fine);
    else
      p.position[k] = p.cell.wrap(p.position[k]);
  }
  p.cell.strain_rate.setZero();
  p.pressure = pressure_;
}

std::vector<NetworkModel::ContactBlock> NetworkModel::contact_blocks(const Packing& p) const {
  std::vector<ContactBlock> blocks;
  PairParams law = law_;
  for (std::size_t c = 0; c < list_.size(); ++c) {
    if (!state_[c].touching || pair_start_[c] < 0) continue;
    ContactBlock b;
    b.i = list_.first()[c];
    b.j = list_.second()[c];
    const double h = p.overlap(b.i, b.j, b.branch);
    law.eff_radius = effective_radius(p.radius[b.i], p.radius[b.j]);
    b.state = evaluate_contact(law, p.radius[b.i], p.radius[b.j], b.branch, h, rotation_[b.i],
                               rotation_[b.j], starts_[pair_start_[c]], StatusRule::Fixed,
                               &b.jacobian);
    if (b.state.touching) blocks.push_back(b);
  }
  return blocks;
}

void NetworkModel::set_statuses(SlipStatus status) {
  if (!frictional_) return;
  for (IncrementStart& s : starts_) {
    s.status = status;
    s.unloading = false;
  }
}

}  // namespace granpack
