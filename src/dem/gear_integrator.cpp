/// GearIntegrator implementation: one kernel per (component, order) instantiated for k = 3..5,
/// so that the derivative loops have compile-time bounds. Each particle is independent, so the
/// OpenMP loops give results bitwise independent of the thread count.
#include "dem/gear_integrator.hpp"

#include <array>
#include <cstddef>

#include "core/error.hpp"

namespace tumble::dem {

namespace {

/// Below this many particles the loops run serially (thread start-up would dominate).
constexpr std::ptrdiff_t kParallelMin = 512;

// Corrector coefficients, index k - 3 (see the header for the references).
constexpr double kTranslation3[] = {1.0 / 6.0, 5.0 / 6.0, 1.0, 1.0 / 3.0};
constexpr double kTranslation4[] = {19.0 / 120.0, 3.0 / 4.0, 1.0, 1.0 / 2.0, 1.0 / 12.0};
constexpr double kTranslation5[] = {3.0 / 16.0,  251.0 / 360.0, 1.0,
                                    11.0 / 18.0, 1.0 / 6.0,     1.0 / 60.0};
constexpr double kRotation3[] = {3.0 / 8.0, 1.0, 3.0 / 4.0, 1.0 / 6.0};
constexpr double kRotation4[] = {251.0 / 720.0, 1.0, 11.0 / 12.0, 1.0 / 3.0, 1.0 / 24.0};
constexpr double kRotation5[] = {95.0 / 288.0, 1.0,        25.0 / 24.0,
                                 35.0 / 72.0,  5.0 / 48.0, 1.0 / 120.0};

constexpr double binomial(int m, int j) {
  double b = 1.0;
  for (int q = 1; q <= j; ++q) b = b * (m - j + q) / q;
  return b;
}

constexpr double factorial(int n) { return n <= 1 ? 1.0 : n * factorial(n - 1); }

double power(double s, int n) {
  double p = 1.0;
  for (int q = 0; q < n; ++q) p *= s;
  return p;
}

void check_order(int k, const char* which) {
  if (k < GearIntegrator::kMinOrder || k > GearIntegrator::kMaxOrder) {
    throw core::Error(std::string("Gear integrator: ") + which + " order " + std::to_string(k) +
                      " is not supported (3..5; order k uses k+1 values)");
  }
}

/// Pointers to the first M arrays of `w` (the scaled derivatives a kernel of order K uses).
template <int M, std::size_t N>
std::array<Vec3*, M> columns(std::array<std::vector<Vec3>, N>& w) {
  std::array<Vec3*, M> out;
  for (int j = 0; j < M; ++j) out[j] = w[j].data();
  return out;
}

/// The Taylor (Pascal-triangle) shift of the scaled derivatives d[first..K] by one step,
/// stored for particle i: out[j - first][i] = sum_{m = j..K} binomial(m, j) d[m].
template <int K>
inline void store_shifted(const Vec3 (&d)[K + 1], int first, Vec3* const* out, std::ptrdiff_t i) {
  for (int j = first; j <= K; ++j) {
    Vec3 p = d[j];
    for (int m = j + 1; m <= K; ++m) p += binomial(m, j) * d[m];
    out[j - first][i] = p;
  }
}

/// Translation predictor, order K: r_2..r_K in r[0..K-2]; X and U in the ParticleSet.
template <int K>
void predict_translation(ParticleSet& ps, std::array<std::vector<Vec3>, 4>& r, double dt) {
  const auto n = static_cast<std::ptrdiff_t>(ps.size());
  Vec3* x = ps.position.data();
  Vec3* v = ps.velocity.data();
  const auto rr = columns<K - 1>(r);
  const double inv_dt = 1.0 / dt;
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    Vec3 d[K + 1];  // d[m] = r_m for m >= 2
    for (int m = 2; m <= K; ++m) d[m] = rr[m - 2][i];
    Vec3 dx = dt * v[i];
    Vec3 dv{};
    for (int m = 2; m <= K; ++m) {
      dx += d[m];
      dv += static_cast<double>(m) * d[m];
    }
    x[i] += dx;
    v[i] += inv_dt * dv;
    store_shifted<K>(d, 2, rr.data(), i);
  }
}

template <int K>
void correct_translation(ParticleSet& ps, std::array<std::vector<Vec3>, 4>& r, double dt,
                         const BodyForce& body, const double* c) {
  const auto n = static_cast<std::ptrdiff_t>(ps.size());
  Vec3* x = ps.position.data();
  Vec3* v = ps.velocity.data();
  const auto rr = columns<K - 1>(r);
  const double half_dt2 = 0.5 * dt * dt;
  const double cx = c[0];
  const double cv = c[1] / dt;
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Vec3 r2 = half_dt2 * translational_acceleration(ps, static_cast<std::size_t>(i), body);
    const Vec3 delta = r2 - rr[0][i];
    x[i] += cx * delta;
    v[i] += cv * delta;
    rr[0][i] = r2;  // c_2 = 1
    for (int j = 3; j <= K; ++j) rr[j - 2][i] += c[j] * delta;
  }
}

