/// Steady Navier-Stokes by Picard iteration with FGMRES on the Oseen system (steady_solve.hpp).
#include "fluid/steady_solve.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/error.hpp"
#include "core/timer.hpp"
#include "fluid/element_speed.hpp"
#include "linalg/components.hpp"
#include "linalg/vector_ops.hpp"
#include "solvers/fgmres.hpp"

namespace tumble::fluid {

namespace {

/// The vector operations FGMRES needs, on velocity components and pressure together.
struct OseenSpace {
  static double dot(const OseenVector& a, const OseenVector& b) {
    double s = linalg::dot(a.p, b.p);
    for (int c = 0; c < 3; ++c) s += linalg::dot(a.u[c], b.u[c]);
    return s;
  }
  static void axpy(double a, const OseenVector& x, OseenVector& y) {
    for (int c = 0; c < 3; ++c) linalg::axpy(a, x.u[c], y.u[c]);
    linalg::axpy(a, x.p, y.p);
  }
  static void scale(OseenVector& x, double a) {
    for (int c = 0; c < 3; ++c) linalg::scale(x.u[c], a);
    linalg::scale(x.p, a);
  }
  static void copy(const OseenVector& from, OseenVector& to) {
    for (int c = 0; c < 3; ++c) {
      to.u[c].resize(from.u[c].size());
      linalg::copy(from.u[c], to.u[c]);
    }
    to.p.resize(from.p.size());
    linalg::copy(from.p, to.p);
  }
  static void zero_like(const OseenVector& ref, OseenVector& out) {
    for (int c = 0; c < 3; ++c) out.u[c].assign(ref.u[c].size(), 0.0);
    out.p.assign(ref.p.size(), 0.0);
  }
};

}  // namespace

SteadySolve::SteadySolve(const fem::FemHierarchy& fem, BurgersStep& burgers, Projection& projection,
                         const SteadyControl& control, double nu)
    : fem_(&fem),
      burgers_(&burgers),
      projection_(&projection),
      control_(control),
      nu_(nu),
      alpha_(control.pseudo_dt > 0.0 ? 1.0 / control.pseudo_dt : 0.0) {
  if (!(nu > 0.0)) throw core::Error("SteadySolve: the kinematic viscosity must be positive");
}

double SteadySolve::defect(const std::array<Vector, 3>& u, const Vector& p,
                           const std::array<Vector, 3>* force, OseenVector& d) {
  const fem::FemLevel& top = fem_->finest();
  const linalg::CsrMatrix& a = burgers_->finest_matrix();
  for (int c = 0; c < 3; ++c) {
    Vector& dc = d.u[c];
    dc.resize(u[c].size());
    // d = M f - N(u) u - B p with N(u) u = A u - alpha M u (A has unit rows at the Dirichlet
    // faces, which the filter zeroes).
    a.apply(u[c], dc, -1.0, 0.0);
    if (alpha_ != 0.0) {
      burgers_->apply_mass(u[c], tmp_);
      linalg::axpy(alpha_, tmp_, dc);
    }
    if (force) {
      burgers_->apply_mass((*force)[c], tmp_);
      linalg::axpy(1.0, tmp_, dc);
    }
    top.gradient[c].apply(p, dc, -1.0, 1.0);
    top.dirichlet_filter->filter_def(dc);
  }
  projection_->divergence(u, d.p);
  linalg::scale(d.p, -1.0);
  if (top.schur_filter) top.schur_filter->filter_def(d.p);
  return std::sqrt(OseenSpace::dot(d, d));
}

double SteadySolve::data_defect(const std::array<Vector, 3>& u,
                                const std::array<Vector, 3>* force) {
  const std::vector<std::uint8_t>& mask = fem_->finest().dirichlet_mask;
  for (int c = 0; c < 3; ++c) {
    delta_.u[c].assign(u[c].size(), 0.0);
    for (std::size_t i = 0; i < mask.size(); ++i)
      if (mask[i]) delta_.u[c][i] = u[c][i];
  }
  delta_.p.assign(fem_->finest().mesh().num_elements(), 0.0);
  return defect(delta_.u, delta_.p, force, d_);
}

double SteadySolve::schur_time(const std::array<Vector, 3>& u) const {
  if (control_.schur_dt > 0.0) return control_.schur_dt;
  // The volume-weighted mean over elements of h_T / |u_T| (h_T = cube root of the volume,
  // u_T the face mean), over the elements faster than 1 % of the fastest: the time the flow
  // takes to cross an element, the scale of the convection in A.
  const mesh::MeshLevel& m = fem_->finest().mesh();
  const Index ne = m.num_elements();
  std::vector<double>& speed = speed_;
  speed.resize(static_cast<std::size_t>(ne));
  double vmax = 0.0;
#pragma omp parallel for schedule(static) reduction(max : vmax) if (ne >= fem::kParallelMin)
  for (Index e = 0; e < ne; ++e) {
    speed[static_cast<std::size_t>(e)] = element_speed(m, u, e);
    vmax = std::max(vmax, speed[static_cast<std::size_t>(e)]);
  }
  if (!(vmax > 0.0)) return std::numeric_limits<double>::max();  // at rest: no convection
  double sum = 0.0, vol = 0.0;
  for (Index e = 0; e < ne; ++e) {
    const double v = speed[static_cast<std::size_t>(e)];
    if (!(v > 0.01 * vmax)) continue;
    sum += m.elem_volume[e] * std::cbrt(m.elem_volume[e]) / v;
    vol += m.elem_volume[e];
  }
  return sum / vol;
}

void SteadySolve::apply_oseen(const OseenVector& x, OseenVector& y) {
  const auto t0 = core::now();
  const fem::FemLevel& top = fem_->finest();
  const linalg::CsrMatrix& a = burgers_->finest_matrix();
  for (int c = 0; c < 3; ++c) {
    y.u[c].resize(x.u[c].size());
    a.apply(x.u[c], y.u[c]);
    top.gradient[c].apply(x.p, y.u[c], 1.0, 1.0);
    top.dirichlet_filter->filter_def(y.u[c]);
  }
  y.p.resize(x.p.size());
  projection_->divergence(x.u, y.p);
  if (top.schur_filter) top.schur_filter->filter_def(y.p);
  timings_->assembly += core::seconds_since(t0);
}

void SteadySolve::precondition(const OseenVector& r, OseenVector& z) {
  const fem::FemLevel& top = fem_->finest();
  // dp = -S~^-1 r_p, S~^-1 = nu M_p^-1 + alpha S^-1.
  auto t0 = core::now();
  const std::vector<double>& vol = top.mesh().elem_volume;
  const auto ne = static_cast<std::ptrdiff_t>(r.p.size());
  z.p.resize(r.p.size());
  if (schur_alpha_ > 0.0) {
    const solvers::SolveReport sr = projection_->solve_schur(r.p, z.p);
    schur_ok_ = schur_ok_ && sr.ok();
    linalg::scale(z.p, -schur_alpha_);
  } else {
    linalg::fill(z.p, 0.0);
  }
  double* zp = z.p.data();
  const double* rp = r.p.data();
#pragma omp parallel for schedule(static) if (ne >= fem::kParallelMin)
  for (std::ptrdiff_t e = 0; e < ne; ++e) zp[e] -= nu_ * rp[e] / vol[e];
  if (top.schur_filter) top.schur_filter->filter_cor(z.p);
  timings_->pressure += core::seconds_since(t0);

  // du = A^-1 (r_u - B dp).
  t0 = core::now();
  for (int c = 0; c < 3; ++c) {
    z.u[c].resize(r.u[c].size());
    linalg::copy(r.u[c], z.u[c]);
    top.gradient[c].apply(z.p, z.u[c], -1.0, 1.0);
    top.dirichlet_filter->filter_def(z.u[c]);
  }
  linalg::interleave(3, {&z.u[0], &z.u[1], &z.u[2]}, d3_);
  timings_->assembly += core::seconds_since(t0);
  t0 = core::now();
  solvers::SolveReport mr[3];
  burgers_->solve_components(c3_, d3_, mr);
  for (const auto& m : mr) {
    rep_->momentum_iterations += m.iterations;
    rep_->momentum_ok = rep_->momentum_ok && m.ok();
  }
  timings_->momentum += core::seconds_since(t0);
  linalg::deinterleave(3, c3_, {&z.u[0], &z.u[1], &z.u[2]});
}

void SteadySolve::solve(std::array<Vector, 3>& u, Vector& p, const std::array<Vector, 3>* force,
                        SubStepReport& rep, FluidTimings& timings) {
  rep_ = &rep;
  timings_ = &timings;
  rep.nonlinear_iterations = 0;
  rep.nonlinear_converged = false;
  rep.momentum_iterations = 0;
  rep.momentum_ok = true;
  rep.pressure = solvers::SolveReport{};
  rep.pressure.status = solvers::SolveStatus::converged;
  schur_ok_ = true;
  solvers::StopCriteria crit;
  crit.rel_tol = control_.linear_rel_tol;
  crit.abs_tol = 0.0;
  crit.max_iter = control_.linear_max_iter;
  crit.stagnation_window = control_.linear_max_iter + 1;  // GMRES residuals do not rise
  solvers::ConvergenceMonitor mon;
  mon.set_criteria(crit);
  // Inside the preconditioner: momentum_cycles fixed cycles for A^-1 and schur_iterations
  // fixed iterations of the pressure solver for S^-1 (0: the solvers as configured).
  const solvers::FixedStepsScope fixed_a(burgers_->momentum_solver(), control_.momentum_cycles);
  const solvers::FixedStepsScope fixed_s(projection_->solver(), control_.schur_iterations);
  double scale = 0.0;  // the defect the tolerance is relative to
  for (int it = 0;; ++it) {
    auto t0 = core::now();
    burgers_->assemble_oseen(u, alpha_);
    if (it == 0) scale = data_defect(u, force);
    schur_alpha_ = alpha_ + 1.0 / schur_time(u);
    const double norm = defect(u, p, force, d_);
    timings.assembly += core::seconds_since(t0);
    if (it == 0) {
      rep.nonlinear_initial = norm;
      scale = std::max(scale, norm);
    }
    rep.nonlinear_final = norm;
    if (!std::isfinite(norm)) break;
    if (norm <= control_.rel_tol * scale || norm <= control_.abs_tol) {
      rep.nonlinear_converged = true;
      break;
    }
    if (it == control_.max_iter) break;
    t0 = core::now();
    const double before = timings.assembly + timings.momentum + timings.pressure;
    const solvers::SolveReport lr = solvers::fgmres<OseenSpace>(
        [this](const OseenVector& x, OseenVector& y) { apply_oseen(x, y); },
        [this](const OseenVector& r, OseenVector& z) { precondition(r, z); }, d_, delta_, mon,
        control_.restart, basis_, precond_);
    const double inner = timings.assembly + timings.momentum + timings.pressure - before;
    timings.update += core::seconds_since(t0) - inner;
    rep.pressure.iterations += lr.iterations;
    rep.pressure.final_residual = lr.final_residual;
    if (it == 0) rep.pressure.initial_residual = lr.initial_residual;
    if (!lr.ok()) rep.pressure.status = lr.status;
    ++rep.nonlinear_iterations;
    if (lr.status == solvers::SolveStatus::diverged) break;
    for (int c = 0; c < 3; ++c) linalg::axpy(1.0, delta_.u[c], u[c]);
    linalg::axpy(1.0, delta_.p, p);
  }
  if (!schur_ok_ && rep.pressure.ok()) rep.pressure.status = solvers::SolveStatus::max_iterations;
  rep.divergence = projection_->divergence_norm(u);
}

}  // namespace tumble::fluid
