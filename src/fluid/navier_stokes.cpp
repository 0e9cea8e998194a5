/// The Navier-Stokes solver (navier_stokes.hpp): set-up, the macro step (step(), the whole
/// scheme in one place), state access, diagnostics and the momentum residual.
#include "fluid/navier_stokes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/timer.hpp"
#include "fem/burgers_element.hpp"
#include "fluid/burgers_step.hpp"
#include "fluid/dirichlet_data.hpp"
#include "fluid/element_speed.hpp"
#include "fluid/projection.hpp"
#include "fluid/steady_solve.hpp"
#include "linalg/vector_ops.hpp"

namespace tumble::fluid {

namespace {

std::shared_ptr<const solvers::SolverConfig> fixed_child(solvers::SolverType type,
                                                         const std::string& path) {
  auto c = std::make_shared<solvers::SolverConfig>();
  c->type = type;
  c->key_path = path;
  c->fixed_steps = type != solvers::SolverType::umfpack;
  c->steps = 1;
  return c;
}

/// A V(2,2) multigrid at `path` with one step of `smoother` and the direct coarse solve.
solvers::SolverConfig multigrid_v22(const std::string& path, solvers::SolverType smoother) {
  solvers::SolverConfig c;
  c.type = solvers::SolverType::multigrid;
  c.key_path = path;
  c.cycle = solvers::CycleType::V;
  c.pre_steps = 2;
  c.post_steps = 2;
  c.smoother = fixed_child(smoother, path + ".smoother");
  c.coarse = fixed_child(solvers::SolverType::umfpack, path + ".coarse");
  return c;
}

void check_setup(const FluidSetup& s) {
  if (!(s.density > 0.0) || !std::isfinite(s.density))
    throw core::Error("NavierStokes: the density must be positive");
  if (!(s.viscosity > 0.0) || !std::isfinite(s.viscosity))
    throw core::Error("NavierStokes: the viscosity must be positive");
  const NonlinearControl& n = s.nonlinear;
  if (!(n.rel_tol >= 0.0) || !(n.abs_tol >= 0.0) || (n.rel_tol == 0.0 && n.abs_tol == 0.0))
    throw core::Error("NavierStokes: nonlinear tolerances must be >= 0 and not both 0");
  if (n.max_iter < 1 || n.min_iter < 0 || n.min_iter > n.max_iter)
    throw core::Error(
        "NavierStokes: nonlinear iteration limits need 0 <= min_iter <= max_iter, "
        "max_iter >= 1");
  if (!(n.damping > 0.0) || !(n.damping <= 2.0))
    throw core::Error("NavierStokes: nonlinear damping must lie in (0, 2]");
}

}  // namespace

solvers::SolverConfig default_momentum_solver() {
  solvers::SolverConfig c = multigrid_v22("fluid.momentum.solver", solvers::SolverType::ilu0);
  c.stop.rel_tol = 1e-3;
  c.stop.max_iter = 25;
  return c;
}

solvers::SolverConfig default_pressure_solver() {
  solvers::SolverConfig c;
  c.type = solvers::SolverType::cg;
  c.key_path = "fluid.pressure.solver";
  c.stop.rel_tol = 1e-10;
  c.stop.max_iter = 100;
  auto mg = std::make_shared<solvers::SolverConfig>(
      multigrid_v22(c.key_path + ".preconditioner", solvers::SolverType::ssor));
  mg->fixed_steps = true;
  mg->steps = 1;
  c.preconditioner = mg;
  return c;
}

bool StepReport::ok() const {
  return std::all_of(sub_steps.begin(), sub_steps.end(), [](const SubStepReport& s) {
    return s.nonlinear_converged && s.momentum_ok && s.pressure.ok();
  });
}
int StepReport::nonlinear_iterations() const {
  int n = 0;
  for (const auto& s : sub_steps) n += s.nonlinear_iterations;
  return n;
}
int StepReport::momentum_iterations() const {
  int n = 0;
  for (const auto& s : sub_steps) n += s.momentum_iterations;
  return n;
}
int StepReport::pressure_iterations() const {
  int n = 0;
  for (const auto& s : sub_steps) n += s.pressure.iterations;
  return n;
}
double StepReport::max_divergence() const {
  double d = 0.0;
  for (const auto& s : sub_steps) d = std::max(d, s.divergence);
  return d;
}

struct NavierStokes::Impl {
  Impl(const mesh::MeshHierarchy& m, FluidSetup s);

