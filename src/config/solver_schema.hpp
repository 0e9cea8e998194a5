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

namespace tumble::config {

/// Reads a solver table (the reader of e.g. [fluid.pressure.solver]), including finish().
solvers::SolverConfig read_solver_config(TableReader& r,
                                         solvers::SolverRole role = solvers::SolverRole::solver);

/// Parses TOML text and reads the solver table at the dotted `table_path` (tests, tools).
solvers::SolverConfig parse_solver_config(std::string_view toml_text, const std::string& file,
                                          std::string_view table_path);

}  // namespace tumble::config
