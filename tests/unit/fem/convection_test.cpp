/// The convection operator K(u) and the Burgers matrix (fem/convection.hpp, fem/upwind.hpp).
/// Reference numbers come from outside the assembly: the load vector int f phi_i of
/// q1t_assembly (exact for the integrands used), element-wise divergence theorems evaluated
/// with the face rule, closed-form reference-cube integrals (on [-1,1]^3 the Q1~ basis has
/// d/dr phi_{r=+-1} = +-1/2 + r and d/dr phi = -r/2 for the four other faces, so
/// int d_r phi_i d_r phi_j = 14/3 (same r-face), 2/3 (opposite r-faces), -4/3 (r-face with
/// another), 2/3 (two non-r faces)), the exact vector areas of closed surfaces, and the
/// Samarskij bound of upwind.hpp. Meshes: boxes, plain or mapped by non-affine maps (planar
/// faces: (x (1 + 0.3 z), y, z); twisted faces: additionally y + 0.1 x^2, z + 0.05 x y).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/error.hpp"
#include "fem/convection.hpp"
#include "fem/interpolation.hpp"
#include "fem/q1t_assembly.hpp"
#include "fem/q1t_element.hpp"
#include "fem/upwind.hpp"
#include "mesh/box_generator.hpp"
#include "mesh/hex_map.hpp"

namespace fem = tumble::fem;
namespace mesh = tumble::mesh;
namespace la = tumble::linalg;
using tumble::core::Vec3;
using Opt = fem::ConvectionOptions;
using Stab = Opt::Stabilisation;

namespace {

Vec3 planar_map(const Vec3& p) { return {p.x * (1 + 0.3 * p.z), p.y, p.z}; }
Vec3 twisted_map(const Vec3& p) {
  return {p.x * (1 + 0.3 * p.z), p.y + 0.1 * p.x * p.x, p.z + 0.05 * p.x * p.y};
}
// Affine shear: every element a (non-rectangular) parallelepiped, i.e. the assembly's exact
// reference-table path (convection_kernel.hpp), where the twisted mesh takes the quadrature path.
Vec3 sheared_map(const Vec3& p) {
  return {p.x + 0.3 * p.y + 0.2 * p.z, 0.9 * p.y + 0.1 * p.z, 1.1 * p.z + 0.15 * p.x};
}

mesh::MeshLevel box(int nx, int ny, int nz, Vec3 lo, Vec3 hi, Vec3 (*map)(const Vec3&)) {
  mesh::MeshLevel m = mesh::make_box(nx, ny, nz, lo, hi).coarse;
  if (map != nullptr) {
    for (auto& v : m.vertices) v = map(v);
    mesh::compute_geometry(m);
  }
  return m;
}

using Field = std::array<la::Vector, 3>;
Field interpolate(const mesh::MeshLevel& m, const fem::VectorFunction& u) {
  Field f;
  for (int c = 0; c < 3; ++c)
    f[c] = fem::interpolate_q1t(m, [&u, c](const Vec3& x) { return u(x)[c]; });
  return f;
}
std::array<const la::Vector*, 3> ptr(const Field& f) { return {&f[0], &f[1], &f[2]}; }

/// A smooth field with non-zero divergence.
Vec3 swirl(const Vec3& x) {
  return {1.0 + 0.5 * std::sin(2 * x.y) * x.z, -0.6 + 0.4 * std::cos(x.x + x.z), 0.3 + x.x * x.y};
}

double entry(const la::CsrMatrix& a, la::Index i, la::Index j) {
  const auto k = a.pattern().find(i, j);
  return k < 0 ? 0.0 : a.values()[k];
}
double max_abs(const la::CsrMatrix& a) {
  double v = 0.0;
  for (double x : a.values()) v = std::max(v, std::abs(x));
  return v;
}

Opt options(Stab kind, double nu, double delta_star = 0.0) {
  Opt o;
  o.kind = kind;
  o.viscosity = nu;
  o.delta_star = delta_star;
  return o;
}

la::CsrMatrix convection(const fem::LevelStructure& s, const Field& u, const Opt& o) {
  la::CsrMatrix k;
  fem::assemble_convection(s, ptr(u), o, k);
  return k;
}

/// Dense Cholesky of (a + a^T)/2 + eps I; true if every pivot is positive.
bool cholesky_succeeds(const la::CsrMatrix& a, double eps) {
  const int n = a.rows();
  std::vector<double> d(static_cast<std::size_t>(n) * n, 0.0);
  for (int i = 0; i < n; ++i)
    for (auto k = a.pattern().row_ptr[i]; k < a.pattern().row_ptr[i + 1]; ++k) {
      const int j = a.pattern().col[k];
      d[i * n + j] += 0.5 * a.values()[k];
      d[j * n + i] += 0.5 * a.values()[k];
    }
  for (int i = 0; i < n; ++i) d[i * n + i] += eps;
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < j; ++k) d[j * n + j] -= d[j * n + k] * d[j * n + k];
    if (!(d[j * n + j] > 0.0)) return false;
    const double ljj = std::sqrt(d[j * n + j]);
    d[j * n + j] = ljj;
    for (int i = j + 1; i < n; ++i) {
      for (int k = 0; k < j; ++k) d[i * n + j] -= d[i * n + k] * d[j * n + k];
      d[i * n + j] /= ljj;
    }
  }
  return true;
}

