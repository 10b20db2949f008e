#include "moduli/moduli_options.hpp"

#include "model/errors.hpp"

namespace granpack {

ContactTreatment contact_treatment_from_string(const std::string& s) {
  if (s == "stick") return ContactTreatment::Stick;
  if (s == "sliding") return ContactTreatment::Sliding;
  if (s == "frictionless") return ContactTreatment::Frictionless;
  throw InputError("--contacts = '" + s + "': must be stick, sliding or frictionless");
}

std::string to_string(ContactTreatment t) {
  switch (t) {
    case ContactTreatment::Stick: return "stick";
    case ContactTreatment::Sliding: return "sliding";
    case ContactTreatment::Frictionless: return "frictionless";
  }
  return "?";
}

void ModuliOptions::validate() const { check_fields(*this, "ModuliOptions"); }

}  // namespace granpack
