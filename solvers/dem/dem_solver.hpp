#pragma once
// Damped molecular dynamics of the grains and of a stress-controlled periodic cell: the
// paper's own way to reach an equilibrium at pressure P (section II.B, III.A).
//
// Grain positions x_i and fluctuating velocities u_i (the affine part eps_dot . x is not
// stored); the cell lengths follow
//   eps_dot_a' = (sigma_aa - P) Omega / (M L_a^2) - eta_a eps_dot_a,      (cell motion)
// with sigma from eq. (5), kinetic term included, |eps_dot_a| <= I_max sqrt(aP/m). Grains:
//   m u_i' = F_i - m eps_dot . u_i,   I w_i' = M_i,
// integrated by velocity Verlet; the relative velocity of a pair across the cell includes
// the affine term eps_dot . r_ij. Contacts follow the Hertz-Mindlin law of
// contact/hertz_mindlin.hpp. The run ends when the paper's four criteria hold.
#include <vector>

#include "common/solve_target.hpp"
#include "contact/hertz_mindlin.hpp"
#include "contact/pair_list.hpp"
#include "contact/tangential_pass.hpp"
#include "dem/dem_options.hpp"
#include "model/packing.hpp"

namespace granpack {

// DEM's progress report as the shared per-iteration summary (source dem).
IterationSummary iteration_summary(const DemProgress& progress);

// `options` with the target's pressure, criteria and interrupt hook (when set), and its
// on_iteration receiving every DemOptions::progress report (as well as
// DemOptions::progress, when that is set).
DemOptions towards(const DemOptions& options, const SolveTarget& target);
// DEM towards `target` (dem_target.cpp): DemSolver(towards(options, target)).run(packing).
// A free function because DemSolver's constructor validates its options, pressure
// included.
DemSummary run_dem(Packing& packing, const DemOptions& options, const SolveTarget& target);

class DemSolver {
 public:
  explicit DemSolver(DemOptions options);  // validates (throws InputError)

  // Moves `packing` towards equilibrium at options.pressure. Always leaves the packing
  // in its last state (history stored), whatever the termination.
  DemSummary run(Packing& packing);

 private:
  struct RunScales;
  struct RunState;
  // A touching pair's loads: total and elastic force on j, branch vector r, its term of the
  // affine cell stiffness, the moments on i and j (contact_moments), K_N.
  struct PairLoad {
    Vec3 force, branch, kcell;
    Vec3 elastic = Vec3::Zero();  // set only when the elastic loads are asked for
    Vec3 moment_a = Vec3::Zero(), moment_b = Vec3::Zero();  // M_i, M_j; set for mu > 0 only
    double k_normal;
  };
  // Where add_load sums a pair's loads: grain arrays (the solver's own, or one thread's)
  // and the cell sums.
  struct LoadSums {
    Vec3* force = nullptr;
    Vec3* elastic = nullptr;
    Vec3* moment = nullptr;
    char* contact = nullptr;
    Mat3 s = Mat3::Zero(), s_elastic = Mat3::Zero();
    Vec3 kcell = Vec3::Zero();
    double kmax = 0.0;
    long touching = 0;
  };
  // What every pair of one force evaluation shares (copied once: no aliasing with the
  // history the pair loop writes).
  struct ForceStep {
    PairParams law;         // the material's constants (R*, m* per pair)
    Vec3 strain_rate;       // eps_dot, 1/s
    double dt;              // s; 0 leaves the history unchanged
    bool elastic_loads, frictional;
  };

  // run(): the scales of the run, then velocity-Verlet steps (half kick, drift with the
  // pair list rebuilt when needed, forces, half kick) with a check every check_interval.
  RunScales begin_run(Packing& p);
  double time_step(const RunScales& sc) const;
  bool should_stop_before_step(RunState& rs, const RunScales& sc) const;
  void advance(Packing& p, const RunScales& sc, RunState& rs);
  void half_kick(Packing& p, const RunScales& sc, double dt) const;
  double cell_acceleration(const Packing& p, const RunScales& sc, int axis) const;
  void drift(Packing& p, const RunScales& sc, RunState& rs);
  bool check_step(Packing& p, RunState& rs, const RunScales& sc);
  void track_stress(DemSummary& sum) const;
  void report_progress(const Packing& p, const RunState& rs, const RunScales& sc) const;
  DemSummary end_run(Packing& p, RunState& rs, const RunScales& sc);

