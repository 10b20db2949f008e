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