  FluidSetup setup;
  const mesh::MeshHierarchy* mesh;
  DirichletData bc;
  fem::FemHierarchy fem;
  BurgersStep burgers;
  Projection projection;
  std::vector<SubStep> scheme;
  std::unique_ptr<SteadySolve> steady;  ///< TimeScheme::steady only

  // State (finest level): velocity, kinematic pressure, time; the start of the last step.
  std::array<Vector, 3> u;
  Vector p;
  double t = 0.0;
  std::array<Vector, 3> u_prev;
  double last_dt = 0.0;  ///< 0: no step yet
  long steps = 0;        ///< macro steps done
  FluidTimings timings;

  // Extra Dirichlet faces of the finest level (set_constraints) and their values.
  std::vector<mesh::Index> extra_faces;
  std::array<std::vector<double>, 3> extra_values;
  void impose_constraints(std::array<Vector, 3>& v);

  // Linearisation::extrapolated: the convecting velocity of the current sub-step.
  std::array<Vector, 3> u_conv;
  /// u_conv = u + r (u - older) (older null: u), r = (t_new - t) / (t - t_older); sub_step()
  /// then imposes the boundary data and constraints of t_new on it.
  void extrapolate(const std::array<Vector, 3>* older, double r);

  // Work: right-hand side, Q1~ interpolants of the body force at f_time[0], f_time[1].
  std::array<Vector, 3> rhs;
  std::array<std::array<Vector, 3>, 2> f;
  std::array<double, 2> f_time{std::nan(""), std::nan("")};

