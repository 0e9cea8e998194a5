/// Element matrices of the Burgers operator alpha M + beta (nu L + K(u)) of convection.hpp,
/// one element at a time, exactly as assemble_burgers_matrix assembles them (the same terms,
/// delta_T of the streamline diffusion with the level's max face speed, the face terms of the
/// skew forms): the element loop of that assembly, and element-wise residuals (the consistent
/// staircase tractions of coupling/hydrodynamic_loads.hpp; DESIGN.md section 2).
#pragma once

#include <array>
#include <vector>

#include "fem/convection.hpp"
#include "fem/convection_kernel.hpp"
#include "fem/level_structure.hpp"

namespace tumble::fem {

class BurgersElementMatrices {
 public:
  /// Weights of the terms: alpha M (M_L if lumped) + lap L + conv K(u) (conv != 0: with the
  /// stabilisation and form of opt; lap is the weight of L itself, i.e. beta nu).
  struct Weights {
    double mass = 0.0;
    bool lumped = false;
    double lap = 0.0;
    double conv = 0.0;
  };

  /// u[c] of size num_faces, kept by pointer (as s and opt): they must outlive this object
  /// and not change while it is used. core::Error on wrong sizes, negative delta* or
  /// viscosity, or a flux part that is not a boundary part of the level.
  BurgersElementMatrices(const LevelStructure& s, const std::array<const linalg::Vector*, 3>& u,
                         const ConvectionOptions& opt, const Weights& w);
  /// The weights of assemble_burgers_matrix: mass alpha, lap beta nu, conv beta.
  static Weights burgers(const ConvectionOptions& opt, const BurgersCoefficients& c);

  /// Gauss points per direction of the kernel on general elements: make one
  /// BurgersKernel(n_general()) per thread.
  int n_general() const { return n_general_; }
  /// a = the matrix of element e (local faces of mesh_types.hpp). False if e is degenerate.
  bool element(BurgersKernel& k, Index e, Pad6& a) const;

 private:
  const LevelStructure* s_;
  std::array<const double*, 3> u_{};
  const ConvectionOptions* opt_;
  BurgersTerms t_;
  bool all_faces_ = false;
  std::vector<char> flux_part_;
  int n_general_ = 0;
  double umax_ = 0.0;
};

}  // namespace tumble::fem
