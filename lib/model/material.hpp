#pragma once
// Grain material and contact-law parameters (paper section II.A). SI units.
#include <string>

namespace granpack {

struct Material {
  double young = 70e9;      // E, Pa (glass)
  double poisson = 0.3;     // nu
  double friction = 0.3;    // mu, Coulomb coefficient on the elastic forces
  double density = 2500.0;  // kg/m^3
  double damping = 0.98;    // zeta, fraction of the critical normal damping, eq. (3)-(4)
  // Elastic limit: the largest shear stress tau_max (eq. 9) the grains carry without
  // breaking or yielding, Pa. Only warned about, never enforced; not stored in state
  // files. Glass: the paper finds glass beads overloaded from P ~ 10 MPa on (section
  // II.A); there, at the mean contact force with z Phi = 4, eq. (8) gives
  // p_max / E~ = 0.85 kappa^(-1/2) = 0.043 (kappa = 390), p_max = 3.3 GPa and
  // tau_max = 0.31 p_max = 1.0 GPa. The largest contacts (N ~ 4 <N>) reach it from
  // about 2.5 MPa on.
  double max_shear_stress = 1.0e9;

  // E~ = E / (1 - nu^2), Pa.
  double effective_modulus() const { return young / (1.0 - poisson * poisson); }
  // alpha_T = (2 - 2 nu) / (2 - nu), eq. (2).
  double tangential_ratio() const { return (2.0 - 2.0 * poisson) / (2.0 - poisson); }

  // Throws std::invalid_argument naming the parameter, its value and the allowed range.
  void validate() const;
};

// kappa = (E~ / P)^(2/3), eq. (6).
double reduced_stiffness(const Material& material, double pressure);

}  // namespace granpack
