/// Relative velocity change per step (see velocity_change.hpp).
#include "fluid/velocity_change.hpp"

#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>

namespace tumble::fluid {

VelocityChange::VelocityChange(const std::array<linalg::Vector, 3>& u0) : prev_(u0) {}

double VelocityChange::update(const std::array<linalg::Vector, 3>& u) {
  double num = 0.0, den = 0.0;
  for (std::size_t c = 0; c < 3; ++c) {
    const linalg::Vector& uc = u[c];
    linalg::Vector& pc = prev_[c];
    if (uc.size() != pc.size())
      throw std::invalid_argument("VelocityChange: the velocity changed its size");
    // Serial on purpose: the sum order (and so the step at which a march counts as steady)
    // must not depend on the thread count; the loop is negligible next to a time step.
    for (std::size_t k = 0; k < uc.size(); ++k) {
      const double d = uc[k] - pc[k];
      num += d * d;
      den += uc[k] * uc[k];
      pc[k] = uc[k];
    }
  }
  if (den > 0.0) return std::sqrt(num / den);
  return num > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
}

}  // namespace tumble::fluid