/// Rotation predictor, order K: w_1..w_K in w[0..K-1]; omega in the ParticleSet.
template <int K>
void predict_rotation(ParticleSet& ps, std::array<std::vector<Vec3>, 5>& w) {
  const auto n = static_cast<std::ptrdiff_t>(ps.size());
  Vec3* om = ps.omega.data();
  const auto ww = columns<K>(w);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    Vec3 d[K + 1];  // d[m] = w_m for m >= 1
    for (int m = 1; m <= K; ++m) d[m] = ww[m - 1][i];
    Vec3 dom{};
    for (int m = 1; m <= K; ++m) dom += d[m];
    om[i] += dom;
    store_shifted<K>(d, 1, ww.data(), i);
  }
}

template <int K>
void correct_rotation(ParticleSet& ps, std::array<std::vector<Vec3>, 5>& w, double dt,
                      const double* l) {
  const auto n = static_cast<std::ptrdiff_t>(ps.size());
  Vec3* om = ps.omega.data();
  const auto ww = columns<K>(w);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Vec3 w1 = dt * angular_acceleration(ps, static_cast<std::size_t>(i));
    const Vec3 delta = w1 - ww[0][i];
    om[i] += l[0] * delta;
    ww[0][i] = w1;  // l_1 = 1
    for (int j = 2; j <= K; ++j) ww[j - 1][i] += l[j] * delta;
  }
}

}  // namespace

std::span<const double> GearIntegrator::translation_coefficients(int k) {
  check_order(k, "translation");
  if (k == 3) return kTranslation3;
  if (k == 4) return kTranslation4;
  return kTranslation5;
}

std::span<const double> GearIntegrator::rotation_coefficients(int k) {
  check_order(k, "rotation");
  if (k == 3) return kRotation3;
  if (k == 4) return kRotation4;
  return kRotation5;
}

GearIntegrator::GearIntegrator(int order_translation, int order_rotation)
    : kt_(order_translation), kr_(order_rotation) {
  check_order(kt_, "translation");
  check_order(kr_, "rotation");
}

void GearIntegrator::resize(std::size_t n) {
  for (int j = 0; j < kt_ - 1; ++j) r_[j].resize(n);  // appended entries are zero
  for (int j = 0; j < kr_; ++j) w_[j].resize(n);
  n_ = n;
}

void GearIntegrator::start(ParticleSet& ps, double dt, const BodyForce& body) {
  if (!(dt > 0)) throw core::Error("Gear integrator: time step must be > 0");
  resize(ps.size());
  dt_ = dt;
  const auto n = static_cast<std::ptrdiff_t>(n_);
  const double half_dt2 = 0.5 * dt * dt;
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    r_[0][i] = half_dt2 * translational_acceleration(ps, i, body);
    for (int j = 1; j < kt_ - 1; ++j) r_[j][i] = Vec3{};
    w_[0][i] = dt * angular_acceleration(ps, i);
    for (int j = 1; j < kr_; ++j) w_[j][i] = Vec3{};
  }
}

void GearIntegrator::check_ready(const ParticleSet& ps, const char* what) const {
  if (dt_ == 0) throw core::Error(std::string("Gear integrator: ") + what + " before start()");
  if (ps.size() != n_) {
    throw core::Error(std::string("Gear integrator: ") + what + " with " +
                      std::to_string(ps.size()) + " particles but state for " + std::to_string(n_) +
                      " (call resize())");
  }
}

void GearIntegrator::rescale(double dt) {
  if (!(dt > 0)) throw core::Error("Gear integrator: time step must be > 0");
  if (dt == dt_) return;
  const double s = dt / dt_;
  for (int j = 0; j < kt_ - 1; ++j) {
    const double f = power(s, j + 2);
    for (Vec3& q : r_[j]) q *= f;
  }
  for (int j = 0; j < kr_; ++j) {
    const double f = power(s, j + 1);
    for (Vec3& q : w_[j]) q *= f;
  }
  dt_ = dt;
}

void GearIntegrator::predict(ParticleSet& ps, double dt) {
  check_ready(ps, "predict()");
  rescale(dt);
  switch (kt_) {
    case 3:
      predict_translation<3>(ps, r_, dt);
      break;
    case 4:
      predict_translation<4>(ps, r_, dt);
      break;
    default:
      predict_translation<5>(ps, r_, dt);
      break;
  }
  switch (kr_) {
    case 3:
      predict_rotation<3>(ps, w_);
      break;
    case 4:
      predict_rotation<4>(ps, w_);
      break;
    default:
      predict_rotation<5>(ps, w_);
      break;
  }
}

