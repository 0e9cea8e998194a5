/// Burgers step: right-hand side, level matrices and the defect correction (burgers_step.hpp).
#include "fluid/burgers_step.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/timer.hpp"
#include "fem/convection.hpp"
#include "fem/q1t_assembly.hpp"
#include "linalg/components.hpp"
#include "linalg/vector_ops.hpp"

namespace tumble::fluid {

BurgersStep::BurgersStep(const mesh::MeshHierarchy& mesh, const fem::FemHierarchy& fem,
                         const FluidSetup& setup)
    : mesh_(&mesh),
      fem_(&fem),
      conv_(setup.convection),
      convection_(setup.convection_enabled),
      lumped_(setup.lumped_mass),
      control_(setup.nonlinear),
      conv_u_(mesh),
      zero_u_(std::make_unique<LevelVelocity>(mesh)) {
  conv_.viscosity = setup.viscosity / setup.density;
  // The flux term of the skew-symmetric convection lives on the do-nothing outflow parts.
  conv_.flux_parts.clear();
  for (const VelocityBoundary& b : setup.boundaries)
    if (b.kind == VelocityBoundary::Kind::outflow) conv_.flux_parts.push_back(b.part);
  if (!convection_) conv_.kind = fem::ConvectionOptions::Stabilisation::none;
  zero_u_->set_zero();
  const int nl = fem.num_levels();
  const fem::FemLevel& top = fem.finest();
  if (!lumped_) fem::assemble_mass(top.structure, mass_);
  if (lumped_ && top.lumped_mass.empty())
    throw core::Error("BurgersStep: the FemHierarchy has no lumped mass");

  // Matrices (patterns once), assembled as M + N(0) so that the solvers can be set up.
  std::vector<solvers::LevelSystem> levels;
  for (int l = 0; l < nl; ++l) {
    a_.push_back(std::make_shared<linalg::CsrMatrix>());
    assemble(l, zero_u_->pointers(l), 1.0, 1.0, *a_.back());
    fem.level(l).dirichlet_filter->filter_mat(*a_.back());
    levels.push_back({a_.back(), fem.level(l).dirichlet_filter, fem.level(l).q1t_prolongation});
  }
  a_beta_.assign(static_cast<std::size_t>(nl), std::nan(""));
  solver_ = solvers::build_solver(setup.momentum_solver, levels);
  solver_->init_symbolic();
  const auto nf = static_cast<std::size_t>(top.mesh().num_faces());
  d_.assign(3 * nf, 0.0);
  c_.assign(3 * nf, 0.0);
  if (!lumped_) tmp_.assign(nf, 0.0);
  if (convection_) zero_u_.reset();  // 3 vectors on every level, no longer needed
}

void BurgersStep::assemble(int l, const std::array<const Vector*, 3>& conv, double alpha,
                           double beta, linalg::CsrMatrix& a) const {
  fem::BurgersCoefficients bc;
  bc.alpha = alpha;
  bc.beta = beta;
  bc.lumped_mass = lumped_;
  fem::assemble_burgers_matrix(fem_->level(l).structure, conv, conv_, bc, a);
}

void BurgersStep::assemble_system(int l, double implicit_k) {
  const auto conv = convection_ ? conv_u_.pointers(l) : zero_u_->pointers(l);
  assemble(l, conv, 1.0, implicit_k, *a_[static_cast<std::size_t>(l)]);
  fem_->level(l).dirichlet_filter->filter_mat(*a_[static_cast<std::size_t>(l)]);
  a_beta_[static_cast<std::size_t>(l)] = implicit_k;
  numeric_ready_ = false;
}

void BurgersStep::assemble_oseen(const std::array<Vector, 3>& w, double alpha) {
  const int nl = fem_->num_levels();
  if (convection_) conv_u_.update(w);
  for (int l = 0; l < nl; ++l) {
    const auto conv = convection_ ? conv_u_.pointers(l) : zero_u_->pointers(l);
    linalg::CsrMatrix& a = *a_[static_cast<std::size_t>(l)];
    assemble(l, conv, alpha, 1.0, a);
    fem_->level(l).dirichlet_filter->filter_mat(a);
    a_beta_[static_cast<std::size_t>(l)] = std::nan("");  // not a time step's matrix
  }
  numeric_ready_ = false;
}

void BurgersStep::solve_components(Vector& c, Vector& d, solvers::SolveReport* reports) {
  if (!numeric_ready_) {  // ILU factors, coarse LU
    solver_->init_numeric();
    numeric_ready_ = true;
  }
  solver_->apply_multi(3, c, d, reports);
}

void BurgersStep::apply_mass(const Vector& x, Vector& y) const {
  if (!lumped_) {
    mass_.apply(x, y);
    return;
  }
  const Vector& ml = fem_->finest().lumped_mass;
  y.resize(x.size());
  const auto n = static_cast<std::ptrdiff_t>(x.size());
#pragma omp parallel for schedule(static) if (n >= fem::kParallelMin)
  for (std::ptrdiff_t i = 0; i < n; ++i) y[i] = ml[i] * x[i];
}

void BurgersStep::explicit_rhs(const std::array<Vector, 3>& u_old, double explicit_k,
                               std::array<Vector, 3>& rhs) const {
  if (explicit_k == 0.0) {
    for (int c = 0; c < 3; ++c) apply_mass(u_old[c], rhs[c]);
    return;
  }
  // Element by element, no matrix (fem::apply_burgers_operator).
  fem::BurgersCoefficients bc;
  bc.alpha = 1.0;
  bc.beta = -explicit_k;
  bc.lumped_mass = lumped_;
  apply(u_old, bc, u_old, rhs);
}

void BurgersStep::apply(const std::array<Vector, 3>& conv, const fem::BurgersCoefficients& bc,
                        const std::array<Vector, 3>& x, std::array<Vector, 3>& y) const {
  const int top = fem_->num_levels() - 1;
  const std::array<const Vector*, 3> w =
      convection_ ? std::array<const Vector*, 3>{&conv[0], &conv[1], &conv[2]}
                  : zero_u_->pointers(top);
  fem::apply_burgers_operator(fem_->level(top).structure, w, conv_, bc, {&x[0], &x[1], &x[2]},
                              {&y[0], &y[1], &y[2]});
}

void BurgersStep::add_mass_times(const std::array<Vector, 3>& f, double w,
                                 std::array<Vector, 3>& rhs) {
  if (!lumped_) {
    for (int c = 0; c < 3; ++c) {
      apply_mass(f[c], tmp_);
      linalg::axpy(w, tmp_, rhs[c]);
    }
    return;
  }
  const Vector& ml = fem_->finest().lumped_mass;
  const auto n = static_cast<std::ptrdiff_t>(ml.size());
  for (int c = 0; c < 3; ++c) {
    const double* fc = f[c].data();
    double* rc = rhs[c].data();
#pragma omp parallel for schedule(static) if (n >= fem::kParallelMin)
    for (std::ptrdiff_t i = 0; i < n; ++i) rc[i] += w * (ml[i] * fc[i]);
  }
}

void BurgersStep::apply_operator(const std::array<Vector, 3>& u, std::array<Vector, 3>& y) const {
  fem::BurgersCoefficients bc;
  bc.alpha = 0.0;
  bc.beta = 1.0;
  bc.lumped_mass = lumped_;
  apply(u, bc, u, y);
}

double BurgersStep::defect(const std::array<Vector, 3>& u, const std::array<Vector, 3>& rhs) {
  const linalg::CsrMatrix& a = *a_.back();
  const linalg::Filter& filter = *fem_->finest().dirichlet_filter;
  linalg::interleave(3, {&rhs[0], &rhs[1], &rhs[2]}, d_);
  linalg::interleave(3, {&u[0], &u[1], &u[2]}, c_);  // c_ is free until correct()
  a.apply_multi(3, c_, d_, -1.0, 1.0);
  filter.filter_def_multi(3, d_);
  double n[3];
  linalg::component_norms(3, d_, n);
  return std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

bool BurgersStep::correct(std::array<Vector, 3>& u, double damping, SubStepReport& rep,
                          double& final_sq) {
  // The three components in one solve (the numeric set-up first if needed): the momentum
  // multigrid reads each matrix once for all of them, and each component gets the correction
  // of a solve on its own.
  solvers::SolveReport r[3];
  solve_components(c_, d_, r);
  bool diverged = false;
  for (int c = 0; c < 3; ++c) {
    rep.momentum_iterations += r[c].iterations;
    rep.momentum_ok = rep.momentum_ok && r[c].ok();
    final_sq += r[c].final_residual * r[c].final_residual;
    diverged = diverged || r[c].status == solvers::SolveStatus::diverged;
  }
  // A diverged solve (NaN, or a defect grown by divergence_factor) gives no usable
  // correction: keep u finite, stop and report the failure.
  if (diverged) return false;
  linalg::axpy_deinterleaved(3, damping, c_, {&u[0], &u[1], &u[2]});
  return true;
}

void BurgersStep::solve(std::array<Vector, 3>& u, const std::array<Vector, 3>& rhs,
                        double implicit_k, SubStepReport& rep, FluidTimings& timings) {
  const int top = fem_->num_levels() - 1;
  rep.nonlinear_iterations = 0;
  rep.nonlinear_converged = false;
  rep.momentum_iterations = 0;
  rep.momentum_ok = true;
  if (convection_) conv_u_.update(u);  // finest level: u itself (the current iterate)
  for (int it = 0;; ++it) {
    // Finest-level matrix and the defect d = rhs - A(u) u (zero at Dirichlet rows).
    auto t0 = core::now();
    if (must_assemble(top, implicit_k)) assemble_system(top, implicit_k);
    const double norm = defect(u, rhs);
    if (it == 0) rep.nonlinear_initial = norm;
    rep.nonlinear_final = norm;
    if (!std::isfinite(norm)) {
      timings.assembly += core::seconds_since(t0);
      break;
    }
    if (it >= control_.min_iter &&
        (norm <= control_.rel_tol * rep.nonlinear_initial || norm <= control_.abs_tol)) {
      rep.nonlinear_converged = true;
      timings.assembly += core::seconds_since(t0);
      break;
    }
    if (it == control_.max_iter) {
      timings.assembly += core::seconds_since(t0);
      break;
    }
    // Coarse levels with the restricted velocity, then the multigrid's numeric set-up (ILU
    // factors, coarse LU; timed as part of the momentum solve).
    if (!numeric_ready_) {
      if (convection_) conv_u_.update(u);
      for (int l = 0; l < top; ++l)
        if (must_assemble(l, implicit_k)) assemble_system(l, implicit_k);
    }
    timings.assembly += core::seconds_since(t0);

    t0 = core::now();
    double final_sq = 0.0;
    const bool ok = correct(u, control_.damping, rep, final_sq);
    ++rep.nonlinear_iterations;
    timings.momentum += core::seconds_since(t0);
    if (!ok) break;
  }
}

void BurgersStep::solve_linear(std::array<Vector, 3>& u, const std::array<Vector, 3>& rhs,
                               const std::array<Vector, 3>& w, double implicit_k,
                               SubStepReport& rep, FluidTimings& timings) {
  rep.nonlinear_iterations = 1;
  rep.momentum_iterations = 0;
  rep.momentum_ok = true;
  auto t0 = core::now();
  if (convection_) conv_u_.update(w);
  for (int l = 0; l < fem_->num_levels(); ++l)
    if (must_assemble(l, implicit_k)) assemble_system(l, implicit_k);
  rep.nonlinear_initial = defect(u, rhs);
  timings.assembly += core::seconds_since(t0);
  if (!std::isfinite(rep.nonlinear_initial)) {
    rep.nonlinear_final = rep.nonlinear_initial;
    rep.nonlinear_converged = false;
    return;
  }
  t0 = core::now();
  double final_sq = 0.0;
  const bool ok = correct(u, 1.0, rep, final_sq);
  rep.nonlinear_final = std::sqrt(final_sq);  // a diverged component's residual included
  rep.nonlinear_converged = ok && rep.momentum_ok;
  timings.momentum += core::seconds_since(t0);
}

}  // namespace tumble::fluid
