#include "dem/dem_solver.hpp"

#include "common/runaway_guard.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <utility>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "contact/hertz_mindlin.hpp"
#include "contact/tangential_pass.hpp"
#include "dem/grain_order.hpp"

namespace granpack {

// The scales of a run, fixed at its start (section II.B, III.A).
struct DemSolver::RunScales {
  double pressure;         // P, Pa
  double time_unit;        // sqrt(m/(aP)), s
  double rate_max;         // I_max / time_unit: bound on the cell's expansion rate, eq. (8), 1/s
  double contraction_max;  // the same on contraction, 1/s
  double skin;             // Verlet skin, m
  double max_radius;       // m
  double cell_mass;        // M, kg
  double k_floor;          // K_N at the typical deflection h = a / kappa of P, N/m
  double min_mass;         // kg
  bool stress_control, frictional;
  bool strain_control;     // CellControl::Strain: the cell driven to target_length, then held
  Vec3 target_length;      // m
};

// What a run carries from step to step besides the packing.
struct DemSolver::RunState {
  DemSummary summary;
  long step = 0;
  double dt = 0.0;         // s
  double sim_time = 0.0;   // s
  Vec3 build_length;       // cell lengths at the last pair-list build
  double travel = 0.0;     // upper bound of any grain's displacement since the last build
  bool cell_at_target = false;  // CellControl::Strain: L = target_length (to 1e-12)
  std::chrono::steady_clock::time_point start, last_progress, last_checkpoint;
};

DemSolver::DemSolver(DemOptions options) : opt_(std::move(options)) {
  opt_.validate();
#ifdef _OPENMP
  if (opt_.threads == 0) opt_.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
#else
  opt_.threads = 1;  // built without OpenMP: the serial loop
#endif
}

TangentialArrays DemSolver::TouchingPairs::tangential_arrays() {
  return {nx.data(),     ny.data(),     nz.data(),     overlap.data(),     k_normal.data(),
          normal_force.data(), eff_radius.data(), vx.data(), vy.data(), vz.data(),
          twist_rate.data(), tx_old.data(), ty_old.data(), tz_old.data(), nx_old.data(),
          ny_old.data(), nz_old.data(), overlap_old.data(), tx.data(), ty.data(), tz.data(),
          vn.data(), redo.data()};
}

void DemSolver::TouchingPairs::resize(std::size_t n, bool frictional) {
  pair.resize(n);
  opened.resize(n);
  for (auto* v : {&rx, &ry, &rz, &eff_radius, &eff_mass, &nx, &ny, &nz, &overlap, &normal_force,
                  &k_normal, &damping})
    v->resize(n);
  const std::size_t m = frictional ? n : 0;
  for (auto* v : {&vx, &vy, &vz, &twist_rate, &tx_old, &ty_old, &tz_old, &nx_old, &ny_old,
                  &nz_old, &overlap_old, &tx, &ty, &tz, &vn, &redo})
    v->resize(m);
}

// The first pass of a force evaluation, over the listed pairs [begin, end): the touching
// ones (|r| < R_i + R_j) listed in order from contacts_.pair[base] on, with r, R_i + R_j,
// R* and m*; the history of the pairs that separated since the last evaluation cleared
// (a pair already apart, overlap 0 and T 0, is not written, so the history arrays of the
// open pairs stay clean in cache). Returns the count of touching pairs. Without a branch
// on touching (a coin toss for the branch predictor: ~1/3 of the listed pairs are open,
// perf showed its mispredictions as 10 % of the pair loop's samples).
std::size_t DemSolver::find_touching(const Packing& p, std::size_t begin, std::size_t end,
                                     std::size_t base) {
  const auto& R = p.radius;
  TouchingPairs& t = contacts_;
  const Vec3 inv_length = p.cell.inverse_length();
  std::size_t c = base, o = base;
  for (std::size_t k = begin; k < end; ++k) {
    const int a = pairs_.i[k], b = pairs_.j[k];
    const Vec3 r = p.cell.minimum_image(p.position[b] - p.position[a], inv_length);
    const double rs = R[a] + R[b];
    const bool touching = !(r.squaredNorm() >= rs * rs);  // a NaN distance touches, as before
    const bool opened = !touching & (pairs_.overlap[k] != 0.0);
    t.pair[c] = static_cast<int>(k);
    t.rx[c] = r[0], t.ry[c] = r[1], t.rz[c] = r[2];
    t.overlap[c] = rs;
    t.eff_radius[c] = pair_eff_radius_[k];
    t.eff_mass[c] = pair_eff_mass_[k];
    c += touching;
    t.opened[o] = static_cast<int>(k);
    o += opened;
  }
  for (std::size_t q = base; q < o; ++q) {
    pairs_.overlap[t.opened[q]] = 0.0;
    pairs_.tangential_force[t.opened[q]].setZero();
  }
  return c - base;
}

// The second pass, over the touching pairs [begin, begin + count): distance d = |r|, unit
// normal n = r / d, overlap h = R_i + R_j - d and the normal law (normal_law: N, K_N,
// alpha), one array each: a loop the compiler vectorises (its square roots and divisions
// two contacts at a time), out of the dependency chain of each contact's tangential law.
// The same operations in the same order as Eigen's r.squaredNorm() and r / d: the same bits.
void DemSolver::normal_pass(const ForceStep& f, std::size_t begin, std::size_t count) {
  TouchingPairs& t = contacts_;
  const double modulus = f.law.modulus, damping = f.law.damping;
#pragma GCC ivdep
  for (std::size_t c = begin; c < begin + count; ++c) {
    const double d = std::sqrt(t.rx[c] * t.rx[c] + t.ry[c] * t.ry[c] + t.rz[c] * t.rz[c]);
    t.nx[c] = t.rx[c] / d;
    t.ny[c] = t.ry[c] / d;
    t.nz[c] = t.rz[c] / d;
    const double h = t.overlap[c] - d;
    t.overlap[c] = h;
    const NormalLaw nl = normal_law(modulus, damping, t.eff_radius[c], t.eff_mass[c], h);
    t.normal_force[c] = nl.force;
    t.k_normal[c] = nl.stiffness;
    t.damping[c] = nl.damping;
  }
}

// With friction, the third pass over the touching pairs [begin, begin + count): the
// velocity of j's contact point relative to i's (affine term eps_dot . r and the spins
// included) and the twist rate, and the pair's history (T, normal, overlap of the last
// step), one array each, for tangential_pass. The grains' and pairs' arrays are read here
// at scattered indices, so that tangential_pass reads only contiguous arrays.
void DemSolver::kinematics_pass(const Packing& p, const ForceStep& f, std::size_t begin,
                                std::size_t count) {
  const auto& R = p.radius;
  const auto& w = p.angular_velocity;
  TouchingPairs& t = contacts_;
  for (std::size_t c = begin; c < begin + count; ++c) {
    const std::size_t k = t.pair[c];
    const int a = pairs_.i[k], b = pairs_.j[k];
    const Vec3 r(t.rx[c], t.ry[c], t.rz[c]), n(t.nx[c], t.ny[c], t.nz[c]);
    const double h = t.overlap[c];
    Vec3 v = p.velocity[b] - p.velocity[a] + f.strain_rate.cwiseProduct(r);
    v += contact_point_spin_motion(contact_arm(R[a], h), w[a], contact_arm(R[b], h), w[b], n);
    t.vx[c] = v[0], t.vy[c] = v[1], t.vz[c] = v[2];
    t.twist_rate[c] = twist_about_normal(w[a], w[b], n);
    const Vec3& t_old = pairs_.tangential_force[k];
    const Vec3& n_old = pairs_.normal[k];
    t.tx_old[c] = t_old[0], t.ty_old[c] = t_old[1], t.tz_old[c] = t_old[2];
    t.nx_old[c] = n_old[0], t.ny_old[c] = n_old[1], t.nz_old[c] = n_old[2];
    t.overlap_old[c] = pairs_.overlap[k];
  }
}

// Touching pair c's response over dt (its history updated in place). Without friction,
// hertz_mindlin_step on the kinematics of contact k = contacts_.pair[c] (normal, overlap,
// the velocity of j's contact point relative to i's with the affine term eps_dot . r);
// with friction, the loads of the T that tangential_pass left in contacts_.
__attribute__((always_inline)) inline void DemSolver::pair_load(const Packing& p,
                                                                const ForceStep& f,
                                                                std::size_t c, PairLoad& out) {
  const TouchingPairs& t = contacts_;
  const std::size_t k = t.pair[c];
  const Vec3 r(t.rx[c], t.ry[c], t.rz[c]);
  const Vec3 n(t.nx[c], t.ny[c], t.nz[c]);
  const double h = t.overlap[c];
  double normal_viscous;
  if (f.frictional) {
    const Vec3 tf(t.tx[c], t.ty[c], t.tz[c]);
    normal_viscous = -t.damping[c] * t.vn[c];  // hdot = -vn, as in hertz_mindlin_step
    out.force = (t.normal_force[c] + normal_viscous) * n + tf;
    const int a = pairs_.i[k], b = pairs_.j[k];
    const ContactMoments m =
        contact_moments(n, tf, contact_arm(p.radius[a], h), contact_arm(p.radius[b], h));
    out.moment_a = m.i;
    out.moment_b = m.j;
    pairs_.tangential_force[k] = tf;
    pairs_.normal[k] = n;
    pairs_.overlap[k] = h;
  } else {
    const int a = pairs_.i[k], b = pairs_.j[k];
    ContactKinematics kin;
    kin.normal = n;
    kin.overlap = h;
    kin.rel_velocity = p.velocity[b] - p.velocity[a] + f.strain_rate.cwiseProduct(r);
    kin.twist_rate = 0.0;
    PairParams q = f.law;
    q.eff_radius = t.eff_radius[c];
    q.eff_mass = t.eff_mass[c];
    const NormalLaw nl{t.normal_force[c], t.k_normal[c], t.damping[c]};
    const ContactResponse cr = hertz_mindlin_step(q, kin, nl, f.dt, pairs_.tangential_force[k],
                                                  pairs_.normal[k], pairs_.overlap[k]);
    out.force = cr.force;
    normal_viscous = cr.normal_viscous;
  }
  if (f.elastic_loads) out.elastic = out.force - normal_viscous * n;
  out.branch = r;
  out.kcell = t.k_normal[c] * r.cwiseProduct(n).cwiseAbs2();
  out.k_normal = t.k_normal[c];
}

// Pair k's share of the grain loads, the stress (eq. (5), contact part) and the cell
// stiffness, added into `t`.
__attribute__((always_inline)) inline void DemSolver::add_load(LoadSums& t, const ForceStep& f,
                                                               std::size_t k,
                                                               const PairLoad& l) const {
  const bool elastic_loads = f.elastic_loads, frictional = f.frictional;
  const int a = pairs_.i[k], b = pairs_.j[k];
  t.force[b] += l.force;
  t.force[a] -= l.force;
  t.contact[a] = t.contact[b] = 1;
  if (elastic_loads) {
    t.elastic[b] += l.elastic;
    t.elastic[a] -= l.elastic;
    add_stress_share(t.s_elastic, l.elastic, l.branch);
  }
  if (frictional) {
    t.moment[a] += l.moment_a;
    t.moment[b] += l.moment_b;
  }
  add_stress_share(t.s, l.force, l.branch);
  t.kcell += l.kcell;
  t.kmax = std::max(t.kmax, l.k_normal);
  ++t.touching;
}

// The second pass: the loads of the touching pairs contacts_.pair[begin, begin + count),
// in pair order, added into t.
__attribute__((always_inline)) inline void DemSolver::sum_touching_loads(
    LoadSums& sums, const Packing& p, const ForceStep& f, std::size_t begin, std::size_t count) {
  // Summed in a local whose address does not escape (its fields stay in registers across
  // the stores of the loop), copied out after it.
  LoadSums t = sums;
  PairLoad l;
  for (std::size_t c = begin; c < begin + count; ++c) {
    pair_load(p, f, c, l);
    add_load(t, f, contacts_.pair[c], l);
  }
  sums = t;
}

// The passes over [begin, end) chunk by chunk of kPassChunk listed pairs, each chunk's
// touching pairs in contacts_[base, base + count) (thread `id`'s base: id * kPassChunk):
// the ~30 arrays of a chunk (~20 kB) stay in the L1 cache from one pass to the next (over
// the whole pair list they took 2 MB at n = 4000 and doubled the L1 and L2 misses,
// callgrind). The pairs are taken in the same order: the same sums, the same bits.
void DemSolver::sum_block_loads(LoadSums& t, const Packing& p, const ForceStep& f,
                                std::size_t begin, std::size_t end, std::size_t base) {
  for (std::size_t kb = begin; kb < end; kb += kPassChunk) {
    const std::size_t count = find_touching(p, kb, std::min(end, kb + kPassChunk), base);
    normal_pass(f, base, count);
    if (f.frictional) {
      kinematics_pass(p, f, base, count);
      tangential_pass(f.law, f.dt, contacts_.tangential_arrays(), base, count);
    }
    sum_touching_loads(t, p, f, base, count);
  }
}

// Thread `id` of `team`'s block of `count` items, as libgomp's schedule(static) deals them
// (the first count % team threads one more): the force loop's blocks, and so its sums and
// bits, are those of the earlier `omp for` over the pairs.
static std::pair<long, long> static_block(long count, int team, int id) {
  long q = count / team, extra = count % team;
  if (id < extra) {
    extra = 0;
    ++q;
  }
  const long begin = q * id + extra;
  return {begin, begin + q};
}

void DemSolver::compute_forces(Packing& p, double dt, bool elastic_loads) {
  ForceStep f;
  f.law = PairParams::of_material(p.material);
  f.strain_rate = p.cell.strain_rate;
  f.dt = dt;
  f.elastic_loads = elastic_loads;
  f.frictional = f.law.friction > 0.0;
  const bool frictional = f.frictional;
  std::fill(force_.begin(), force_.end(), Vec3::Zero());
  if (elastic_loads) std::fill(elastic_force_.begin(), elastic_force_.end(), Vec3::Zero());
  std::fill(in_contact_.begin(), in_contact_.end(), 0);
  if (frictional) std::fill(moment_.begin(), moment_.end(), Vec3::Zero());
  const std::size_t np = pairs_.size();
  const int threads = std::min<int>(opt_.threads, std::max<std::size_t>(1, np / 256));
  LoadSums sums;
  if (threads <= 1) {
    LoadSums t{force_.data(), elastic_force_.data(), moment_.data(), in_contact_.data()};
    sum_block_loads(t, p, f, 0, np, 0);
    sums = t;
  } else {
    sums = sum_loads_threaded(p, f, threads);
  }
  finish_loads(p, sums, elastic_loads);
}

DemSolver::LoadSums DemSolver::sum_loads_threaded(const Packing& p, const ForceStep& f,
                                                  int threads) {
  // Each thread sums its static share of the pairs into its own grain arrays (kept in
  // its cache), then the threads add them up per grain: the sums are associated by
  // thread, so the bits depend on the thread count (not on the run).
  const int n = p.size();
  const bool frictional = f.frictional, elastic_loads = f.elastic_loads;
  if (static_cast<int>(thread_force_.size()) < threads) {
    thread_force_.resize(threads);
    thread_elastic_.resize(threads);
    thread_moment_.resize(threads);
    thread_contact_.resize(threads);
    thread_sums_.resize(threads);
  }
  const long npl = static_cast<long>(pairs_.size());
  int team = 1;  // the threads OpenMP gives (OMP_THREAD_LIMIT etc. may give fewer)
#pragma omp parallel num_threads(threads)
  {
#ifdef _OPENMP
    const int id = omp_get_thread_num();
#pragma omp single
    team = omp_get_num_threads();  // implicit barrier: every thread sees it below
#else
    const int id = 0;
#endif
    thread_force_[id].assign(n, Vec3::Zero());
    thread_moment_[id].assign(frictional ? n : 0, Vec3::Zero());
    thread_elastic_[id].assign(elastic_loads ? n : 0, Vec3::Zero());
    thread_contact_[id].assign(n, 0);
    // On this thread's stack (the sums of several threads side by side in memory would
    // share cache lines: measured 0.7x).
    LoadSums t{thread_force_[id].data(), thread_elastic_[id].data(),
               thread_moment_[id].data(), thread_contact_[id].data()};
    const auto [begin, end] = static_block(npl, team, id);
    sum_block_loads(t, p, f, begin, end, static_cast<std::size_t>(id) * kPassChunk);
    thread_sums_[id] = t;
#pragma omp barrier
#pragma omp for schedule(static)
    for (int q = 0; q < n; ++q) {
      for (int th = 0; th < team; ++th) {
        force_[q] += thread_force_[th][q];
        in_contact_[q] |= thread_contact_[th][q];
        if (frictional) moment_[q] += thread_moment_[th][q];
        if (elastic_loads) elastic_force_[q] += thread_elastic_[th][q];
      }
    }
  }
  LoadSums total;
  for (int th = 0; th < team; ++th) {
    const LoadSums& t = thread_sums_[th];
    total.s += t.s;
    total.s_elastic += t.s_elastic;
    total.kcell += t.kcell;
    total.kmax = std::max(total.kmax, t.kmax);
    total.touching += t.touching;
  }
  return total;
}

void DemSolver::finish_loads(const Packing& p, const LoadSums& sums, bool elastic_loads) {
  Mat3 s_kinetic = Mat3::Zero();
  for (int q = 0; q < p.size(); ++q)
    s_kinetic.noalias() += mass_[q] * p.velocity[q] * p.velocity[q].transpose();
  const double vol = p.cell.volume();
  const Mat3 s = sums.s + s_kinetic;
  stress_ = 0.5 * (s + s.transpose()) / vol;
  // The static stress and grain loads are what check() judges: only at the steps that
  // ask for them (every check_interval), not at every step.
  if (elastic_loads) {
    const Mat3 s_elastic = sums.s_elastic + s_kinetic;
    static_stress_ = 0.5 * (s_elastic + s_elastic.transpose()) / vol;
  }
  for (int a = 0; a < 3; ++a)
    cell_stiffness_[a] = sums.kcell[a] / (p.cell.length[a] * p.cell.length[a]);
  k_normal_max_ = sums.kmax;
  touching_ = sums.touching;
}

void DemSolver::rebuild_pairs(const Packing& p, double skin, const std::vector<int>* new_of_old) {
  pairs_.rebuild(p, skin, new_of_old);
  const std::size_t np = pairs_.size();
  pair_eff_radius_.resize(np);
  pair_eff_mass_.resize(np);
  contacts_.resize(kPassChunk * std::max(1, opt_.threads), p.material.friction > 0.0);
  for (std::size_t k = 0; k < np; ++k) {
    const int a = pairs_.i[k], b = pairs_.j[k];
    pair_eff_radius_[k] = effective_radius(p.radius[a], p.radius[b]);
    pair_eff_mass_[k] = effective_mass(mass_[a], mass_[b]);
  }
}

std::vector<int> DemSolver::renumber_grains_in_space(Packing& p) {
  const int n = p.size();
  if (opt_.renumber_min_grains == 0 || n < opt_.renumber_min_grains) return {};
  const std::vector<int> old_of_new = morton_order(p.position, p.cell);
  if (user_id_.empty()) {
    user_id_.resize(n);
    for (int k = 0; k < n; ++k) user_id_[k] = k;
  }
  renumber_grains(p, old_of_new);
  permute(user_id_, old_of_new);
  for (auto* v : {&mass_, &inv_mass_, &inv_inertia_}) permute(*v, old_of_new);
  for (auto* v : {&force_, &moment_, &elastic_force_}) permute(*v, old_of_new);
  permute(in_contact_, old_of_new);
  return inverse_permutation(old_of_new);
}

Packing DemSolver::in_user_order(const Packing& p) const {
  Packing copy = p;
  if (!user_id_.empty()) renumber_grains(copy, inverse_permutation(user_id_));
  return copy;
}

void DemSolver::export_state(Packing& p) const {
  for (int k = 0; k < p.size(); ++k) p.position[k] = p.cell.wrap(p.position[k]);
  pairs_.store_history(p.contacts);
  p.pressure = opt_.pressure;
  if (!user_id_.empty()) renumber_grains(p, inverse_permutation(user_id_));
}

bool DemSolver::static_criteria_met(const EquilibriumReport& r) const {
  const double tol = opt_.criteria.tol_force;
  const bool stress = opt_.cell_control == CellControl::Strain || r.stress_error < tol;
  return r.max_force_residual < tol && r.max_moment_residual < tol && stress;
}

bool DemSolver::at_target_length(const Packing& p, const RunScales& sc) const {
  return (p.cell.length - sc.target_length).cwiseAbs().maxCoeff() <=
         1e-12 * p.cell.length.maxCoeff();
}

bool DemSolver::grains_at_rest(const EquilibriumReport& r) const {
  return static_criteria_met(r) && r.kinetic_energy < opt_.criteria.tol_energy;
}

long DemSolver::quench_free_grains(Packing& p) {
  long count = 0;
  for (int k = 0; k < p.size(); ++k) {
    if (in_contact_[k]) continue;
    if (p.velocity[k].squaredNorm() + p.angular_velocity[k].squaredNorm() == 0.0) continue;
    p.velocity[k].setZero();
    p.angular_velocity[k].setZero();
    ++count;
  }
  return count;
}

EquilibriumReport DemSolver::check(const Packing& p) const {
  // criteria.mode chooses the loads judged (analysis/equilibrium.hpp): the elastic ones
  // (strict, the default) or the total ones, viscous forces included (paper).
  return check_equilibrium(p, {elastic_force_, force_, moment_, static_stress_, stress_},
                           opt_.pressure, opt_.criteria);
}

DemSummary DemSolver::run(Packing& p) {
  RunState rs;
  rs.start = rs.last_progress = rs.last_checkpoint = std::chrono::steady_clock::now();
  p.validate();
  const RunScales sc = begin_run(p);
  user_id_.clear();
  renumber_grains_in_space(p);  // p.contacts relabelled with the grains
  rebuild_pairs(p, sc.skin);
  pairs_.load_history(p.contacts);
  rs.build_length = p.cell.length;
  compute_forces(p, 0.0, true);
  rs.dt = time_step(sc);
  rs.summary.residual = check(p);
  rs.cell_at_target = at_target_length(p, sc);
  track_stress(rs.summary);
  while (!should_stop_before_step(rs, sc)) {
    advance(p, sc, rs);
    if (rs.step % opt_.check_interval == 0 && !check_step(p, rs, sc)) break;
  }
  return end_run(p, rs, sc);
}

DemSolver::RunScales DemSolver::begin_run(Packing& p) {
  const int n = p.size();
  RunScales sc;
  sc.pressure = opt_.pressure;
  sc.frictional = p.material.friction > 0.0;
  sc.stress_control = opt_.cell_control == CellControl::Stress;
  sc.strain_control = opt_.cell_control == CellControl::Strain;
  sc.target_length = p.cell.length.cwiseProduct(Vec3::Ones() + opt_.strain_target);
  if (sc.stress_control) require_enough_grains(p);
  if (!sc.stress_control) p.cell.strain_rate.setZero();
  if (!sc.frictional)
    for (auto& w : p.angular_velocity) w.setZero();  // mu = 0: rotations play no part
  mass_.resize(n);
  inv_mass_.resize(n);
  inv_inertia_.resize(n);
  double m_total = 0.0;
  sc.min_mass = INFINITY;
  for (int k = 0; k < n; ++k) {
    mass_[k] = p.mass(k);
    inv_mass_[k] = 1.0 / mass_[k];
    inv_inertia_[k] = 1.0 / p.inertia(k);
    m_total += mass_[k];
    sc.min_mass = std::min(sc.min_mass, mass_[k]);
  }
  force_.assign(n, Vec3::Zero());
  elastic_force_.assign(n, Vec3::Zero());
  moment_.assign(n, Vec3::Zero());
  in_contact_.assign(n, 0);
  const double a = p.mean_diameter();
  const double m = m_total / n;
  sc.time_unit = std::sqrt(m / (a * sc.pressure));
  sc.rate_max = opt_.inertia_max / sc.time_unit;  // eq. (8)
  sc.contraction_max = opt_.inertia_max_contraction > 0.0
                           ? opt_.inertia_max_contraction / sc.time_unit
                           : sc.rate_max;
  sc.skin = opt_.skin * a;
  sc.max_radius = *std::max_element(p.radius.begin(), p.radius.end());
  sc.cell_mass = opt_.cell_mass_factor * m_total;
  const double kappa = reduced_stiffness(p.material, sc.pressure);
  sc.k_floor = hertz_normal_stiffness(p.material.effective_modulus(), a / 4.0, a / kappa);
  return sc;
}

double DemSolver::time_step(const RunScales& sc) const {
  return opt_.time_step_fraction * std::sqrt(sc.min_mass / std::max(k_normal_max_, sc.k_floor));
}

// Cell acceleration from the current stress (the affine stiffness sets the damping):
// eps_dot_a' = (sigma_aa - P) Omega / (M L_a^2) - eta_a eps_dot_a, 1/s^2.
double DemSolver::cell_acceleration(const Packing& p, const RunScales& sc, int ax) const {
  const double L = p.cell.length[ax];
  const double drive = (stress_(ax, ax) - sc.pressure) * p.cell.volume() / (sc.cell_mass * L * L);
  const double eta = 2.0 * opt_.cell_damping * std::sqrt(cell_stiffness_[ax] / sc.cell_mass);
  return drive - eta * p.cell.strain_rate[ax];
}

// Half kick of grains (m u' = F - m eps_dot . u, I w' = M) and of the cell.
void DemSolver::half_kick(Packing& p, const RunScales& sc, double dt) const {
  const int n = p.size();
  for (int k = 0; k < n; ++k)
    p.velocity[k] += 0.5 * dt *
                     (force_[k] * inv_mass_[k] - p.cell.strain_rate.cwiseProduct(p.velocity[k]));
  if (sc.frictional)
    for (int k = 0; k < n; ++k) p.angular_velocity[k] += 0.5 * dt * inv_inertia_[k] * moment_[k];
  if (sc.stress_control)
    for (int ax = 0; ax < 3; ++ax) {
      double& e = p.cell.strain_rate[ax];
      e = std::clamp(e + 0.5 * dt * cell_acceleration(p, sc, ax), -sc.contraction_max, sc.rate_max);
    }
  if (sc.strain_control)  // the rate that reaches L_target in the next drift, within the bound
    for (int ax = 0; ax < 3; ++ax)
      p.cell.strain_rate[ax] = std::clamp((sc.target_length[ax] / p.cell.length[ax] - 1.0) / dt,
                                          -sc.contraction_max, sc.rate_max);
}

// Drift: fluctuating motion, then the affine map of positions and cell; the pair list
// rebuilt when a pair might have come within reach unseen.
void DemSolver::drift(Packing& p, const RunScales& sc, RunState& rs) {
  const double dt = rs.dt;
  // n read once: Eigen's stores may alias anything, so p.size() in the loop's test would
  // be reloaded at every grain (5 instructions per particle-step, callgrind).
  const int n = p.size();
  double vmax2 = 0.0;
  const Vec3 g = (Vec3::Ones() + dt * p.cell.strain_rate);
  for (int k = 0; k < n; ++k) {
    p.position[k] = (p.position[k] + dt * p.velocity[k]).cwiseProduct(g);
    vmax2 = std::max(vmax2, p.velocity[k].squaredNorm());
  }
  p.cell.length = p.cell.length.cwiseProduct(g);
  rs.travel += std::sqrt(vmax2) * dt;
  // Relative motion of two grains (2 travel) plus the affine change of the longest listed
  // pair.
  const double strain =
      (p.cell.length.cwiseQuotient(rs.build_length) - Vec3::Ones()).cwiseAbs().maxCoeff();
  if (2.0 * rs.travel + (2.0 * sc.max_radius + sc.skin) * strain >= sc.skin) {
    for (int k = 0; k < n; ++k) p.position[k] = p.cell.wrap(p.position[k]);
    const std::vector<int> new_of_old = renumber_grains_in_space(p);
    rebuild_pairs(p, sc.skin, new_of_old.empty() ? nullptr : &new_of_old);
    rs.build_length = p.cell.length;
    rs.travel = 0.0;
    ++rs.summary.rebuilds;
  }
}

// One velocity-Verlet step of grains and cell.
void DemSolver::advance(Packing& p, const RunScales& sc, RunState& rs) {
  p.position_fine.clear();  // the DEM moves the rounded positions and cell (no-op after
  p.cell.length_fine.setZero();  // step 0)
  half_kick(p, sc, rs.dt);
  drift(p, sc, rs);
  compute_forces(p, rs.dt, (rs.step + 1) % opt_.check_interval == 0);
  half_kick(p, sc, rs.dt);
  ++rs.step;
  rs.sim_time += rs.dt;
  rs.dt = time_step(sc);
}

bool DemSolver::should_stop_before_step(RunState& rs, const RunScales& sc) const {
  DemSummary& sum = rs.summary;
  if (sc.strain_control && rs.cell_at_target && grains_at_rest(sum.residual)) {
    sum.termination = Termination::Converged;
    sum.message = "grains at rest in the strained cell";
    return true;
  }
  if (sum.residual.equilibrium && sc.stress_control) {
    sum.termination = Termination::Converged;
    sum.message = "equilibrium reached";
    return true;
  }
  if (rs.step >= opt_.max_steps) {
    sum.termination = Termination::NoConvergence;
    sum.message = "step budget (" + std::to_string(opt_.max_steps) + ") used up";
    return true;
  }
  return false;
}

// The mean static stress relative to P at each check (DemSummary::min_stress_ratio).
void DemSolver::track_stress(DemSummary& sum) const {
  const double ratio = static_stress_.trace() / (3.0 * opt_.pressure);
  if (!(sum.min_stress_ratio <= ratio)) sum.min_stress_ratio = ratio;  // NaN at first
}

// The equilibrium check of every check_interval steps, with the quench, the progress
// report, the interrupt and the checkpoint; false when the run must stop.
bool DemSolver::check_step(Packing& p, RunState& rs, const RunScales& sc) {
  DemSummary& sum = rs.summary;
  sum.residual = check(p);
  rs.cell_at_target = at_target_length(p, sc);
  track_stress(sum);
  if (opt_.quench_free_grains && !sum.residual.equilibrium && static_criteria_met(sum.residual))
    sum.quenched += quench_free_grains(p);
  if (std::string runaway = runaway_check(p, sum.residual, k_normal_max_, rs.step); !runaway.empty()) {
    if (!user_id_.empty()) runaway = runaway_check(in_user_order(p), sum.residual, k_normal_max_, rs.step);
    sum.termination = Termination::NumericalFailure;
    sum.message = "numerical failure at " + runaway;
    return false;
  }
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - rs.last_progress).count() >= opt_.progress_seconds) {
    rs.last_progress = now;
    report_progress(p, rs, sc);
    if (opt_.interrupted && opt_.interrupted()) {
      sum.termination = Termination::Interrupted;
      sum.message = "interrupted at step " + std::to_string(rs.step);
      return false;
    }
  }
  if (opt_.checkpoint &&
      std::chrono::duration<double>(now - rs.last_checkpoint).count() >= opt_.checkpoint_seconds) {
    rs.last_checkpoint = now;
    Packing copy = p;
    export_state(copy);
    opt_.checkpoint(copy, rs.step);
  }
  return true;
}

