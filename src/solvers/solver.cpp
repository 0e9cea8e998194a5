/// The default multi-component apply of the Solver interface (solver.hpp): component by
/// component through apply().
#include "solvers/solver.hpp"

#include <string>

#include "core/error.hpp"
#include "linalg/components.hpp"

namespace tumble::solvers {

void Solver::apply_multi(int m, Vector& cor, Vector& def, SolveReport* reports) {
  if (m == 1) {
    reports[0] = apply(cor, def);
    return;
  }
  if (m < 1 || m > linalg::kMaxComponents || def.size() % static_cast<std::size_t>(m) != 0)
    throw core::Error("Solver::apply_multi: " + std::to_string(m) + " components of a vector of " +
                      std::to_string(def.size()));
  const std::size_t n = def.size() / static_cast<std::size_t>(m);
  const auto mm = static_cast<std::size_t>(m);
  cor.resize(def.size());
  part_def_.resize(n);
  for (std::size_t c = 0; c < mm; ++c) {
    for (std::size_t i = 0; i < n; ++i) part_def_[i] = def[mm * i + c];
    reports[c] = apply(part_cor_, part_def_);
    for (std::size_t i = 0; i < n; ++i) cor[mm * i + c] = part_cor_[i];
  }
}

}  // namespace tumble::solvers
