/// Reader of the solver tables of a case file ([fluid.momentum.solver],
/// [fluid.pressure.solver]; PETSc-style nested options, DESIGN.md section 6, every key in
/// docs/solvers.md) into the solvers module's plain solvers::SolverConfig
/// (solvers/solver_config.hpp), without building anything. A table gives `type` and its
/// settings; sub-tables [.preconditioner] (cg, bicgstab), [.smoother], [.post_smoother] and
/// [.coarse] (multigrid) configure the children the same way. Every unknown key, wrong type,
/// bad value or key that does not apply to the type is a core::InputError(file, line, key
/// path, what).
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "config/toml_reader.hpp"
#include "core/enum_names.hpp"
#include "solvers/solver_config.hpp"

/// The case-file spellings of the solver tables' type, cycle and variant
/// (core/enum_names.hpp), named here for the enums of the solvers module.
namespace tumble::solvers {
constexpr auto enum_names(SolverType) {
  return core::in_order<SolverType>(
      {"cg", "bicgstab", "multigrid", "jacobi", "ssor", "ilu0", "umfpack"});
}
constexpr auto enum_names(CycleType) { return core::in_order<CycleType>({"V", "F", "W"}); }
constexpr auto enum_names(SsorVariant) {
  return core::in_order<SsorVariant>({"symmetric", "forward", "backward"});
}
}  // namespace tumble::solvers

namespace tumble::config {

/// Reads a solver table (the reader of e.g. [fluid.pressure.solver]), including finish().
solvers::SolverConfig read_solver_config(TableReader& r,
                                         solvers::SolverRole role = solvers::SolverRole::solver);

/// Parses TOML text and reads the solver table at the dotted `table_path` (tests, tools).
solvers::SolverConfig parse_solver_config(std::string_view toml_text, const std::string& file,
                                          std::string_view table_path);

}  // namespace tumble::config
