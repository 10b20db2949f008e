#include "contact/static_forces.hpp"

#include "contact/hertz_mindlin.hpp"
#include "contact/neighbor_list.hpp"
#include "contact/tangential_history.hpp"

namespace granpack {

ContactForces compute_static_forces(const Packing& p) {
  NeighborList list;
  list.build(p.position, p.radius, p.cell, 0.0);
  const TangentialHistory history(p.contacts);

  const double modulus = p.material.effective_modulus();
  const bool frictional = p.material.friction > 0.0;
  ContactForces f;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const int a = list.first()[k], b = list.second()[k];
    Vec3 r;
    const double h = p.overlap(a, b, r);  // to ~ulp(h), with the sub-ulp positions if any
    const double d = r.norm();
    if (h <= 0.0 || d == 0.0) continue;
    const Vec3 n = r / d;
    const double nf = hertz_normal_force(modulus, effective_radius(p.radius[a], p.radius[b]), h);
    const Vec3 t = frictional ? history.rotated(a, b, n) : Vec3(Vec3::Zero());
    f.i.push_back(a);
    f.j.push_back(b);
    f.branch.push_back(r);
    f.normal.push_back(n);
    f.overlap.push_back(h);
    f.normal_force.push_back(nf);
    f.tangential.push_back(t);
  }
  return f;
}

void accumulate_grain_loads(const Packing& p, const ContactForces& f, std::vector<Vec3>& force,
                            std::vector<Vec3>& moment) {
  force.assign(p.size(), Vec3::Zero());
  moment.assign(p.size(), Vec3::Zero());
  for (std::size_t c = 0; c < f.size(); ++c) {
    const int a = f.i[c], b = f.j[c];
    const Vec3 fc = f.force(c);
    force[b] += fc;
    force[a] -= fc;
    const ContactMoments m =
        contact_moments(f.normal[c], f.tangential[c], contact_arm(p.radius[a], f.overlap[c]),
                        contact_arm(p.radius[b], f.overlap[c]));
    moment[a] += m.i;
    moment[b] += m.j;
  }
}

Mat3 stress_tensor(const Packing& p, const ContactForces& f) {
  Mat3 s = Mat3::Zero();
  for (int k = 0; k < p.size(); ++k) s += p.mass(k) * p.velocity[k] * p.velocity[k].transpose();
  for (std::size_t c = 0; c < f.size(); ++c) s += stress_share(f.force(c), f.branch[c]);
  s = 0.5 * (s + s.transpose());
  return s / p.cell.volume();
}

}  // namespace granpack
