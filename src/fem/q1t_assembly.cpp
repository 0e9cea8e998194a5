/// Assembly of M, M_L, L, B_c, B_c^T and load vectors (see q1t_assembly.hpp for the rules).
#include "fem/q1t_assembly.hpp"

#include <algorithm>

#include "fem/element_loop.hpp"

namespace tumble::fem {

namespace {
using Local = std::array<std::array<double, 6>, 6>;

/// A symmetric face-face matrix: add_point(cache, q, a) adds quadrature point q's part to the
/// upper triangle (j >= i) of the element matrix a, which is then mirrored and added.
template <class AddPoint>
void assemble_symmetric(const LevelStructure& s, int gauss, bool gradients, CsrMatrix& m,
                        AddPoint add_point) {
  reset_matrix(m, s.face_face);
  assemble_elements(s, gauss, gradients, [&](ElementScratch& st, Index e) {
    const ElementCache& c = st.cache;
    Local a{};
    for (int q = 0; q < c.size(); ++q) add_point(c, q, a);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < i; ++j) a[i][j] = a[j][i];
    add_element_matrix(m, s.mesh->elem_faces[e], a);
  });
}
}  // namespace

void assemble_mass(const LevelStructure& s, CsrMatrix& m) {
  assemble_symmetric(s, kMassGauss, false, m, [](const ElementCache& c, int q, Local& a) {
    const auto& phi = c.phi(q);
    const double w = c.jxw(q);
    for (int i = 0; i < 6; ++i) {
      const double wi = w * phi[i];
      for (int j = i; j < 6; ++j) a[i][j] += wi * phi[j];
    }
  });
}

void assemble_laplacian(const LevelStructure& s, double coeff, CsrMatrix& l) {
  assemble_symmetric(s, kLaplaceGauss, true, l, [coeff](const ElementCache& c, int q, Local& a) {
    const auto& g = c.grad(q);
    const double w = coeff * c.jxw(q);
    for (int i = 0; i < 6; ++i) {
      const Vec3 wi = w * g[i];
      for (int j = i; j < 6; ++j) a[i][j] += core::dot(wi, g[j]);
    }
  });
}

void assemble_lumped_mass(const LevelStructure& s, Vector& ml) {
  ml.assign(s.mesh->num_faces(), 0.0);
  assemble_elements(s, kLumpedGauss, false, [&](ElementScratch& st, Index e) {
    const ElementCache& c = st.cache;
    std::array<double, 6> loc{};
    for (int q = 0; q < c.size(); ++q)
      for (int i = 0; i < 6; ++i) loc[i] += c.jxw(q) * c.phi(q)[i];
    const auto& faces = s.mesh->elem_faces[e];
    for (int i = 0; i < 6; ++i) ml[faces[i]] += loc[i];
  });
}

namespace {
/// d[i][c] = int_T d phi_i / dx_c (exact with kDivergenceGauss).
std::array<Vec3, 6> element_divergence(const ElementCache& c) {
  std::array<Vec3, 6> d{};
  for (int q = 0; q < c.size(); ++q)
    for (int i = 0; i < 6; ++i) d[i] += c.jxw(q) * c.grad(q)[i];
  return d;
}

/// The entries -int_T dphi_i/dx_c of B (rows faces, columns elements; by_element false) or of
/// B^T (rows elements, columns faces), component c in m[c].
void assemble_divergence_entries(const LevelStructure& s, std::array<CsrMatrix, 3>& m,
                                 bool by_element) {
  const std::shared_ptr<const CsrPattern>& pattern = by_element ? s.elem_face : s.face_elem;
  for (auto& mc : m) reset_matrix(mc, pattern);
  const CsrPattern& p = *pattern;
  assemble_elements(s, kDivergenceGauss, true, [&](ElementScratch& st, Index e) {
    const std::array<Vec3, 6> d = element_divergence(st.cache);
    const auto& faces = s.mesh->elem_faces[e];
    for (int i = 0; i < 6; ++i) {
      const std::int64_t k = by_element ? find_in_row(p, e, faces[i]) : find_in_row(p, faces[i], e);
      for (int c = 0; c < 3; ++c) m[c].values()[k] = -d[i][c];
    }
  });
}
}  // namespace

void assemble_gradient(const LevelStructure& s, std::array<CsrMatrix, 3>& b) {
  assemble_divergence_entries(s, b, false);
}

void assemble_divergence(const LevelStructure& s, std::array<CsrMatrix, 3>& bt) {
  assemble_divergence_entries(s, bt, true);
}

void assemble_load(const LevelStructure& s, const ScalarFunction& f, Vector& b) {
  b.assign(s.mesh->num_faces(), 0.0);
  assemble_elements(s, kLoadGauss, false, [&](ElementScratch& st, Index e) {
    const ElementCache& c = st.cache;
    std::array<double, 6> loc{};
    for (int q = 0; q < c.size(); ++q) {
      const double wf = c.jxw(q) * f(c.x(q));
      for (int i = 0; i < 6; ++i) loc[i] += wf * c.phi(q)[i];
    }
    const auto& faces = s.mesh->elem_faces[e];
    for (int i = 0; i < 6; ++i) b[faces[i]] += loc[i];
  });
}

}  // namespace tumble::fem
