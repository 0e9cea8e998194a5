/// The convection operator K(u) of DESIGN.md section 2 for the Q1~ velocity space, with
/// streamline-diffusion stabilisation or Samarskij upwind, and the Burgers matrix
/// alpha M + beta (nu L + K(u)) of the discrete projection's momentum step (seed paper
/// section 5.1; Turek 1999, "Efficient Solvers for Incompressible Flow Problems", ch. 3).
/// The convecting field u is a Q1~ function (three face vectors u_x, u_y, u_z), the three
/// velocity components share the one scalar matrix.
///
///   Galerkin:  K_ij = int (u_h . grad phi_j) phi_i,  u_h = sum_f u_f phi_f   (advective form:
///              rows sum to zero, K 1 = 0).
///   Streamline diffusion (FEATFLOW's variant: only the streamline term is added to the test
///   function, no residual terms):
///              K_ij += sum_T delta_T int_T (u_h . grad phi_j)(u_h . grad phi_i),
///              delta_T = delta* h_T / U * 2 Re_T / (1 + Re_T),   Re_T = ||u||_T h_T / nu,
///              ||u||_T = |mean of the six face values of T|, h_T = chord of T through its
///              centre along that mean velocity (or |T|^(1/3)), and U = max_f |u_f| over the
///              whole level (FEATFLOW PP3D / Turek's book, default) or U = ||u||_T (then
///              delta_T = 2 delta* h_T^2 / (nu + ||u||_T h_T)). delta* = 0 is Galerkin.
///   Forms of the Galerkin term (ConvectionOptions::Form; the streamline term is added to any):
///     advective             K_ij as above;
///     skew_symmetric        1/2 (K_ij - K_ji) + 1/2 int_{Gamma_N} (u_h . n) phi_i phi_j over
///                           the faces of the natural (do-nothing) boundary parts listed in
///                           ConvectionOptions::flux_parts: w^T K w = 1/2 int_{Gamma_N}
///                           (u_h . n) |w|^2 for every w, the energy identity of the
///                           continuous term for w = 0 on the Dirichlet boundary (Temam's form
///                           with the outflow flux, so that the do-nothing condition keeps its
///                           meaning). On the other boundary faces F (Dirichlet: walls,
///                           inflow) the flux 1/2 int_F (u_h . n) phi_F phi_j enters only the
///                           face's own row F, which the Dirichlet filter replaces in the
///                           system: it keeps the unfiltered residual consistent (rows sum to
///                           zero for a constant u, as K's do; volume-integral forces) without
///                           touching the energy identity. In the free rows such terms would
///                           feed energy in: the nonconforming traces of u_h and w_h on a
///                           Dirichlet face have zero means only, and pointwise values of the
///                           size of the neighbouring face values on a coarse mesh;
///     divergence_corrected  K_ij + 1/2 sum_T int_T (div u_h) phi_i phi_j, assembled per element
///                           as 1/2 (K_T - K_T^T) + 1/2 int_{dT} (u_h . n_T) phi_i phi_j.
///   For a conforming, pointwise divergence-free u all three are equal. For the nonconforming
///   Q1~ with a velocity that is only discretely divergence-free (element means of div u_h
///   vanish) they differ: K + K^T = sum_T int_{dT} (u_h . n_T) phi_i phi_j - D(div u_h), and
///   the interior face terms do not cancel (phi_i phi_j jumps across a face), so the advective
///   and the divergence-corrected forms can feed energy into a perturbation (w^T K w < 0
///   without any inflow); on the coarsest DFG 3D-1Z mesh this makes Galerkin and streamline
///   diffusion (delta* = 0.1) diverge, the skew form does not (cases/dfg_3d1z/README.md,
///   "Coarse-level stability"). The face terms are integrated exactly (BurgersKernel::
///   add_face_flux).
///   Upwind:    the Samarskij-type upwind of upwind.hpp (dual cells of the faces, facet fluxes,
///              weight Phi), replacing the Galerkin term.
/// Quadrature: on parallelepipeds (every element of a box mesh and its refinements) nothing is
/// integrated numerically: M, M_L, L, K and the streamline term come exactly from reference-cube
/// tables scaled by the constant Jacobian, and h_T in closed form (convection_kernel.hpp,
/// convection_reference.hpp). On general trilinear elements u_h and phi are of degree 2 in x,
/// grad phi of degree 1, so the Galerkin integrand has degree 5 in x, degree 7 per reference
/// direction with det J: the 4-point Gauss rule (kConvectionGauss, exact to degree 7) integrates
/// it exactly; the same rule serves M (degree 6 per direction) and L. The streamline term
/// (degree 8 per direction) is integrated by the same rule (a positive-weight rule keeps it
/// symmetric positive semidefinite; its quadrature error is of higher order than the O(delta_T)
/// term itself).
/// Assembly: for_each_element_coloured with the element kernel (colour by colour, deterministic
/// for any thread count), patterns
/// of LevelStructure reused (face_face). A degenerate element throws core::Error naming it.
#pragma once