  const std::array<Vector, 3>& force_at(double time, int slot);
  /// `t_new`: the sub-step's end time (the running time plus its fraction of dt, or the run
  /// clock's time for the last sub-step).
  void sub_step(const SubStep& s, double dt, double t_new, SubStepReport& rep);
};

namespace {

FluidSetup defaulted(FluidSetup s) {
  check_setup(s);
  if (s.momentum_solver.key_path.empty()) s.momentum_solver = default_momentum_solver();
  if (s.pressure_solver.key_path.empty()) s.pressure_solver = default_pressure_solver();
  return s;
}

fem::FemHierarchyOptions fem_options(const DirichletData& bc) {
  fem::FemHierarchyOptions o;
  o.dirichlet_parts = bc.dirichlet_parts();
  o.laplacian = false;  // the Burgers matrices include nu L
  o.mass = false;       // consistent M only on the finest level (BurgersStep)
  o.pressure = true;
  o.velocity_transfer = true;
  return o;
}

}  // namespace

NavierStokes::Impl::Impl(const mesh::MeshHierarchy& m, FluidSetup s)
    : setup(defaulted(std::move(s))),
      mesh(&m),
      bc(m.finest(), setup.boundaries),
      fem(m, fem_options(bc)),
      burgers(m, fem, setup),
      projection(fem, setup.pressure_solver),
      scheme(sub_steps(setup.scheme)) {
  if (setup.scheme == TimeScheme::steady)
    steady = std::make_unique<SteadySolve>(fem, burgers, projection, setup.steady,
                                           setup.viscosity / setup.density);
  const auto nf = static_cast<std::size_t>(m.finest().num_faces());
  for (int c = 0; c < 3; ++c) {
    u[c].assign(nf, 0.0);
    rhs[c].assign(nf, 0.0);
    if (setup.nonlinear.method == Linearisation::extrapolated) u_conv[c].assign(nf, 0.0);
  }
  p.assign(static_cast<std::size_t>(m.finest().num_elements()), 0.0);
  bc.bind(fem.finest().dirichlet_faces, 0.0);
  bc.impose(u);
}

void NavierStokes::Impl::impose_constraints(std::array<Vector, 3>& v) {
  for (int c = 0; c < 3; ++c) {
    const std::vector<double>& values = extra_values[static_cast<std::size_t>(c)];
    double* vc = v[static_cast<std::size_t>(c)].data();
    for (std::size_t k = 0; k < extra_faces.size(); ++k) vc[extra_faces[k]] = values[k];
  }
}

void NavierStokes::Impl::extrapolate(const std::array<Vector, 3>* older, double r) {
  for (int c = 0; c < 3; ++c) {
    if (older == nullptr) {
      linalg::copy(u[c], u_conv[c]);
      continue;
    }
    const auto n = static_cast<std::ptrdiff_t>(u[c].size());
    const double* uc = u[c].data();
    const double* oc = (*older)[c].data();
    double* wc = u_conv[c].data();
#pragma omp parallel for schedule(static) if (n >= fem::kParallelMin)
    for (std::ptrdiff_t i = 0; i < n; ++i) wc[i] = uc[i] + r * (uc[i] - oc[i]);
  }
}

const std::array<Vector, 3>& NavierStokes::Impl::force_at(double time, int slot) {
  for (int k = 0; k < 2; ++k)
    if (f_time[k] == time) return f[k];
  f[slot] = interpolate_velocity(mesh->finest(), setup.body_force, time);
  f_time[slot] = time;
  return f[slot];
}

/// One sub-step (time_scheme.hpp): Burgers step, pressure Poisson, update.
void NavierStokes::Impl::sub_step(const SubStep& s, double dt, double t_new, SubStepReport& rep) {
  const double k = s.fraction * dt, k_impl = s.implicit_weight * dt;
  const double k_expl = s.explicit_weight * dt;
  const double t_old = t;
  const fem::FemLevel& top = fem.finest();

  // Right-hand side [M - k_expl N(u_old)] u_old + M (k_impl f_new + k_expl f_old) - k B p^n.
  auto t0 = core::now();
  burgers.explicit_rhs(u, k_expl, rhs);
  if (setup.body_force) {
    if (k_expl != 0.0) burgers.add_mass_times(force_at(t_old, 0), k_expl, rhs);
    burgers.add_mass_times(force_at(t_new, 1), k_impl, rhs);
  }
  for (int c = 0; c < 3; ++c) top.gradient[c].apply(p, rhs[c], -k, 1.0);
  timings.assembly += core::seconds_since(t0);

  // Boundary data at the new time, imposed on the initial guess u_old (and on the
  // extrapolated convecting velocity, step()).
  t0 = core::now();
  bc.update(t_new);
  bc.impose(u);
  impose_constraints(u);
  const bool linear = setup.nonlinear.method == Linearisation::extrapolated;
  if (linear) {
    bc.impose(u_conv);
    impose_constraints(u_conv);
  }
  timings.update += core::seconds_since(t0);

  // 1. Burgers step (defect correction or one linear solve, multigrid per component).
  if (linear)
    burgers.solve_linear(u, rhs, u_conv, k_impl, rep, timings);
  else
    burgers.solve(u, rhs, k_impl, rep, timings);

  // 2. Pressure Poisson, 3. update of u and p.
  t0 = core::now();
  rep.pressure = projection.solve(u, k);
  timings.pressure += core::seconds_since(t0);
  t0 = core::now();
  projection.update(u, p, k);
  t = t_new;
  rep.time = t;
  rep.divergence = projection.divergence_norm(u);
  timings.update += core::seconds_since(t0);
}

NavierStokes::NavierStokes(const mesh::MeshHierarchy& mesh, FluidSetup setup)
    : impl_(std::make_unique<Impl>(mesh, std::move(setup))) {}

NavierStokes::~NavierStokes() = default;

void NavierStokes::set_initial(const VelocityField& u0, double t0) {
  Impl& s = *impl_;
  if (u0)
    s.u = interpolate_velocity(s.mesh->finest(), u0, t0);
  else
    for (auto& c : s.u) linalg::fill(c, 0.0);
  s.t = t0;
  s.bc.update(t0);
  s.bc.impose(s.u);
  linalg::fill(s.p, 0.0);
  s.last_dt = 0.0;
  s.steps = 0;
}

void NavierStokes::set_state(const std::array<Vector, 3>& u, const Vector& kinematic_pressure,
                             double t) {
  Impl& s = *impl_;
  const auto nf = s.u[0].size();
  if (u[0].size() != nf || u[1].size() != nf || u[2].size() != nf ||
      kinematic_pressure.size() != s.p.size())
    throw core::Error("NavierStokes::set_state: vector sizes do not match the finest level");
  s.u = u;
  s.p = kinematic_pressure;
  s.t = t;
  s.bc.update(t);
  s.bc.impose(s.u);
  s.last_dt = 0.0;
  s.steps = 0;
}

StepReport NavierStokes::step(double dt, std::optional<double> t_end) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw core::Error("NavierStokes::step: the time step must be positive");
  Impl& s = *impl_;
  if (t_end && !(std::abs(*t_end - (s.t + dt)) <= std::max(1e-9 * dt, 1e-12 * std::abs(*t_end))))
    throw core::Error(
        fmt::format("NavierStokes::step: the end time {} s is not the start time "
                    "{} s plus the step {} s",
                    *t_end, s.t, dt));
  StepReport rep;
  rep.dt = dt;
  if (s.steady) {
    // The steady equations for the data at the step's end; no time derivative remains, so
    // the state has no previous velocity (last_dt stays 0: momentum_residual() without a
    // time term).
    const double t_new = t_end ? *t_end : s.t + dt;
    rep.sub_steps.emplace_back();
    SubStepReport& sr = rep.sub_steps.back();
    const auto t0 = core::now();
    s.bc.update(t_new);
    s.bc.impose(s.u);
    s.impose_constraints(s.u);
    s.timings.update += core::seconds_since(t0);
    s.steady->solve(s.u, s.p, s.setup.body_force ? &s.force_at(t_new, 1) : nullptr, sr, s.timings);
    s.t = t_new;
    sr.time = s.t;
    s.last_dt = 0.0;
    ++s.steps;
    rep.time = s.t;
    return rep;
  }
  const bool linear = s.setup.nonlinear.method == Linearisation::extrapolated;
  const double t_start = s.t;
  if (!linear) {
    for (int c = 0; c < 3; ++c) linalg::copy(s.u[c], s.u_prev[c]);
  }
  for (std::size_t i = 0; i < s.scheme.size(); ++i) {
    const SubStep& sub = s.scheme[i];
    const bool last = i + 1 == s.scheme.size();
    const double t_new = last && t_end ? *t_end : s.t + sub.fraction * dt;
    if (linear && i == 0) {
      // From the previous macro step's start (u_prev until it becomes this step's start).
      const double r = s.last_dt > 0.0 ? (t_new - s.t) / s.last_dt : 0.0;
      s.extrapolate(s.last_dt > 0.0 ? &s.u_prev : nullptr, r);
      for (int c = 0; c < 3; ++c) linalg::copy(s.u[c], s.u_prev[c]);
    } else if (linear) {
      s.extrapolate(&s.u_prev, (t_new - s.t) / (s.t - t_start));  // from this step's start
    }
    rep.sub_steps.emplace_back();
    s.sub_step(sub, dt, t_new, rep.sub_steps.back());
  }
  s.last_dt = dt;
  ++s.steps;
  rep.time = s.t;
  return rep;
}

