#include "protocol/pressure_cycle.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "analysis/state_report.hpp"
#include "model/errors.hpp"
#include "analysis/elastic_energy.hpp"

namespace granpack {

std::string to_string(Branch b) { return b == Branch::Up ? "up" : "down"; }

std::vector<CycleLevel> cycle_levels(double p0, double pmax, double factor) {
  require_range("p0", p0, 0.0, INFINITY, false);
  require_range("pmax", pmax, 0.0, INFINITY, false);
  require_range("factor", factor, 1.0, INFINITY, false);
  constexpr double kSnap = 1e-9;  // relative
  // A grid level within 0.1 % of pmax is pmax: a user's "3.16228e5" means the grid level
  // 1e4 10^1.5 = 316227.766..., not two levels 7e-7 apart.
  constexpr double kGridSnap = 1e-3;
  if (pmax < p0 * (1.0 - kSnap))
    throw InputError("pmax = " + format_number(pmax) + " Pa: must be >= P0 = " +
                     format_number(p0) + " Pa");
  const double up_steps = std::ceil(std::log(pmax / p0) / std::log(factor) - kGridSnap);
  if (!(2.0 * up_steps + 1.0 <= kMaxCycleLevels))
    throw InputError("factor = " + format_number(factor) + " from P0 = " + format_number(p0) +
                     " Pa to pmax = " + format_number(pmax) + " Pa makes " +
                     format_number(2.0 * up_steps + 1.0) + " levels: at most " +
                     std::to_string(kMaxCycleLevels) + " (a larger factor, or a smaller range)");
  std::vector<double> up{p0};
  if (std::fabs(pmax - p0) > kSnap * pmax) {
    for (int k = 1;; ++k) {
      const double p = p0 * std::pow(factor, k);
      if (std::fabs(p - pmax) <= kGridSnap * pmax || p > pmax) {
        up.push_back(pmax);
        break;
      }
      up.push_back(p);
    }
  }
  std::vector<CycleLevel> levels;
  for (double p : up) levels.push_back({static_cast<int>(levels.size()), Branch::Up, p});
  for (int k = static_cast<int>(up.size()) - 2; k >= 0; --k)
    levels.push_back({static_cast<int>(levels.size()), Branch::Down, up[k]});
  return levels;
}

void CycleOptions::validate() const {
  check_fields(*this, "CycleOptions");
  // The pressure is set per level; any valid level checks the rest.
  level_relax_options(*this, {0, Branch::Up, max_pressure}).validate();
}

RelaxOptions level_relax_options(const CycleOptions& o, const CycleLevel& level) {
  RelaxOptions ro;
  ro.solver = o.solver;
  ro.target.pressure = level.pressure;
  ro.target.criteria = o.dem.criteria;
  ro.target.interrupted = o.dem.interrupted;
  ro.target.on_iteration = o.on_iteration;
  ro.dem = o.dem;
  ro.dem.inertia_max = level.branch == Branch::Up ? o.inertia_up : o.inertia_down;
  ro.dem.inertia_max_contraction = level.branch == Branch::Up ? 0.0 : o.inertia_down_contraction;
  ro.dem.cell_control = CellControl::Stress;
  ro.newton = o.newton;
  ro.automatic = o.automatic;
  ro.minimize = o.minimize;
  return ro;
}

CycleRow make_row(const Packing& packing, const CycleLevel& level, const RelaxSummary& summary,
                  double wall_seconds) {
  const ContactForces forces = compute_static_forces(packing);
  const StateReport rep = analyze_state(packing, forces, level.pressure, {}, &summary.residual);
  const Backbone backbone = find_backbone(packing, forces);
  const ElasticEnergy energy = elastic_energy(packing, forces, backbone);
  CycleRow r;
  r.level = level;
  r.kappa = reduced_stiffness(packing.material, level.pressure);  // eq. (6)
  r.phi = rep.phi;
  r.z = rep.z;
  r.z_star = rep.z_star;
  r.x0 = rep.x0;
  r.Z2 = rep.forces.Z2;
  r.M1 = rep.forces.M1;
  r.M2 = rep.forces.M2;
  r.w_tilde = energy.w_tilde;
  r.Z53_tilde = energy.Z53_tilde;
  r.max_force_residual = summary.residual.max_force_residual;
  static_cast<SolveCost&>(r) = summary;
  r.wall_seconds = wall_seconds;
  r.steps = summary.dem_steps + summary.iterations;
  r.min_stress_ratio = summary.min_stress_ratio;
  return r;
}

double next_switch_tolerance(const RelaxSummary& summary, double base, double final_tol,
                             double retry_factor) {
  const double t = summary.newton_switch_tol > 0.0 ? summary.newton_switch_tol : final_tol;
  return std::min(base, t * retry_factor);
}

LevelOutcome run_level(Packing& packing, const CycleLevel& level, const CycleOptions& o,
                       double switch_tol_force) {
  o.validate();
  const auto t0 = std::chrono::steady_clock::now();
  packing.material.friction = o.friction;
  RelaxOptions ro = level_relax_options(o, level);
  if (switch_tol_force > 0.0) {
    const double scale = switch_tol_force / ro.automatic.switch_tol_force;
    ro.automatic.switch_tol_force = switch_tol_force;
    ro.automatic.switch_tol_energy *= scale;
  }
  LevelOutcome out;
  out.summary = relax(packing, ro);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.row = make_row(packing, level, out.summary, wall);
  return out;
}

}  // namespace granpack
