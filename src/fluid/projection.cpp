/// Pressure Poisson solve and velocity update of the discrete projection (projection.hpp).
#include "fluid/projection.hpp"

#include <cmath>

#include "fem/q1t_assembly.hpp"
#include "linalg/vector_ops.hpp"

namespace tumble::fluid {

Projection::Projection(const fem::FemHierarchy& fem, const solvers::SolverConfig& pressure_solver)
    : fem_(&fem), config_(pressure_solver) {
  const fem::FemLevel& top = fem.finest();
  fem::assemble_divergence(top.structure, bt_);
  build();
  const auto ne = static_cast<std::size_t>(top.mesh().num_elements());
  r_.assign(ne, 0.0);
  q_.assign(ne, 0.0);
  tmp_e_.assign(ne, 0.0);
}

void Projection::build() {
  std::vector<solvers::LevelSystem> levels;
  for (int l = 0; l < fem_->num_levels(); ++l) {
    const fem::FemLevel& lv = fem_->level(l);
    levels.push_back({lv.schur, lv.schur_filter, lv.q0_prolongation});
  }
  solver_ = solvers::build_solver(config_, levels);
  solver_->init_symbolic();
  solver_->init_numeric();
}

void Projection::constraints_changed() { build(); }

void Projection::divergence(const std::array<Vector, 3>& u, Vector& out) const {
  bt_[0].apply(u[0], out);
  bt_[1].apply(u[1], out, 1.0, 1.0);
  bt_[2].apply(u[2], out, 1.0, 1.0);
}

double Projection::divergence_norm(const std::array<Vector, 3>& u) const {
  divergence(u, tmp_e_);
  const auto& vol = fem_->finest().mesh().elem_volume;
  const auto n = static_cast<std::ptrdiff_t>(tmp_e_.size());
#pragma omp parallel for schedule(static) if (n >= fem::kParallelMin)
  for (std::ptrdiff_t e = 0; e < n; ++e) tmp_e_[e] /= std::sqrt(vol[e]);
  return linalg::norm2(tmp_e_);
}

solvers::SolveReport Projection::solve(const std::array<Vector, 3>& u, double k) {
  const fem::FemLevel& top = fem_->finest();
  divergence(u, r_);
  linalg::scale(r_, 1.0 / k);
  if (top.schur_filter) top.schur_filter->filter_rhs(r_);
  return solver_->apply(q_, r_);
}

solvers::SolveReport Projection::solve_schur(const Vector& r, Vector& q) {
  const fem::FemLevel& top = fem_->finest();
  r_.resize(r.size());
  linalg::copy(r, r_);
  if (top.schur_filter) top.schur_filter->filter_rhs(r_);
  return solver_->apply(q, r_);
}

void Projection::update(std::array<Vector, 3>& u, Vector& p, double k) {
  const fem::FemLevel& top = fem_->finest();
  linalg::axpy(1.0, q_, p);
  const auto& ml = top.lumped_mass;
  const auto& mask = top.dirichlet_mask;
  const auto nf = static_cast<std::ptrdiff_t>(ml.size());
  const double* q = q_.data();
  for (int c = 0; c < 3; ++c) {
    // u_c -= k M_L^-1 B_c q row by row (the product's row sum as CsrMatrix::apply forms it).
    const linalg::CsrPattern& pat = top.gradient[c].pattern();
    const std::int64_t* rp = pat.row_ptr.data();
    const linalg::Index* col = pat.col.data();
    const double* v = top.gradient[c].values().data();
    double* uc = u[c].data();
#pragma omp parallel for schedule(static) if (nf >= fem::kParallelMin)
    for (std::ptrdiff_t i = 0; i < nf; ++i) {
      if (mask[i]) continue;
      double s = 0.0;
      for (std::int64_t j = rp[i]; j < rp[i + 1]; ++j) s += v[j] * q[col[j]];
      uc[i] -= k * s / ml[i];
    }
  }
}

}  // namespace tumble::fluid
