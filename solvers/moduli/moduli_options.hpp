#pragma once
// Options of the elastic moduli of an equilibrium state (elastic_moduli.hpp), declared once
// in a field list (model/option_fields.hpp) that drives validate() and the CLI options of
// `granpack moduli` and `cycle --moduli`.
#include <string>

#include "model/option_fields.hpp"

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
  // Lowest eigenvalues of the backbone stiffness in the stability certificate. [0, 64].
  int eigenvalues = 6;
  // Backbone: a contact carries force when N > rattler_threshold <N> (BackboneOptions,
  // paper I section III.A). [0, 1).
  double rattler_threshold = 1e-4;
  // Rigid when the lowest eigenvalue of the backbone stiffness exceeds this times the
  // mean contact stiffness <K_N> (K~ is known to ~1e-16 <K_N> per entry). (0, 1).
  double eigen_tolerance = 1e-10;
  // Neighbour-search skin, in mean diameters (NetworkModel). (0, 1).
  double skin = 0.1;

  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    visit(FieldInfo("contacts", "Contact response: stick (every contact elastic, K_N and K_T: "
                                "paper III), sliding (contacts on the Coulomb cone slide: the "
                                "loading response) or frictionless (K_T = 0, no rotations)"),
          choice(o.contacts, {"stick", "sliding", "frictionless"}, to_string,
                 contact_treatment_from_string));
    visit(FieldInfo("eigenvalues", "Lowest eigenvalues of the stability certificate (0: none)")
              .in(closed_range(0.0, 64.0)),
          o.eigenvalues);
    visit(FieldInfo("rattler_threshold", "A contact carries force when N > this <N> (the "
                                         "backbone; rattlers are excluded)")
              .in(closed_open_range(0.0, 1.0)),
          o.rattler_threshold);
    visit(FieldInfo("eigen_tolerance", "Rigid when the lowest eigenvalue exceeds this <K_N>")
              .in(open_range(0.0, 1.0)).grouped(kDiagnostics),
          o.eigen_tolerance);
    visit(FieldInfo("moduli_skin", "Neighbour-search skin of the moduli, in mean diameters")
              .in(open_range(0.0, 1.0)).programmatic(),
          o.skin);
  }
  // Throws InputError "ModuliOptions::NAME = VALUE. Violated constraint: RANGE."
  void validate() const;
};

}  // namespace granpack
