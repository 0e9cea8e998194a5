/// VelocityVerlet implementation. Each particle is independent, so the OpenMP loops give
/// results bitwise independent of the thread count.
#include "dem/velocity_verlet.hpp"

#include <cstddef>

#include "core/error.hpp"

namespace tumble::dem {

namespace {
/// Below this many particles the loops run serially (thread start-up would dominate).
constexpr std::ptrdiff_t kParallelMin = 512;
}  // namespace

void VelocityVerlet::resize(std::size_t n) {
  acc_.resize(n);  // appended entries are zero
  alpha_.resize(n);
}

void VelocityVerlet::start(ParticleSet& ps, double dt, const BodyForce& body) {
  if (!(dt > 0)) throw core::Error("velocity Verlet: time step must be > 0");
  resize(ps.size());
  const auto n = static_cast<std::ptrdiff_t>(ps.size());
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    acc_[i] = translational_acceleration(ps, i, body);
    alpha_[i] = dem::angular_acceleration(ps, i);
  }
  started_ = true;
}

void VelocityVerlet::check_ready(const ParticleSet& ps, const char* what) const {
  if (!started_) throw core::Error(std::string("velocity Verlet: ") + what + " before start()");
  if (!(ps.size() == acc_.size())) {
    throw core::Error(std::string("velocity Verlet: ") + what + " with " +
                      std::to_string(ps.size()) + " particles but state for " +
                      std::to_string(acc_.size()) + " (call resize())");
  }
}

void VelocityVerlet::predict(ParticleSet& ps, double dt) {
  check_ready(ps, "predict()");
  const auto n = static_cast<std::ptrdiff_t>(ps.size());
  const double half_dt = 0.5 * dt;
  Vec3* x = ps.position.data();
  Vec3* v = ps.velocity.data();
  Vec3* om = ps.omega.data();
  const Vec3* a = acc_.data();
  const Vec3* al = alpha_.data();
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    v[i] += half_dt * a[i];
    x[i] += dt * v[i];
    om[i] += half_dt * al[i];
  }
}

void VelocityVerlet::correct(ParticleSet& ps, double dt, const BodyForce& body) {
  check_ready(ps, "correct()");
  const auto n = static_cast<std::ptrdiff_t>(ps.size());
  const double half_dt = 0.5 * dt;
  Vec3* v = ps.velocity.data();
  Vec3* om = ps.omega.data();
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    acc_[i] = translational_acceleration(ps, i, body);
    alpha_[i] = dem::angular_acceleration(ps, i);
    v[i] += half_dt * acc_[i];
    om[i] += half_dt * alpha_[i];
  }
}

std::string VelocityVerlet::describe() const {
  return "velocity Verlet (kick-drift-kick, second order)";
}

IntegratorState VelocityVerlet::save_state() const {
  if (!started_) throw core::Error("velocity Verlet: save_state() before start()");
  IntegratorState s;
  s.kind = IntegratorKind::velocity_verlet;
  s.arrays.push_back({"acceleration", acc_});
  s.arrays.push_back({"angular_acceleration", alpha_});
  return s;
}

void VelocityVerlet::restore_state(const IntegratorState& s, std::size_t n) {
  if (s.kind != IntegratorKind::velocity_verlet)
    throw core::Error("velocity Verlet: cannot restore the state of another integrator kind");
  auto get = [&](const std::string& name) -> const std::vector<Vec3>& {
    return s.values(name, n, "velocity Verlet");
  };
  const std::vector<Vec3>& a = get("acceleration");
  const std::vector<Vec3>& al = get("angular_acceleration");
  acc_ = a;
  alpha_ = al;
  started_ = true;
}

}  // namespace tumble::dem
