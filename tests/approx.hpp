#pragma once
// doctest::Approx adds a scale of 1 to the tolerance, which makes it absolute for small
// SI numbers (an overlap of 1e-7 m would pass against anything below 1e-7). rel() is a
// purely relative comparison.
#include <doctest/doctest.h>

namespace granpack::test {
inline doctest::Approx rel(double value, double epsilon) {
  return doctest::Approx(value).epsilon(epsilon).scale(0.0);
}
// doctest's default epsilon (~1.2e-5), relative only; chain .epsilon() to tighten.
inline doctest::Approx approx(double value) { return doctest::Approx(value).scale(0.0); }
}  // namespace granpack::test
