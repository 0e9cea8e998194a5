/// Assembly of K(u) (Galerkin, streamline diffusion, upwind) and of the Burgers matrix
/// alpha M + beta (nu L + K(u)) in one element loop (see convection.hpp).
#include "fem/convection.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "fem/burgers_element.hpp"
#include "fem/convection_kernel.hpp"
#include "fem/element_loop.hpp"
#include "fem/q1t_assembly.hpp"
#include "mesh/hex_map.hpp"

namespace tumble::fem {

namespace {

using Terms = BurgersElementMatrices::Weights;

/// a into a matrix with the face_face pattern. Rows are short and sorted: the position of
/// column f in a row is the number of its columns below f, counted for the six faces at once
/// without branches (faster than searching: no mispredicted loop exits). False if an entry
/// is outside the pattern.
bool scatter(const CsrPattern& p, double* v, const std::array<Index, 6>& faces, const Pad6& a) {
  constexpr Index kLow = std::numeric_limits<Index>::min();  // never above a column
  const simd::V8i f8 = {faces[0], faces[1], faces[2], faces[3], faces[4], faces[5], kLow, kLow};
  bool ok = true;
  for (int i = 0; i < 6; ++i) {
    const std::int64_t b = p.row_ptr[faces[i]];
    const auto n = static_cast<Index>(p.row_ptr[faces[i] + 1] - b);
    const Index* col = p.col.data() + b;
    simd::V8i pos = {0, 0, 0, 0, 0, 0, 0, 0};  // a comparison is -1 where true
    for (Index k = 0; k < n; ++k) pos -= (col[k] < f8);
    double* row = v + b;
    for (int j = 0; j < 6; ++j) {
      const Index k = pos[j];
      ok = ok && k < n && col[k] == faces[j];
      if (ok) row[k] += a.m[i][j];
    }
  }
  return ok;
}

/// body(e, a) with the matrix a of every element of the level, colour by colour (writes into
/// the element's face rows do not race); a degenerate element is an error after the loop.
template <class Body>
void for_each_element_matrix(const BurgersElementMatrices& elements, const LevelStructure& s,
                             Body&& body) {
  Index bad = std::numeric_limits<Index>::max();
  for_each_element_coloured(
      s.colouring, [&] { return BurgersKernel(elements.n_general()); },
      [&](BurgersKernel& k, Index e) {
        Pad6 a;
        if (!elements.element(k, e, a)) {
#pragma omp critical(tumble_fem_degenerate)
          bad = std::min(bad, e);
          return;
        }
        body(e, a);
      });
  if (bad != std::numeric_limits<Index>::max()) detail::throw_degenerate(bad);
}

void assemble_operator(const LevelStructure& s, const std::array<const Vector*, 3>& u,
                       const ConvectionOptions& opt, const Terms& w, CsrMatrix& out) {
  const BurgersElementMatrices elements(s, u, opt, w);
  reset_matrix(out, s.face_face);
  const mesh::MeshLevel& m = *s.mesh;
  const CsrPattern& pattern = out.pattern();
  double* values = out.values().data();
  bool outside = false;
  for_each_element_matrix(elements, s, [&](Index e, const Pad6& a) {
    if (!scatter(pattern, values, m.elem_faces[e], a)) {
#pragma omp atomic write
      outside = true;
    }
  });
  if (outside) throw core::Error("fem convection: element entry outside the matrix pattern");
}

}  // namespace

void apply_burgers_operator(const LevelStructure& s, const std::array<const Vector*, 3>& u,
                            const ConvectionOptions& opt, const BurgersCoefficients& c,
                            const std::array<const Vector*, 3>& x,
                            const std::array<Vector*, 3>& y) {
  const BurgersElementMatrices elements(s, u, opt, BurgersElementMatrices::burgers(opt, c));
  const mesh::MeshLevel& m = *s.mesh;
  const auto nf = static_cast<std::size_t>(m.num_faces());
  for (int k = 0; k < 3; ++k) {
    if (x[k] == nullptr || x[k]->size() != nf || y[k] == nullptr || y[k] == x[k])
      throw core::Error("fem apply_burgers_operator: component " + std::to_string(k) +
                        " missing, not of size num_faces or aliased");
    y[k]->assign(nf, 0.0);
  }
  const std::array<const double*, 3> xd = {x[0]->data(), x[1]->data(), x[2]->data()};
  const std::array<double*, 3> yd = {y[0]->data(), y[1]->data(), y[2]->data()};
  for_each_element_matrix(elements, s, [&](Index e, const Pad6& a) {
    const auto& faces = m.elem_faces[e];
    for (int comp = 0; comp < 3; ++comp) {
      const double* xc = xd[comp];
      double* yc = yd[comp];
      double xl[6];
      for (int j = 0; j < 6; ++j) xl[j] = xc[faces[j]];
      for (int i = 0; i < 6; ++i) {
        double v = 0.0;
        for (int j = 0; j < 6; ++j) v += a.m[i][j] * xl[j];
        yc[faces[i]] += v;
      }
    }
  });
}

double streamline_diffusion_delta(const ConvectionOptions& opt, double h_t, double unorm_t,
                                  double unorm_max) {
  if (opt.delta_star == 0.0) return 0.0;
  const double nu = opt.viscosity, uh = unorm_t * h_t;
  if (!(nu + uh > 0.0)) return 0.0;
  if (opt.velocity_scale == ConvectionOptions::VelocityScale::element)
    return 2.0 * opt.delta_star * h_t * h_t / (nu + uh);  // = delta* h/|u| 2 Re / (1 + Re)
  if (!(unorm_max > 0.0)) return 0.0;
  return opt.delta_star * h_t / unorm_max * (2.0 * uh / (nu + uh));  // 2 Re / (1 + Re)
}

void assemble_convection(const LevelStructure& s, const std::array<const Vector*, 3>& u,
                         const ConvectionOptions& opt, CsrMatrix& k) {
  Terms w;
  w.conv = 1.0;
  assemble_operator(s, u, opt, w, k);
}

void assemble_burgers_matrix(const LevelStructure& s, const std::array<const Vector*, 3>& u,
                             const ConvectionOptions& opt, const BurgersCoefficients& c,
                             CsrMatrix& a) {
  assemble_operator(s, u, opt, BurgersElementMatrices::burgers(opt, c), a);
}

}  // namespace tumble::fem