/// Outward vector area of a face (exact for bilinear faces), oriented out of face_elems[f][0].
Vec3 face_vector_area(const mesh::MeshLevel& m, la::Index f) {
  mesh::QuadVertices q;
  for (int k = 0; k < 4; ++k) q[k] = m.vertices[m.face_vertices[f][k]];
  return mesh::quad_vector_area(q);
}

la::Vector column_sums(const la::CsrMatrix& a) {
  la::Vector one(a.rows(), 1.0), s(a.cols());
  a.apply_transposed(one, s);
  return s;
}

}  // namespace

TEST(ConvectionGalerkin, LinearFunctionExactOnDistortedBox) {
  // For g = 0.4 + G.x and u constant or linear, u_h = u and g_h = g on every element (the
  // non-parametric space contains the linear functions, on twisted faces too), so
  // (K g)_i = int (u . G) phi_i exactly: the Galerkin integrand (degree 5 in x) is exact with
  // 4 Gauss points, the load integrand (u.G) phi_i (degree 3) with the load's 3 points.
  // Values O(1e-2), round-off of 11-term sums of O(1e-2) products: 1e-12 relative.
  for (auto* map : {twisted_map, sheared_map}) {
    const mesh::MeshLevel m = box(4, 3, 3, {0, 0, 1}, {1, 1, 2}, map);
    const fem::LevelStructure s = fem::build_level_structure(m);
    const Vec3 G{0.7, -1.3, 2.2};
    const la::Vector g = fem::interpolate_q1t(m, [&](const Vec3& x) { return 0.4 + dot(G, x); });
    const std::vector<fem::VectorFunction> fields = {
        [](const Vec3&) {
          return Vec3{0.8, -0.5, 0.3};
        },
        [](const Vec3& x) {
          return Vec3{0.5 * x.x - 0.2 * x.y + 0.3 * x.z + 0.1, 1.1 * x.x - 0.8 * x.y,
                      0.25 * x.x + 0.6 * x.y + 1.7 * x.z - 2.0};
        }};
    for (const auto& uf : fields) {
      const Field u = interpolate(m, uf);
      const la::CsrMatrix k = convection(s, u, options(Stab::none, 1.0));
      la::Vector kg(m.num_faces()), b, k1(m.num_faces());
      k.apply(g, kg);
      fem::assemble_load(
          s, [&](const Vec3& x) { return dot(uf(x), G); }, b);
      double bmax = 0.0;
      for (double v : b) bmax = std::max(bmax, std::abs(v));
      for (la::Index i = 0; i < m.num_faces(); ++i) EXPECT_NEAR(kg[i], b[i], 1e-12 * bmax) << i;
      // Rows sum to zero (u . grad 1 = 0): relative to the largest entry, 1e-14 per term.
      k.apply(la::Vector(m.num_faces(), 1.0), k1);
      for (double v : k1) EXPECT_NEAR(v, 0.0, 1e-13 * max_abs(k));
    }
  }
}

TEST(ConvectionGalerkin, SkewSymmetricUpToElementBoundaryTerms) {
  // Constant u: K_ij + K_ji = sum_T int_T u . grad(phi_i phi_j) = sum_T sum_F int_F (u.n)
  // phi_i phi_j over every face F of every element T (divergence theorem per element). For the
  // nonconforming Q1~ the interior face terms do not cancel (phi_i phi_j jumps), so the identity
  // holds with element boundaries, not only with the domain boundary. Reference: the face rule
  // of q1t_element (3x3 Gauss, exact for phi_i phi_j on planar faces). Columns: K^T 1 is the
  // boundary flux u . n |F| (DoF property int_F phi_j = |F| delta). Round-off: 1e-13 relative.
  const mesh::MeshLevel m = box(3, 3, 3, {-0.5, 0, 1}, {1, 1, 3}, planar_map);
  const fem::LevelStructure s = fem::build_level_structure(m);
  const Vec3 uc{0.8, -0.5, 0.3};
  const Field u = interpolate(m, [&](const Vec3&) { return uc; });
  const la::CsrMatrix k = convection(s, u, options(Stab::none, 1.0));
  la::CsrMatrix bt(s.face_face);
  fem::Q1tElement el;
  std::array<double, 6> phi;
  for (la::Index e = 0; e < m.num_elements(); ++e) {
    ASSERT_TRUE(el.reinit(m, e));
    std::array<std::array<double, 6>, 6> a{};
    for (int f = 0; f < 6; ++f) {
      const Vec3 n = mesh::quad_vector_area(mesh::hex_face(el.vertices(), f));
      const double un = dot(uc, n) / norm(n);
      const fem::FacePoints& fp = el.face(f);
      for (int q = 0; q < fem::kFacePoints; ++q) {
        el.values(fp.x[q], phi);
        for (int i = 0; i < 6; ++i)
          for (int j = 0; j < 6; ++j) a[i][j] += fp.w[q] * un * phi[i] * phi[j];
      }
    }
    fem::add_element_matrix(bt, m.elem_faces[e], a);
  }
  const double scale = max_abs(bt);
  double interior_max = 0.0;
  for (la::Index i = 0; i < m.num_faces(); ++i)
    for (auto p = k.pattern().row_ptr[i]; p < k.pattern().row_ptr[i + 1]; ++p) {
      const la::Index j = k.pattern().col[p];
      EXPECT_NEAR(k.values()[p] + entry(k, j, i), entry(bt, i, j), 1e-13 * scale);
      if (m.face_boundary[i] == mesh::kNone && m.face_boundary[j] == mesh::kNone)
        interior_max = std::max(interior_max, std::abs(entry(bt, i, j)));
    }
  EXPECT_GT(interior_max, 1e-3 * scale);  // the jump terms are really there
  const la::Vector cs = column_sums(k);
  for (la::Index f = 0; f < m.num_faces(); ++f) {
    const double flux = m.face_boundary[f] == mesh::kNone ? 0.0 : dot(uc, face_vector_area(m, f));
    EXPECT_NEAR(cs[f], flux, 1e-13 * scale);
  }
}