#include <array>
#include <vector>

#include "fem/convection_options.hpp"
#include "fem/level_structure.hpp"

namespace tumble::fem {

/// Gauss points per direction of the convection/Burgers assembly (see above).
inline constexpr int kConvectionGauss = 4;

// ConvectionOptions (kind, delta*, upwind theta, h_T, U, form, flux parts):
// fem/convection_options.hpp.

/// "none", "streamline_diffusion" or "upwind" (the case file's [fluid.stabilisation] kind).

/// K(u) (with the stabilisation of opt) into k (pattern s.face_face, reused if k has it).
/// u[c] has size num_faces. core::Error on wrong sizes or negative delta*/viscosity.
void assemble_convection(const LevelStructure& s, const std::array<const linalg::Vector*, 3>& u,
                         const ConvectionOptions& opt, linalg::CsrMatrix& k);

struct BurgersCoefficients {
  double alpha = 1.0;        ///< weight of the mass matrix
  double beta = 1.0;         ///< weight of nu L + K(u), nu = ConvectionOptions::viscosity
  bool lumped_mass = false;  ///< M_L (diagonal, int phi_i) instead of the consistent M
};

/// a = alpha M + beta (nu L + K(u)) in one element loop (pattern s.face_face). Equal, up to
/// round-off, to the sum of assemble_mass, assemble_laplacian and assemble_convection.
void assemble_burgers_matrix(const LevelStructure& s, const std::array<const linalg::Vector*, 3>& u,
                             const ConvectionOptions& opt, const BurgersCoefficients& c,
                             linalg::CsrMatrix& a);

/// y[c] = (alpha M + beta (nu L + K(u))) x[c] for the three components, without a matrix: the
/// element matrices of assemble_burgers_matrix applied element by element, colour by colour
/// (deterministic for every thread count). Equal to assemble_burgers_matrix(...).apply(x[c])
/// up to round-off (the sums run in element order instead of row order), at the cost of the
/// element matrices alone: no matrix is zeroed, scattered into or read back. y[c] is resized
/// to num_faces; x[c] and y[c] must not alias.
void apply_burgers_operator(const LevelStructure& s, const std::array<const linalg::Vector*, 3>& u,
                            const ConvectionOptions& opt, const BurgersCoefficients& c,
                            const std::array<const linalg::Vector*, 3>& x,
                            const std::array<linalg::Vector*, 3>& y);

/// delta_T of the streamline diffusion for an element with mesh width h_t and velocity norm
/// unorm_t, on a level with max face velocity unorm_max (formula above; nu = 0 gives the limit
/// Re_T -> infinity; a vanishing denominator gives 0).
double streamline_diffusion_delta(const ConvectionOptions& opt, double h_t, double unorm_t,
                                  double unorm_max);

}  // namespace tumble::fem
