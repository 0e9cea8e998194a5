/// NavierStokes::element_momentum_residual (navier_stokes.hpp): the element parts of the
/// momentum residual, summed over the elements of every face, reproduce momentum_residual()
/// (assembled globally: N(u) u by the CSR operator, M (u - u_prev) / dt by the consistent or
/// lumped mass, B p by the gradient matrix) for every stabilisation, both mass forms, with
/// and without convection, including the flux rows of the skew form on a do-nothing outflow
/// and on Dirichlet faces. The state is a developing flow after two steps, so every term is
/// non-zero.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "core/error.hpp"
#include "fluid/navier_stokes.hpp"
#include "mesh/box_generator.hpp"
#include "mesh/mesh_level.hpp"

namespace fl = tumble::fluid;
namespace fem = tumble::fem;
namespace mesh = tumble::mesh;
namespace la = tumble::linalg;
using tumble::core::Vec3;
using Opt = fem::ConvectionOptions;

namespace {

struct Variant {
  Opt::Stabilisation kind;
  Opt::Form form;
  bool lumped;
  bool convection;
};

/// max over faces and components of |sum of element parts - global residual|, and max |r|.
std::pair<double, double> mismatch(const fl::NavierStokes& ns, const mesh::MeshLevel& m) {
  std::vector<mesh::Index> all(static_cast<std::size_t>(m.num_elements()));
  std::iota(all.begin(), all.end(), mesh::Index{0});
  std::vector<fl::NavierStokes::ElementRows> rows;
  ns.element_momentum_residual(all, rows);
  const std::array<la::Vector, 3> r = ns.momentum_residual();
  std::array<la::Vector, 3> sum;
  for (auto& v : sum) v.assign(r[0].size(), 0.0);
  for (std::size_t k = 0; k < all.size(); ++k)
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < 6; ++i)
        sum[c][static_cast<std::size_t>(m.elem_faces[all[k]][i])] += rows[k][c][i];
  double err = 0.0, scale = 0.0;
  for (int c = 0; c < 3; ++c)
    for (std::size_t f = 0; f < r[c].size(); ++f) {
      err = std::max(err, std::abs(sum[c][f] - r[c][f]));
      scale = std::max(scale, std::abs(r[c][f]));
    }
  return {err, scale};
}

}  // namespace

TEST(ElementMomentumResidual, SumsToTheGlobalResidual) {
  // Box [0,2] x [0,1] x [0,1], 8 x 4 x 4 after one refinement, the upper z face tilted so
  // that the elements are not parallelepipeds (the general quadrature path of the kernel):
  // inflow at x = 0, do-nothing outflow at x = 2, walls elsewhere.
  mesh::GeneratedMesh g = mesh::make_box(4, 2, 2, {0, 0, 0}, {2, 1, 1},
                                         {"inflow", "outflow", "wall", "wall", "wall", "wall"});
  for (Vec3& v : g.coarse.vertices) v.z *= 1.0 + 0.15 * v.x * v.y;
  mesh::compute_geometry(g.coarse);
  const mesh::MeshHierarchy h(g.coarse, 1, {});
  const fl::VelocityField inflow = [](const Vec3& x, double) {
    return Vec3{16.0 * x.y * (1 - x.y) * x.z * (1 - x.z), 0.1 * x.z, 0.0};
  };
  const std::vector<Variant> variants = {
      {Opt::Stabilisation::streamline_diffusion, Opt::Form::skew_symmetric, true, true},
      {Opt::Stabilisation::streamline_diffusion, Opt::Form::skew_symmetric, false, true},
      {Opt::Stabilisation::none, Opt::Form::advective, true, true},
      {Opt::Stabilisation::none, Opt::Form::divergence_corrected, false, true},
      {Opt::Stabilisation::upwind, Opt::Form::advective, true, true},
      {Opt::Stabilisation::none, Opt::Form::advective, false, false},
  };
  for (const Variant& v : variants) {
    fl::FluidSetup s;
    s.density = 2.0;
    s.viscosity = 0.05;
    s.convection.kind = v.kind;
    s.convection.delta_star = 0.3;
    s.convection.form = v.form;
    s.convection_enabled = v.convection;
    s.lumped_mass = v.lumped;
    s.body_force = [](const Vec3& x, double) { return Vec3{0.0, 0.5 * x.x, 0.0}; };
    s.boundaries = {
        {g.coarse.boundary_id("inflow"), fl::VelocityBoundary::Kind::dirichlet, inflow, false},
        {g.coarse.boundary_id("outflow"), fl::VelocityBoundary::Kind::outflow, {}, false}};
    fl::NavierStokes ns(h, s);
    ns.set_initial([](const Vec3&, double) { return Vec3{}; }, 0.0);
    for (int k = 0; k < 2; ++k) ASSERT_TRUE(ns.step(0.05).ok());
    const auto [err, scale] = mismatch(ns, h.finest());
    // A developing flow: the residual is far from round-off (the theta scheme's end-of-step
    // residual is not zero in the free rows, and the Dirichlet rows carry the wall forces).
    EXPECT_GT(scale, 1e-3);
    // Round-off: each entry is a sum of O(10) products of size scale; the global CSR operators
    // and the element matrices add the same terms in different orders.
    EXPECT_LT(err, 1e-10 * scale) << "stabilisation " << fem::to_string(v.kind) << ", form "
                                  << static_cast<int>(v.form) << ", lumped " << v.lumped
                                  << ", convection " << v.convection;
  }
}

TEST(ElementMomentumResidual, RejectsElementsOutOfRange) {
  const mesh::GeneratedMesh g = mesh::make_box(2, 2, 2, {0, 0, 0}, {1, 1, 1});
  const mesh::MeshHierarchy h(g.coarse, 0, {});
  fl::FluidSetup s;
  const fl::NavierStokes ns(h, s);
  std::vector<fl::NavierStokes::ElementRows> rows;
  const std::vector<mesh::Index> bad = {0, 8};
  EXPECT_THROW(ns.element_momentum_residual(bad, rows), tumble::core::Error);
}
