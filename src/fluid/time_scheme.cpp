/// Sub-step weights of the one-step theta schemes (time_scheme.hpp).
#include "fluid/time_scheme.hpp"

#include <cmath>

namespace tumble::fluid {

const char* to_string(TimeScheme s) { return core::to_string(s).data(); }

std::vector<SubStep> sub_steps(TimeScheme s) {
  switch (s) {
    case TimeScheme::fractional_step_theta: {
      const double theta = 1.0 - std::sqrt(2.0) / 2.0;
      const double theta_p = 1.0 - 2.0 * theta;
      const double alpha = (1.0 - 2.0 * theta) / (1.0 - theta);
      const double beta = 1.0 - alpha;
      return {{theta, alpha * theta, beta * theta},
              {theta_p, beta * theta_p, alpha * theta_p},
              {theta, alpha * theta, beta * theta}};
    }
    case TimeScheme::crank_nicolson:
      return {{1.0, 0.5, 0.5}};
    case TimeScheme::backward_euler:
    case TimeScheme::steady:
      return {{1.0, 1.0, 0.0}};
  }
  return {};
}

}  // namespace tumble::fluid
