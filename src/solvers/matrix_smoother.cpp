/// The shared part of Jacobi, SSOR and ILU(0) (matrix_smoother.hpp).
#include "solvers/matrix_smoother.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "linalg/vector_ops.hpp"

namespace tumble::solvers {

Vector scaled_inverse_diagonal(const linalg::CsrMatrix& a, double omega, const char* who) {
  const linalg::CsrPattern& p = a.pattern();
  Vector out(p.rows);
  for (Index i = 0; i < p.rows; ++i) {
    const double d = p.diag_pos[i] >= 0 ? a.values()[p.diag_pos[i]] : 0.0;
    if (!(d != 0.0) || !std::isfinite(d))
      throw core::Error(fmt::format("{}: zero or missing diagonal in row {}", who, i));
    out[i] = omega / d;
  }
  return out;
}

MatrixSmoother::MatrixSmoother(const char* name, std::shared_ptr<const linalg::CsrMatrix> a,
                               std::shared_ptr<const linalg::Filter> filter)
    : a_(std::move(a)), filter_(std::move(filter)), name_(name) {
  if (!a_ || a_->rows() != a_->cols())
    throw core::Error(std::string(name_) + ": needs a square matrix");
  set_fixed_steps(1);
}

bool MatrixSmoother::begin_apply(Vector& cor, const Vector& def, std::size_t prepared) {
  const auto n = static_cast<std::size_t>(a_->rows());
  if (prepared != n) throw core::Error(std::string(name_) + "::apply before init_numeric()");
  if (def.size() != n) throw core::Error(std::string(name_) + "::apply: wrong size");
  cor.resize(n);
  if (monitor_.start(monitor_.needs_residuals() ? linalg::norm2(def) : 0.0)) {
    linalg::fill(cor, 0.0);
    return true;
  }
  return false;
}

void MatrixSmoother::defect(const Vector& cor, const Vector& def, Vector& r) const {
  a_->apply(cor, r);
  linalg::axpby(1.0, def, -1.0, r);
  if (filter_) filter_->filter_def(r);
}

}  // namespace tumble::solvers
