#pragma once
// Stability certificate of a backbone: the lowest eigenvalues of the symmetric part of its
// stiffness K~ (N/m; translations removed by a pinned grain, the cell fixed), by
// shift-invert Lanczos about 0 (Spectra) on a sparse factorisation (sparse_solver.hpp).
// The symmetric part decides stability: the second-order work dq~^T K~ dq~ = dq~^T
// K~_sym dq~ is positive for every motion iff K~_sym is positive definite.
#include <Eigen/Sparse>
#include <vector>

namespace granpack {

struct StabilityCertificate {
  bool positive_definite = false;   // the Cholesky factorisation of K~_sym succeeded
  std::vector<double> eigenvalues;  // lowest found, ascending, N/m (empty: none asked,
                                    // no Spectra, or Lanczos did not converge)
  bool converged = false;           // Lanczos converged
};

// K: the square grain block of K~ (both triangles stored). count: eigenvalues wanted.
StabilityCertificate stability_certificate(const Eigen::SparseMatrix<double>& K, int count);

bool have_eigen_solver();  // built with Spectra

}  // namespace granpack