TEST(ConvectionStreamlineDiffusion, ZeroDeltaIsGalerkinBitwise) {
  // delta* = 0 must not perturb the Galerkin matrix at all (both velocity scales).
  const mesh::MeshLevel m = box(3, 4, 3, {0, 0, 1}, {1, 1, 2}, twisted_map);
  const fem::LevelStructure s = fem::build_level_structure(m);
  const Field u = interpolate(m, swirl);
  const la::CsrMatrix kg = convection(s, u, options(Stab::none, 0.01));
  for (auto scale : {Opt::VelocityScale::domain_max, Opt::VelocityScale::element}) {
    Opt o = options(Stab::streamline_diffusion, 0.01, 0.0);
    o.velocity_scale = scale;
    const la::CsrMatrix ks = convection(s, u, o);
    ASSERT_EQ(ks.values().size(), kg.values().size());
    for (std::size_t p = 0; p < kg.values().size(); ++p) ASSERT_EQ(ks.values()[p], kg.values()[p]);
  }
  // ... and a positive delta* changes the matrix (the comparison above can fail).
  const la::CsrMatrix ks = convection(s, u, options(Stab::streamline_diffusion, 0.01, 0.3));
  double diff = 0.0;
  for (std::size_t p = 0; p < kg.values().size(); ++p)
    diff = std::max(diff, std::abs(ks.values()[p] - kg.values()[p]));
  EXPECT_GT(diff, 1e-3 * max_abs(kg));
}

TEST(ConvectionStreamlineDiffusion, PartIsSymmetricPositiveSemidefinite) {
  // D = K_SD - K_Galerkin = sum_T delta_T int (u.grad phi_j)(u.grad phi_i): symmetric (up to the
  // cancellation error of the subtraction, 1e-13 of the largest entry of K), D 1 = 0, and
  // positive semidefinite: Cholesky of D + eps I with eps = 1e-10 max|D| (far above the
  // round-off, far below the non-zero eigenvalues) succeeds. The symmetric part of the Galerkin
  // K is indefinite (inflow and outflow boundary terms), so the same check fails for it.
  const mesh::MeshLevel m = box(3, 3, 3, {0, 0, 1}, {1, 1, 2}, twisted_map);
  const fem::LevelStructure s = fem::build_level_structure(m);
  const Field u = interpolate(m, swirl);
  const la::CsrMatrix kg = convection(s, u, options(Stab::none, 0.01));
  for (auto lh : {Opt::LocalH::ray, Opt::LocalH::volume}) {
    Opt o = options(Stab::streamline_diffusion, 0.01, 0.5);
    o.local_h = lh;
    la::CsrMatrix d = convection(s, u, o);
    for (std::size_t p = 0; p < d.values().size(); ++p) d.values()[p] -= kg.values()[p];
    const double dmax = max_abs(d), tol = 1e-13 * max_abs(kg);
    EXPECT_GT(dmax, 1e-2 * max_abs(kg));
    for (la::Index i = 0; i < m.num_faces(); ++i) {
      double row = 0.0;
      for (auto p = d.pattern().row_ptr[i]; p < d.pattern().row_ptr[i + 1]; ++p) {
        EXPECT_NEAR(d.values()[p], entry(d, d.pattern().col[p], i), tol);
        row += d.values()[p];
      }
      EXPECT_NEAR(row, 0.0, 10 * tol);
    }
    EXPECT_TRUE(cholesky_succeeds(d, 1e-10 * dmax));
  }
  EXPECT_FALSE(cholesky_succeeds(kg, 1e-10 * max_abs(kg)));
}

