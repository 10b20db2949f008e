#pragma once
// Options of the elastic moduli of an equilibrium state (elastic_moduli.hpp).
#include <string>

namespace granpack {

// How the contacts respond to the strain increment (paper III, section II).
//   Stick: every contact elastic, K_N and K_T (paper III's stiffness matrix).
//   Sliding: contacts on the Coulomb cone (|T| >= (1 - 1e-9) mu N) slide, T = mu N t^
//     (the loading response: their K_T drops out, mu K_N couples N to the sliding
//     direction); the others stick.
//   Frictionless: K_T = 0 and no rotations: the state's friction is set to 0 (normal
//     forces and K_N only; a frictional state's tangential forces are dropped).
enum class ContactTreatment { Stick, Sliding, Frictionless };
ContactTreatment contact_treatment_from_string(const std::string& s);  // throws InputError
std::string to_string(ContactTreatment t);

struct ModuliOptions {
  ContactTreatment contacts = ContactTreatment::Stick;  // the response of paper III
  // Lowest eigenvalues of the backbone stiffness in the stability certificate. [0, 65).
  int eigenvalues = 6;
  // Backbone: a contact carries force when N > rattler_threshold <N> (BackboneOptions,
  // paper I section III.A). [0, 1).
  double rattler_threshold = 1e-4;
  // Rigid when the lowest eigenvalue of the backbone stiffness exceeds this times the
  // mean contact stiffness <K_N> (K~ is known to ~1e-16 <K_N> per entry). (0, 1).
  double eigen_tolerance = 1e-10;
  // Neighbour-search skin, in mean diameters (NetworkModel). (0, 1).
  double skin = 0.1;

  // Throws InputError naming the field, its value and the allowed range.
  void validate() const;
};

}  // namespace granpack
