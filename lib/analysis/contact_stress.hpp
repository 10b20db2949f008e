#pragma once
// Stresses inside the grains at their contacts (paper section II.A, eqs. 8-9, after
// Johnson 1985): whether the elastic model still describes the material. A Hertzian
// contact carrying the normal force N has, at its centre, the pressure
//   p_max = (3 N E~^2 / (2 pi^3 R*^2))^(1/3),  Pa,
// which for equal spheres of diameter a (R* = a/4) is the paper's
// (2 3^(1/3) / pi) E~^(2/3) a^(-2/3) N^(1/3); the largest shear stress, below the
// surface, is tau_max = 0.31 p_max (nu = 0.3; eq. 9).
#include <string>

#include "contact/static_forces.hpp"
#include "model/packing.hpp"

namespace granpack {

// tau_max / p_max of eq. (9), for nu = 0.3 (Johnson 1985).
constexpr double kShearToContactPressure = 0.31;

// Small strain: Hertz's law (eq. 1) holds while the contact radius c = sqrt(R* h) is
// small beside the grain: for equal spheres c/R = sqrt(h/a), 0.32 at h/a = 0.1. The
// paper's stiffest state (100 MPa, kappa = 84) has h/a ~ 1/kappa = 0.012 on average.
constexpr double kMaxOverlapRatio = 0.1;  // largest h / (R_i + R_j)

struct ContactStressPeak {
  double p_max = 0.0;    // largest Hertz contact pressure in the packing, Pa
  double tau_max = 0.0;  // kShearToContactPressure p_max, Pa
  int i = -1, j = -1;    // the pair that carries it (-1: no contact)
  double overlap_ratio = 0.0;          // largest h / (R_i + R_j) over the contacts
  int overlap_i = -1, overlap_j = -1;  // its pair
};

// The most loaded contact of `forces` (elastic normal forces of `packing`).
ContactStressPeak contact_stress_peak(const Packing& packing, const ContactForces& forces);

// "" when peak.overlap_ratio <= kMaxOverlapRatio; else "grains I and J overlap by h/a =
// X, past the small-strain bound 0.1 of the Hertz law".
std::string overlap_warning(const ContactStressPeak& peak);

// "" when peak.tau_max <= packing.material.max_shear_stress; else the warning: "the
// largest shear stress in the grains, tau_max = X Pa at the contact of grains I and J
// (p_max = Y Pa, eqs. 8-9), passes the material's elastic limit Z Pa: ...".
std::string elastic_limit_warning(const Packing& packing, const ContactStressPeak& peak);

}  // namespace granpack
