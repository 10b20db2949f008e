#include "model/material.hpp"

#include <cmath>

namespace granpack {

void Material::validate() const { check_fields(*this, "Material"); }

double reduced_stiffness(const Material& material, double pressure) {
  return std::pow(material.effective_modulus() / pressure, 2.0 / 3.0);
}

}  // namespace granpack