TEST(ConvectionStreamlineDiffusion, ElementMatrixClosedForm) {
  // One box element hx x hy x hz = 0.5 x 0.8 x 1.1, u = (U, 0, 0): ||u||_T = max |u_f| = U, the
  // ray along u has length hx, and D_ij = delta_T U^2 int d_x phi_i d_x phi_j
  //        = delta_T U^2 R_ij (hy hz) / (2 hx)      (R: reference-cube integrals above),
  // delta_T = delta* h / U * 2 Re / (1 + Re), Re = U h / nu, h = hx (ray) or (hx hy hz)^(1/3).
  // Round-off 1e-13 relative.
  const double hx = 0.5, hy = 0.8, hz = 1.1, U = 2.0, nu = 0.3, ds = 0.7;
  const mesh::MeshLevel m = box(1, 1, 1, {0, 0, 0}, {hx, hy, hz}, nullptr);
  const fem::LevelStructure s = fem::build_level_structure(m);
  const Field u = interpolate(m, [&](const Vec3&) { return Vec3{U, 0, 0}; });
  const la::CsrMatrix kg = convection(s, u, options(Stab::none, nu));
  const auto& lf = m.elem_faces[0];
  auto ref = [](int i, int j) {  // local faces 2 (r = +1) and 4 (r = -1) are the r-faces
    const bool ri = i == 2 || i == 4, rj = j == 2 || j == 4;
    if (ri && rj) return i == j ? 14.0 / 3 : 2.0 / 3;
    if (ri || rj) return -4.0 / 3;
    return 2.0 / 3;
  };
  for (auto lh : {Opt::LocalH::ray, Opt::LocalH::volume})
    for (auto vs : {Opt::VelocityScale::domain_max, Opt::VelocityScale::element}) {
      Opt o = options(Stab::streamline_diffusion, nu, ds);
      o.local_h = lh;
      o.velocity_scale = vs;
      const la::CsrMatrix ks = convection(s, u, o);
      const double h = lh == Opt::LocalH::ray ? hx : std::cbrt(hx * hy * hz);
      const double re = U * h / nu, delta = ds * h / U * 2 * re / (1 + re);
      EXPECT_NEAR(fem::streamline_diffusion_delta(o, h, U, U), delta, 1e-15);
      const double scale = delta * U * U * hy * hz / (2 * hx);
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
          EXPECT_NEAR(entry(ks, lf[i], lf[j]) - entry(kg, lf[i], lf[j]), scale * ref(i, j),
                      1e-13 * scale * 5);
    }
  // nu = 0: the limit Re -> infinity, delta = 2 delta* h / U.
  Opt o0 = options(Stab::streamline_diffusion, 0.0, ds);
  EXPECT_NEAR(fem::streamline_diffusion_delta(o0, hx, U, 3 * U), 2 * ds * hx / (3 * U), 1e-15);

  // Non-constant face values: the two velocity scales differ exactly by ||u||_T / max_f |u_f|.
  Field w = u;
  const double ux[6] = {1.0, 1.2, 2.5, 0.9, 0.5, 1.1};
  for (int f = 0; f < 6; ++f) {
    w[0][lf[f]] = ux[f];
    w[1][lf[f]] = 0.1 * f;
    w[2][lf[f]] = -0.05 * f;
  }
  Vec3 mean, umax_v;
  double umax = 0.0;
  for (int f = 0; f < 6; ++f) {
    const Vec3 uf{w[0][lf[f]], w[1][lf[f]], w[2][lf[f]]};
    mean += uf / 6.0;
    umax = std::max(umax, norm(uf));
  }
  const la::CsrMatrix kgw = convection(s, w, options(Stab::none, nu));
  Opt od = options(Stab::streamline_diffusion, nu, ds), oe = od;
  oe.velocity_scale = Opt::VelocityScale::element;
  const la::CsrMatrix kd = convection(s, w, od), ke = convection(s, w, oe);
  const la::Index f2 = lf[2];
  const double dd = entry(kd, f2, f2) - entry(kgw, f2, f2);
  const double de = entry(ke, f2, f2) - entry(kgw, f2, f2);
  EXPECT_GT(de, 0.0);
  EXPECT_NEAR(dd / de, norm(mean) / umax, 1e-12);
}

TEST(ConvectionStreamlineDiffusion, RayLengthOnNonSymmetricElement) {
  // Element [0,1]^3 mapped by x -> x (1 + 0.3 z) (planar faces, right face x = 1 + 0.3 z):
  // centre c = (0.575, 0.5, 0.5). Along d = (1, 0, 1/2) the chord leaves through the right face
  // at s = 0.575 / 0.85 and enters through the left face at s = 0.575 (c + s d), so its length
  // is (0.575 / 0.85 + 0.575) |d|. Along z it is 1, along x 2 * 0.575.
  const mesh::MeshLevel m = box(1, 1, 1, {0, 0, 0}, {1, 1, 1}, planar_map);
  const auto v = mesh::gather_hex(m.vertices, m.elem_vertices[0]);
  EXPECT_NEAR(fem::ray_length(v, {1, 0, 0.5}), (0.575 / 0.85 + 0.575) * std::sqrt(1.25), 1e-14);
  EXPECT_NEAR(fem::ray_length(v, {0, 0, -3}), 1.0, 1e-14);
  EXPECT_NEAR(fem::ray_length(v, {2, 0, 0}), 1.15, 1e-14);
}

