#pragma once
// Bond-orientational order (Steinhardt, Nelson & Ronchetti 1983) and crystal-like grains
// (ten Wolde, Ruiz-Montero & Frenkel 1996): is a packing random, or partly crystallised?
// Paper I reports that slow frictionless compressions crystallise partly ("traces of
// crystallization" above Phi_RCP ~ 0.639); this is how a state is checked for it.
//
// Bonds: the pairs whose centres are closer than r_cut a (minimum image), a the mean
// diameter; u_b the unit vector of bond b. With Y_lm the spherical harmonics (orthonormal,
// Condon-Shortley phase), for l = 4 and 6:
//   local   q_lm(i) = (1/N_b(i)) sum_{b at i} Y_lm(u_b),
//           q_l(i)  = sqrt(4 pi/(2l+1) sum_m |q_lm(i)|^2);
//   global  Q_l     = sqrt(4 pi/(2l+1) sum_m |Qbar_lm|^2), Qbar_lm = (1/N_b) sum_b Y_lm(u_b).
// l is even, so a bond counts the same seen from either end. Q_l is rotation-invariant and
// 0 for an isotropic set of bonds (~ 1/sqrt(N_b) for a finite random one). Perfect
// lattices, nearest-neighbour shell: FCC Q4 = 0.19094, Q6 = 0.57452; HCP 0.09722, 0.48476;
// simple cubic 0.76376, 0.35355.
// Crystal-like: bond (i, j) is "connected" when the normalised product
//   d6(i, j) = Re sum_m q_6m(i) q_6m(j)* / (|q_6(i)| |q_6(j)|),  |q_6|^2 = sum_m |q_6m|^2,
// exceeds dot_threshold (1 for identical neighbourhoods); grain i is crystal-like when at
// least min_connections of its bonds are connected (the hard-sphere convention of Auer &
// Frenkel: 0.7 and 7 of ~12 neighbours).
#include <vector>

#include "model/option_fields.hpp"
#include "model/packing.hpp"

namespace granpack {

struct BondOrderOptions {
  // Bond cutoff in units of a. 1.3 separates an FCC crystal's first shell (1 a) from its
  // second (sqrt 2 a) down to 100 MPa (kappa ~ 84, shells 1 % closer), and holds the first
  // peak of g(r) of a random packing (contacts and gaps below 0.3 a). Range (0, 3].
  double r_cut = 1.3;
  double dot_threshold = 0.7;  // d6 above which a bond is connected. Range (-1, 1).
  int min_connections = 7;     // connected bonds of a crystal-like grain. Range [1, 100].

  template <class Self, class Visit>
  static void for_each_field(Self& o, Visit&& visit) {
    visit(FieldInfo("bond_rcut", "Bond cutoff of --bond-order, centre distance in a (1.3 keeps an "
                                 "FCC's second shell out down to 100 MPa)")
              .in(open_closed_range(0.0, 3.0)).grouped(kBondOrder),
          o.r_cut);
    visit(FieldInfo("crystal_dot", "Normalised q6 product above which a bond joins matching "
                                   "neighbourhoods")
              .in(open_range(-1.0, 1.0)).grouped(kBondOrder),
          o.dot_threshold);
    visit(FieldInfo("crystal_bonds", "Matching bonds that make a grain crystal-like")
              .in(closed_range(1.0, 100.0)).grouped(kBondOrder),
          o.min_connections);
  }
  void validate() const;
};

struct BondOrder {
  double r_cut = 0;                 // a
  long bonds = 0;                   // pairs closer than r_cut a
  double mean_neighbors = 0;        // 2 bonds / n
  double Q4 = 0, Q6 = 0;            // global, over all bonds
  double mean_q4 = 0, mean_q6 = 0;  // local, averaged over the grains with a bond
  int crystal_like = 0;             // grains
  double crystal_fraction = 0;      // crystal_like / n
  // Per grain (NaN q_l for a grain without bonds):
  std::vector<double> q4, q6;
  std::vector<int> neighbors, connections;
  std::vector<char> crystal;
};

// Cell-list search, O(n) for a fixed r_cut. Throws InputError on invalid options, fewer
// than 2 grains, or r_cut >= half the shortest cell length (the minimum image would miss
// bonds).
BondOrder bond_order(const Packing& packing, const BondOrderOptions& options = {});

}  // namespace granpack
