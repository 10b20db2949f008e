#pragma once
// Elastic contact forces of a packing as it stands: every touching pair (found by a
// neighbour search, so a state without contact history works too), its Hertz normal force
// and its tangential force from the stored history (zero for a pair not in the history).
// No viscous part: this is the force network an equilibrium state carries. Used by the
// analyses and as the starting point of the Newton solver.
#include <vector>

#include "contact/hertz_mindlin.hpp"
#include "model/packing.hpp"
#include "model/vec.hpp"

namespace granpack {

struct ContactForces {
  std::vector<int> i, j;
  std::vector<Vec3> branch;        // r_ij = x_j - x_i (minimum image), m
  std::vector<Vec3> normal;        // r_ij / |r_ij|
  std::vector<double> overlap;     // h = R_i + R_j - |r_ij| > 0, m
  std::vector<double> normal_force;  // elastic N >= 0, N
  std::vector<Vec3> tangential;    // T, N (force on j by i)

  std::size_t size() const { return i.size(); }
  Vec3 force(std::size_t c) const { return contact_force(normal_force[c], normal[c], tangential[c]); }
};

ContactForces compute_static_forces(const Packing& packing);

// Net force and moment on every grain from a set of contact forces: the residuals an
// equilibrium must drive to zero (contact_moments, arms contact_arm = R - h/2).
void accumulate_grain_loads(const Packing& packing, const ContactForces& forces,
                            std::vector<Vec3>& force, std::vector<Vec3>& moment);

// Stress tensor, eq. (5): sigma = (1/Omega) [sum_i m_i u_i u_i + sum_c F_c r_c], Pa,
// compressive positive. Symmetrised.
Mat3 stress_tensor(const Packing& packing, const ContactForces& forces);

}  // namespace granpack