void GearIntegrator::correct(ParticleSet& ps, double dt, const BodyForce& body) {
  check_ready(ps, "correct()");
  if (dt != dt_) throw core::Error("Gear integrator: correct() with a dt other than predict()'s");
  const double* c = translation_coefficients(kt_).data();
  const double* l = rotation_coefficients(kr_).data();
  switch (kt_) {
    case 3:
      correct_translation<3>(ps, r_, dt, body, c);
      break;
    case 4:
      correct_translation<4>(ps, r_, dt, body, c);
      break;
    default:
      correct_translation<5>(ps, r_, dt, body, c);
      break;
  }
  switch (kr_) {
    case 3:
      correct_rotation<3>(ps, w_, dt, l);
      break;
    case 4:
      correct_rotation<4>(ps, w_, dt, l);
      break;
    default:
      correct_rotation<5>(ps, w_, dt, l);
      break;
  }
}

std::string GearIntegrator::describe() const {
  return "Gear predictor-corrector (Nordsieck form, one corrector pass): translation " +
         std::to_string(kt_ + 1) + " values (order " + std::to_string(kt_) + "), rotation " +
         std::to_string(kr_ + 1) + " values (order " + std::to_string(kr_) + ")";
}

void GearIntegrator::set_time_derivatives(std::size_t i, std::span<const Vec3> translation,
                                          std::span<const Vec3> rotation) {
  if (dt_ == 0) throw core::Error("Gear integrator: set_time_derivatives() before start()");
  if (i >= n_) throw core::Error("Gear integrator: set_time_derivatives(): index out of range");
  if (translation.size() != static_cast<std::size_t>(kt_ - 1) ||
      rotation.size() != static_cast<std::size_t>(kr_)) {
    throw core::Error("Gear integrator: set_time_derivatives() expects " + std::to_string(kt_ - 1) +
                      " translational and " + std::to_string(kr_) + " rotational derivatives");
  }
  for (int j = 0; j < kt_ - 1; ++j) {
    r_[j][i] = power(dt_, j + 2) / factorial(j + 2) * translation[j];
  }
  for (int j = 0; j < kr_; ++j) w_[j][i] = power(dt_, j + 1) / factorial(j + 1) * rotation[j];
}

Vec3 GearIntegrator::translation_derivative(std::size_t i, int n) const {
  if (dt_ == 0 || i >= n_ || n < 2 || n > kt_) {
    throw core::Error("Gear integrator: translation_derivative(): no such derivative");
  }
  return factorial(n) / power(dt_, n) * r_[n - 2][i];
}

Vec3 GearIntegrator::rotation_derivative(std::size_t i, int n) const {
  if (dt_ == 0 || i >= n_ || n < 1 || n > kr_) {
    throw core::Error("Gear integrator: rotation_derivative(): no such derivative");
  }
  return factorial(n) / power(dt_, n) * w_[n - 1][i];
}

IntegratorState GearIntegrator::save_state() const {
  if (dt_ == 0) throw core::Error("Gear integrator: save_state() before start()");
  IntegratorState s;
  s.kind = IntegratorKind::gear;
  s.order_translation = kt_;
  s.order_rotation = kr_;
  s.dt = dt_;
  for (int j = 0; j < kt_ - 1; ++j)
    s.arrays.push_back({"translation_" + std::to_string(j + 2), r_[j]});
  for (int j = 0; j < kr_; ++j) s.arrays.push_back({"rotation_" + std::to_string(j + 1), w_[j]});
  return s;
}

void GearIntegrator::restore_state(const IntegratorState& s, std::size_t n) {
  if (s.kind != IntegratorKind::gear)
    throw core::Error("Gear integrator: cannot restore the state of another integrator kind");
  if (s.order_translation != kt_ || s.order_rotation != kr_) {
    throw core::Error("Gear integrator: state of orders " + std::to_string(s.order_translation) +
                      "/" + std::to_string(s.order_rotation) + " (translation/rotation), this " +
                      "integrator has " + std::to_string(kt_) + "/" + std::to_string(kr_));
  }
  if (!(s.dt > 0)) throw core::Error("Gear integrator: restored state has no time step");
  // Validate everything before changing anything.
  auto get = [&](const std::string& name) -> const std::vector<Vec3>& {
    return s.values(name, n, "Gear integrator");
  };
  for (int j = 0; j < kt_ - 1; ++j) get("translation_" + std::to_string(j + 2));
  for (int j = 0; j < kr_; ++j) get("rotation_" + std::to_string(j + 1));
  for (int j = 0; j < kt_ - 1; ++j) r_[j] = get("translation_" + std::to_string(j + 2));
  for (int j = 0; j < kr_; ++j) w_[j] = get("rotation_" + std::to_string(j + 1));
  n_ = n;
  dt_ = s.dt;
}

}  // namespace tumble::dem
