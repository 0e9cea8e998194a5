/// Preconditioned CG (cg.hpp).
#include "solvers/cg.hpp"

#include <cmath>

#include "linalg/vector_ops.hpp"

namespace tumble::solvers {

void CgSolver::resize_work(std::size_t n) {
  for (Vector* v : {&r_, &z_, &p_, &q_}) v->resize(n);
}

SolveReport CgSolver::apply(Vector& cor, const Vector& def) {
  begin_apply(cor, def, r_);
  const bool measure = monitor_.needs_residuals();
  if (monitor_.start(measure ? linalg::norm2(r_) : 0.0)) return monitor_.report();

  precondition(z_, r_);
  linalg::copy(z_, p_);
  double rz = linalg::dot(r_, z_);
  for (;;) {
    product(p_, q_);
    const double pq = linalg::dot(p_, q_);
    if (rz == 0.0 && pq == 0.0) {  // r = 0 exactly (possible only with min_iter > 0)
      monitor_.force(SolveStatus::converged, 0.0);
      break;
    }
    if (!(pq > 0.0) || !std::isfinite(pq) || !std::isfinite(rz)) {
      // Not SPD, or NaN/inf: a breakdown.
      monitor_.force(SolveStatus::diverged, std::nan(""));
      break;
    }
    const double alpha = rz / pq;
    linalg::axpy(alpha, p_, cor);
    linalg::axpy(-alpha, q_, r_);
    filter_def(r_);
    if (monitor_.step(measure ? linalg::norm2(r_) : 0.0)) break;
    precondition(z_, r_);
    const double rz_new = linalg::dot(r_, z_);
    const double beta = rz_new / rz;
    rz = rz_new;
    linalg::axpby(1.0, z_, beta, p_);
  }
  filter_cor(cor);
  return monitor_.report();
}

}  // namespace tumble::solvers
