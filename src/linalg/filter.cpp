/// UnitFilter and MeanFilter (filter.hpp). The mean filter's sums use the same fixed-block
/// reduction as linalg::dot, so filtered vectors do not depend on the thread count.
#include "linalg/filter.hpp"

#include <algorithm>
#include <cstddef>
#include <string>

#include "core/error.hpp"
#include "linalg/vector_ops.hpp"

namespace tumble::linalg {

namespace {

constexpr std::size_t kBlock = 4096;
constexpr std::size_t kParallelMin = 16384;

/// Sum of x over fixed blocks, block sums added in order (thread-count independent).
double blocked_sum(const Vector& x) {
  const std::size_t n = x.size();
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  static thread_local std::vector<double> partial;
  if (partial.size() < blocks) partial.resize(blocks);
  double* p = partial.data();
  const double* xd = x.data();
  const auto nb = static_cast<std::ptrdiff_t>(blocks);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::ptrdiff_t k = 0; k < nb; ++k) {
    const std::size_t b = static_cast<std::size_t>(k) * kBlock, e = std::min(n, b + kBlock);
    double s = 0.0;
    for (std::size_t i = b; i < e; ++i) s += xd[i];
    p[k] = s;
  }
  double s = 0.0;
  for (std::size_t k = 0; k < blocks; ++k) s += p[k];
  return s;
}

void shift(Vector& x, double c) {
  const auto n = static_cast<std::ptrdiff_t>(x.size());
  double* xd = x.data();
#pragma omp parallel for schedule(static) if (x.size() >= kParallelMin)
  for (std::ptrdiff_t i = 0; i < n; ++i) xd[i] -= c;
}

}  // namespace

namespace {

/// f applied to each component of an interleaved vector through a separate copy.
template <class F>
void per_component(int m, Vector& v, F&& f) {
  static thread_local Vector part;
  const std::size_t n = v.size() / static_cast<std::size_t>(m);
  part.resize(n);
  for (int c = 0; c < m; ++c) {
    for (std::size_t i = 0; i < n; ++i) part[i] = v[static_cast<std::size_t>(m) * i + c];
    f(part);
    for (std::size_t i = 0; i < n; ++i) v[static_cast<std::size_t>(m) * i + c] = part[i];
  }
}

}  // namespace

void Filter::filter_def_multi(int m, Vector& d) const {
  if (m == 1) {
    filter_def(d);
    return;
  }
  per_component(m, d, [this](Vector& part) { filter_def(part); });
}

void Filter::filter_cor_multi(int m, Vector& c) const {
  if (m == 1) {
    filter_cor(c);
    return;
  }
  per_component(m, c, [this](Vector& part) { filter_cor(part); });
}

UnitFilter::UnitFilter(std::vector<Index> dofs, std::vector<double> values)
    : dofs_(std::move(dofs)), values_(std::move(values)) {
  if (dofs_.size() != values_.size())
    throw core::Error("UnitFilter: " + std::to_string(dofs_.size()) + " DoFs but " +
                      std::to_string(values_.size()) + " values");
}

void UnitFilter::assign(std::vector<Index> dofs, std::vector<double> values) {
  *this = UnitFilter(std::move(dofs), std::move(values));
}

void UnitFilter::filter_rhs(Vector& b) const {
  const std::size_t n = dofs_.size();
  for (std::size_t k = 0; k < n; ++k) b[dofs_[k]] = values_[k];
}

void UnitFilter::filter_sol(Vector& x) const { filter_rhs(x); }

void UnitFilter::filter_def(Vector& d) const {
  for (const Index i : dofs_) d[i] = 0.0;
}

void UnitFilter::filter_cor(Vector& c) const { filter_def(c); }

void UnitFilter::filter_def_multi(int m, Vector& d) const {
  const auto mm = static_cast<std::size_t>(m);
  for (const Index i : dofs_)
    for (std::size_t c = 0; c < mm; ++c) d[mm * static_cast<std::size_t>(i) + c] = 0.0;
}

void UnitFilter::filter_mat(CsrMatrix& a) const {
  for (const Index i : dofs_) a.set_unit_row(i);
}

MeanFilter::MeanFilter(std::vector<double> weights, std::vector<Index> fixed)
    : weights_(std::move(weights)), fixed_(std::move(fixed)) {
  std::sort(fixed_.begin(), fixed_.end());
  fixed_.erase(std::unique(fixed_.begin(), fixed_.end()), fixed_.end());
  if (!fixed_.empty()) {
    if (fixed_.front() < 0 || static_cast<std::size_t>(fixed_.back()) >= weights_.size())
      throw core::Error("MeanFilter: fixed DoF " + std::to_string(fixed_.back()) + " outside the " +
                        std::to_string(weights_.size()) + " weights");
    free_.assign(weights_.size(), 1.0);
    for (Index i : fixed_) {
      weights_[static_cast<std::size_t>(i)] = 0.0;
      free_[static_cast<std::size_t>(i)] = 0.0;
    }
    free_count_ = static_cast<double>(weights_.size() - fixed_.size());
  }
  weight_sum_ = blocked_sum(weights_);
  // Every DoF fixed (a one-element coarse level of a closed domain): nothing to average.
  const bool all_fixed = !fixed_.empty() && free_count_ == 0.0;
  if (!(weight_sum_ > 0.0) && !all_fixed)
    throw core::Error("MeanFilter: the weights of the free DoFs must have a positive sum");
}

void MeanFilter::filter_rhs(Vector& b) const { filter_def(b); }

void MeanFilter::filter_sol(Vector& x) const { filter_cor(x); }

void MeanFilter::filter_def(Vector& d) const {
  if (d.empty()) return;
  if (fixed_.empty()) {
    shift(d, blocked_sum(d) / static_cast<double>(d.size()));
    return;
  }
  if (d.size() != free_.size())
    throw core::Error("MeanFilter: vector size " + std::to_string(d.size()) + ", " +
                      std::to_string(free_.size()) + " weights");
  for (Index i : fixed_) d[static_cast<std::size_t>(i)] = 0.0;
  if (free_count_ > 0.0) axpy(-blocked_sum(d) / free_count_, free_, d);
}

void MeanFilter::filter_cor(Vector& c) const {
  if (c.size() != weights_.size())
    throw core::Error("MeanFilter: vector size " + std::to_string(c.size()) + ", " +
                      std::to_string(weights_.size()) + " weights");
  if (fixed_.empty()) {
    shift(c, dot(weights_, c) / weight_sum_);
    return;
  }
  for (Index i : fixed_) c[static_cast<std::size_t>(i)] = 0.0;
  if (free_count_ > 0.0) axpy(-dot(weights_, c) / weight_sum_, free_, c);
}

void MeanFilter::filter_mat(CsrMatrix& a) const {
  if (fixed_.empty()) return;
  UnitFilter(fixed_, std::vector<double>(fixed_.size(), 0.0)).filter_mat(a);
}

}  // namespace tumble::linalg
