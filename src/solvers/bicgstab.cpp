/// Right-preconditioned BiCGStab (bicgstab.hpp).
#include "solvers/bicgstab.hpp"

#include <cmath>

#include "linalg/vector_ops.hpp"

namespace tumble::solvers {

void BicgstabSolver::resize_work(std::size_t n) {
  for (Vector* v : {&r_, &rhat_, &p_, &phat_, &v_, &s_, &shat_, &t_}) v->resize(n);
}

SolveReport BicgstabSolver::apply(Vector& cor, const Vector& def) {
  begin_apply(cor, def, r_);
  // BiCGStab needs ||r|| for its breakdown tests anyway; it is reported in every mode.
  const double r0 = linalg::norm2(r_);
  if (monitor_.start(r0)) return monitor_.report();

  auto breakdown = [&] { monitor_.force(SolveStatus::diverged, std::nan("")); };

  linalg::copy(r_, rhat_);
  linalg::fill(p_, 0.0);
  linalg::fill(v_, 0.0);
  double rho = 1.0, alpha = 1.0, omega = 1.0;
  for (;;) {
    const double rho_new = linalg::dot(rhat_, r_);
    if (!(rho_new != 0.0) || !std::isfinite(rho_new)) {
      breakdown();
      break;
    }
    const double beta = (rho_new / rho) * (alpha / omega);
    rho = rho_new;
    // p = r + beta (p - omega v)
    linalg::axpy(-omega, v_, p_);
    linalg::axpby(1.0, r_, beta, p_);
    precondition(phat_, p_);
    product(phat_, v_);
    const double rv = linalg::dot(rhat_, v_);
    if (!(rv != 0.0) || !std::isfinite(rv)) {
      breakdown();
      break;
    }
    alpha = rho / rv;
    // s = r - alpha v
    linalg::copy(r_, s_);
    linalg::axpy(-alpha, v_, s_);
    filter_def(s_);
    const double snorm = linalg::norm2(s_);
    const StopCriteria& c = monitor_.criteria();
    const bool half_done = !monitor_.fixed() && monitor_.iterations() + 1 >= c.min_iter &&
                           (snorm <= c.rel_tol * r0 || snorm <= c.abs_tol);
    if (half_done || snorm == 0.0) {
      linalg::axpy(alpha, phat_, cor);
      if (half_done)
        monitor_.step(snorm);
      else
        monitor_.force(SolveStatus::converged, 0.0);
      break;
    }
    precondition(shat_, s_);
    product(shat_, t_);
    const double tt = linalg::dot(t_, t_);
    if (!(tt > 0.0) || !std::isfinite(tt)) {
      breakdown();
      break;
    }
    omega = linalg::dot(t_, s_) / tt;
    linalg::axpy(alpha, phat_, cor);
    linalg::axpy(omega, shat_, cor);
    // r = s - omega t
    linalg::copy(s_, r_);
    linalg::axpy(-omega, t_, r_);
    filter_def(r_);
    if (monitor_.step(linalg::norm2(r_))) break;
    if (omega == 0.0) {
      breakdown();
      break;
    }
  }
  filter_cor(cor);
  return monitor_.report();
}

}  // namespace tumble::solvers
