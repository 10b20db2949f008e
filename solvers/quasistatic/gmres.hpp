#pragma once
// Right-preconditioned restarted GMRES(m) (Saad & Schultz 1986) for K x = b.
#include <Eigen/Dense>
#include <cmath>

namespace granpack {

struct GmresResult {
  bool converged = false;
  int iterations = 0;         // Krylov iterations, all restarts
  double relative_residual = 0.0;  // |b - K x| / |b| (true residual, not the estimate)
};

// Work arrays of gmres(), kept by the caller between solves: the Krylov basis of an
// n = 4000 frictional system is 24 000 x 61 doubles (12 MB), and allocating it per solve
// cost page faults on every Newton iteration.
struct GmresWorkspace {
  Eigen::MatrixXd V, Z, H;
  Eigen::VectorXd r, w, zj, cs, sn, g;
  void resize(int n, int restart) {
    if (V.rows() != n || V.cols() != restart + 1) {
      V.resize(n, restart + 1);
      Z.resize(n, restart);
      r.resize(n);
      w.resize(n);
      zj.resize(n);
    }
    H.resize(restart + 1, restart);
    cs.resize(restart);
    sn.resize(restart);
    g.resize(restart + 1);
  }
};

// Stops at |b - K x| <= tol |b|, after max_iter iterations, or when a restart cycle does
// not halve the true residual (stagnation: round-off or a poor preconditioner). x starts
// at zero. `apply(v, out)`: out = K v; `prec(v, out)`: out = M^-1 v.
template <class Apply, class Prec>
GmresResult gmres(const Apply& apply, const Prec& prec, const Eigen::VectorXd& b, double tol,
                  int restart, int max_iter, Eigen::VectorXd& x, GmresWorkspace& ws) {
  const int n = static_cast<int>(b.size());
  GmresResult res;
  x.setZero(n);
  const double bnorm = b.norm();
  if (bnorm == 0.0) {
    res.converged = true;
    return res;
  }
  ws.resize(n, restart);
  Eigen::MatrixXd &V = ws.V, &Z = ws.Z, &H = ws.H;
  Eigen::VectorXd &r = ws.r, &w = ws.w, &zj = ws.zj, &cs = ws.cs, &sn = ws.sn, &g = ws.g;
  double last = bnorm;
  while (res.iterations < max_iter) {
    apply(x, w);
    r = b - w;
    const double beta = r.norm();
    res.relative_residual = beta / bnorm;
    if (beta <= tol * bnorm) {
      res.converged = true;
      return res;
    }
    V.col(0) = r / beta;
    g.setZero();
    g[0] = beta;
    H.setZero();
    int j = 0;
    while (j < restart && res.iterations < max_iter) {
      prec(V.col(j), zj);
      Z.col(j) = zj;
      apply(zj, w);
      for (int i = 0; i <= j; ++i) {  // modified Gram-Schmidt
        H(i, j) = w.dot(V.col(i));
        w -= H(i, j) * V.col(i);
      }
      H(j + 1, j) = w.norm();
      const bool breakdown = !(H(j + 1, j) > 0.0);  // the Krylov space is invariant
      if (!breakdown) V.col(j + 1) = w / H(j + 1, j);
      for (int i = 0; i < j; ++i) {  // the previous Givens rotations
        const double t = cs[i] * H(i, j) + sn[i] * H(i + 1, j);
        H(i + 1, j) = -sn[i] * H(i, j) + cs[i] * H(i + 1, j);
        H(i, j) = t;
      }
      const double den = std::hypot(H(j, j), H(j + 1, j));
      cs[j] = H(j, j) / den;
      sn[j] = H(j + 1, j) / den;
      H(j, j) = den;
      H(j + 1, j) = 0.0;
      g[j + 1] = -sn[j] * g[j];
      g[j] = cs[j] * g[j];
      ++j;
      ++res.iterations;
      if (std::abs(g[j]) <= tol * bnorm || breakdown) break;
    }
    const Eigen::VectorXd y =
        H.topLeftCorner(j, j).triangularView<Eigen::Upper>().solve(g.head(j));
    x += Z.leftCols(j) * y;
    apply(x, w);
    const double now = (b - w).norm();
    res.relative_residual = now / bnorm;
    if (now <= tol * bnorm) {
      res.converged = true;
      return res;
    }
    if (!(now < 0.5 * last)) return res;  // a restart without real progress
    last = now;
  }
  return res;
}

template <class Apply, class Prec>
GmresResult gmres(const Apply& apply, const Prec& prec, const Eigen::VectorXd& b, double tol,
                  int restart, int max_iter, Eigen::VectorXd& x) {
  GmresWorkspace ws;
  return gmres(apply, prec, b, tol, restart, max_iter, x, ws);
}

}  // namespace granpack
