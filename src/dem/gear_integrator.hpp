/// GearIntegrator: Gear predictor-corrector in Nordsieck form for (P3) and (P4), seed section
/// 5.2, "after Allen & Tildesley". Order k keeps k+1 values per particle and per component:
///
///   translation, second-order ODE X'' = a(X, U):  r_j = dt^j / j! d^j X / dt^j,  j = 0..k
///   rotation,    first-order ODE omega' = alpha:  w_j = dt^j / j! d^j omega / dt^j,  j = 0..k
///
/// Step: (1) predictor = Pascal triangle, r_j <- sum_{m >= j} C(m, j) r_m (the Taylor series);
/// (2) loads at the predicted state (velocity-dependent forces use the predicted velocity
/// U_p = r_1 / dt); (3) corrector with the single residual
///   translation: D = dt^2/2 a - r_2,   r_j <- r_j + c_j D
///   rotation:    D = dt alpha - w_1,   w_j <- w_j + l_j D
/// applied once (one corrector pass per step, as in Allen & Tildesley).
///
/// Corrector coefficients (Gear 1971, Numerical Initial Value Problems in Ordinary Differential
/// Equations, Prentice-Hall, table p. 154; Allen & Tildesley 1987, Computer Simulation of
/// Liquids, OUP, section 3.2 and appendix E):
///   second order, 4 values (k=3): 1/6, 5/6, 1, 1/3
///                 5 values (k=4): 19/120, 3/4, 1, 1/2, 1/12
///                 6 values (k=5): 3/16, 251/360, 1, 11/18, 1/6, 1/60
///   first order,  4 values (k=3): 3/8, 1, 3/4, 1/6
///                 5 values (k=4): 251/720, 1, 11/12, 1/3, 1/24
///                 6 values (k=5): 95/288, 1, 25/24, 35/72, 5/48, 1/120
/// (For 6 values 3/20 is also in use for c_0; 3/16 keeps all roots of the undamped oscillator's
/// step matrix inside the unit circle for w dt < 0.31, see docs/integrators.md.)
///
/// Measured global order (docs/integrators.md): with an exact start, at least k for translation
/// (X and U; exactly k with damping) and k+1 for rotation; with the default start (higher
/// derivatives zero) the inconsistent r_3 (resp. w_2) limits both to 2 unless X''' (resp.
/// omega'') vanishes at t = 0, as for free particles under gravity.
///
/// Storage: X and U stay in ParticleSet (r_0 = X, r_1 = dt U); r_2..r_k and w_1..w_k are held
/// here as one array per derivative. The scaled values refer to the step dt_ of the last call;
/// a call with another dt rescales them (r_j *= (dt'/dt)^j), the Nordsieck step-size change.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "dem/integrator.hpp"

namespace tumble::dem {

class GearIntegrator final : public TimeIntegrator {
 public:
  static constexpr int kMinOrder = 3;
  static constexpr int kMaxOrder = 5;

  /// order_translation, order_rotation in 3..5 (k+1 values); throws core::Error otherwise.
  explicit GearIntegrator(int order_translation = 4, int order_rotation = 3);

  void resize(std::size_t n) override;
  /// r_2 = dt^2/2 a(0), w_1 = dt alpha(0) from the current loads; higher derivatives zero.
  void start(ParticleSet& ps, double dt, const BodyForce& body) override;
  /// The Pascal-triangle predictor (1) of the header comment.
  void predict(ParticleSet& ps, double dt) override;
  /// The corrector (3) with the loads at the predicted state.
  void correct(ParticleSet& ps, double dt, const BodyForce& body) override;
  std::string describe() const override;
  /// Arrays "translation_2".."translation_k_t" (r_j) and "rotation_1".."rotation_k_r" (w_j),
  /// scaled for state.dt, copied without rescaling (so a restore is exact).
  IntegratorState save_state() const override;
  void restore_state(const IntegratorState& s, std::size_t n) override;

  int order_translation() const { return kt_; }
  int order_rotation() const { return kr_; }

  /// Sets the higher time derivatives of particle i exactly (for an exact start, or a restart).
  /// translation[j] = d^(j+2) X / dt^(j+2) for j = 0..order_translation-2 (acceleration, jerk,
  /// ...); rotation[j] = d^(j+1) omega / dt^(j+1) for j = 0..order_rotation-1. Unscaled, in SI
  /// units; they are scaled with the current dt. Call after start(). Throws core::Error when
  /// not started, i is out of range or a span has the wrong length.
  void set_time_derivatives(std::size_t i, std::span<const Vec3> translation,
                            std::span<const Vec3> rotation);

  /// d^n X / dt^n of particle i for 2 <= n <= order_translation (unscaled).
  Vec3 translation_derivative(std::size_t i, int n) const;
  /// d^n omega / dt^n of particle i for 1 <= n <= order_rotation (unscaled).
  Vec3 rotation_derivative(std::size_t i, int n) const;

  /// Corrector coefficients c_0..c_k (second order) and l_0..l_k (first order) for order k.
  static std::span<const double> translation_coefficients(int k);
  static std::span<const double> rotation_coefficients(int k);

 private:
  void check_ready(const ParticleSet& ps, const char* what) const;
  void rescale(double dt);

  int kt_;
  int kr_;
  double dt_ = 0;      ///< step the scaled derivatives refer to; 0 before start()
  std::size_t n_ = 0;  ///< number of particles
  /// r_[j][i] = dt^(j+2)/(j+2)! X^(j+2) of particle i, j = 0..kt_-2 (unused entries empty)
  std::array<std::vector<Vec3>, kMaxOrder - 1> r_;
  /// w_[j][i] = dt^(j+1)/(j+1)! omega^(j+1) of particle i, j = 0..kr_-1
  std::array<std::vector<Vec3>, kMaxOrder> w_;
};

}  // namespace tumble::dem