TEST(ConvectionUpwind, CouplingsNonPositiveForAnyPeclet) {
  // Uniform box of cubes (h = 1/4), a non-constant field, theta = 1: every coupling of two faces
  // sharing an edge has nu L_ij < 0 (-nu h per element) and nu L_ij + K_ij = -d + t/(2 + t/d)
  // < 0 for any flux t (upwind.hpp), cell Peclet |u| h / nu from 0.03 to 3e4. The margin is
  // 2 d^2 / (2 d + t) >= 2e-4 d at the highest Peclet number, far above round-off (1e-12 d is
  // allowed). Couplings of opposite faces (nu L_ij = +nu h > 0: the Q1~ Laplacian itself is not
  // an M-matrix) are never touched by the upwind: K_ij = 0 there. The central scheme
  // (theta = 0) violates the sign at high Peclet numbers, so the check can fail.
  const mesh::MeshLevel m = box(4, 4, 4, {0, 0, 0}, {1, 1, 1}, nullptr);
  const fem::LevelStructure s = fem::build_level_structure(m);
  const Field u = interpolate(m, swirl);
  auto worst = [&](double nu, double theta, int& opposite_touched) {
    la::CsrMatrix l;
    fem::assemble_laplacian(s, nu, l);
    Opt o = options(Stab::upwind, nu);
    o.upwind_theta = theta;
    const la::CsrMatrix k = convection(s, u, o);
    double w = -1e300;
    for (la::Index i = 0; i < m.num_faces(); ++i)
      for (auto p = l.pattern().row_ptr[i]; p < l.pattern().row_ptr[i + 1]; ++p) {
        if (l.pattern().col[p] == i) continue;
        if (l.values()[p] < 0.0)
          w = std::max(w, (l.values()[p] + k.values()[p]) / -l.values()[p]);
        else if (k.values()[p] != 0.0)
          ++opposite_touched;
      }
    return w;  // max of (nu L + K)_ij / |nu L_ij| over the edge couplings
  };
  for (double nu : {10.0, 1.0, 0.1, 1e-2, 1e-3, 1e-5})
    for (double theta : {1.0, 2.0, -1.0}) {
      int touched = 0;
      const double w = worst(nu, theta, touched);
      std::printf("  nu %-6g theta %4.1f: max (nu L + K)_ij / |nu L_ij| = %.3e\n", nu, theta, w);
      EXPECT_LT(w, 1e-12) << "nu " << nu << " theta " << theta;
      EXPECT_EQ(touched, 0);
    }
  int touched = 0;
  const double central = worst(1e-3, 0.0, touched);
  std::printf("  central (theta 0), nu 1e-3: %.3e\n", central);
  EXPECT_GT(central, 0.5);
}

TEST(ConvectionUpwind, RowsSumToZeroColumnsToMinusDualDivergence) {
  // Rows: K 1 = 0 (the form sum_l t_jl (c_upw - c_j) vanishes for constants).
  // Columns: lambda_jl + lambda_lj = 1, so column j sums to -sum_l t_jl over the facets of the
  // dual cell of face j: minus the discrete divergence of u (net outflow with the facet
  // velocity (u_j + u_l)/2), whatever theta and nu. Reference: the outflow computed here from
  // the face pairs of each element (shared vertices -> facet triangle with the centre).
  // For a constant u the facets and the base of each pyramid form a closed surface, so the
  // column sum is exactly the boundary flux u . N_F (N_F: vector area of a boundary face), on
  // twisted faces too. Round-off: 1e-13 relative to the largest entry.
  const mesh::MeshLevel m = box(3, 3, 4, {0, 0, 1}, {1, 1, 2}, twisted_map);
  const fem::LevelStructure s = fem::build_level_structure(m);
  const Field uc = interpolate(m, [](const Vec3&) { return Vec3{0.8, -0.5, 0.3}; });
  const Field u = interpolate(m, swirl);
  // Independent dual-cell outflow.
  la::Vector outflow(m.num_faces(), 0.0);
  for (la::Index e = 0; e < m.num_elements(); ++e) {
    const auto v = mesh::gather_hex(m.vertices, m.elem_vertices[e]);
    Vec3 c;
    for (const Vec3& p : v) c += p / 8.0;
    const auto& ef = m.elem_faces[e];
    for (int j = 0; j < 6; ++j)
      for (int l = j + 1; l < 6; ++l) {
        std::vector<int> shared;
        for (int a : mesh::kHexFaceVertices[j])
          for (int b : mesh::kHexFaceVertices[l])
            if (a == b) shared.push_back(a);
        if (shared.size() != 2) continue;  // opposite faces
        Vec3 mj, ml;
        for (int k = 0; k < 4; ++k) {
          mj += v[mesh::kHexFaceVertices[j][k]] / 4.0;
          ml += v[mesh::kHexFaceVertices[l][k]] / 4.0;
        }
        Vec3 area = 0.5 * cross(v[shared[0]] - c, v[shared[1]] - c);
        if (dot(area, ml - mj) < 0) area = -area;
        const Vec3 uj{u[0][ef[j]], u[1][ef[j]], u[2][ef[j]]};
        const Vec3 ul{u[0][ef[l]], u[1][ef[l]], u[2][ef[l]]};
        const double t = dot(area, 0.5 * (uj + ul));
        outflow[ef[j]] += t;
        outflow[ef[l]] -= t;
      }
  }
  for (double nu : {1.0, 1e-3})
    for (double theta : {1.0, 0.0, -1.0, 5.0}) {
      Opt o = options(Stab::upwind, nu);
      o.upwind_theta = theta;
      for (const Field* field : {&uc, &u}) {
        const la::CsrMatrix k = convection(s, *field, o);
        const double tol = 1e-13 * max_abs(k);
        la::Vector k1(m.num_faces());
        k.apply(la::Vector(m.num_faces(), 1.0), k1);
        for (double r : k1) EXPECT_NEAR(r, 0.0, tol);
        const la::Vector cs = column_sums(k);
        for (la::Index f = 0; f < m.num_faces(); ++f) {
          double ref = -outflow[f];
          if (field == &uc)
            ref = m.face_boundary[f] == mesh::kNone
                      ? 0.0
                      : dot(Vec3{0.8, -0.5, 0.3}, face_vector_area(m, f));
          EXPECT_NEAR(cs[f], ref, tol) << "face " << f << " theta " << theta;
        }
      }
    }
}

