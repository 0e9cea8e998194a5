/// SolverConfig: the plain settings of one solver of a solver tree (PETSc-style nested
/// options, DESIGN.md section 6; every key is documented in docs/solvers.md): its type, the
/// iteration control and the settings of its type, and the configurations of its children
/// (preconditioner of cg / bicgstab; smoother, post-smoother and coarse solver of a
/// multigrid). Filled from a case file's solver tables ([fluid.pressure.solver], ...) by
/// config/solver_schema.hpp, turned into solvers by solvers::build_solver
/// (solvers/solver_factory.hpp). No TOML here.
#pragma once

#include <memory>
#include <string>

#include "core/enum_names.hpp"
#include "solvers/multigrid.hpp"
#include "solvers/solver.hpp"
#include "solvers/ssor.hpp"
#include "solvers/umfpack_solver.hpp"

namespace tumble::solvers {

/// Row blocks of SSOR and ILU(0) unless configured: enough for 16 threads; results do not
/// depend on the thread count, and systems below 2 * kMinRowsPerBlock rows stay sequential.
inline constexpr int kDefaultSmootherBlocks = 16;

enum class SolverType { cg, bicgstab, multigrid, jacobi, ssor, ilu0, umfpack };
/// The case-file spelling ("cg", "bicgstab", "multigrid", "jacobi", "ssor", "ilu0", "umfpack").
/// The case-file spellings of `type` (core/enum_names.hpp).
constexpr auto enum_names(SolverType) {
  return core::in_order<SolverType>(
      {"cg", "bicgstab", "multigrid", "jacobi", "ssor", "ilu0", "umfpack"});
}
inline const char* to_string(SolverType t) { return core::to_string(t).data(); }

/// Where a configuration sits in the tree; decides the defaults (docs/solvers.md):
/// solver and coarse iterate to stopping criteria, preconditioner and smoother run a fixed
/// number of steps (1) unless configured otherwise.
enum class SolverRole { solver, preconditioner, smoother, coarse };

struct SolverConfig {
  SolverType type = SolverType::cg;
  std::string key_path;  ///< table path, e.g. "fluid.pressure.solver.preconditioner"
  std::string file;
  int line = 0;  ///< line of the table (0: defaulted, no table)

  // Iteration control (all types but umfpack).
  bool fixed_steps = false;  ///< true: `steps` iterations (status fixed_steps)
  int steps = 1;
  bool monitor = false;  ///< fixed-steps mode: measure residuals anyway
  StopCriteria stop;     ///< criteria mode

  double omega = 1.0;                            ///< jacobi (default 0.7), ssor (1.0)
  SsorVariant variant = SsorVariant::symmetric;  ///< ssor
  int blocks = kDefaultSmootherBlocks;           ///< ssor, ilu0 (row_blocks.hpp)
  CycleType cycle = CycleType::V;                ///< multigrid
  int pre_steps = 2, post_steps = 2;             ///< multigrid smoother applications
  MeanPin pin = MeanPin::automatic;              ///< umfpack

  std::shared_ptr<const SolverConfig> preconditioner;  ///< cg, bicgstab; null: none
  std::shared_ptr<const SolverConfig> smoother;        ///< multigrid
  std::shared_ptr<const SolverConfig> post_smoother;   ///< multigrid; null: `smoother`
  std::shared_ptr<const SolverConfig> coarse;          ///< multigrid
};

}  // namespace tumble::solvers
