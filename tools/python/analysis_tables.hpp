#pragma once
// analyze's tables as dicts of numpy arrays, one array per column of the CSV file the CLI
// writes for them (--pf, --gr, --zh, --bond-order-csv, --min-energy-csv; docs/analysis.md),
// same names.
#include <pybind11/pybind11.h>

#include "analysis/bond_order.hpp"
#include "analysis/force_distribution.hpp"
#include "analysis/gap_coordination.hpp"
#include "analysis/pair_correlation.hpp"
#include "contact/static_forces.hpp"
#include "network/min_energy_forces.hpp"

namespace granpack::python {

// f_center, density (1/<N>), count.
pybind11::dict force_distribution_table(const ForceDistribution& d);
// r, r_star (a), g, count, cumulative.
pybind11::dict pair_correlation_table(const PairCorrelation& g);
// h (a), zI of the state, zII of the state with its rattlers pushed, and h_star (a) when
// `rescaled` (phi0 > 0).
pybind11::dict gap_coordination_table(const GapCoordination& zI, const GapCoordination& zII,
                                      bool rescaled);
// Per grain: q4, q6 (NaN without bonds), neighbors, connections, crystal (bool).
pybind11::dict bond_order_table(const BondOrder& b);
// Per backbone contact: contact (row of the static forces), i, j, N, N_min_energy, T,
// T_min_energy (|T| of the state and of the network), forces in N.
pybind11::dict min_energy_table(const MinEnergyForces& me, const ContactForces& forces);

}  // namespace granpack::python