double NavierStokes::time() const { return impl_->t; }
const std::array<Vector, 3>& NavierStokes::velocity() const { return impl_->u; }
const Vector& NavierStokes::kinematic_pressure() const { return impl_->p; }

Vector NavierStokes::pressure() const {
  Vector out = impl_->p;
  linalg::scale(out, impl_->setup.density);
  return out;
}

Vector NavierStokes::divergence() const {
  Vector out(impl_->p.size());
  impl_->projection.divergence(impl_->u, out);
  return out;
}

double NavierStokes::kinetic_energy() const {
  const Impl& s = *impl_;
  const Vector& ml = s.fem.finest().lumped_mass;
  Vector w(ml.size());
  double e = 0.0;
  for (int c = 0; c < 3; ++c) {
    const auto n = static_cast<std::ptrdiff_t>(ml.size());
    const double* uc = s.u[c].data();
#pragma omp parallel for schedule(static) if (n >= fem::kParallelMin)
    for (std::ptrdiff_t i = 0; i < n; ++i) w[i] = ml[i] * uc[i];
    e += linalg::dot(w, s.u[c]);
  }
  return 0.5 * s.setup.density * e;
}

double NavierStokes::cfl_time_step(double cfl) const {
  const Impl& s = *impl_;
  const mesh::MeshLevel& m = s.mesh->finest();
  const Index ne = m.num_elements();
  double ratio = std::numeric_limits<double>::infinity();  // min h_T / |u_T|
#pragma omp parallel for schedule(static) reduction(min : ratio) if (ne >= fem::kParallelMin)
  for (Index e = 0; e < ne; ++e) {
    const double speed = element_speed(m, s.u, e);
    if (speed > 0.0) ratio = std::min(ratio, std::cbrt(m.elem_volume[e]) / speed);
  }
  return cfl * ratio;
}

