/// Flexible GMRES(m) with right preconditioning (Saad 1993, "A flexible inner-outer
/// preconditioned GMRES algorithm", SIAM J. Sci. Comput. 14; Saad, Iterative Methods, 2nd ed.,
/// 9.4.1): for A x = b from x = 0, Arnoldi with modified Gram-Schmidt on
/// v_1 = b / ||b||, z_j = P_j^-1 v_j, w = A z_j; the least-squares problem on the Hessenberg
/// matrix by Givens rotations, whose last entry is the residual norm ||b - A x_j|| (in exact
/// arithmetic) that the ConvergenceMonitor tests after every iteration; x = Z y at the end of a
/// cycle of m iterations or when the monitor stops. The preconditioner may change from one
/// iteration to the next (an inner solve to a tolerance, a multigrid solver in criteria mode):
/// the z_j are kept, which is what makes it flexible (memory: 2 m + 1 vectors). After a
/// restart the residual is recomputed as b - A x. A happy breakdown (h_{j+1,j} = 0) ends the
/// solve with the exact solution of the Krylov space.
///
/// The vector type V is any type with the operations of Space (a struct of static functions):
///   double dot(const V&, const V&); void axpy(double a, const V& x, V& y);  // y += a x
///   void scale(V&, double); void copy(const V& from, V& to); void zero_like(const V&, V&).
/// ApplyA(const V& x, V& y): y = A x; ApplyP(const V& r, V& z): z ~ A^-1 r.
#pragma once

#include <cmath>
#include <vector>

#include "solvers/iterative_solver.hpp"

namespace tumble::solvers {

template <class Space, class V, class ApplyA, class ApplyP>
SolveReport fgmres(ApplyA&& apply_a, ApplyP&& apply_p, const V& b, V& x, ConvergenceMonitor& mon,
                   int restart, std::vector<V>& basis, std::vector<V>& precond) {
  if (restart < 1) restart = 1;
  const auto m = static_cast<std::size_t>(restart);
  basis.resize(m + 1);
  precond.resize(m);
  Space::zero_like(b, x);
  V& r = basis[0];
  Space::copy(b, r);
  double beta = std::sqrt(Space::dot(r, r));
  if (mon.start(beta)) return mon.report();
  std::vector<double> h((m + 1) * m), cs(m), sn(m), g(m + 1), y(m);
  const auto H = [&](std::size_t i, std::size_t j) -> double& { return h[i * m + j]; };
  V w;
  for (;;) {
    Space::scale(r, 1.0 / beta);  // r is basis[0]
    std::fill(g.begin(), g.end(), 0.0);
    g[0] = beta;
    std::size_t k = 0;  // iterations of this cycle
    bool stop = false, breakdown = false;
    for (std::size_t j = 0; j < m; ++j) {
      apply_p(basis[j], precond[j]);
      apply_a(precond[j], w);
      for (std::size_t i = 0; i <= j; ++i) {
        H(i, j) = Space::dot(w, basis[i]);
        Space::axpy(-H(i, j), basis[i], w);
      }
      const double hn = std::sqrt(Space::dot(w, w));
      H(j + 1, j) = hn;
      for (std::size_t i = 0; i < j; ++i) {  // the earlier rotations on column j
        const double a = H(i, j), c = H(i + 1, j);
        H(i, j) = cs[i] * a + sn[i] * c;
        H(i + 1, j) = -sn[i] * a + cs[i] * c;
      }
      const double a = H(j, j), c = H(j + 1, j);
      const double rho = std::hypot(a, c);
      cs[j] = rho > 0.0 ? a / rho : 1.0;
      sn[j] = rho > 0.0 ? c / rho : 0.0;
      H(j, j) = rho;
      H(j + 1, j) = 0.0;
      g[j + 1] = -sn[j] * g[j];
      g[j] = cs[j] * g[j];
      k = j + 1;
      breakdown = !(hn > 0.0);
      if (!breakdown) {
        Space::copy(w, basis[j + 1]);
        Space::scale(basis[j + 1], 1.0 / hn);
      }
      stop = mon.step(std::abs(g[j + 1]));
      if (stop || breakdown) break;
    }
    // y = R^-1 g (back substitution), x += Z y.
    for (std::size_t i = k; i-- > 0;) {
      double s = g[i];
      for (std::size_t l = i + 1; l < k; ++l) s -= H(i, l) * y[l];
      y[i] = H(i, i) != 0.0 ? s / H(i, i) : 0.0;
    }
    for (std::size_t i = 0; i < k; ++i) Space::axpy(y[i], precond[i], x);
    if (stop) break;
    if (breakdown) {  // the Krylov space is invariant: x solves the system
      mon.force(SolveStatus::converged, 0.0);
      break;
    }
    // Restart from the true residual b - A x.
    apply_a(x, w);
    Space::copy(b, r);
    Space::axpy(-1.0, w, r);
    beta = std::sqrt(Space::dot(r, r));
    if (!(beta > 0.0)) {
      mon.force(SolveStatus::converged, 0.0);
      break;
    }
  }
  return mon.report();
}

}  // namespace tumble::solvers
