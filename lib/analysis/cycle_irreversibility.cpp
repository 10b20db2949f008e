#include "analysis/cycle_irreversibility.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "model/errors.hpp"

namespace granpack {

void IrreversibilityOptions::validate() const {
  require_range("irreversibility.level_tolerance", level_tolerance, 0.0, 0.1, true);
}

namespace {

std::vector<BranchPoint> sorted_branch(const std::vector<BranchPoint>& branch, const char* name) {
  if (branch.empty()) throw InputError(std::string("cycle_irreversibility: empty ") + name + " branch");
  for (std::size_t k = 0; k < branch.size(); ++k) {
    const std::string where = std::string(name) + "[" + std::to_string(k) + "]";
    require_range(where + ".pressure", branch[k].pressure, 0.0, HUGE_VAL, false);
    require_range(where + ".phi", branch[k].phi, 0.0, 1.0, false);
  }
  std::vector<BranchPoint> s = branch;
  std::sort(s.begin(), s.end(),
            [](const BranchPoint& x, const BranchPoint& y) { return x.pressure < y.pressure; });
  for (std::size_t k = 1; k < s.size(); ++k)
    if (s[k].pressure == s[k - 1].pressure)
      throw InputError(std::string("cycle_irreversibility: ") + name + " branch has pressure " +
                       std::to_string(s[k].pressure) + " Pa twice");
  return s;
}

}  // namespace

CycleIrreversibility cycle_irreversibility(const std::vector<BranchPoint>& up_in,
                                           const std::vector<BranchPoint>& down_in,
                                           double modulus, const IrreversibilityOptions& options) {
  options.validate();
  require_range("cycle_irreversibility.effective_modulus", modulus, 0.0, HUGE_VAL, false);
  const std::vector<BranchPoint> up = sorted_branch(up_in, "up");
  const std::vector<BranchPoint> down = sorted_branch(down_in, "down");
  const double tol = options.level_tolerance;
  const double lo = down.front().pressure * (1.0 - tol), hi = down.back().pressure * (1.0 + tol);

  CycleIrreversibility out;
  for (const BranchPoint& u : up) {
    if (u.pressure < lo || u.pressure > hi) continue;
    PhiDifference d;
    d.pressure = u.pressure;
    d.phi_up = u.phi;
    // First down level >= P (within tolerance).
    auto it = std::lower_bound(down.begin(), down.end(), u.pressure * (1.0 - tol),
                               [](const BranchPoint& b, double p) { return b.pressure < p; });
    if (it != down.end() && std::abs(it->pressure - u.pressure) <= tol * u.pressure) {
      d.phi_down = it->phi;
    } else if (it == down.begin() || it == down.end()) {
      d.phi_down = it == down.end() ? down.back().phi : down.front().phi;  // end level, within tol
    } else {
      // Strictly between two down levels: linear in log P.
      const BranchPoint& b1 = *it;
      const BranchPoint& b0 = *(it - 1);
      const double s = std::log(u.pressure / b0.pressure) / std::log(b1.pressure / b0.pressure);
      d.phi_down = b0.phi + s * (b1.phi - b0.phi);
      d.interpolated = true;
    }
    d.delta_phi = d.phi_down - d.phi_up;
    out.points.push_back(d);
  }
  if (out.points.empty())
    throw InputError("cycle_irreversibility: no up-branch pressure lies within the down branch's "
                     "range [" + std::to_string(down.front().pressure) + ", " +
                     std::to_string(down.back().pressure) + "] Pa");

  // Eq. (14), trapezoid rule in P.
  double integral = 0.0;
  auto integrand = [](const PhiDifference& d) {
    const double phi = 0.5 * (d.phi_up + d.phi_down);
    return d.delta_phi / (phi * phi);
  };
  for (std::size_t k = 1; k < out.points.size(); ++k)
    integral += 0.5 * (integrand(out.points[k]) + integrand(out.points[k - 1])) *
                (out.points[k].pressure - out.points[k - 1].pressure);
  out.delta_w_ext = M_PI / 6.0 * integral / modulus;
  return out;
}

}  // namespace granpack
