/// Compressed sparse row storage for the FEM operators: a pattern (built once per level and
/// shared by every matrix with that structure, e.g. M, L and K(u) on the face DoFs) and the
/// values. Columns are sorted ascending within a row; diag_pos caches the position of the
/// diagonal (kNone for rows without one) for smoothers and Dirichlet filters.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/index.hpp"

namespace tumble::linalg {

using Index = core::Index;
using Vector = std::vector<double>;

struct CsrPattern {
  Index rows = 0;
  Index cols = 0;
  std::vector<std::int64_t> row_ptr;   ///< size rows + 1
  std::vector<Index> col;              ///< size nnz, ascending within each row
  std::vector<std::int64_t> diag_pos;  ///< size rows; -1 if (i, i) is not stored

  std::int64_t nnz() const { return row_ptr.empty() ? 0 : row_ptr.back(); }
  /// Position of (i, j) or -1 (binary search in row i).
  std::int64_t find(Index i, Index j) const;
  /// Fills diag_pos from row_ptr/col.
  void index_diagonal();
};

/// Builds a pattern from per-row column lists (duplicates removed, sorted).
std::shared_ptr<const CsrPattern> make_pattern(Index rows, Index cols,
                                               const std::vector<std::vector<Index>>& row_cols);

class CsrMatrix {
 public:
  CsrMatrix() = default;
  explicit CsrMatrix(std::shared_ptr<const CsrPattern> pattern)
      : pattern_(std::move(pattern)), values_(pattern_->nnz(), 0.0) {}

  const CsrPattern& pattern() const { return *pattern_; }
  const std::shared_ptr<const CsrPattern>& pattern_ptr() const { return pattern_; }
  Index rows() const { return pattern_->rows; }
  Index cols() const { return pattern_->cols; }
  std::vector<double>& values() { return values_; }
  const std::vector<double>& values() const { return values_; }
  double diag(Index i) const { return values_[pattern_->diag_pos[i]]; }
  void set_zero();

  /// y = A x (OpenMP over rows).
  void apply(const Vector& x, Vector& y) const;
  /// y = alpha A x + beta y.
  void apply(const Vector& x, Vector& y, double alpha, double beta) const;
  /// y_c = alpha A x_c + beta y_c for m components stored interleaved (v[m i + c],
  /// linalg/components.hpp): one pass over the matrix for all of them. Each component is
  /// summed in the order of apply(); it equals apply() on the separate vector to round-off,
  /// not bitwise (the compiler may fuse a * b + c into an FMA differently in the two loops).
  /// m = 1 is apply().
  void apply_multi(int m, const Vector& x, Vector& y, double alpha, double beta) const;
  /// y = A^T x (serial scatter; prefer an explicit transpose() in hot loops).
  void apply_transposed(const Vector& x, Vector& y) const;
  /// Explicit transpose with its own pattern.
  CsrMatrix transpose() const;
  /// Unit row i (diagonal 1, rest 0); requires a stored diagonal.
  void set_unit_row(Index i);

 private:
  std::shared_ptr<const CsrPattern> pattern_;
  std::vector<double> values_;
};

/// C = A * B (sparse product, pattern computed), used for B^T M_L^-1 B and Galerkin checks.
CsrMatrix multiply(const CsrMatrix& a, const CsrMatrix& b);

}  // namespace tumble::linalg