TEST(ConvectionUpwind, WeakConsistencyFirstOrder) {
  // Constant u, g = G.x, smooth w: w_h^T K g_h approximates int w (u . G) with an O(h) error for
  // the upwind (artificial diffusion ~ |u| h; nu = 1e-6: the simple-upwind regime) and O(h^2)
  // for Galerkin (there w_h^T K g_h = (u.G) int w_h exactly). Boxes 4^3, 8^3, 16^3 on [0,1]^3;
  // int w for w = sin(x) cos(y) e^(z/2) is (1 - cos 1) sin 1 2 (e^(1/2) - 1). Observed orders
  // between consecutive levels: upwind in (0.85, 1.3), Galerkin > 1.8.
  const Vec3 uc{1.0, 0.6, -0.3}, G{0.7, -0.4, 1.1};
  const double exact = dot(uc, G) * (1 - std::cos(1.0)) * std::sin(1.0) * 2 * (std::exp(0.5) - 1);
  double prev_up = 0, prev_gal = 0, prev_h = 0;
  for (int n : {4, 8, 16}) {
    const mesh::MeshLevel m = box(n, n, n, {0, 0, 0}, {1, 1, 1}, nullptr);
    const fem::LevelStructure s = fem::build_level_structure(m);
    const Field u = interpolate(m, [&](const Vec3&) { return uc; });
    const la::Vector g = fem::interpolate_q1t(m, [&](const Vec3& x) { return dot(G, x); });
    const la::Vector w = fem::interpolate_q1t(
        m, [](const Vec3& x) { return std::sin(x.x) * std::cos(x.y) * std::exp(0.5 * x.z); });
    la::Vector kg(m.num_faces());
    double err[2];
    int k = 0;
    for (Stab kind : {Stab::upwind, Stab::none}) {
      convection(s, u, options(kind, 1e-6)).apply(g, kg);
      double wkg = 0.0;
      for (la::Index i = 0; i < m.num_faces(); ++i) wkg += w[i] * kg[i];
      err[k++] = std::abs(wkg - exact);
    }
    const double h = 1.0 / n;
    if (prev_h > 0) {
      const double o_up = std::log(prev_up / err[0]) / std::log(prev_h / h);
      const double o_gal = std::log(prev_gal / err[1]) / std::log(prev_h / h);
      std::printf("  h = 1/%d: upwind error %.3e (order %.2f), Galerkin %.3e (order %.2f)\n", n,
                  err[0], o_up, err[1], o_gal);
      EXPECT_GT(o_up, 0.85);
      EXPECT_LT(o_up, 1.3);
      EXPECT_GT(o_gal, 1.8);
    }
    prev_up = err[0];
    prev_gal = err[1];
    prev_h = h;
  }
}

