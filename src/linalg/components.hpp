/// Interleaved multi-component vectors: m vectors of one length n stored as v[m i + c]
/// (c = 0..m-1), so that a sparse operator shared by the components (the velocity components'
/// Burgers matrix, its ILU factors and the grid transfers) is read once for all of them
/// (CsrMatrix::apply_multi). Conversions from and to separate vectors, and the Euclidean norm
/// of each component with the same fixed-block summation as linalg::norm2, so a component's
/// norm is bitwise the norm2 of the separate vector for every thread count.
#pragma once

#include <array>

#include "linalg/csr_matrix.hpp"

namespace tumble::linalg {

/// Most components an interleaved vector may have (the three velocity components).
constexpr int kMaxComponents = 3;

/// out[m i + c] = parts[c][i]; every part has length n (core::Error otherwise).
void interleave(int m, const std::array<const Vector*, kMaxComponents>& parts, Vector& out);
/// parts[c][i] = in[m i + c] (parts resized to n = in.size() / m).
void deinterleave(int m, const Vector& in, const std::array<Vector*, kMaxComponents>& parts);
/// parts[c][i] += a in[m i + c] (parts must have length in.size() / m).
void axpy_deinterleaved(int m, double a, const Vector& in,
                        const std::array<Vector*, kMaxComponents>& parts);
/// norms[c] = sqrt(sum_i x[m i + c]^2), summed exactly as norm2 sums a separate vector.
void component_norms(int m, const Vector& x, double* norms);
/// x[m i + c] = 0 for every i (one component of an interleaved vector).
void zero_component(int m, int c, Vector& x);

}  // namespace tumble::linalg