void DemSolver::report_progress(const Packing& p, const RunState& rs, const RunScales& sc) const {
  if (!opt_.progress) return;
  DemProgress pr;
  pr.step = rs.step;
  pr.time = rs.sim_time / sc.time_unit;
  pr.mean_stress = stress_.trace() / 3.0;
  pr.solid_fraction = p.solid_fraction();
  pr.coordination = 2.0 * touching_ / p.size();
  pr.residual = rs.summary.residual;
  opt_.progress(pr);
}

// The loads of the final state (a zero step: history unchanged), the history stored, the
// summary's last residual and costs.
DemSummary DemSolver::end_run(Packing& p, RunState& rs, const RunScales& sc) {
  DemSummary& sum = rs.summary;
  for (int k = 0; k < p.size(); ++k) p.position[k] = p.cell.wrap(p.position[k]);
  compute_forces(p, 0.0, true);
  sum.residual = check(p);  // before export_state: in the solver's numbering, as force_
  export_state(p);
  const bool done = sc.strain_control ? grains_at_rest(sum.residual) : sum.residual.equilibrium;
  if (sum.termination == Termination::Converged && !done)
    sum.termination = Termination::NoConvergence;
  report_progress(p, rs, sc);
  sum.steps = rs.step;
  sum.simulated_time = rs.sim_time / sc.time_unit;
  sum.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - rs.start).count();
  return sum;
}

}  // namespace granpack