TEST(ConvectionUpwind, RowwiseFactorsOnCubes) {
  // Not row-wise consistent: on cubes of side h with u = e_x and g = x, the facets of the two
  // pyramids of an interior face carry fluxes A . e_x = -+h^2/4 (facet area h^2/(2 sqrt 2))
  // and g_l - g_j = -+h/2, giving (K g)_i = h^3/2 for faces normal to u and h^3/4 for faces
  // parallel to it, for the central and the simple upwind alike; M_L,i = h^3/3, so
  // (K g)_i / M_L,i = 3/2 and 3/4 (mean over the three face directions: 1 = u . grad g; the
  // scheme is consistent only weakly, previous test). Round-off 1e-13.
  const mesh::MeshLevel m = box(4, 4, 4, {0, 0, 0}, {1, 1, 1}, nullptr);
  const fem::LevelStructure s = fem::build_level_structure(m);
  const Field u = interpolate(m, [](const Vec3&) { return Vec3{1, 0, 0}; });
  const la::Vector g = fem::interpolate_q1t(m, [](const Vec3& x) { return x.x; });
  la::Vector ml, kg(m.num_faces());
  fem::assemble_lumped_mass(s, ml);
  for (double theta : {0.0, -1.0}) {
    Opt o = options(Stab::upwind, 1.0);
    o.upwind_theta = theta;
    convection(s, u, o).apply(g, kg);
    for (la::Index f = 0; f < m.num_faces(); ++f) {
      if (m.face_boundary[f] != mesh::kNone) continue;
      const double expect = std::abs(m.face_normal[f].x) > 0.5 ? 1.5 : 0.75;
      EXPECT_NEAR(kg[f] / ml[f], expect, 1e-13);
    }
  }
}

TEST(ConvectionBurgers, EqualsSumOfParts) {
  // alpha M + beta (nu L + K) in one pass equals the separately assembled parts (consistent or
  // lumped mass) for every stabilisation; round-off 1e-13 relative. Re-assembly into the same
  // matrix reuses the pattern and overwrites the values.
  for (auto* map : {twisted_map, sheared_map}) {
    const mesh::MeshLevel m = box(3, 3, 3, {0, 0, 1}, {1, 1, 2}, map);
    const fem::LevelStructure s = fem::build_level_structure(m);
    const Field u = interpolate(m, swirl);
    const double nu = 0.02, alpha = 1.7, beta = 0.3;
    la::CsrMatrix mass, lap;
    la::Vector ml;
    fem::assemble_mass(s, mass);
    fem::assemble_laplacian(s, nu, lap);
    fem::assemble_lumped_mass(s, ml);
    for (Stab kind : {Stab::none, Stab::streamline_diffusion, Stab::upwind})
      for (bool lumped : {false, true}) {
        const Opt o = options(kind, nu, 0.4);
        const la::CsrMatrix k = convection(s, u, o);
        fem::BurgersCoefficients c;
        c.alpha = alpha;
        c.beta = beta;
        c.lumped_mass = lumped;
        la::CsrMatrix a;
        fem::assemble_burgers_matrix(s, ptr(u), o, c, a);
        const auto* pattern = &a.pattern();
        fem::assemble_burgers_matrix(s, ptr(u), o, c, a);
        EXPECT_EQ(&a.pattern(), pattern);
        const double tol = 1e-13 * max_abs(a);
        for (la::Index i = 0; i < m.num_faces(); ++i)
          for (auto p = a.pattern().row_ptr[i]; p < a.pattern().row_ptr[i + 1]; ++p) {
            const la::Index j = a.pattern().col[p];
            const double mij = lumped ? (i == j ? ml[i] : 0.0) : mass.values()[p];
            EXPECT_NEAR(a.values()[p], alpha * mij + beta * (lap.values()[p] + k.values()[p]), tol);
          }
      }
  }
}

TEST(ConvectionBurgers, MatrixFreeApplicationEqualsMatrix) {
  // apply_burgers_operator (element by element, no matrix) against the assembled matrix times
  // the same three vectors, for every stabilisation and form, consistent and lumped mass, on
  // the quadrature path (twisted) and the exact parallelepiped path (sheared). Only the order
  // of the sums differs: 1e-13 relative to the largest |a_ij| |x_j| row sum.
  for (auto* map : {twisted_map, sheared_map}) {
    const mesh::MeshLevel m = box(3, 3, 3, {0, 0, 1}, {1, 1, 2}, map);
    const fem::LevelStructure s = fem::build_level_structure(m);
    const Field u = interpolate(m, swirl);
    const Field x = interpolate(m, [](const Vec3& p) {
      return Vec3{std::cos(3 * p.x) + p.z, p.x * p.y - 0.5, std::sin(p.y + 2 * p.z)};
    });
    std::vector<Opt> opts = {options(Stab::none, 0.02),
                             options(Stab::streamline_diffusion, 0.02, 0.4),
                             options(Stab::upwind, 0.02)};
    for (Opt::Form form : {Opt::Form::skew_symmetric, Opt::Form::divergence_corrected}) {
      Opt o = options(Stab::streamline_diffusion, 0.02, 0.4);
      o.form = form;
      o.flux_parts = {0, 3};
      opts.push_back(o);
    }
    for (const Opt& o : opts)
      for (bool lumped : {false, true}) {
        fem::BurgersCoefficients c;
        c.alpha = 1.7;
        c.beta = -0.3;
        c.lumped_mass = lumped;
        la::CsrMatrix a;
        fem::assemble_burgers_matrix(s, ptr(u), o, c, a);
        Field y;
        fem::apply_burgers_operator(s, ptr(u), o, c, ptr(x), {&y[0], &y[1], &y[2]});
        for (int comp = 0; comp < 3; ++comp) {
          la::Vector ref;
          a.apply(x[comp], ref);
          double scale = 0.0;
          for (double v : a.values()) scale = std::max(scale, std::abs(v));
          double xmax = 0.0;
          for (double v : x[comp]) xmax = std::max(xmax, std::abs(v));
          ASSERT_EQ(y[comp].size(), ref.size());
          for (std::size_t i = 0; i < ref.size(); ++i)
            EXPECT_NEAR(y[comp][i], ref[i], 1e-13 * 11 * scale * xmax)
                << "row " << i;  // 11 entries per row
        }
      }
  }
}

