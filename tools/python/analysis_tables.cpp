#include "analysis_tables.hpp"

#include <pybind11/numpy.h>

#include <vector>

namespace granpack::python {

namespace py = pybind11;

namespace {
// A copy of `v` as a 1-D array of its own type.
template <class T>
py::array_t<T> column(const std::vector<T>& v) {
  return py::array_t<T>(static_cast<py::ssize_t>(v.size()), v.data());
}

// The column `get` of every row, as an array of the member's type.
template <class Row, class Get>
auto column_of(const std::vector<Row>& rows, Get get) {
  std::vector<decltype(get(rows.front()))> v;
  for (const Row& r : rows) v.push_back(get(r));
  return column(v);
}
}  // namespace

py::dict force_distribution_table(const ForceDistribution& d) {
  py::dict t;
  using Bin = ForceHistogramBin;
  t["f_center"] = column_of(d.bins, [](const Bin& b) { return b.f_center; });
  t["density"] = column_of(d.bins, [](const Bin& b) { return b.density; });
  t["count"] = column_of(d.bins, [](const Bin& b) { return b.count; });
  return t;
}

py::dict pair_correlation_table(const PairCorrelation& g) {
  py::dict t;
  using Bin = PairCorrelationBin;
  t["r"] = column_of(g.bins, [](const Bin& b) { return b.r; });
  t["r_star"] = column_of(g.bins, [](const Bin& b) { return b.r_star; });
  t["g"] = column_of(g.bins, [](const Bin& b) { return b.g; });
  t["count"] = column_of(g.bins, [](const Bin& b) { return b.count; });
  t["cumulative"] = column_of(g.bins, [](const Bin& b) { return b.cumulative; });
  return t;
}

py::dict gap_coordination_table(const GapCoordination& zI, const GapCoordination& zII,
                                bool rescaled) {
  py::dict t;
  t["h"] = column(zI.h);
  t["zI"] = column(zI.z);
  t["zII"] = column(zII.z);
  if (rescaled) t["h_star"] = column(zI.h_star);
  return t;
}

py::dict bond_order_table(const BondOrder& b) {
  py::dict t;
  t["q4"] = column(b.q4);
  t["q6"] = column(b.q6);
  t["neighbors"] = column(b.neighbors);
  t["connections"] = column(b.connections);
  py::array_t<bool> crystal(static_cast<py::ssize_t>(b.crystal.size()));
  auto w = crystal.mutable_unchecked<1>();
  for (std::size_t i = 0; i < b.crystal.size(); ++i) w(i) = b.crystal[i] != 0;
  t["crystal"] = crystal;
  return t;
}

py::dict min_energy_table(const MinEnergyForces& me, const ContactForces& forces) {
  std::vector<int> i, j;
  std::vector<double> N, T, T_min;
  for (std::size_t q = 0; q < me.contact.size(); ++q) {
    const int c = me.contact[q];
    i.push_back(forces.i[c]);
    j.push_back(forces.j[c]);
    N.push_back(forces.normal_force[c]);
    T.push_back(forces.tangential[c].norm());
    T_min.push_back(me.tangential[q].norm());
  }
  py::dict t;
  t["contact"] = column(me.contact);
  t["i"] = column(i);
  t["j"] = column(j);
  t["N"] = column(N);
  t["N_min_energy"] = column(me.normal);
  t["T"] = column(T);
  t["T_min_energy"] = column(T_min);
  return t;
}

}  // namespace granpack::python
