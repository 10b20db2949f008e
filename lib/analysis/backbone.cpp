#include "analysis/backbone.hpp"

#include <string>

#include "model/errors.hpp"

namespace granpack {

void BackboneOptions::validate() const { check_fields(*this, "BackboneOptions"); }

double Backbone::rattler_fraction() const {
  return is_rattler.empty() ? 0.0 : static_cast<double>(n_rattlers) / size();
}

double Backbone::coordination() const {
  return is_rattler.empty() ? 0.0 : 2.0 * n_contacts / size();
}

double Backbone::backbone_coordination() const {
  const int n_backbone = size() - n_rattlers;
  return n_backbone > 0 ? 2.0 * n_contacts / n_backbone : 0.0;
}

int minimum_contacts(const BackboneOptions& options, double friction) {
  if (options.min_contacts > 0) return options.min_contacts;
  return friction > 0.0 ? 2 : 4;  // frictional: 2; frictionless: d + 1 = 4
}

Backbone find_backbone(const ContactForces& f, int n, double friction,
                       const BackboneOptions& options) {
  options.validate();
  if (n < 0) throw InputError("find_backbone: n_grains = " + std::to_string(n) + " < 0");
  const std::size_t nc = f.size();
  if (f.j.size() != nc || f.normal_force.size() != nc)
    throw InputError("find_backbone: contact arrays disagree in length (i " + std::to_string(nc) +
                     ", j " + std::to_string(f.j.size()) + ", normal_force " +
                     std::to_string(f.normal_force.size()) + ")");
  for (std::size_t c = 0; c < nc; ++c)
    if (f.i[c] < 0 || f.j[c] < 0 || f.i[c] >= n || f.j[c] >= n)
      throw InputError("find_backbone: contact " + std::to_string(c) + " joins grains (" +
                       std::to_string(f.i[c]) + ", " + std::to_string(f.j[c]) + ") outside [0, " +
                       std::to_string(n) + ")");

  Backbone b;
  b.min_contacts = minimum_contacts(options, friction);
  b.is_rattler.assign(n, 0);
  b.contact_active.assign(nc, 0);

  double mean = 0.0;
  for (std::size_t c = 0; c < nc; ++c) mean += f.normal_force[c];
  if (nc > 0) mean /= static_cast<double>(nc);
  b.force_threshold = options.relative_threshold * mean;

  // Force-carrying contacts and, per grain, their count; adjacency in CSR form.
  std::vector<int> count(n, 0);
  for (std::size_t c = 0; c < nc; ++c) {
    if (!(f.normal_force[c] > b.force_threshold) || f.i[c] == f.j[c]) continue;
    b.contact_active[c] = 1;
    ++count[f.i[c]];
    ++count[f.j[c]];
  }
  std::vector<int> start(n + 1, 0);
  for (int k = 0; k < n; ++k) start[k + 1] = start[k] + count[k];
  std::vector<int> row(start[n]);
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (std::size_t c = 0; c < nc; ++c) {
      if (!b.contact_active[c]) continue;
      row[fill[f.i[c]]++] = static_cast<int>(c);
      row[fill[f.j[c]]++] = static_cast<int>(c);
    }
  }

  // Recursive elimination with a work list: a grain enters it once, when it falls below
  // k_min; removing it drops its active contacts and may push its neighbours in.
  std::vector<int> work;
  work.reserve(n);
  for (int k = 0; k < n; ++k)
    if (count[k] < b.min_contacts) {
      b.is_rattler[k] = 1;
      work.push_back(k);
    }
  while (!work.empty()) {
    const int k = work.back();
    work.pop_back();
    for (int r = start[k]; r < start[k + 1]; ++r) {
      const int c = row[r];
      if (!b.contact_active[c]) continue;
      b.contact_active[c] = 0;
      const int other = f.i[c] == k ? f.j[c] : f.i[c];
      --count[k];
      if (--count[other] < b.min_contacts && !b.is_rattler[other]) {
        b.is_rattler[other] = 1;
        work.push_back(other);
      }
    }
  }

  for (int k = 0; k < n; ++k) b.n_rattlers += b.is_rattler[k];
  for (std::size_t c = 0; c < nc; ++c) b.n_contacts += b.contact_active[c];
  return b;
}

Backbone find_backbone(const Packing& packing, const ContactForces& forces,
                       const BackboneOptions& options) {
  return find_backbone(forces, packing.size(), packing.material.friction, options);
}

}  // namespace granpack
