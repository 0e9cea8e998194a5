/// Element matrices of the Burgers operator (burgers_element.hpp).
#include "fem/burgers_element.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "fem/q1t_assembly.hpp"
#include "mesh/hex_map.hpp"

namespace tumble::fem {

namespace {

using Stab = ConvectionOptions::Stabilisation;

/// max_f |u_f| (a max reduction: independent of the thread count).
double max_face_speed(const std::array<const double*, 3>& u, Index nf) {
  const double *ux = u[0], *uy = u[1], *uz = u[2];
  double umax = 0.0;
#pragma omp parallel for schedule(static) reduction(max : umax) if (nf >= kParallelMin)
  for (Index i = 0; i < nf; ++i)
    umax = std::max(umax, std::sqrt(ux[i] * ux[i] + uy[i] * uy[i] + uz[i] * uz[i]));
  return umax;
}

}  // namespace

BurgersElementMatrices::Weights BurgersElementMatrices::burgers(const ConvectionOptions& opt,
                                                                const BurgersCoefficients& c) {
  Weights w;
  w.mass = c.alpha;
  w.lumped = c.lumped_mass;
  w.lap = c.beta * opt.viscosity;
  w.conv = c.beta;
  return w;
}

BurgersElementMatrices::BurgersElementMatrices(const LevelStructure& s,
                                               const std::array<const linalg::Vector*, 3>& u,
                                               const ConvectionOptions& opt, const Weights& w)
    : s_(&s), opt_(&opt) {
  const auto nf = static_cast<std::size_t>(s.mesh->num_faces());
  for (int c = 0; c < 3; ++c) {
    if (u[c] == nullptr || u[c]->size() != nf)
      throw core::Error("fem convection: velocity component " + std::to_string(c) +
                        " missing or not of size num_faces = " + std::to_string(nf));
    u_[c] = u[c]->data();
  }
  if (!(opt.delta_star >= 0.0))
    throw core::Error("fem convection: streamline-diffusion delta* must be >= 0");
  if (!(opt.viscosity >= 0.0)) throw core::Error("fem convection: viscosity must be >= 0");
  t_.mass = w.mass;
  t_.lumped = w.lumped;
  t_.lap = w.lap;
  t_.conv = w.conv;
  t_.upwind = w.conv != 0.0 && opt.kind == Stab::upwind;
  t_.galerkin = w.conv != 0.0 && !t_.upwind;
  t_.sd = t_.galerkin && opt.kind == Stab::streamline_diffusion && opt.delta_star > 0.0;
  t_.skew = t_.galerkin && opt.form != ConvectionOptions::Form::advective;
  all_faces_ = opt.form == ConvectionOptions::Form::divergence_corrected;
  flux_part_.assign(s.mesh->boundary_parts.size(), 0);
  for (const Index p : opt.flux_parts) {
    if (p < 0 || static_cast<std::size_t>(p) >= flux_part_.size())
      throw core::Error("fem convection: flux part id " + std::to_string(p) +
                        " is not a boundary part of the level");
    flux_part_[static_cast<std::size_t>(p)] = 1;
  }
  // General elements: the rules of convection.hpp (parallelepipeds: exact integrals, see
  // convection_kernel.hpp).
  n_general_ = (w.mass != 0.0 || t_.galerkin) ? kConvectionGauss : kLaplaceGauss;
  umax_ = t_.sd && opt.velocity_scale == ConvectionOptions::VelocityScale::domain_max
              ? max_face_speed(u_, static_cast<Index>(nf))
              : 0.0;
}

bool BurgersElementMatrices::element(BurgersKernel& k, Index e, Pad6& a) const {
  const mesh::MeshLevel& m = *s_->mesh;
  if (!k.reinit(mesh::gather_hex(m.vertices, m.elem_vertices[e]))) return false;
  const auto& faces = m.elem_faces[e];
  std::array<Vec3, 6> uf;
  for (int f = 0; f < 6; ++f) uf[f] = {u_[0][faces[f]], u_[1][faces[f]], u_[2][faces[f]]};
  double delta = 0.0;
  if (t_.sd) {
    const Vec3 mean = (uf[0] + uf[1] + uf[2] + uf[3] + uf[4] + uf[5]) / 6.0;
    const double unorm = core::norm(mean);
    const double h = opt_->local_h == ConvectionOptions::LocalH::ray && unorm > 0.0
                         ? k.chord(mean)
                         : std::cbrt(k.volume());
    delta = streamline_diffusion_delta(*opt_, h, unorm, umax_);
  }
  // Skew forms: the faces whose flux term is added (natural parts; every face of the
  // divergence-corrected form), and the other boundary faces, whose flux enters their own row
  // only (see convection.hpp).
  unsigned flux_faces = 0, row_faces = 0;
  if (t_.skew)
    for (int f = 0; f < 6; ++f) {
      const Index part = m.face_boundary[faces[f]];
      if (all_faces_ || (part != mesh::kNone && flux_part_[static_cast<std::size_t>(part)]))
        flux_faces |= 1u << f;
      else if (part != mesh::kNone)
        row_faces |= 1u << f;
    }
  k.element_matrix(t_, uf, delta, opt_->viscosity, opt_->upwind_theta, a, flux_faces, row_faces);
  return true;
}

}  // namespace tumble::fem
