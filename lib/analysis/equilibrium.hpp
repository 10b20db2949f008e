#pragma once
// The paper's equilibrium test (section III.A): all four criteria at once.
//   every force component     < eps_F P a^2
//   every moment component    < eps_F P a^3
//   |sigma_aa - P| / P        < eps_F        (a = 1, 2, 3)
//   kinetic energy per grain  < eps_E P a^3  (affine motion of the cell included)
// a is the mean diameter. Residuals are reported in these reduced units.
#include <vector>

#include "model/option_fields.hpp"
#include "model/packing.hpp"
#include "model/vec.hpp"

namespace granpack {

struct EquilibriumCriteria {
  double tol_force = 1e-4;   // eps_F (paper default)
  double tol_energy = 1e-7;  // eps_E (paper default)

  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    visit(FieldInfo("tol_force", "eps_F: equilibrium when every force component < eps_F P a^2, "
                                 "every moment component < eps_F P a^3 and |sigma_aa - P|/P < eps_F")
              .in(above(0.0)),
          o.tol_force);
    visit(FieldInfo("tol_energy", "eps_E: equilibrium needs a kinetic energy per grain < eps_E P a^3")
              .in(above(0.0)),
          o.tol_energy);
  }
  void validate() const;  // throws InputError
};

struct EquilibriumReport {
  double max_force_residual = 0.0;   // max |F_i^alpha|, in P a^2
  double max_moment_residual = 0.0;  // max |M_i^alpha|, in P a^3
  double stress_error = 0.0;         // max_alpha |sigma_aa - P| / P
  double kinetic_energy = 0.0;       // per grain, in P a^3 (translation + rotation)
  bool equilibrium = false;
};

// force, moment: net loads on each grain (N, N m); stress: the cell stress tensor (Pa);
// pressure: the target P (Pa).
EquilibriumReport check_equilibrium(const Packing& packing, const std::vector<Vec3>& force,
                                    const std::vector<Vec3>& moment, const Mat3& stress,
                                    double pressure, const EquilibriumCriteria& criteria);

// Kinetic energy, J (sum over grains): fluctuating translation and rotation, plus the
// affine motion of the cell (eps_dot_a x_a about the cell centre).
double kinetic_energy(const Packing& packing);

}  // namespace granpack
