#include "state_arrays.hpp"

#include <string>

#include "analysis/mobilization.hpp"
#include "contact/static_forces.hpp"

namespace granpack::python {

namespace py = pybind11;

py::array_t<double> vectors_array(const std::vector<Vec3>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t(3)});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < v.size(); ++k)
    for (int c = 0; c < 3; ++c) w(k, c) = v[k][c];
  return a;
}

py::array_t<double> positions_array(const Packing& p) {
  py::array_t<double> a = vectors_array(p.position);
  if (!p.has_fine_positions()) return a;
  auto w = a.mutable_unchecked<2>();
  for (int k = 0; k < p.size(); ++k)
    for (int c = 0; c < 3; ++c) w(k, c) += p.position_fine[k][c];
  return a;
}

py::array_t<double> scalars_array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  auto w = a.mutable_unchecked<1>();
  for (std::size_t k = 0; k < v.size(); ++k) w(k) = v[k];
  return a;
}

py::array_t<double> vec3_array(const Vec3& v) {
  return scalars_array({v[0], v[1], v[2]});
}

std::vector<Vec3> vectors_from(const py::array_t<double>& a, int n, const char* what) {
  if (a.ndim() != 2 || a.shape(0) != n || a.shape(1) != 3)
    throw py::value_error(std::string(what) + ": an array of shape (" + std::to_string(n) +
                          ", 3) is needed (the grain count, 3)");
  auto r = a.unchecked<2>();
  std::vector<Vec3> v(n);
  for (int k = 0; k < n; ++k) v[k] = Vec3(r(k, 0), r(k, 1), r(k, 2));
  return v;
}

std::vector<double> scalars_from(const py::array_t<double>& a, int n, const char* what) {
  if (a.ndim() != 1 || a.shape(0) != n)
    throw py::value_error(std::string(what) + ": an array of shape (" + std::to_string(n) +
                          ",) is needed (the grain count)");
  auto r = a.unchecked<1>();
  std::vector<double> v(n);
  for (int k = 0; k < n; ++k) v[k] = r(k);
  return v;
}

Vec3 vec3_from(const py::array_t<double>& a, const char* what) {
  const std::vector<double> v = scalars_from(a, 3, what);
  return Vec3(v[0], v[1], v[2]);
}

py::dict contacts_dict(const Packing& p) {
  const ContactForces f = compute_static_forces(p);
  const auto m = static_cast<py::ssize_t>(f.size());
  py::array_t<int> i(m), j(m);
  py::array_t<bool> sliding(m);
  py::array_t<double> mob(m);
  auto wi = i.mutable_unchecked<1>(), wj = j.mutable_unchecked<1>();
  auto ws = sliding.mutable_unchecked<1>();
  auto wm = mob.mutable_unchecked<1>();
  const double mu = p.material.friction;
  for (py::ssize_t c = 0; c < m; ++c) {
    wi(c) = f.i[c];
    wj(c) = f.j[c];
    const double t = f.tangential[c].norm();
    ws(c) = is_sliding(t, f.normal_force[c], mu);
    wm(c) = mobilization(t, f.normal_force[c], mu);
  }
  py::dict d;
  d["i"] = i;
  d["j"] = j;
  d["N"] = scalars_array(f.normal_force);
  d["T"] = vectors_array(f.tangential);
  d["normal"] = vectors_array(f.normal);
  d["branch"] = vectors_array(f.branch);
  d["overlap"] = scalars_array(f.overlap);
  d["sliding"] = sliding;
  d["mobilization"] = mob;
  return d;
}

}  // namespace granpack::python