  // Forces, moments and stress at the current state; with elastic_loads also the grain
  // loads without viscous forces (what the equilibrium test judges).
  void compute_forces(Packing& p, double dt, bool elastic_loads);
  // The force loop over the listed pairs [begin, end) (one thread's block), chunk by chunk
  // of kPassChunk pairs in passes: find_touching, normal_pass, with friction
  // kinematics_pass and tangential_pass, then sum_touching_loads; the chunk's touching
  // pairs in contacts_ from `base` on (the thread's own kPassChunk entries).
  static constexpr std::size_t kPassChunk = 128;
  void sum_block_loads(LoadSums& t, const Packing& p, const ForceStep& f, std::size_t begin,
                       std::size_t end, std::size_t base);
  std::size_t find_touching(const Packing& p, std::size_t begin, std::size_t end,
                            std::size_t base);
  void normal_pass(const ForceStep& f, std::size_t begin, std::size_t count);
  void kinematics_pass(const Packing& p, const ForceStep& f, std::size_t begin, std::size_t count);
  void pair_load(const Packing& p, const ForceStep& f, std::size_t c, PairLoad& out);
  void sum_touching_loads(LoadSums& t, const Packing& p, const ForceStep& f, std::size_t begin,
                          std::size_t count);
  void add_load(LoadSums& t, const ForceStep& f, std::size_t k, const PairLoad& l) const;
  LoadSums sum_loads_threaded(const Packing& p, const ForceStep& f, int threads);
  // Stress (kinetic part added), static stress, cell stiffness, K_N max, contact count.
  void finish_loads(const Packing& p, const LoadSums& sums, bool elastic_loads);
  EquilibriumReport check(const Packing& p) const;
  bool static_criteria_met(const EquilibriumReport& r) const;  // CellControl::Strain: no stress one
  bool grains_at_rest(const EquilibriumReport& r) const;       // static and energy criteria
  bool at_target_length(const Packing& p, const RunScales& sc) const;
  long quench_free_grains(Packing& p);
  // What run() leaves in a packing: positions wrapped, contact history stored, the
  // target pressure set (the final state and every checkpoint copy).
  void export_state(Packing& p) const;
  // pairs_.rebuild, then the per-pair constants R* and m* of the new pairs; new_of_old
  // as for PairList::rebuild.
  void rebuild_pairs(const Packing& p, double skin, const std::vector<int>* new_of_old = nullptr);
  // The grains of p and of the solver's per-grain arrays renumbered along the Morton
  // curve (user_id_ follows); returns new_of_old for the pair list. Empty when n is below
  // DemOptions::renumber_min_grains.
  std::vector<int> renumber_grains_in_space(Packing& p);
  // A copy of p in the user's numbering (runaway_check's messages name the user's grains).
  Packing in_user_order(const Packing& p) const;

  DemOptions opt_;
  PairList pairs_;
  std::vector<Vec3> force_, moment_, elastic_force_;
  std::vector<double> inv_mass_, inv_inertia_, mass_;
  // Per pair of pairs_: R* = R_i R_j / (R_i + R_j), m, and m* = m_i m_j / (m_i + m_j), kg
  // (two divisions a touching pair would otherwise pay at every step).
  std::vector<double> pair_eff_radius_, pair_eff_mass_;
  // Scratch of one chunk of the force loop, kPassChunk entries per thread (no allocation in
  // the loop), one array per quantity in the order the passes read them: the touching pairs (index
  // into pairs_) with their branch vectors r = x_j - x_i (m), R*, m*, then their unit
  // normals, overlaps h (m; R_i + R_j until normal_pass) and normal laws; with friction
  // their kinematics and history (kinematics_pass) and the tangential law's output
  // (tangential_pass); the pairs that separated.
  struct TouchingPairs {
    std::vector<int> pair, opened;
    std::vector<double> rx, ry, rz, eff_radius, eff_mass;
    std::vector<double> nx, ny, nz, overlap, normal_force, k_normal, damping;
    std::vector<double> vx, vy, vz, twist_rate;      // m/s, rad/s
    std::vector<double> tx_old, ty_old, tz_old, nx_old, ny_old, nz_old, overlap_old;
    std::vector<double> tx, ty, tz, vn, redo;        // N, m/s
    void resize(std::size_t n, bool frictional);
    TangentialArrays tangential_arrays();
  } contacts_;
  std::vector<char> in_contact_;  // grain touched something at the last force evaluation
  // The user's number of the solver's grain k; empty while the grains keep the user's order.
  std::vector<int> user_id_;
  Mat3 stress_ = Mat3::Zero();         // last computed, all forces, Pa
  Mat3 static_stress_ = Mat3::Zero();  // the same without viscous forces, Pa
  Vec3 cell_stiffness_ = Vec3::Zero();  // affine sum K_N (r_a n_a)^2 / L_a^2, N/m
  // Per-thread grain sums of the parallel force loop (DemOptions::threads > 1).
  std::vector<std::vector<Vec3>> thread_force_, thread_elastic_, thread_moment_;
  std::vector<std::vector<char>> thread_contact_;
  std::vector<LoadSums> thread_sums_;
  double k_normal_max_ = 0.0;
  long touching_ = 0;
};

}  // namespace granpack