std::array<Vector, 3> NavierStokes::momentum_residual() const {
  const Impl& s = *impl_;
  const fem::FemLevel& top = s.fem.finest();
  std::array<Vector, 3> r;
  s.burgers.apply_operator(s.u, r);  // N(u) u
  Vector w(s.u[0].size()), mw(s.u[0].size());
  std::array<Vector, 3> f;
  if (s.setup.body_force) f = interpolate_velocity(s.mesh->finest(), s.setup.body_force, s.t);
  for (int c = 0; c < 3; ++c) {
    top.gradient[c].apply(s.p, w);
    linalg::axpy(1.0, w, r[c]);  // + B p
    if (s.last_dt > 0.0) {       // + M (u - u_prev) / dt
      linalg::copy(s.u[c], w);
      linalg::axpy(-1.0, s.u_prev[c], w);
      s.burgers.apply_mass(w, mw);
      linalg::axpy(1.0 / s.last_dt, mw, r[c]);
    }
    if (s.setup.body_force) {  // - M f
      s.burgers.apply_mass(f[c], mw);
      linalg::axpy(-1.0, mw, r[c]);
    }
  }
  return r;
}

void NavierStokes::element_momentum_residual(std::span<const Index> elements,
                                             std::vector<ElementRows>& out) const {
  const Impl& s = *impl_;
  const fem::FemLevel& top = s.fem.finest();
  const mesh::MeshLevel& m = s.mesh->finest();
  const BurgersStep& b = s.burgers;
  const fem::ConvectionOptions& opt = b.convection_options();
  const Index ne = m.num_elements();
  for (const Index e : elements)
    if (e < 0 || e >= ne)
      throw core::Error("NavierStokes::element_momentum_residual: element " + std::to_string(e) +
                        " out of range");
  // The terms of momentum_residual(): N(u) u (apply_operator: alpha 0, beta 1), M x
  // (apply_mass), B p, the mass form of the body force.
  Vector zero;
  std::array<const Vector*, 3> conv{&s.u[0], &s.u[1], &s.u[2]};
  if (!b.convection()) {
    zero.assign(s.u[0].size(), 0.0);
    conv = {&zero, &zero, &zero};
  }
  fem::BurgersCoefficients nc;
  nc.alpha = 0.0;
  nc.beta = 1.0;
  nc.lumped_mass = b.lumped_mass();
  const fem::BurgersElementMatrices n_op(top.structure, conv, opt,
                                         fem::BurgersElementMatrices::burgers(opt, nc));
  fem::BurgersElementMatrices::Weights mw;
  mw.mass = 1.0;
  mw.lumped = b.lumped_mass();
  const fem::BurgersElementMatrices m_op(top.structure, conv, opt, mw);
  std::array<Vector, 3> f;
  if (s.setup.body_force) f = interpolate_velocity(m, s.setup.body_force, s.t);
  const bool time_term = s.last_dt > 0.0;
  const double inv_dt = time_term ? 1.0 / s.last_dt : 0.0;

  out.resize(elements.size());
  const auto count = static_cast<std::ptrdiff_t>(elements.size());
  bool degenerate = false;
#pragma omp parallel if (count >= 64)
  {
    fem::BurgersKernel kn(n_op.n_general()), km(m_op.n_general());
    fem::Pad6 an, am;
#pragma omp for schedule(static)
    for (std::ptrdiff_t k = 0; k < count; ++k) {
      const Index e = elements[static_cast<std::size_t>(k)];
      if (!n_op.element(kn, e, an) || !m_op.element(km, e, am)) {
#pragma omp atomic write
        degenerate = true;
        continue;
      }
      const auto& faces = m.elem_faces[e];
      ElementRows& r = out[static_cast<std::size_t>(k)];
      for (int c = 0; c < 3; ++c) {
        const Vector& u = s.u[c];
        // B's entry of (face i, element e): rows are faces, columns elements.
        const linalg::CsrPattern& bp = top.gradient[c].pattern();
        const std::vector<double>& bv = top.gradient[c].values();
        for (int i = 0; i < 6; ++i) {
          double v = 0.0;
          for (int j = 0; j < 6; ++j) {
            const Index fj = faces[j];
            v += an.m[i][j] * u[fj];
            if (time_term) v += inv_dt * am.m[i][j] * (u[fj] - s.u_prev[c][fj]);
            if (s.setup.body_force) v -= am.m[i][j] * f[c][fj];
          }
          const Index fi = faces[i];
          for (auto q = bp.row_ptr[fi]; q < bp.row_ptr[fi + 1]; ++q)
            if (bp.col[static_cast<std::size_t>(q)] == e)
              v += bv[static_cast<std::size_t>(q)] * s.p[e];
          r[c][i] = v;
        }
      }
    }
  }
  if (degenerate)
    throw core::Error("NavierStokes::element_momentum_residual: a degenerate element");
}

