#pragma once
// Grain material and contact-law parameters (paper section II.A). SI units.
#include <string>

#include "model/option_fields.hpp"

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

  // The material's fields (model/option_fields.hpp). A state file keeps the material
  // under its own keys (material.young, ...; io/native_state.cpp), and every command but
  // prepare and ensemble takes it from there; elastic_limit is not in state files.
  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    const char* g = kMaterial;
    visit(FieldInfo("young", "Young modulus E of the grains, Pa (glass: 70e9)").in(above(0.0)).grouped(g),
          o.young);
    visit(FieldInfo("poisson", "Poisson ratio nu of the grains (glass: 0.3)")
              .in(open_range(-1.0, 0.5)).grouped(g),
          o.poisson);
    visit(FieldInfo("mu", "Coulomb friction coefficient of the contacts (paper: 0.3)")
              .in(at_least(0.0)).grouped(g),
          o.friction);
    visit(FieldInfo("density", "Grain density, kg/m^3 (glass: 2500)").in(above(0.0)).grouped(g),
          o.density);
    visit(FieldInfo("damping", "zeta, fraction of the critical normal damping, eq. (3)-(4) "
                               "(paper: 0.98)")
              .in(at_least(0.0)).grouped(g),
          o.damping);
    visit(FieldInfo("elastic_limit", "The grains' elastic limit tau_max (eq. 9), Pa: warned "
                                     "about, never enforced")
              .in(above(0.0)).grouped(g).not_recorded(),
          o.max_shear_stress);
  }

  // check_fields: throws InputError naming the parameter, its value and the allowed range.
  void validate() const;
};

// kappa = (E~ / P)^(2/3), eq. (6).
double reduced_stiffness(const Material& material, double pressure);

}  // namespace granpack
