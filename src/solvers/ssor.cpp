/// SSOR / SOR / backward SOR sweeps (ssor.hpp). The correction filter is applied after every
/// step; between sweeps the defect filter is the identity for consistently filtered systems
/// (unit rows with zero defect entries; symmetric matrices with the constants as kernel), so
/// it is applied only to the defects that criteria mode measures.
#include "solvers/ssor.hpp"

#include <fmt/format.h>

#include <cmath>
#include <type_traits>

#include "core/error.hpp"
#include "linalg/vector_ops.hpp"

namespace tumble::solvers {

SsorSolver::SsorSolver(std::shared_ptr<const linalg::CsrMatrix> a,
                       std::shared_ptr<const linalg::Filter> filter, double omega,
                       SsorVariant variant, int blocks)
    : MatrixSmoother("SsorSolver", std::move(a), std::move(filter)),
      omega_(omega),
      variant_(variant),
      blocks_(blocks) {
  if (blocks_ < 1) throw core::Error("SsorSolver: blocks must be >= 1");
}

void SsorSolver::init_numeric() {
  const linalg::CsrPattern& p = a_->pattern();
  omega_dinv_ = scaled_inverse_diagonal(*a_, omega_, "SsorSolver");
  r_.resize(p.rows);
  row_blocks_ = make_row_blocks(p.rows, blocks_);
  if (row_blocks_.count() > 1) x_old_.resize(p.rows);
}

namespace {

/// Columns of [lo, hi) read the current iterate x, the others the one from before the sweep.
inline double coupled(const double* x, const double* x_old, Index j, Index lo, Index width) {
  return static_cast<std::make_unsigned_t<Index>>(j - lo) <
                 static_cast<std::make_unsigned_t<Index>>(width)
             ? x[j]
             : x_old[j];
}

/// The arrays a sweep reads: the matrix (CSR with diagonal positions), omega / a_ii and d.
struct SweepArrays {
  const std::int64_t* rp;
  const std::int64_t* dp;
  const Index* ci;
  const double* v;
  const double* w;
  const double* d;
};

/// One sweep over the rows i of [lo, hi), upwards (Forward) or downwards:
/// x_i += w_i (d_i - sum_k a_ik x_k). Blocked: [lo, hi) is one of several blocks swept in
/// parallel, and columns outside it read x_old (the iterate before the sweep); otherwise
/// [lo, hi) holds every row and x_old is not read. FromZero: x = 0 before the sweep, so only
/// the in-block strictly lower (forward) or upper (backward) part contributes, and
/// x_i = w_i (d_i - ...).
template <bool Forward, bool FromZero, bool Blocked>
inline void sweep_rows(Index lo, Index hi, const SweepArrays& a, double* x, const double* xo) {
  const std::int64_t* rp = a.rp;
  const Index* ci = a.ci;
  const double* v = a.v;
  for (Index r = 0; r < hi - lo; ++r) {
    const Index i = Forward ? lo + r : hi - 1 - r;
    double s = a.d[i];
    if constexpr (FromZero) {
      const std::int64_t k0 = Forward ? rp[i] : a.dp[i] + 1, k1 = Forward ? a.dp[i] : rp[i + 1];
      for (std::int64_t k = k0; k < k1; ++k)
        if (!Blocked || (Forward ? ci[k] >= lo : ci[k] < hi)) s -= v[k] * x[ci[k]];
      x[i] = a.w[i] * s;
    } else {
      for (std::int64_t k = rp[i]; k < rp[i + 1]; ++k)
        s -= v[k] * (Blocked ? coupled(x, xo, ci[k], lo, hi - lo) : x[ci[k]]);
      x[i] += a.w[i] * s;
    }
  }
}

}  // namespace

void SsorSolver::step(Vector& xv, const Vector& dv, bool zero_start) {
  const linalg::CsrPattern& p = a_->pattern();
  const SweepArrays arrays{p.row_ptr.data(),    p.diag_pos.data(),  p.col.data(),
                           a_->values().data(), omega_dinv_.data(), dv.data()};
  double* x = xv.data();
  double* xo = x_old_.data();
  const RowBlocks& rb = row_blocks_;
  const int nb = rb.count();
  // One sweep, over all rows or over the blocks in parallel (each block is one thread's);
  // forward is a std::bool_constant, so the direction is a compile-time constant of the kernel.
  auto sweep = [&](auto forward, bool from_zero) {
    constexpr bool kForward = decltype(forward)::value;
    if (nb <= 1) {
      if (from_zero)
        sweep_rows<kForward, true, false>(0, p.rows, arrays, x, nullptr);
      else
        sweep_rows<kForward, false, false>(0, p.rows, arrays, x, nullptr);
      return;
    }
    if (!from_zero) linalg::copy(xv, x_old_);
#pragma omp parallel for schedule(static)
    for (int b = 0; b < nb; ++b) {
      if (from_zero)
        sweep_rows<kForward, true, true>(rb.begin(b), rb.end(b), arrays, x, xo);
      else
        sweep_rows<kForward, false, true>(rb.begin(b), rb.end(b), arrays, x, xo);
    }
  };
  const bool fwd = variant_ != SsorVariant::backward;
  const bool bwd = variant_ != SsorVariant::forward;
  if (fwd) sweep(std::true_type{}, zero_start);
  if (bwd) sweep(std::false_type{}, zero_start && !fwd);
}

SolveReport SsorSolver::apply(Vector& cor, const Vector& def) {
  if (begin_apply(cor, def, omega_dinv_.size())) return monitor_.report();
  const bool measure = monitor_.needs_residuals();
  bool first = true;
  for (;;) {
    step(cor, def, first);
    first = false;
    filter_cor(cor);
    double res = 0.0;
    if (measure) {
      defect(cor, def, r_);
      res = linalg::norm2(r_);
    }
    if (monitor_.step(res)) break;
  }
  return monitor_.report();
}

std::string SsorSolver::describe(int indent) const {
  const std::string var =
      variant_ == SsorVariant::symmetric ? "" : fmt::format(" variant={}", to_string(variant_));
  const std::string blocks = blocks_ > 1 ? fmt::format(" blocks={}", blocks_) : "";
  return fmt::format("{:{}}ssor{} omega={}{} {}\n", "", indent, var, format_number(omega_), blocks,
                     describe_iteration());
}

}  // namespace tumble::solvers
