#include "model/material.hpp"

#include <cmath>
#include <stdexcept>

#include "model/errors.hpp"

namespace granpack {

void Material::validate() const {
  require_range("material.young", young, 0.0, INFINITY, false);
  require_range("material.poisson", poisson, -1.0, 0.5, false);
  require_range("material.friction", friction, 0.0, INFINITY, true);
  require_range("material.density", density, 0.0, INFINITY, false);
  require_range("material.damping", damping, 0.0, INFINITY, true);
  require_range("material.max_shear_stress", max_shear_stress, 0.0, INFINITY, false);
}

double reduced_stiffness(const Material& material, double pressure) {
  return std::pow(material.effective_modulus() / pressure, 2.0 / 3.0);
}

}  // namespace granpack
