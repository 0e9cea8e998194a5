/// SolveReport helpers.
#include <cmath>

#include "solvers/solver.hpp"

namespace tumble::solvers {

double SolveReport::rate() const {
  if (iterations <= 0 || initial_residual <= 0.0) return 0.0;
  return std::pow(final_residual / initial_residual, 1.0 / iterations);
}

}  // namespace tumble::solvers
