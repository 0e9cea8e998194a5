/// Interleaved multi-component vectors (components.hpp). component_norms mirrors the blocked
/// dot product of vector_ops.cpp (blocks of kBlock entries of one component, four partial
/// sums inside a block, block sums added in order), so it reproduces norm2 bitwise.
#include "linalg/components.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

#include "core/error.hpp"

namespace tumble::linalg {

namespace {

constexpr std::size_t kBlock = 4096;  // as vector_ops.cpp
constexpr std::size_t kParallelMin = 16384;

void check_m(int m, const char* what) {
  if (m < 1 || m > kMaxComponents)
    throw core::Error(std::string("linalg::") + what + ": " + std::to_string(m) +
                      " components (1 to " + std::to_string(kMaxComponents) + ")");
}

/// Sum of x[m i + c]^2 over i in [b, e), four partial sums combined as block_dot does.
double block_square_sum(const double* x, int m, int c, std::size_t b, std::size_t e) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  const auto mm = static_cast<std::size_t>(m);
  const double* p = x + c;
  std::size_t i = b;
  for (; i + 4 <= e; i += 4) {
    const double a0 = p[mm * i], a1 = p[mm * (i + 1)], a2 = p[mm * (i + 2)], a3 = p[mm * (i + 3)];
    s0 += a0 * a0;
    s1 += a1 * a1;
    s2 += a2 * a2;
    s3 += a3 * a3;
  }
  for (; i < e; ++i) s0 += p[mm * i] * p[mm * i];
  return (s0 + s1) + (s2 + s3);
}

}  // namespace

void interleave(int m, const std::array<const Vector*, kMaxComponents>& parts, Vector& out) {
  check_m(m, "interleave");
  const std::size_t n = parts[0]->size();
  for (int c = 1; c < m; ++c)
    if (parts[static_cast<std::size_t>(c)]->size() != n)
      throw core::Error("linalg::interleave: components of different lengths");
  out.resize(n * static_cast<std::size_t>(m));
  double* o = out.data();
  const auto nn = static_cast<std::ptrdiff_t>(n);
  for (int c = 0; c < m; ++c) {
    const double* p = parts[static_cast<std::size_t>(c)]->data();
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (std::ptrdiff_t i = 0; i < nn; ++i) o[m * i + c] = p[i];
  }
}

void deinterleave(int m, const Vector& in, const std::array<Vector*, kMaxComponents>& parts) {
  check_m(m, "deinterleave");
  const std::size_t n = in.size() / static_cast<std::size_t>(m);
  const double* v = in.data();
  const auto nn = static_cast<std::ptrdiff_t>(n);
  for (int c = 0; c < m; ++c) {
    Vector& part = *parts[static_cast<std::size_t>(c)];
    part.resize(n);
    double* p = part.data();
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (std::ptrdiff_t i = 0; i < nn; ++i) p[i] = v[m * i + c];
  }
}

void axpy_deinterleaved(int m, double a, const Vector& in,
                        const std::array<Vector*, kMaxComponents>& parts) {
  check_m(m, "axpy_deinterleaved");
  const std::size_t n = in.size() / static_cast<std::size_t>(m);
  const double* v = in.data();
  const auto nn = static_cast<std::ptrdiff_t>(n);
  for (int c = 0; c < m; ++c) {
    Vector& part = *parts[static_cast<std::size_t>(c)];
    if (part.size() != n)
      throw core::Error("linalg::axpy_deinterleaved: component of length " +
                        std::to_string(part.size()) + ", expected " + std::to_string(n));
    double* p = part.data();
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (std::ptrdiff_t i = 0; i < nn; ++i) p[i] += a * v[m * i + c];
  }
}

void component_norms(int m, const Vector& x, double* norms) {
  check_m(m, "component_norms");
  const std::size_t n = x.size() / static_cast<std::size_t>(m);
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  if (blocks <= 1) {
    for (int c = 0; c < m; ++c) norms[c] = std::sqrt(block_square_sum(x.data(), m, c, 0, n));
    return;
  }
  static thread_local std::vector<double> partial;
  const std::size_t mb = static_cast<std::size_t>(m) * blocks;
  if (partial.size() < mb) partial.resize(mb);
  double* p = partial.data();
  const double* xd = x.data();
  const auto nb = static_cast<std::ptrdiff_t>(blocks);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::ptrdiff_t k = 0; k < nb; ++k) {
    const std::size_t b = static_cast<std::size_t>(k) * kBlock, e = std::min(n, b + kBlock);
    for (int c = 0; c < m; ++c)
      p[static_cast<std::size_t>(m) * k + c] = block_square_sum(xd, m, c, b, e);
  }
  for (int c = 0; c < m; ++c) {
    double s = 0.0;
    for (std::size_t k = 0; k < blocks; ++k) s += p[static_cast<std::size_t>(m) * k + c];
    norms[c] = std::sqrt(s);
  }
}

void zero_component(int m, int c, Vector& x) {
  check_m(m, "zero_component");
  const std::size_t n = x.size() / static_cast<std::size_t>(m);
  for (std::size_t i = 0; i < n; ++i) x[static_cast<std::size_t>(m) * i + c] = 0.0;
}

}  // namespace tumble::linalg
