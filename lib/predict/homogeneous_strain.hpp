#pragma once
// The homogeneous-strain predictors of paper II, section III.D ("Can one predict the
// changes in coordination number?", Figs. 10-13): a reference state, every centre-to-centre
// distance rescaled by one factor, the grains keeping their size.
//
// At solid fraction Phi the distances of the reference state (Phi_ref) are multiplied by
//   lambda = (Phi_ref / Phi)^(1/3)
// (lambda < 1: homogeneous shrinking, the compression prediction from the lowest-pressure
// state; lambda > 1: homogeneous expansion, the decompression prediction from the highest).
// A pair at distance r in the reference state touches at Phi when lambda r < R_i + R_j,
// with normal deflection h = R_i + R_j - lambda r, and carries the Hertz force N(h) of
// eq. (1). Then
//   z(Phi) = 2 N_c / n                            (all n grains, rattlers included: z^I(0))
//   P(Phi) = (1 / (3 Omega)) sum_c N_c lambda r   (trace of eq. (5); Omega = lambda^3 Omega_ref)
// Tangential forces are orthogonal to the branch vectors and add nothing to the trace, so
// at Phi = Phi_ref the prediction is the reference state's own z and P (its elastic
// pressure). The paper evaluates the same two effects (deflections of the contacts that
// exist, contacts created by closing gaps) from the reference's overlap distribution and
// z(h); here they are summed over the reference's pairs themselves, which is that
// assumption without binning. On the rattler-pushed configuration (z^II, analysis/
// gap_coordination.hpp) the same map gives the prediction of z^II(0).
//
// For a crystal, where every contact is equivalent, the map is exact: an FCC lattice at
// pressure P1 predicts the lattice at P2 (tests/test_predict.cpp).
#include <vector>

#include "model/packing.hpp"

namespace granpack {

struct HomogeneousStrainOptions {
  // Pairs are gathered once, up to the gap at which they close for the smallest lambda
  // needed: the densest target for solid-fraction targets, or for pressure targets a
  // search that widens the gap until the highest pressure is bracketed. Starting width of
  // that search, in a. Range (0, 1].
  double initial_gap = 0.02;
  // A pair counts as a contact when its gap is <= this (in a), as in z(h)
  // (analysis/gap_coordination.hpp: contacts made by pushing rattlers are exact to
  // round-off only); only overlapping pairs carry a force. 0: overlap > 0. Range [0, 1e-3).
  double contact_tolerance = 0.0;
  void validate() const;
};

// One prediction.
struct StrainPrediction {
  double phi = 0.0;                // solid fraction
  double lambda = 1.0;             // distance factor (Phi_ref / Phi)^(1/3)
  double pressure = 0.0;           // P, Pa (the normal forces' part of eq. (5))
  double kappa = 0.0;              // (E~ / P)^(2/3); 0 when P = 0
  double z = 0.0;                  // 2 N_c / n
  long contacts = 0;               // N_c
  long closed = 0;                 // contacts that were gaps in the reference state
  long opened = 0;                 // reference contacts that are gaps here
  double mean_normal_force = 0.0;  // <N> over the contacts, N
};

// The reference state's pairs, gathered once; predictions at any Phi or P from it.
class HomogeneousStrainPredictor {
 public:
  // Throws InputError on an empty packing or invalid options.
  explicit HomogeneousStrainPredictor(const Packing& reference,
                                      const HomogeneousStrainOptions& options = {});

  double reference_phi() const { return phi_ref_; }
  // The prediction at solid fraction phi. Range (0, 1); throws InputError outside.
  StrainPrediction at_phi(double phi);
  // The prediction at pressure P > 0 (Pa): the Phi at which P(Phi) = P, by bisection in
  // lambda to its last bit (P falls monotonically as lambda grows). Throws InputError for
  // P <= 0, or when no lambda in (0.5, where the reference's last contact opens) gives it.
  StrainPrediction at_pressure(double pressure);

 private:
  void gather(double gap);               // pairs with gap < gap (m) in the reference state
  double smallest_valid_lambda() const;  // below it, pairs not listed may touch
  StrainPrediction evaluate(double lambda) const;

  const Packing& reference_;
  HomogeneousStrainOptions options_;
  double phi_ref_ = 0.0;
  double volume_ref_ = 0.0;
  double modulus_ = 0.0;
  double contact_gap_ = 0.0;     // contact_tolerance, m
  double gathered_gap_ = -1.0;   // m; pairs with larger gaps are not listed
  double max_radius_sum_ = 0.0;  // 2 max R, m
  // Listed pairs (struct of arrays): reference distance r, R_i + R_j, R*, and whether they
  // touch in the reference state.
  std::vector<double> distance_, radius_sum_, eff_radius_;
  std::vector<char> touching_;
};

}  // namespace granpack
