/// The solver-tree builder (solver_factory.hpp, docs/solvers.md).
#include "solvers/solver_factory.hpp"

#include <fmt/format.h>

#include <array>
#include <limits>
#include <utility>

#include "core/error.hpp"
#include "solvers/bicgstab.hpp"
#include "solvers/cg.hpp"
#include "solvers/ilu0.hpp"
#include "solvers/jacobi.hpp"

namespace tumble::solvers {

namespace {

void set_mode(IterativeSolver& s, const SolverConfig& c) {
  if (c.fixed_steps)
    s.set_fixed_steps(c.steps, c.monitor);
  else
    s.set_stop_criteria(c.stop);
}

template <class S>
std::shared_ptr<Solver> with_mode(std::shared_ptr<S> s, const SolverConfig& c) {
  set_mode(*s, c);
  return s;
}

}  // namespace

std::shared_ptr<Solver> build_solver(const SolverConfig& c,
                                     const std::vector<LevelSystem>& levels) {
  if (levels.empty() || !levels.back().matrix)
    throw core::Error("build_solver(" + c.key_path + "): no system matrix");
  const LevelSystem& top = levels.back();
  switch (c.type) {
    case SolverType::jacobi:
      return with_mode(std::make_shared<JacobiSolver>(top.matrix, top.filter, c.omega), c);
    case SolverType::ssor:
      return with_mode(
          std::make_shared<SsorSolver>(top.matrix, top.filter, c.omega, c.variant, c.blocks), c);
    case SolverType::ilu0:
      return with_mode(std::make_shared<Ilu0Solver>(top.matrix, top.filter, c.blocks), c);
    case SolverType::umfpack:
      return std::make_shared<UmfpackSolver>(top.matrix, top.filter, c.pin);
    case SolverType::cg:
      return with_mode(std::make_shared<CgSolver>(
                           top.matrix, top.filter,
                           c.preconditioner ? build_solver(*c.preconditioner, levels) : nullptr),
                       c);
    case SolverType::bicgstab:
      return with_mode(std::make_shared<BicgstabSolver>(
                           top.matrix, top.filter,
                           c.preconditioner ? build_solver(*c.preconditioner, levels) : nullptr),
                       c);
    case SolverType::multigrid: {
      // Configurations built in code may leave the children empty: SSOR(1.0), one step.
      SolverConfig default_smoother;
      default_smoother.type = SolverType::ssor;
      default_smoother.fixed_steps = true;
      const SolverConfig& smoother = c.smoother ? *c.smoother : default_smoother;
      std::vector<MultigridLevel> mg(levels.size());
      for (std::size_t l = 0; l < levels.size(); ++l) {
        mg[l].matrix = levels[l].matrix;
        mg[l].filter = levels[l].filter;
        if (l == 0) continue;
        const std::vector<LevelSystem> one{levels[l]};
        mg[l].prolongation = levels[l].prolongation;
        mg[l].pre_smoother = build_solver(smoother, one);
        mg[l].post_smoother =
            c.post_smoother ? build_solver(*c.post_smoother, one) : mg[l].pre_smoother;
      }
      // No coarse configuration: the MultigridSolver's default (UMFPACK on level 0).
      auto coarse = c.coarse ? build_solver(*c.coarse, {levels.front()}) : nullptr;
      return with_mode(std::make_shared<MultigridSolver>(std::move(mg), coarse, c.cycle,
                                                         c.pre_steps, c.post_steps),
                       c);
    }
  }
  throw core::Error("build_solver: unknown solver type");
}

}  // namespace tumble::solvers