TEST(ConvectionThreads, BitwiseIdenticalWithOneAndTwoThreads) {
  // Colour-by-colour assembly: every entry receives its contributions in the same order for
  // any thread count. Mapped box with 960 elements (> kParallelMin, so two threads really run).
  mesh::GeneratedMesh g = mesh::make_box(6, 5, 4, {0, 0, 1}, {1.2, 1, 2});
  const mesh::MeshHierarchy h(g.coarse, 1, g.projections);
  mesh::MeshLevel m = h.level(1);
  for (auto& v : m.vertices) v = twisted_map(v);
  mesh::compute_geometry(m);
  ASSERT_GE(m.num_elements(), fem::kParallelMin);
  const fem::LevelStructure s = fem::build_level_structure(m);
  const Field u = interpolate(m, swirl);
  auto assemble_all = [&] {
    std::vector<std::vector<double>> out;
    std::vector<Opt> opts = {options(Stab::none, 0.01),
                             options(Stab::streamline_diffusion, 0.01, 0.5),
                             options(Stab::upwind, 0.01)};
    Opt o = opts[1];
    o.local_h = Opt::LocalH::volume;
    o.velocity_scale = Opt::VelocityScale::element;
    opts.push_back(o);
    for (const Opt& op : opts) {
      out.push_back(convection(s, u, op).values());
      for (bool lumped : {false, true}) {
        fem::BurgersCoefficients c;
        c.alpha = 1.3;
        c.beta = 0.2;
        c.lumped_mass = lumped;
        la::CsrMatrix a;
        fem::assemble_burgers_matrix(s, ptr(u), op, c, a);
        out.push_back(a.values());
        Field y;  // the matrix-free application too
        fem::apply_burgers_operator(s, ptr(u), op, c, ptr(u), {&y[0], &y[1], &y[2]});
        for (const la::Vector& yc : y) out.push_back(yc);
      }
    }
    return out;
  };
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = assemble_all();
  omp_set_num_threads(2);
  ASSERT_EQ(omp_get_max_threads(), 2);
  const auto two = assemble_all();
  omp_set_num_threads(saved);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t k = 0; k < one.size(); ++k) {
    ASSERT_EQ(one[k].size(), two[k].size());
    for (std::size_t i = 0; i < one[k].size(); ++i)
      ASSERT_EQ(one[k][i], two[k][i]) << "matrix " << k << " entry " << i;
  }
}

TEST(Convection, RejectsBadInput) {
  const mesh::MeshLevel m = box(2, 2, 2, {0, 0, 0}, {1, 1, 1}, nullptr);
  const fem::LevelStructure s = fem::build_level_structure(m);
  const Field u = interpolate(m, swirl);
  la::CsrMatrix k;
  la::Vector shorter(m.num_faces() - 1, 0.0);
  EXPECT_THROW(fem::assemble_convection(s, {&u[0], &shorter, &u[2]}, Opt{}, k),
               tumble::core::Error);
  EXPECT_THROW(fem::assemble_convection(s, {&u[0], nullptr, &u[2]}, Opt{}, k), tumble::core::Error);
  EXPECT_THROW(fem::assemble_convection(s, ptr(u), options(Stab::streamline_diffusion, 1, -1), k),
               tumble::core::Error);
  EXPECT_THROW(fem::assemble_convection(s, ptr(u), options(Stab::upwind, -0.1), k),
               tumble::core::Error);
  Field y = u;  // matrix-free: aliased output, missing or short input
  const fem::BurgersCoefficients c;
  EXPECT_THROW(fem::apply_burgers_operator(s, ptr(u), Opt{}, c, ptr(y), {&y[0], &y[1], &y[2]}),
               tumble::core::Error);
  Field z;
  EXPECT_THROW(fem::apply_burgers_operator(s, ptr(u), Opt{}, c, {&u[0], &shorter, &u[2]},
                                           {&z[0], &z[1], &z[2]}),
               tumble::core::Error);
  EXPECT_THROW(fem::apply_burgers_operator(s, ptr(u), Opt{}, c, ptr(u), {&z[0], nullptr, &z[2]}),
               tumble::core::Error);
}
