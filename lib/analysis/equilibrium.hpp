#pragma once
// The paper's equilibrium test (section III.A): all four criteria at once.
//   every force component     < eps_F P a^2
//   every moment component    < eps_F P a^3
//   |sigma_aa - P| / P        < eps_F        (a = 1, 2, 3)
//   kinetic energy per grain  < eps_E P a^3
// a is the mean diameter. Residuals are reported in these reduced units.
// Two readings of which loads and which kinetic energy (CriteriaMode, docs/model.md):
// strict, the default, and the paper's words as written.
#include <string>
#include <vector>

#include "model/option_fields.hpp"
#include "model/packing.hpp"
#include "model/vec.hpp"

namespace granpack {

enum class CriteriaMode {
  // Criteria 1 and 3 on the elastic forces only (no viscous N^v of eq. (2)); criterion 4
  // counts the affine motion of the cell. What a solver reports is then what `analyze`
  // finds in the state file: a state still moving cannot pass.
  Strict,
  // Section III.A literally: "the total force on each grain", the stress of eq. (5) with
  // the total contact forces (elastic + viscous), and the kinetic energy of the grains'
  // own (fluctuating) translation and rotation, without the cell's affine motion.
  Paper,
};
std::string to_string(CriteriaMode mode);
CriteriaMode criteria_mode_from_string(const std::string& s);  // throws InputError

struct EquilibriumCriteria {
  double tol_force = 1e-4;   // eps_F (paper default)
  double tol_energy = 1e-7;  // eps_E (paper default)
  CriteriaMode mode = CriteriaMode::Strict;

  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    visit(FieldInfo("tol_force", "eps_F: equilibrium when every force component < eps_F P a^2, "
                                 "every moment component < eps_F P a^3 and |sigma_aa - P|/P < eps_F")
              .in(above(0.0)),
          o.tol_force);
    visit(FieldInfo("tol_energy", "eps_E: equilibrium needs a kinetic energy per grain < eps_E P a^3")
              .in(above(0.0)),
          o.tol_energy);
    visit(FieldInfo("criteria", "Which loads the equilibrium test judges (docs/model.md): strict = "
                                "the elastic forces and stress, the cell's affine motion counted "
                                "as kinetic energy; paper = section III.A as written: the total "
                                "forces (elastic + viscous), no affine term"),
          choice(o.mode, {"strict", "paper"}, to_string, criteria_mode_from_string));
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
// pressure: the target P (Pa). The loads are judged as given (a static network has no
// viscous forces); criteria.mode decides whether the kinetic energy counts the affine
// motion (Strict) or not (Paper).
EquilibriumReport check_equilibrium(const Packing& packing, const std::vector<Vec3>& force,
                                    const std::vector<Vec3>& moment, const Mat3& stress,
                                    double pressure, const EquilibriumCriteria& criteria);

// The loads of a dynamic state, with and without the viscous forces (the DEM's).
struct DynamicLoads {
  const std::vector<Vec3>& elastic_force;  // net elastic contact force per grain, N
  const std::vector<Vec3>& total_force;    // the same with the viscous forces, N
  const std::vector<Vec3>& moment;         // net moment per grain, N m
  const Mat3& elastic_stress;              // eq. (5) with the elastic forces, Pa
  const Mat3& total_stress;                // eq. (5) with the total forces, Pa
};

// The test on the loads criteria.mode names: elastic (Strict) or total (Paper).
EquilibriumReport check_equilibrium(const Packing& packing, const DynamicLoads& loads,
                                    double pressure, const EquilibriumCriteria& criteria);

// Kinetic energy, J (sum over grains): fluctuating translation and rotation, plus, when
// include_affine, the affine motion of the cell (eps_dot_a x_a about the cell centre).
double kinetic_energy(const Packing& packing, bool include_affine = true);

}  // namespace granpack
