#include "dem/dem_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "contact/hertz_mindlin.hpp"

namespace granpack {

DemSolver::DemSolver(DemOptions options) : opt_(std::move(options)) {
  opt_.validate();
#ifdef _OPENMP
  if (opt_.threads == 0) opt_.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
#else
  opt_.threads = 1;  // built without OpenMP: the serial loop
#endif
}

void DemSolver::compute_forces(Packing& p, double dt, bool elastic_loads) {
  const int n = p.size();
  const Material& mat = p.material;
  const double modulus = mat.effective_modulus();
  const double alpha_t = mat.tangential_ratio();
  const bool frictional = mat.friction > 0.0;
  const Vec3 edot = p.cell.strain_rate;
  std::fill(force_.begin(), force_.end(), Vec3::Zero());
  if (elastic_loads) std::fill(elastic_force_.begin(), elastic_force_.end(), Vec3::Zero());
  std::fill(in_contact_.begin(), in_contact_.end(), 0);
  if (frictional) std::fill(moment_.begin(), moment_.end(), Vec3::Zero());
  Mat3 s = Mat3::Zero(), s_elastic = Mat3::Zero();
  Vec3 kcell = Vec3::Zero();
  double kmax = 0.0;
  long touching = 0;

  const auto& x = p.position;
  const auto& u = p.velocity;
  const auto& w = p.angular_velocity;
  const auto& R = p.radius;
  PairParams pp;
  pp.modulus = modulus;
  pp.tangential_ratio = alpha_t;
  pp.friction = mat.friction;
  pp.damping = mat.damping;

  // One pair's response (its history updated in place); false if it does not touch.
  auto pair_load = [&](std::size_t k, PairLoad& out) __attribute__((always_inline)) {
    const int a = pairs_.i[k], b = pairs_.j[k];
    const Vec3 r = p.cell.minimum_image(x[b] - x[a]);
    const double rs = R[a] + R[b];
    const double d2 = r.squaredNorm();
    if (d2 >= rs * rs) {
      pairs_.overlap[k] = 0.0;  // separated: the history goes
      pairs_.tangential_force[k].setZero();
      return false;
    }
    const double d = std::sqrt(d2);
    ContactKinematics kin;
    kin.normal = r / d;
    kin.overlap = rs - d;
    kin.rel_velocity = u[b] - u[a] + edot.cwiseProduct(r);
    kin.twist_rate = 0.0;
    // Contact point at R - h/2 from each centre: the arms add up to d, so a rigid motion
    // of the pair gives no relative velocity (objectivity).
    const double arm_a = R[a] - 0.5 * kin.overlap, arm_b = R[b] - 0.5 * kin.overlap;
    if (frictional) {
      kin.rel_velocity -= (arm_a * w[a] + arm_b * w[b]).cross(kin.normal);
      kin.twist_rate = 0.5 * (w[a] + w[b]).dot(kin.normal);
    }
    PairParams q = pp;
    q.eff_radius = pair_eff_radius_[k];
    q.eff_mass = pair_eff_mass_[k];
    const ContactResponse c = hertz_mindlin_step(q, kin, dt, pairs_.tangential_force[k],
                                                 pairs_.normal[k], pairs_.overlap[k]);
    out.force = c.force;
    if (elastic_loads) out.elastic = c.force - c.normal_viscous * kin.normal;
    out.branch = r;
    out.kcell = c.k_normal * r.cwiseProduct(kin.normal).cwiseAbs2();
    out.k_normal = c.k_normal;
    if (frictional) {
      const Vec3 nxt = kin.normal.cross(pairs_.tangential_force[k]);
      out.moment_a = arm_a * nxt;
      out.moment_b = arm_b * nxt;
    }
    return true;
  };
  // Its share of the grain loads, the stress (eq. 5, contact part) and the cell stiffness,
  // added into `t`.
  auto add_load = [&](LoadSums& t, std::size_t k, const PairLoad& l) __attribute__((always_inline)) {
    const int a = pairs_.i[k], b = pairs_.j[k];
    t.force[b] += l.force;
    t.force[a] -= l.force;
    t.contact[a] = t.contact[b] = 1;
    if (elastic_loads) {
      t.elastic[b] += l.elastic;
      t.elastic[a] -= l.elastic;
      t.s_elastic.noalias() += l.elastic * l.branch.transpose();
    }
    if (frictional) {
      t.moment[a] -= l.moment_a;
      t.moment[b] -= l.moment_b;
    }
    t.s.noalias() += l.force * l.branch.transpose();
    t.kcell += l.kcell;
    t.kmax = std::max(t.kmax, l.k_normal);
    ++t.touching;
  };
  const std::size_t np = pairs_.size();
  const int threads = std::min<int>(opt_.threads, std::max<std::size_t>(1, np / 256));
  if (threads <= 1) {
    LoadSums t{force_.data(), elastic_force_.data(), moment_.data(), in_contact_.data()};
    PairLoad l;
    for (std::size_t k = 0; k < np; ++k)
      if (pair_load(k, l)) add_load(t, k, l);
    s = t.s;
    s_elastic = t.s_elastic;
    kcell = t.kcell;
    kmax = t.kmax;
    touching = t.touching;
  } else {
    // Each thread sums its static share of the pairs into its own grain arrays (kept in
    // its cache), then the threads add them up per grain: the sums are associated by
    // thread, so the bits depend on the thread count (not on the run).
    if (static_cast<int>(thread_force_.size()) < threads) {
      thread_force_.resize(threads);
      thread_elastic_.resize(threads);
      thread_moment_.resize(threads);
      thread_contact_.resize(threads);
      thread_sums_.resize(threads);
    }
    const long npl = static_cast<long>(np);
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
      PairLoad l;
#pragma omp for schedule(static)
      for (long k = 0; k < npl; ++k)
        if (pair_load(static_cast<std::size_t>(k), l)) add_load(t, static_cast<std::size_t>(k), l);
      thread_sums_[id] = t;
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
    for (int th = 0; th < team; ++th) {
      const LoadSums& t = thread_sums_[th];
      s += t.s;
      s_elastic += t.s_elastic;
      kcell += t.kcell;
      kmax = std::max(kmax, t.kmax);
      touching += t.touching;
    }
  }
  Mat3 s_kinetic = Mat3::Zero();
  for (int q = 0; q < n; ++q) s_kinetic.noalias() += mass_[q] * u[q] * u[q].transpose();
  const double vol = p.cell.volume();
  s += s_kinetic;
  s_elastic += s_kinetic;
  stress_ = 0.5 * (s + s.transpose()) / vol;
  // The static stress and grain loads are what check() judges: only at the steps that
  // ask for them (every check_interval), not at every step.
  if (elastic_loads) static_stress_ = 0.5 * (s_elastic + s_elastic.transpose()) / vol;
  for (int a = 0; a < 3; ++a) cell_stiffness_[a] = kcell[a] / (p.cell.length[a] * p.cell.length[a]);
  k_normal_max_ = kmax;
  touching_ = touching;
}

void DemSolver::rebuild_pairs(const Packing& p, double skin) {
  pairs_.rebuild(p, skin);
  const std::size_t np = pairs_.size();
  pair_eff_radius_.resize(np);
  pair_eff_mass_.resize(np);
  for (std::size_t k = 0; k < np; ++k) {
    const int a = pairs_.i[k], b = pairs_.j[k];
    pair_eff_radius_[k] = p.radius[a] * p.radius[b] / (p.radius[a] + p.radius[b]);
    pair_eff_mass_[k] = mass_[a] * mass_[b] / (mass_[a] + mass_[b]);
  }
}

void DemSolver::export_state(Packing& p) const {
  for (int k = 0; k < p.size(); ++k) p.position[k] = p.cell.wrap(p.position[k]);
  pairs_.store_history(p.contacts);
  p.pressure = opt_.pressure;
}

bool DemSolver::static_criteria_met(const EquilibriumReport& r) const {
  const double tol = opt_.criteria.tol_force;
  return r.max_force_residual < tol && r.max_moment_residual < tol && r.stress_error < tol;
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
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  p.validate();
  const int n = p.size();
  const double P = opt_.pressure;
  const bool frictional = p.material.friction > 0.0;
  const bool stress_control = opt_.cell_control == CellControl::Stress;
  if (!stress_control) p.cell.strain_rate.setZero();
  if (!frictional)
    for (auto& w : p.angular_velocity) w.setZero();  // mu = 0: rotations play no part

  mass_.resize(n);
  inv_mass_.resize(n);
  inv_inertia_.resize(n);
  double m_total = 0.0, m_min = INFINITY;
  for (int k = 0; k < n; ++k) {
    mass_[k] = p.mass(k);
    inv_mass_[k] = 1.0 / mass_[k];
    inv_inertia_[k] = 1.0 / p.inertia(k);
    m_total += mass_[k];
    m_min = std::min(m_min, mass_[k]);
  }
  force_.assign(n, Vec3::Zero());
  elastic_force_.assign(n, Vec3::Zero());
  moment_.assign(n, Vec3::Zero());
  in_contact_.assign(n, 0);

  const double a = p.mean_diameter();
  const double m = m_total / n;
  const double time_unit = std::sqrt(m / (a * P));           // sqrt(m/(aP)), s
  const double rate_max = opt_.inertia_max / time_unit;     // eq. (8)
  const double contraction_max =
      opt_.inertia_max_contraction > 0.0 ? opt_.inertia_max_contraction / time_unit : rate_max;
  const double skin = opt_.skin * a;
  const double rmax = *std::max_element(p.radius.begin(), p.radius.end());
  const double cell_mass = opt_.cell_mass_factor * m_total;
  // Stiffness floor: K_N at the typical deflection h = a / kappa of pressure P.
  const double kappa = reduced_stiffness(p.material, P);
  const double k_floor =
      hertz_normal_stiffness(p.material.effective_modulus(), a / 4.0, a / kappa);

  auto time_step = [&] {
    return opt_.time_step_fraction * std::sqrt(m_min / std::max(k_normal_max_, k_floor));
  };

  rebuild_pairs(p, skin);
  pairs_.load_history(p.contacts);
  Vec3 build_length = p.cell.length;
  double travel = 0.0;  // upper bound of any grain's displacement since the last build

  DemSummary sum;
  double dt = 0.0;
  compute_forces(p, 0.0, true);
  dt = time_step();
  // Cell acceleration from the current stress (affine stiffness sets the damping).
  auto cell_accel = [&](int ax) {
    const double L = p.cell.length[ax];
    const double drive = (stress_(ax, ax) - P) * p.cell.volume() / (cell_mass * L * L);
    const double eta = 2.0 * opt_.cell_damping * std::sqrt(cell_stiffness_[ax] / cell_mass);
    return drive - eta * p.cell.strain_rate[ax];
  };

  // Half kick of grains (m u' = F - m eps_dot . u, I w' = M) and of the cell.
  auto half_kick = [&] {
    for (int k = 0; k < n; ++k)
      p.velocity[k] += 0.5 * dt *
                       (force_[k] * inv_mass_[k] - p.cell.strain_rate.cwiseProduct(p.velocity[k]));
    if (frictional)
      for (int k = 0; k < n; ++k) p.angular_velocity[k] += 0.5 * dt * inv_inertia_[k] * moment_[k];
    if (stress_control)
      for (int ax = 0; ax < 3; ++ax) {
        double& e = p.cell.strain_rate[ax];
        e = std::clamp(e + 0.5 * dt * cell_accel(ax), -contraction_max, rate_max);
      }
  };

  auto last_progress = t0, last_checkpoint = t0;
  // The mean static stress relative to P at each check (DemSummary::min_stress_ratio).
  auto track_stress = [&] {
    const double ratio = static_stress_.trace() / (3.0 * P);
    if (!(sum.min_stress_ratio <= ratio)) sum.min_stress_ratio = ratio;  // NaN at first
  };
  sum.residual = check(p);
  track_stress();
  long step = 0;
  double sim_time = 0.0;
  auto report_progress = [&] {
    if (!opt_.progress) return;
    DemProgress pr;
    pr.step = step;
    pr.time = sim_time / time_unit;
    pr.mean_stress = stress_.trace() / 3.0;
    pr.solid_fraction = p.solid_fraction();
    pr.coordination = 2.0 * touching_ / n;
    pr.residual = sum.residual;
    opt_.progress(pr);
  };

  for (;;) {
    if (sum.residual.equilibrium && stress_control) {
      sum.termination = Termination::Converged;
      sum.message = "equilibrium reached";
      break;
    }
    if (step >= opt_.max_steps) {
      sum.termination = Termination::NoConvergence;
      sum.message = "step budget (" + std::to_string(opt_.max_steps) + ") used up";
      break;
    }
    p.position_fine.clear();  // the DEM moves the rounded positions and cell (no-op after
    p.cell.length_fine.setZero();  // step 0)
    half_kick();
    // Drift: fluctuating motion, then the affine map of positions and cell.
    double vmax2 = 0.0;
    const Vec3 g = (Vec3::Ones() + dt * p.cell.strain_rate);
    for (int k = 0; k < n; ++k) {
      p.position[k] = (p.position[k] + dt * p.velocity[k]).cwiseProduct(g);
      vmax2 = std::max(vmax2, p.velocity[k].squaredNorm());
    }
    p.cell.length = p.cell.length.cwiseProduct(g);
    travel += std::sqrt(vmax2) * dt;
    // Rebuild when a pair might have come within reach unseen: relative motion of two
    // grains (2 travel) plus the affine change of the longest listed pair.
    const double strain = (p.cell.length.cwiseQuotient(build_length) - Vec3::Ones()).cwiseAbs().maxCoeff();
    if (2.0 * travel + (2.0 * rmax + skin) * strain >= skin) {
      for (int k = 0; k < n; ++k) p.position[k] = p.cell.wrap(p.position[k]);
      rebuild_pairs(p, skin);
      build_length = p.cell.length;
      travel = 0.0;
      ++sum.rebuilds;
    }
    compute_forces(p, dt, (step + 1) % opt_.check_interval == 0);
    half_kick();
    ++step;
    sim_time += dt;
    dt = time_step();

    if (step % opt_.check_interval == 0) {
      sum.residual = check(p);
      track_stress();
      if (opt_.quench_free_grains && !sum.residual.equilibrium && static_criteria_met(sum.residual))
        sum.quenched += quench_free_grains(p);
      if (!std::isfinite(sum.residual.max_force_residual) || !std::isfinite(p.cell.length.sum())) {
        sum.termination = Termination::NumericalFailure;
        sum.message = "non-finite forces or cell at step " + std::to_string(step);
        break;
      }
      const auto now = clock::now();
      if (std::chrono::duration<double>(now - last_progress).count() >= opt_.progress_seconds) {
        last_progress = now;
        report_progress();
        if (opt_.interrupted && opt_.interrupted()) {
          sum.termination = Termination::Interrupted;
          sum.message = "interrupted at step " + std::to_string(step);
          break;
        }
      }
      if (opt_.checkpoint &&
          std::chrono::duration<double>(now - last_checkpoint).count() >= opt_.checkpoint_seconds) {
        last_checkpoint = now;
        Packing copy = p;
        export_state(copy);
        opt_.checkpoint(copy, step);
      }
    }
  }
  for (int k = 0; k < n; ++k) p.position[k] = p.cell.wrap(p.position[k]);
  compute_forces(p, 0.0, true);  // loads of the final state (a zero step: history unchanged)
  export_state(p);
  sum.residual = check(p);
  if (sum.termination == Termination::Converged && !sum.residual.equilibrium)
    sum.termination = Termination::NoConvergence;
  report_progress();
  sum.steps = step;
  sum.simulated_time = sim_time / time_unit;
  sum.wall_seconds = std::chrono::duration<double>(clock::now() - t0).count();
  return sum;
}

}  // namespace granpack
