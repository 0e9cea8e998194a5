/// CsrMatrix operations: SpMV (OpenMP static schedule over rows, so every y[i] is computed by
/// one thread in a fixed order and the result does not depend on the thread count), transposed
/// product, explicit transpose, unit rows and the sparse product C = A B (Gustavson's row-wise
/// algorithm: a symbolic pass counting each row's columns with a marker array, a prefix sum, a
/// numeric pass with a dense accumulator; rows in parallel, one marker array per thread).
#include <algorithm>
#include <cstddef>
#include <numeric>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "linalg/csr_matrix.hpp"

namespace tumble::linalg {

namespace {

/// Below this many rows the OpenMP fork/join costs more than the product.
constexpr Index kParallelRows = 4096;

[[noreturn]] void size_error(const char* what, std::size_t got, std::size_t want) {
  throw core::Error(std::string("CsrMatrix::") + what + ": vector size " + std::to_string(got) +
                    ", expected " + std::to_string(want));
}

}  // namespace

void CsrMatrix::set_zero() { std::fill(values_.begin(), values_.end(), 0.0); }

void CsrMatrix::apply(const Vector& x, Vector& y) const {
  if (y.size() != static_cast<std::size_t>(pattern_->rows)) y.resize(pattern_->rows);
  apply(x, y, 1.0, 0.0);  // alpha * s with alpha = 1 is s exactly
}

void CsrMatrix::apply(const Vector& x, Vector& y, double alpha, double beta) const {
  const CsrPattern& p = *pattern_;
  if (x.size() != static_cast<std::size_t>(p.cols)) size_error("apply", x.size(), p.cols);
  if (y.size() != static_cast<std::size_t>(p.rows)) size_error("apply", y.size(), p.rows);
  const std::int64_t* rp = p.row_ptr.data();
  const Index* ci = p.col.data();
  const double* v = values_.data();
  const double* xd = x.data();
  double* yd = y.data();
  const Index n = p.rows;
  if (beta == 0.0) {  // y may hold garbage: do not read it
#pragma omp parallel for schedule(static) if (n >= kParallelRows)
    for (Index i = 0; i < n; ++i) {
      double s = 0.0;
      for (std::int64_t k = rp[i]; k < rp[i + 1]; ++k) s += v[k] * xd[ci[k]];
      yd[i] = alpha * s;
    }
    return;
  }
#pragma omp parallel for schedule(static) if (n >= kParallelRows)
  for (Index i = 0; i < n; ++i) {
    double s = 0.0;
    for (std::int64_t k = rp[i]; k < rp[i + 1]; ++k) s += v[k] * xd[ci[k]];
    yd[i] = alpha * s + beta * yd[i];
  }
}

namespace {

/// y_c = alpha A x_c + beta y_c, M components interleaved; beta == 0: y not read.
template <int M>
void apply_components(const CsrPattern& p, const double* v, const double* x, double* y,
                      double alpha, double beta) {
  const std::int64_t* rp = p.row_ptr.data();
  const Index* ci = p.col.data();
  const Index n = p.rows;
#pragma omp parallel for schedule(static) if (n >= kParallelRows)
  for (Index i = 0; i < n; ++i) {
    double s[M] = {};
    for (std::int64_t k = rp[i]; k < rp[i + 1]; ++k) {
      const double a = v[k];
      const double* xj = x + static_cast<std::int64_t>(M) * ci[k];
      for (int c = 0; c < M; ++c) s[c] += a * xj[c];
    }
    double* yi = y + static_cast<std::int64_t>(M) * i;
    if (beta == 0.0)
      for (int c = 0; c < M; ++c) yi[c] = alpha * s[c];
    else
      for (int c = 0; c < M; ++c) yi[c] = alpha * s[c] + beta * yi[c];
  }
}

}  // namespace

void CsrMatrix::apply_multi(int m, const Vector& x, Vector& y, double alpha, double beta) const {
  if (m == 1) {
    apply(x, y, alpha, beta);
    return;
  }
  const CsrPattern& p = *pattern_;
  const auto mm = static_cast<std::size_t>(m);
  if (x.size() != mm * static_cast<std::size_t>(p.cols))
    size_error("apply_multi", x.size(), mm * static_cast<std::size_t>(p.cols));
  if (y.size() != mm * static_cast<std::size_t>(p.rows))
    size_error("apply_multi", y.size(), mm * static_cast<std::size_t>(p.rows));
  switch (m) {
    case 2:
      apply_components<2>(p, values_.data(), x.data(), y.data(), alpha, beta);
      return;
    case 3:
      apply_components<3>(p, values_.data(), x.data(), y.data(), alpha, beta);
      return;
    default:
      throw core::Error("CsrMatrix::apply_multi: " + std::to_string(m) + " components (1 to 3)");
  }
}

void CsrMatrix::apply_transposed(const Vector& x, Vector& y) const {
  const CsrPattern& p = *pattern_;
  if (x.size() != static_cast<std::size_t>(p.rows))
    size_error("apply_transposed", x.size(), p.rows);
  y.assign(p.cols, 0.0);
  for (Index i = 0; i < p.rows; ++i) {
    const double xi = x[i];
    for (std::int64_t k = p.row_ptr[i]; k < p.row_ptr[i + 1]; ++k) y[p.col[k]] += values_[k] * xi;
  }
}

CsrMatrix CsrMatrix::transpose() const {
  const CsrPattern& p = *pattern_;
  auto t = std::make_shared<CsrPattern>();
  t->rows = p.cols;
  t->cols = p.rows;
  t->row_ptr.assign(static_cast<std::size_t>(p.cols) + 1, 0);
  for (const Index j : p.col) ++t->row_ptr[j + 1];
  std::partial_sum(t->row_ptr.begin(), t->row_ptr.end(), t->row_ptr.begin());
  t->col.resize(p.col.size());
  std::vector<double> tv(p.col.size());
  std::vector<std::int64_t> next(t->row_ptr.begin(), t->row_ptr.end() - 1);
  // Rows of A in ascending order: the columns of each row of A^T come out sorted.
  for (Index i = 0; i < p.rows; ++i)
    for (std::int64_t k = p.row_ptr[i]; k < p.row_ptr[i + 1]; ++k) {
      const std::int64_t pos = next[p.col[k]]++;
      t->col[pos] = i;
      tv[pos] = values_[k];
    }
  t->index_diagonal();
  CsrMatrix out(std::move(t));
  out.values_ = std::move(tv);
  return out;
}

void CsrMatrix::set_unit_row(Index i) {
  const CsrPattern& p = *pattern_;
  if (i < 0 || i >= p.rows || p.diag_pos[i] < 0)
    throw core::Error("CsrMatrix::set_unit_row: row " + std::to_string(i) +
                      " has no stored diagonal");
  for (std::int64_t k = p.row_ptr[i]; k < p.row_ptr[i + 1]; ++k) values_[k] = 0.0;
  values_[p.diag_pos[i]] = 1.0;
}

CsrMatrix multiply(const CsrMatrix& a, const CsrMatrix& b) {
  const CsrPattern& pa = a.pattern();
  const CsrPattern& pb = b.pattern();
  if (pa.cols != pb.rows)
    throw core::Error("linalg::multiply: inner dimensions differ (" + std::to_string(pa.cols) +
                      " vs " + std::to_string(pb.rows) + ")");
  const Index n = pa.rows, m = pb.cols;
  auto pc = std::make_shared<CsrPattern>();
  pc->rows = n;
  pc->cols = m;
  pc->row_ptr.assign(static_cast<std::size_t>(n) + 1, 0);
  const double* av = a.values().data();
  const double* bv = b.values().data();

  // Symbolic pass: number of distinct columns of each row of C.
#pragma omp parallel
  {
    std::vector<Index> mark(m, -1);
#pragma omp for schedule(static)
    for (Index i = 0; i < n; ++i) {
      std::int64_t count = 0;
      for (std::int64_t ka = pa.row_ptr[i]; ka < pa.row_ptr[i + 1]; ++ka) {
        const Index k = pa.col[ka];
        for (std::int64_t kb = pb.row_ptr[k]; kb < pb.row_ptr[k + 1]; ++kb) {
          const Index j = pb.col[kb];
          if (mark[j] != i) {
            mark[j] = i;
            ++count;
          }
        }
      }
      pc->row_ptr[i + 1] = count;
    }
  }
  std::partial_sum(pc->row_ptr.begin(), pc->row_ptr.end(), pc->row_ptr.begin());
  pc->col.resize(static_cast<std::size_t>(pc->row_ptr.back()));
  std::vector<double> cv(pc->col.size());

  // Numeric pass: accumulate each row densely, then emit it with sorted columns.
#pragma omp parallel
  {
    std::vector<double> acc(m, 0.0);
    std::vector<Index> mark(m, -1);
#pragma omp for schedule(static)
    for (Index i = 0; i < n; ++i) {
      Index* cols = pc->col.data() + pc->row_ptr[i];
      std::int64_t len = 0;
      for (std::int64_t ka = pa.row_ptr[i]; ka < pa.row_ptr[i + 1]; ++ka) {
        const Index k = pa.col[ka];
        const double aik = av[ka];
        for (std::int64_t kb = pb.row_ptr[k]; kb < pb.row_ptr[k + 1]; ++kb) {
          const Index j = pb.col[kb];
          if (mark[j] != i) {
            mark[j] = i;
            cols[len++] = j;
            acc[j] = 0.0;
          }
          acc[j] += aik * bv[kb];
        }
      }
      std::sort(cols, cols + len);
      double* vals = cv.data() + pc->row_ptr[i];
      for (std::int64_t q = 0; q < len; ++q) vals[q] = acc[cols[q]];
    }
  }
  pc->index_diagonal();
  CsrMatrix c(std::move(pc));
  c.values() = std::move(cv);
  return c;
}

}  // namespace tumble::linalg
