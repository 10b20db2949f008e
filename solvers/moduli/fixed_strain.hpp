#pragma once
// Equilibrium of the grains in a fixed, strained cell by Newton: the cell lengths and every
// grain taken affinely by L_a -> (1 + e_a) L_a (the strain of `relax --strain --solver
// newton`, and the finite differences of the moduli), then the grains relaxed by Newton on
// the grain block of the network stiffness K~ (NetworkModel) with the cell strains left out
// of the unknowns. The history is frozen at the input state (one increment: the affine jump
// is the tangential displacement of every contact); the unknowns are those of the moduli
// (elastic_moduli.hpp: backbone, rattlers freed, one grain pinned). relax/strained_relax.hpp
// gives the other back-ends.
#include <Eigen/Core>

#include "model/option_fields.hpp"
#include "model/packing.hpp"
#include "model/vec.hpp"

namespace granpack {

struct FixedStrainOptions {
  Vec3 strain = Vec3::Zero();  // e_a, relative change of the cell lengths. |e_a| < 0.1.
  // Every force component < tol_force P a^2 (P the state's pressure) or 10x the round-off
  // floor, whichever is larger. Range (0, 1). relax sets it to --newton-tol.
  double tol_force = 1e-12;
  int max_iterations = 50;  // Newton iterations. Range [1, 1e6].
  // Statuses: false, return mapping at every evaluation (the friction law); true, every
  // contact sticks (the elastic response of the moduli's `stick`; a contact may then carry
  // |T| > mu N). Newton only.
  bool stick = false;
  double skin = 0.1;  // neighbour-search skin, mean diameters. Range (0, 1).

  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    for (int a = 0; a < 3; ++a) {
      static const char* const names[3] = {"strain_xx", "strain_yy", "strain_zz"};
      visit(FieldInfo(names[a], "Strain of the cell (relax --strain exx,eyy,ezz sets the three)")
                .in(open_range(-0.1, 0.1)).programmatic(),
            o.strain[a]);
    }
    visit(FieldInfo("strain_tol", "Force target of the strained relaxation (relax: --newton-tol)")
              .in(open_range(0.0, 1.0)).programmatic(),
          o.tol_force);
    visit(FieldInfo("strain_iterations", "Newton iterations of the strained relaxation")
              .in(closed_range(1.0, 1e6)).programmatic(),
          o.max_iterations);
    visit(FieldInfo("strain_stick", "relax --strain, newton: every contact sticks (the elastic "
                                    "response that `moduli --contacts stick` linearises; |T| may "
                                    "exceed mu N)"),
          o.stick);
    visit(FieldInfo("strain_skin", "Neighbour-search skin, in mean diameters")
              .in(open_range(0.0, 1.0)).programmatic(),
          o.skin);
  }
  void validate() const;  // throws InputError "FixedStrainOptions::NAME = VALUE. ..."
};

struct FixedStrainSummary {
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;  // largest force component over the grain unknowns, P a^2
  // Cauchy stress sigma of the final state (Voigt xx yy zz yz xz xy, compressive positive,
  // eq. (5) static), Pa, from the relaxing model itself: with `stick` a contact may end
  // beyond the Coulomb cone (|T| > mu N, the elastic response the moduli's `stick`
  // linearises), and the written state, read back, would have it projected onto the cone.
  Eigen::Matrix<double, 6, 1> stress = Eigen::Matrix<double, 6, 1>::Zero();
};

// Moves `packing` (history written, velocities zero) to the equilibrium at the strained
// cell. P a^2 uses packing.pressure (> 0 required).
FixedStrainSummary relax_fixed_strain(Packing& packing, const FixedStrainOptions& options);

}  // namespace granpack
