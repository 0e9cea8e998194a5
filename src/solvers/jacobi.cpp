/// Damped Jacobi (jacobi.hpp). Fixed-steps mode fuses defect and update into one pass over the
/// matrix, t_i = c_i + omega/a_ii (d_i - sum_j a_ij c_j), and swaps t with c; the defect filter
/// is not applied between (for consistently filtered systems it is the identity: unit rows with
/// zero defect entries, or a symmetric matrix with the constants as kernel, whose products stay
/// in the range), the correction filter after every step. Criteria mode forms the filtered
/// defect explicitly to measure it.
#include "solvers/jacobi.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "core/error.hpp"
#include "linalg/vector_ops.hpp"

namespace tumble::solvers {

namespace {
constexpr Index kParallelRows = 4096;
}

JacobiSolver::JacobiSolver(std::shared_ptr<const linalg::CsrMatrix> a,
                           std::shared_ptr<const linalg::Filter> filter, double omega)
    : MatrixSmoother("JacobiSolver", std::move(a), std::move(filter)), omega_(omega) {}

void JacobiSolver::init_numeric() {
  const linalg::CsrPattern& p = a_->pattern();
  omega_dinv_ = scaled_inverse_diagonal(*a_, omega_, "JacobiSolver");
  r_.resize(p.rows);
  t_.resize(p.rows);
}

SolveReport JacobiSolver::apply(Vector& cor, const Vector& def) {
  const linalg::CsrPattern& p = a_->pattern();
  const Index n = p.rows;
  if (begin_apply(cor, def, omega_dinv_.size())) return monitor_.report();
  const bool measure = monitor_.needs_residuals();
  const double* w = omega_dinv_.data();
  // Step 1 from c = 0: c = omega D^-1 d.
  {
    const double* d = def.data();
    double* c = cor.data();
#pragma omp parallel for schedule(static) if (n >= kParallelRows)
    for (Index i = 0; i < n; ++i) c[i] = w[i] * d[i];
  }
  filter_cor(cor);
  const std::int64_t* rp = p.row_ptr.data();
  const Index* ci = p.col.data();
  const double* v = a_->values().data();
  for (;;) {
    if (measure) {
      defect(cor, def, r_);
      if (monitor_.step(linalg::norm2(r_))) break;
      double* c = cor.data();
      const double* r = r_.data();
#pragma omp parallel for schedule(static) if (n >= kParallelRows)
      for (Index i = 0; i < n; ++i) c[i] += w[i] * r[i];
    } else {
      if (monitor_.step(0.0)) break;
      const double* d = def.data();
      const double* c = cor.data();
      double* t = t_.data();
#pragma omp parallel for schedule(static) if (n >= kParallelRows)
      for (Index i = 0; i < n; ++i) {
        double s = d[i];
        for (std::int64_t k = rp[i]; k < rp[i + 1]; ++k) s -= v[k] * c[ci[k]];
        t[i] = c[i] + w[i] * s;
      }
      std::swap(cor, t_);
    }
    filter_cor(cor);
  }
  return monitor_.report();
}

std::string JacobiSolver::describe(int indent) const {
  return fmt::format("{:{}}jacobi omega={} {}\n", "", indent, format_number(omega_),
                     describe_iteration());
}

}  // namespace tumble::solvers
