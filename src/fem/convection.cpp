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
#include "fem/convection_kernel.hpp"
#include "fem/q1t_assembly.hpp"
#include "mesh/hex_map.hpp"

namespace tumble::fem {

namespace {

using Stab = ConvectionOptions::Stabilisation;

/// Weights of the terms of one assembly: out = mass M (or M_L) + lap L + conv K(u).
struct Terms {
  double mass = 0.0;
  bool lumped = false;
  double lap = 0.0;
  double conv = 0.0;
};

void check_inputs(const LevelStructure& s, const std::array<const Vector*, 3>& u,
                  const ConvectionOptions& opt) {
  const auto nf = static_cast<std::size_t>(s.mesh->num_faces());
  for (int c = 0; c < 3; ++c)
    if (u[c] == nullptr || u[c]->size() != nf)
      throw core::Error("fem convection: velocity component " + std::to_string(c) +
                        " missing or not of size num_faces = " + std::to_string(nf));
  if (!(opt.delta_star >= 0.0))
    throw core::Error("fem convection: streamline-diffusion delta* must be >= 0");
  if (!(opt.viscosity >= 0.0)) throw core::Error("fem convection: viscosity must be >= 0");
}

/// max_f |u_f| (a max reduction: independent of the thread count).
double max_face_speed(const std::array<const Vector*, 3>& u) {
  const auto nf = static_cast<Index>(u[0]->size());
  const double* ux = u[0]->data();
  const double* uy = u[1]->data();
  const double* uz = u[2]->data();
  double umax = 0.0;
#pragma omp parallel for schedule(static) reduction(max : umax) if (nf >= kParallelMin)
  for (Index i = 0; i < nf; ++i)
    umax = std::max(umax, std::sqrt(ux[i] * ux[i] + uy[i] * uy[i] + uz[i] * uz[i]));
  return umax;
}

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

void assemble_operator(const LevelStructure& s, const std::array<const Vector*, 3>& u,
                       const ConvectionOptions& opt, const Terms& w, CsrMatrix& out) {
  check_inputs(s, u, opt);
  reset_matrix(out, s.face_face);
  BurgersTerms t;
  t.mass = w.mass;
  t.lumped = w.lumped;
  t.lap = w.lap;
  t.conv = w.conv;
  t.upwind = w.conv != 0.0 && opt.kind == Stab::upwind;
  t.galerkin = w.conv != 0.0 && !t.upwind;
  t.sd = t.galerkin && opt.kind == Stab::streamline_diffusion && opt.delta_star > 0.0;
  t.skew = t.galerkin && opt.form != ConvectionOptions::Form::advective;
  const bool all_faces = opt.form == ConvectionOptions::Form::divergence_corrected;
  std::vector<char> flux_part(s.mesh->boundary_parts.size(), 0);
  for (const Index p : opt.flux_parts) {
    if (p < 0 || static_cast<std::size_t>(p) >= flux_part.size())
      throw core::Error("fem convection: flux part id " + std::to_string(p) +
                        " is not a boundary part of the level");
    flux_part[static_cast<std::size_t>(p)] = 1;
  }
  // General elements: the rules of convection.hpp (parallelepipeds: exact integrals, see
  // convection_kernel.hpp).
  const int n_general = (w.mass != 0.0 || t.galerkin) ? kConvectionGauss : kLaplaceGauss;
  const double umax =
      t.sd && opt.velocity_scale == ConvectionOptions::VelocityScale::domain_max
          ? max_face_speed(u)
          : 0.0;
  const mesh::MeshLevel& m = *s.mesh;
  const double *ux = u[0]->data(), *uy = u[1]->data(), *uz = u[2]->data();
  const CsrPattern& pattern = out.pattern();
  double* values = out.values().data();
  Index bad = std::numeric_limits<Index>::max();
  bool outside = false;
  for_each_element_coloured(
      s.colouring, [&] { return BurgersKernel(n_general); },
      [&](BurgersKernel& k, Index e) {
        if (!k.reinit(mesh::gather_hex(m.vertices, m.elem_vertices[e]))) {
#pragma omp critical(tumble_fem_degenerate)
          bad = std::min(bad, e);
          return;
        }
        const auto& faces = m.elem_faces[e];
        std::array<Vec3, 6> uf;
        for (int f = 0; f < 6; ++f) uf[f] = {ux[faces[f]], uy[faces[f]], uz[faces[f]]};
        double delta = 0.0;
        if (t.sd) {
          const Vec3 mean = (uf[0] + uf[1] + uf[2] + uf[3] + uf[4] + uf[5]) / 6.0;
          const double unorm = core::norm(mean);
          const double h = opt.local_h == ConvectionOptions::LocalH::ray && unorm > 0.0
                               ? k.chord(mean)
                               : std::cbrt(k.volume());
          delta = streamline_diffusion_delta(opt, h, unorm, umax);
        }
        // Skew forms: the faces whose flux term is added (natural parts; every face of the
        // divergence-corrected form), and the other boundary faces, whose flux enters their
        // own row only (see convection.hpp).
        unsigned flux_faces = 0, row_faces = 0;
        if (t.skew)
          for (int f = 0; f < 6; ++f) {
            const Index part = m.face_boundary[faces[f]];
            if (all_faces || (part != mesh::kNone && flux_part[static_cast<std::size_t>(part)]))
              flux_faces |= 1u << f;
            else if (part != mesh::kNone)
              row_faces |= 1u << f;
          }
        Pad6 a;
        k.element_matrix(t, uf, delta, opt.viscosity, opt.upwind_theta, a, flux_faces,
                         row_faces);
        if (!scatter(pattern, values, faces, a)) {
#pragma omp atomic write
          outside = true;
        }
      });
  if (bad != std::numeric_limits<Index>::max())
    throw core::Error("fem: element " + std::to_string(bad) +
                      " is degenerate (singular Q1~ basis or non-positive Jacobian)");
  if (outside) throw core::Error("fem convection: element entry outside the matrix pattern");
}

}  // namespace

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
  Terms w;
  w.mass = c.alpha;
  w.lumped = c.lumped_mass;
  w.lap = c.beta * opt.viscosity;
  w.conv = c.beta;
  assemble_operator(s, u, opt, w, a);
}

const char* to_string(ConvectionOptions::Stabilisation s) {
  switch (s) {
    case ConvectionOptions::Stabilisation::none: return "none";
    case ConvectionOptions::Stabilisation::streamline_diffusion: return "streamline_diffusion";
    case ConvectionOptions::Stabilisation::upwind: return "upwind";
  }
  return "unknown";
}

}  // namespace tumble::fem