long NavierStokes::step_count() const { return impl_->steps; }
double NavierStokes::last_step_size() const { return impl_->last_dt; }

FluidState NavierStokes::save_state() const {
  const Impl& s = *impl_;
  FluidState out;
  out.time = s.t;
  out.steps = s.steps;
  out.last_dt = s.last_dt;
  out.velocity = s.u;
  out.kinematic_pressure = s.p;
  if (s.last_dt > 0.0) out.previous_velocity = s.u_prev;
  return out;
}

void NavierStokes::restore_state(const FluidState& state) {
  Impl& s = *impl_;
  const auto nf = s.u[0].size();
  for (int c = 0; c < 3; ++c)
    if (state.velocity[c].size() != nf)
      throw core::Error(
          "NavierStokes::restore_state: the velocity does not have one value per "
          "face of the finest level");
  if (state.kinematic_pressure.size() != s.p.size())
    throw core::Error(
        "NavierStokes::restore_state: the pressure does not have one value per "
        "element of the finest level");
  if (!std::isfinite(state.time) || !std::isfinite(state.last_dt) || state.last_dt < 0.0 ||
      state.steps < 0)
    throw core::Error("NavierStokes::restore_state: invalid time, step count or last step size");
  if (state.last_dt > 0.0)
    for (int c = 0; c < 3; ++c)
      if (state.previous_velocity[c].size() != nf)
        throw core::Error(
            "NavierStokes::restore_state: the previous velocity does not have one "
            "value per face of the finest level");
  s.u = state.velocity;
  s.p = state.kinematic_pressure;
  s.t = state.time;
  s.steps = state.steps;
  s.last_dt = state.last_dt;
  if (state.last_dt > 0.0) s.u_prev = state.previous_velocity;
  s.bc.update(s.t);  // the saved velocity already holds these values at the Dirichlet faces
}

const FluidSetup& NavierStokes::setup() const { return impl_->setup; }
const fem::FemHierarchy& NavierStokes::fem() const { return impl_->fem; }
const mesh::MeshHierarchy& NavierStokes::mesh() const { return *impl_->mesh; }
const FluidTimings& NavierStokes::timings() const { return impl_->timings; }

void NavierStokes::set_constraints(const std::vector<FaceConstraints>& levels) {
  Impl& s = *impl_;
  const int nl = s.fem.num_levels();
  if (!levels.empty() && static_cast<int>(levels.size()) != nl)
    throw core::Error(fmt::format("NavierStokes::set_constraints: {} levels given, the mesh has {}",
                                  levels.size(), nl));
  const std::vector<mesh::Index> none;
  bool changed = false;
  for (int l = 0; l < nl; ++l) {
    const auto& faces = levels.empty() ? none : levels[static_cast<std::size_t>(l)].faces;
    changed = s.fem.set_extra_dirichlet(l, faces) || changed;
  }
  // Finest-level values of the faces that are not on a Dirichlet boundary part (walls win).
  s.extra_faces.clear();
  for (auto& v : s.extra_values) v.clear();
  if (!levels.empty()) {
    const FaceConstraints& top = levels.back();
    for (int c = 0; c < 3; ++c)
      if (top.values[static_cast<std::size_t>(c)].size() != top.faces.size())
        throw core::Error(fmt::format(
            "NavierStokes::set_constraints: {} values of component {} for {} finest-level faces",
            top.values[static_cast<std::size_t>(c)].size(), c, top.faces.size()));
    const std::vector<mesh::Index>& kept = s.fem.extra_dirichlet(nl - 1);  // ascending
    for (std::size_t k = 0; k < top.faces.size(); ++k) {
      const mesh::Index f = top.faces[k];
      if (!std::binary_search(kept.begin(), kept.end(), f)) continue;
      s.extra_faces.push_back(f);
      for (int c = 0; c < 3; ++c)
        s.extra_values[static_cast<std::size_t>(c)].push_back(
            top.values[static_cast<std::size_t>(c)][k]);
    }
  }
  if (!changed) return;  // same faces on every level: S, filters and solvers stay valid
  s.projection.constraints_changed();
  s.burgers.constraints_changed();
}

std::string NavierStokes::describe() const {
  return "momentum (Burgers, per velocity component):\n" + impl_->burgers.describe(2) +
         "pressure Poisson (B^T M_L^-1 B):\n" + impl_->projection.describe(2);
}

}  // namespace tumble::fluid
