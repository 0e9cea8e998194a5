/// make_integrator: the one place that maps IntegratorParams to an integrator; the checked
/// array lookup of a restored IntegratorState.
#include "dem/integrator.hpp"

#include "core/error.hpp"
#include "dem/gear_integrator.hpp"
#include "dem/velocity_verlet.hpp"

namespace tumble::dem {

const std::vector<Vec3>& IntegratorState::values(const std::string& name, std::size_t n,
                                                 const std::string& who) const {
  const IntegratorArray* a = find(name);
  if (!a) throw core::Error(who + ": restored state lacks '" + name + "'");
  if (a->values.size() != n)
    throw core::Error(who + ": restored '" + name + "' has " + std::to_string(a->values.size()) +
                      " entries, expected " + std::to_string(n));
  return a->values;
}

std::unique_ptr<TimeIntegrator> make_integrator(const IntegratorParams& p) {
  switch (p.kind) {
    case IntegratorKind::gear:
      // The constructor validates both orders (3..5) and throws core::Error otherwise.
      return std::make_unique<GearIntegrator>(p.gear_order_translation, p.gear_order_rotation);
    case IntegratorKind::velocity_verlet:
      return std::make_unique<VelocityVerlet>();
  }
  throw core::Error("make_integrator: unknown integrator kind");
}

}  // namespace tumble::dem
