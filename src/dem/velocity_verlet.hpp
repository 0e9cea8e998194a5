/// VelocityVerlet: the reference integrator for (P3) and (P4) (seed section 5.2 names Gear;
/// velocity Verlet is kept to cross-check it). Kick-drift-kick form (Swope, Andersen, Berens &
/// Wilson 1982, J. Chem. Phys. 76, 637; Allen & Tildesley 1987, section 3.2):
///
///   predict:  U += a dt/2,  X += U dt,  omega += alpha dt/2    (a, alpha from the last
///                                                               correct() or start())
///   loads at (X(t+dt), U(t+dt/2), omega(t+dt/2))
///   correct:  a, alpha from the new loads;  U += a dt/2,  omega += alpha dt/2
///
/// Second order in X and U for forces that depend on X only; velocity-dependent forces
/// (damping) see the half-step velocity, which keeps the scheme consistent but first order in
/// the velocity dependence. For spheres alpha = (T + T_f) / theta (no gyroscopic term).
/// Per particle it stores a and alpha; the stored values do not depend on dt.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "dem/integrator.hpp"

namespace tumble::dem {

class VelocityVerlet final : public TimeIntegrator {
 public:
  /// Appended particles get a = alpha = 0 until their first correct().
  void resize(std::size_t n) override;
  /// a, alpha from the current loads.
  void start(ParticleSet& ps, double dt, const BodyForce& body) override;
  /// The first half kick and the drift (header comment).
  void predict(ParticleSet& ps, double dt) override;
  /// New a, alpha from the loads and the second half kick.
  void correct(ParticleSet& ps, double dt, const BodyForce& body) override;
  std::string describe() const override;
  /// Arrays "acceleration" (a) and "angular_acceleration" (alpha).
  IntegratorState save_state() const override;
  void restore_state(const IntegratorState& s, std::size_t n) override;

  /// Stored accelerations of particle i (from the last correct() or start()).
  const Vec3& acceleration(std::size_t i) const { return acc_[i]; }
  const Vec3& angular_acceleration(std::size_t i) const { return alpha_[i]; }

 private:
  void check_ready(const ParticleSet& ps, const char* what) const;
  bool started_ = false;
  std::vector<Vec3> acc_;
  std::vector<Vec3> alpha_;
};

}  // namespace tumble::dem
