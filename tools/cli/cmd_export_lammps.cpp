// granpack export-lammps: a state and a LAMMPS input that relaxes it at pressure P under
// granpack's contact law, on any number of MPI ranks, and stops on the paper's four
// equilibrium criteria (docs/cli.md, "export-lammps"). No MPI in granpack: LAMMPS is the
// parallel engine, granpack reads its final dump back (convert) and analyses it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "contact/hertz_mindlin.hpp"
#include "io/lammps_data.hpp"
#include "io/state_io.hpp"
#include "io/text_fields.hpp"
#include "model/errors.hpp"
#include "model/material.hpp"

namespace granpack::cli {

namespace fs = std::filesystem;

namespace {

struct ExportArgs {
  std::string state, out;
  double pressure = 0.0;     // Pa; 0: the state's own
  double tol_force = 1e-4;   // eps_F (paper)
  double tol_energy = 1e-7;  // eps_E (paper)
  long max_steps = 10000000;
  int check_every = 100;
  double dt_fraction = 0.1;  // granpack DEM's default (solvers/dem/dem_options.hpp)
  double skin = 0.05;        // mean diameters, granpack DEM's default
  double pdamp = 1.0;        // barostat period Pdamp, in the cell's own period (below)
  double drag = 2.0;         // fix nph drag: the barostat's velocity decays at drag / Pdamp
  double viscous = 0.1;      // fix viscous gamma, in sqrt(m K_N(a/kappa)) (see below)
};

// Tsuji's damping prefactor alpha(e) of LAMMPS's `damping tsuji` (pair_granular.cpp:
// alpha = 1.2728 - 4.2783 e + ... + 4.8218 e^6), decreasing from 1.2728 at e = 0 to ~0 at 1.
double tsuji_alpha(double e) {
  static const double c[7] = {1.2728, -4.2783, 11.087, -22.348, 27.467, -18.022, 4.8218};
  double s = 0.0;
  for (int k = 6; k >= 0; --k) s = s * e + c[k];
  return s;
}

// LAMMPS's tsuji damping force alpha sqrt(m* k) hdot, with k = (4/3) E_eff sqrt(R* h) =
// (2/3) K_N (hertz/material: E_eff = E~/2), is the paper's N^v = zeta sqrt(2 m K_N) hdot
// = 2 zeta sqrt(m* K_N) hdot (eqs. 3-4) when alpha = zeta sqrt(6): the same law. Tsuji's
// alpha reaches 1.2728 at most (e = 0), i.e. zeta <= 0.5196. Returns the restitution
// coefficient e in [0, 1] with alpha(e) = zeta sqrt(6), or 0 (the closest) above that.
double tsuji_restitution(double zeta) {
  const double target = zeta * std::sqrt(6.0);
  if (target >= tsuji_alpha(0.0)) return 0.0;
  double lo = 0.0, hi = 1.0;  // alpha(lo) > target >= alpha(hi)
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (tsuji_alpha(mid) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The numbers the input needs, SI.
struct RelaxSetup {
  double pressure = 0, diameter = 0, mass = 0;
  double time_step = 0, skin = 0, pdamp = 0, ptemp = 0, gamma = 0;
  double restitution = 0, lammps_zeta = 0;
};

// The period 2 pi / omega of the cell's oscillation on the packing's stiffness with granpack's
// cell mass M = n m: per axis, k = dF/d(eps) ~ z Phi K_N V / (3 pi a) (the Hertz network at
// coordination z, K_N at the typical deflection) against the inertia M L^2, i.e.
// omega = sqrt(z / 18) (a / L) sqrt(K_N / m). An estimate, for the barostat's time scale.
double cell_period(const Packing& p, double k_normal) {
  const double z = std::max(4.0, 2.0 * p.contacts.size() / p.size());
  const double length = std::cbrt(p.cell.volume());
  const double omega =
      std::sqrt(z / 18.0) * (p.mean_diameter() / length) * std::sqrt(k_normal / p.mean_mass());
  return 2.0 * M_PI / omega;
}

// dt = fraction sqrt(m_min / K_N,max), K_N,max over the touching pairs with the floor
// K_N(a/kappa) of pressure P: granpack DEM's rule (solvers/dem/dem_solver.cpp).
RelaxSetup relax_setup(const Packing& p, const ExportArgs& a, double pressure) {
  RelaxSetup s;
  s.pressure = pressure;
  s.diameter = p.mean_diameter();
  s.mass = p.mean_mass();
  const double modulus = p.material.effective_modulus();
  const double k_floor = hertz_normal_stiffness(
      modulus, s.diameter / 4.0, s.diameter / reduced_stiffness(p.material, pressure));
  double k_max = k_floor, m_min = p.mass(0);
  for (int k = 0; k < p.size(); ++k) m_min = std::min(m_min, p.mass(k));
  for (std::size_t c = 0; c < p.contacts.size(); ++c) {
    const int i = p.contacts.i[c], j = p.contacts.j[c];
    Vec3 r;
    const double h = p.overlap(i, j, r);
    const double eff_radius = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
    k_max = std::max(k_max, hertz_normal_stiffness(modulus, eff_radius, h));
  }
  s.time_step = a.dt_fraction * std::sqrt(m_min / k_max);
  s.skin = a.skin * s.diameter;
  s.pdamp = a.pdamp * cell_period(p, k_floor);
  // fix nph's barostat mass W = (N + 1) k_B T0 Pdamp^2 sets eps_ddot = (sigma - P) V / W;
  // granpack's cell, M L_ddot = (sigma - P) Omega / L with M = the grains' mass, is
  // W = M L^2. T0 (ptemp) is chosen to give that W: the grains' own kinetic temperature,
  // nearly 0 in a packing at rest, would give W ~ 0 and an unstable barostat.
  const double boltzmann = 1.380649e-23;  // J/K, LAMMPS units si
  const double length = std::cbrt(p.cell.volume());
  s.ptemp =
      s.mass * p.size() * length * length / ((p.size() + 1.0) * boltzmann * s.pdamp * s.pdamp);
  // fix viscous: F = -gamma v on every grain, gamma = c sqrt(m K_N(a/kappa)): c of the
  // critical damping of one grain on one contact at the typical deflection of pressure P.
  s.gamma = a.viscous * std::sqrt(s.mass * k_floor);
  s.restitution = tsuji_restitution(p.material.damping);
  s.lammps_zeta = tsuji_alpha(s.restitution) / std::sqrt(6.0);
  return s;
}

std::string num(double x) { return detail::format_double(x); }

void write_law(std::ostream& o, const Material& m, const RelaxSetup& s) {
  o << "# granpack's law (docs/model.md) in pair_style granular: hertz/material gives\n"
       "# N = (2/3) E~ sqrt(R* h) h (eq. 1); mindlin_rescale/force is the incremental\n"
       "# T <- T - K_T du_T with K_T = 8 G_eff a_c = alpha_T K_N (eq. 2), scaled by\n"
       "# K_T(new)/K_T(old) when the contact unloads; no tangential viscosity (0.0).\n"
       "# damping tsuji: alpha sqrt(m* (2/3) K_N) hdot = zeta sqrt(2 m K_N) hdot (eqs. 3-4)\n"
       "# with alpha = zeta sqrt(6); restitution "
    << num(s.restitution) << " gives zeta = " << num(s.lammps_zeta)
    << " (granpack's: " << num(m.damping)
    << (s.lammps_zeta < m.damping - 1e-9 ? ", above Tsuji's range" : "")
    << ").\n"
       "# At mu = 0 no tangential force and no history: linear_nohistory with zero stiffness.\n"
       "pair_style granular\n"
       "pair_coeff * * hertz/material "
    << num(m.young) << ' ' << num(s.restitution) << ' ' << num(m.poisson)
    << (m.friction > 0.0 ? " tangential mindlin_rescale/force NULL 0.0 " + num(m.friction)
                         : std::string(" tangential linear_nohistory 0.0 0.0"))
    << " damping tsuji\n";
}

// max(x, y) as LAMMPS's equal-style formulas have it (no two-argument max or ternary in
// the 2021 versions): (x + y + |x - y|) / 2.
std::string formula_max(const std::string& x, const std::string& y) {
  return "0.5*((" + x + ")+(" + y + ")+abs((" + x + ")-(" + y + ")))";
}
std::string formula_max(const std::string& x, const std::string& y, const std::string& z) {
  return formula_max(formula_max(x, y), z);
}

void write_criteria(std::ostream& o, const ExportArgs& a) {
  o << "# The four criteria of section III.A, reduced as in granpack analyze:\n"
       "# forces in P a^2, moments in P a^3, stresses relative to P, energy per grain in P a^3.\n"
       "variable P equal ${pressure}\n"
       "variable a equal ${diameter}\n"
       "variable eps_F equal "
    << num(a.tol_force) << "\nvariable eps_E equal " << num(a.tol_energy)
    << "\n"
       "variable afx atom abs(fx)\nvariable afy atom abs(fy)\nvariable afz atom abs(fz)\n"
       "compute torque all property/atom tqx tqy tqz\n"
       "variable atx atom abs(c_torque[1])\nvariable aty atom abs(c_torque[2])\n"
       "variable atz atom abs(c_torque[3])\n"
       "compute fmax all reduce max v_afx v_afy v_afz v_atx v_aty v_atz\n"
       "compute ktr all ke\n"
       "compute krot all erotate/sphere\n"
       "compute sigma all pressure thermo_temp\n"
       "variable sxx equal abs(c_sigma[1]-v_P)\nvariable syy equal abs(c_sigma[2]-v_P)\n"
       "variable szz equal abs(c_sigma[3]-v_P)\n"
       "variable force equal ("
    << formula_max("c_fmax[1]", "c_fmax[2]", "c_fmax[3]") << ")/(v_P*v_a^2)\n"
    << "variable moment equal (" << formula_max("c_fmax[4]", "c_fmax[5]", "c_fmax[6]")
    << ")/(v_P*v_a^3)\n"
    << "variable stress equal (" << formula_max("v_sxx", "v_syy", "v_szz") << ")/v_P\n"
    << "variable energy equal (c_ktr+c_krot)/atoms/(v_P*v_a^3)\n"
       "variable equilibrium equal "
       "(v_force<v_eps_F)&&(v_moment<v_eps_F)&&(v_stress<v_eps_F)&&(v_energy<v_eps_E)\n";
}

std::string relax_input(const Packing& p, const ExportArgs& a, const RelaxSetup& s) {
  std::ostringstream o;
  o << "# granpack export-lammps: relax the state in `data` at P = " << num(s.pressure)
    << " Pa, on any number of ranks:\n"
       "#   mpirun -np 4 lmp -in in.relax\n"
       "# then back to granpack (a dump holds no material or pressure):\n"
       "#   granpack convert final.dump relaxed.gps --young "
    << num(p.material.young) << " --poisson " << num(p.material.poisson) << " --mu "
    << num(p.material.friction) << " --damping " << num(p.material.damping) << " --pressure "
    << num(s.pressure)
    << "\n"
       "# The data file holds no tangential history: every contact starts at T = 0.\n"
       "variable pressure equal "
    << num(s.pressure) << "\nvariable diameter equal " << num(s.diameter)
    << "\n"
       "units si\natom_style sphere\nboundary p p p\nnewton off\ncomm_modify vel yes\n"
       "read_data data\n";
  write_law(o, p.material, s);
  o << "# granpack DEM's time step and skin (dt = " << num(a.dt_fraction)
    << " sqrt(m_min/K_N,max), skin " << num(a.skin)
    << " a)\n"
       "timestep "
    << num(s.time_step) << "\nneighbor " << num(s.skin)
    << " bin\nneigh_modify delay 0 every 1 check yes\n"
       "# Stress control: each L_alpha driven by sigma_aa - P (Nose-Hoover, no chain), with\n"
       "# granpack's cell mass (ptemp), Pdamp = "
    << num(a.pdamp)
    << " of the cell's period, the barostat's drag; a viscous\n"
       "# force -gamma v on the grains.\n"
       "fix move all nph/sphere aniso ${pressure} ${pressure} "
    << num(s.pdamp) << " ptemp " << num(s.ptemp) << " pchain 0 drag " << num(a.drag)
    << "\nfix damp all viscous " << num(s.gamma) << "\n";
  write_criteria(o, a);
  o << "thermo_style custom step atoms press pxx pyy pzz v_force v_moment v_stress v_energy\n"
       "thermo_modify format float %.10g\n"
       "thermo "
    << a.check_every << "\nfix stop all halt " << a.check_every
    << " v_equilibrium == 1 error continue\n"
       "run "
    << a.max_steps
    << "\n"
       "if \"${equilibrium} == 1\" then \"print 'granpack: equilibrium reached at step "
       "$(step)'\" else \"print 'granpack: equilibrium NOT reached in "
    << a.max_steps
    << " steps'\"\n"
       "print \"granpack: force ${force} moment ${moment} stress ${stress} energy ${energy}\"\n"
       "write_dump all custom final.dump id type radius mass x y z vx vy vz omegax omegay "
       "omegaz modify format float %.17g\n";
  return o.str();
}

}  // namespace

Command add_export_lammps(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  ExportArgs& a = *args;
  CLI::App* sub = app.add_subcommand(
      "export-lammps",
      "Write DIR/data (the state as a LAMMPS data file) and DIR/in.relax, a LAMMPS input "
      "that relaxes it at pressure P under granpack's contact law (pair_style granular "
      "hertz/material, mindlin_rescale/force, tsuji damping) with LAMMPS's own stress "
      "control (fix nph/sphere aniso, fix viscous), on any number of MPI ranks, until the "
      "paper's four equilibrium criteria hold; it writes DIR/final.dump, which `granpack "
      "convert` reads back. The tangential history is not exported (a data file has none).");
  sub->add_option("state", a.state, "State file to export")->required()->check(CLI::ExistingFile);
  sub->add_option("--pressure,-p", a.pressure, "Target pressure P, Pa (default: the state's)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--out,-o", a.out, "Directory DIR to write")->required();
  sub->add_option("--tol-force", a.tol_force,
                  "eps_F: forces < eps_F P a^2, moments < eps_F P a^3, |sigma_aa - P| < eps_F P")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--tol-energy", a.tol_energy, "eps_E: kinetic energy per grain < eps_E P a^3")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--max-steps", a.max_steps, "Steps at most")
      ->capture_default_str()
      ->check(CLI::Range(1L, 2000000000L));
  sub->add_option("--check-every", a.check_every, "Steps between two tests of the criteria")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  sub->add_option("--dt-fraction", a.dt_fraction, "dt = fraction sqrt(m_min/K_N,max)")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 0.5));
  sub->add_option("--skin", a.skin, "Neighbour skin, in mean diameters")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--pdamp", a.pdamp,
                  "Barostat period (fix nph/sphere Pdamp), in the cell's estimated period "
                  "2 pi / omega, omega = sqrt(z/18) (a/L) sqrt(K_N(a/kappa)/m)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--drag", a.drag, "fix nph/sphere drag factor (0: none)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--viscous", a.viscous,
                  "fix viscous gamma, in sqrt(m K_N(a/kappa)) (critical damping of one grain "
                  "on one contact at the typical deflection of P)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  return [args] {
    const ExportArgs& a = *args;
    const Packing p = read_state(a.state);
    const double pressure = a.pressure > 0.0 ? a.pressure : p.pressure;
    if (!(pressure > 0.0))
      throw InputError("export-lammps: " + a.state +
                       " records no pressure: give the target with --pressure P (Pa)");
    const RelaxSetup s = relax_setup(p, a, pressure);
    std::error_code ec;
    fs::create_directories(a.out, ec);
    if (ec) throw InputError("export-lammps: cannot create " + a.out + ": " + ec.message());
    std::ostringstream data;
    write_lammps_data(p, data);
    write_text_atomic((fs::path(a.out) / "data").string(), data.str());
    write_text_atomic((fs::path(a.out) / "in.relax").string(), relax_input(p, a, s));
    std::printf(
        "export-lammps: %d grains -> %s/data, %s/in.relax (P %s Pa, dt %s s, %zu "
        "contacts' tangential history not exported)\n",
        p.size(), a.out.c_str(), a.out.c_str(), num(pressure).c_str(), num(s.time_step).c_str(),
        p.contacts.size());
    return kExitOk;
  };
}

}  // namespace granpack::cli
