/// ILU(0) factorisation and triangular solves (ilu0.hpp).
#include "solvers/ilu0.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "linalg/components.hpp"
#include "linalg/vector_ops.hpp"

namespace tumble::solvers {

Ilu0Solver::Ilu0Solver(std::shared_ptr<const linalg::CsrMatrix> a,
                       std::shared_ptr<const linalg::Filter> filter, int blocks)
    : MatrixSmoother("Ilu0Solver", std::move(a), std::move(filter)), blocks_(blocks) {
  if (blocks_ < 1) throw core::Error("Ilu0Solver: blocks must be >= 1");
}

void Ilu0Solver::init_symbolic() {
  const linalg::CsrPattern& p = a_->pattern();
  for (Index i = 0; i < p.rows; ++i)
    if (p.diag_pos[i] < 0)
      throw core::Error(fmt::format("Ilu0Solver: row {} has no stored diagonal", i));
  mark_.assign(p.cols, -1);
  lu_.resize(static_cast<std::size_t>(p.nnz()));
  udinv_.resize(p.rows);
  row_blocks_ = make_row_blocks(p.rows, blocks_);
}

void Ilu0Solver::init_numeric() {
  const linalg::CsrPattern& p = a_->pattern();
  if (lu_.size() != static_cast<std::size_t>(p.nnz())) init_symbolic();
  factored_ = false;
  lu_ = a_->values();
  const RowBlocks& rb = row_blocks_;
  const int nb = rb.count();
  // A zero pivot is reported for the first such row (a throw must not leave a parallel region).
  Index bad = -1;
#pragma omp parallel for schedule(static) if (nb > 1)
  for (int b = 0; b < nb; ++b) {
    factorise_block(rb.begin(b), rb.end(b));
  }
  for (Index i = 0; i < p.rows && bad < 0; ++i)
    if (!(udinv_[i] != 0.0) || !std::isfinite(udinv_[i])) bad = i;
  if (bad >= 0) throw core::Error(fmt::format("Ilu0Solver: zero pivot in row {}", bad));
  factored_ = true;
}

void Ilu0Solver::factorise_block(Index lo, Index hi) {
  const linalg::CsrPattern& p = a_->pattern();
  for (Index i = lo; i < hi; ++i) {
    const std::int64_t b = p.row_ptr[i], e = p.row_ptr[i + 1];
    for (std::int64_t q = b; q < e; ++q)
      if (p.col[q] >= lo && p.col[q] < hi) mark_[p.col[q]] = q;
    // Eliminate with the rows lo <= k < i present in row i, in ascending order.
    for (std::int64_t q = b; q < p.diag_pos[i]; ++q) {
      const Index k = p.col[q];
      if (k < lo) continue;
      const double lik = lu_[q] * udinv_[k];
      lu_[q] = lik;
      for (std::int64_t qk = p.diag_pos[k] + 1; qk < p.row_ptr[k + 1]; ++qk) {
        const Index j = p.col[qk];
        if (j >= hi) break;  // columns ascend: the rest lies in later blocks
        const std::int64_t pos = mark_[j];
        if (pos >= 0) lu_[pos] -= lik * lu_[qk];
      }
    }
    const double uii = lu_[p.diag_pos[i]];
    // 1/0 = inf and 1/NaN = NaN are caught by init_numeric() after the parallel loop.
    udinv_[i] = !(uii != 0.0) ? std::numeric_limits<double>::infinity() : 1.0 / uii;
    for (std::int64_t q = b; q < e; ++q)
      if (p.col[q] >= lo && p.col[q] < hi) mark_[p.col[q]] = -1;
  }
}

SolveReport Ilu0Solver::apply(Vector& cor, const Vector& def) {
  if (begin_apply(cor, def, factored_ ? udinv_.size() : static_cast<std::size_t>(-1)))
    return monitor_.report();
  const bool measure = monitor_.needs_residuals();
  lu_solve(cor, def);
  filter_cor(cor);
  if (measure || monitor_.steps() > 1 || !monitor_.fixed()) {
    r_.resize(cor.size());
    t_.resize(cor.size());
  }
  for (;;) {
    // The defect of the current iterate is needed both to measure it and for the next step.
    const bool last_unmeasured = !measure && monitor_.iterations() + 1 >= monitor_.steps();
    double res = 0.0;
    if (!last_unmeasured) {
      defect(cor, def, r_);
      if (measure) res = linalg::norm2(r_);
    }
    if (monitor_.step(res)) break;
    lu_solve(t_, r_);
    linalg::axpy(1.0, t_, cor);
    filter_cor(cor);
  }
  return monitor_.report();
}

template <int M>
void Ilu0Solver::lu_solve_multi(Vector& xv, const Vector& dv) const {
  const linalg::CsrPattern& p = a_->pattern();
  const std::int64_t* rp = p.row_ptr.data();
  const std::int64_t* dp = p.diag_pos.data();
  const Index* ci = p.col.data();
  const double* lu = lu_.data();
  const double* ud = udinv_.data();
  const double* d = dv.data();
  double* x = xv.data();
  const RowBlocks& rb = row_blocks_;
  const int nb = rb.count();
  // Block b's rows [lo, hi); with one block every coupling is inside it.
  const auto solve_block = [&](Index lo, Index hi, bool whole) {
    for (Index i = lo; i < hi; ++i) {  // L y = d (unit diagonal)
      double s[M];
      for (int c = 0; c < M; ++c) s[c] = d[M * i + c];
      for (std::int64_t k = rp[i]; k < dp[i]; ++k) {
        if (!whole && ci[k] < lo) continue;
        const double a = lu[k];
        const double* xj = x + static_cast<std::int64_t>(M) * ci[k];
        for (int c = 0; c < M; ++c) s[c] -= a * xj[c];
      }
      for (int c = 0; c < M; ++c) x[M * i + c] = s[c];
    }
    for (Index i = hi - 1; i >= lo; --i) {  // U x = y
      double s[M];
      for (int c = 0; c < M; ++c) s[c] = x[M * i + c];
      for (std::int64_t k = dp[i] + 1; k < rp[i + 1]; ++k) {
        if (!whole && ci[k] >= hi) continue;
        const double a = lu[k];
        const double* xj = x + static_cast<std::int64_t>(M) * ci[k];
        for (int c = 0; c < M; ++c) s[c] -= a * xj[c];
      }
      for (int c = 0; c < M; ++c) x[M * i + c] = s[c] * ud[i];
    }
  };
  if (nb == 1) {
    solve_block(0, p.rows, true);
    return;
  }
#pragma omp parallel for schedule(static)
  for (int b = 0; b < nb; ++b) solve_block(rb.begin(b), rb.end(b), false);
}

void Ilu0Solver::lu_solve(Vector& x, const Vector& d) const { lu_solve_multi<1>(x, d); }

void Ilu0Solver::apply_multi(int m, Vector& cor, Vector& def, SolveReport* reports) {
  if (m == 1 || !monitor_.fixed() || monitor_.monitored() || m > 3) {
    Solver::apply_multi(m, cor, def, reports);
    return;
  }
  const auto n = static_cast<std::size_t>(a_->rows());
  if (!factored_ || udinv_.size() != n)
    throw core::Error("Ilu0Solver::apply before init_numeric()");
  const std::size_t mn = n * static_cast<std::size_t>(m);
  if (def.size() != mn) throw core::Error("Ilu0Solver::apply_multi: wrong size");
  cor.resize(mn);
  const auto solve = [&](Vector& x, const Vector& d) {
    if (m == 2)
      lu_solve_multi<2>(x, d);
    else
      lu_solve_multi<3>(x, d);
  };
  if (monitor_.start(0.0)) {  // zero steps
    linalg::fill(cor, 0.0);
    for (int c = 0; c < m; ++c) reports[c] = monitor_.report();
    return;
  }
  solve(cor, def);
  if (filter_) filter_->filter_cor_multi(m, cor);
  if (monitor_.steps() > 1) {
    r_.resize(mn);
    t_.resize(mn);
  }
  while (!monitor_.step(0.0)) {  // defect corrections, as apply()
    a_->apply_multi(m, cor, r_, 1.0, 0.0);
    linalg::axpby(1.0, def, -1.0, r_);
    if (filter_) filter_->filter_def_multi(m, r_);
    solve(t_, r_);
    linalg::axpy(1.0, t_, cor);
    if (filter_) filter_->filter_cor_multi(m, cor);
  }
  for (int c = 0; c < m; ++c) reports[c] = monitor_.report();
}

std::string Ilu0Solver::describe(int indent) const {
  const std::string blocks = blocks_ > 1 ? fmt::format(" blocks={}", blocks_) : "";
  return fmt::format("{:{}}ilu0{} {}\n", "", indent, blocks, describe_iteration());
}

}  // namespace tumble::solvers
