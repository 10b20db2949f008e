#pragma once
// A random vector of three draws, in a fixed order. C++ leaves the order in which the
// arguments of Vec3(d(rng), d(rng), d(rng)) are evaluated unspecified: GCC draws z first,
// clang x first, so that the same seed gave two gases (the sanitizer build's finding).
// The order here is GCC's, the one every stored state was made with.
#include <random>

#include "model/vec.hpp"

namespace granpack {

template <class Distribution>
Vec3 random_vec3(Distribution& distribution, std::mt19937_64& rng) {
  const double z = distribution(rng);
  const double y = distribution(rng);
  const double x = distribution(rng);
  return Vec3(x, y, z);
}

}  // namespace granpack
