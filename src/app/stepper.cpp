/// Stepper::state, save and restore (stepper.hpp): the RunState and the checkpoint parts of the
/// DEM, the fluid and the coupling, written once for every kind of run.
#include "app/stepper.hpp"

#include <fmt/format.h>

#include <utility>

#include "app/fluid_state_io.hpp"
#include "app/fluid_stepper.hpp"
#include "config/case_params.hpp"
#include "core/error.hpp"
#include "coupling/coupled_step.hpp"
#include "dem/dem_system.hpp"
#include "fluid/navier_stokes.hpp"

namespace tumble::app {

RunState Stepper::state() const {
  const Parts p = parts();
  RunState s;
  s.dem = p.dem;
  s.coupling = p.coupling;
  if (p.fluid) {
    s.fluid = p.fluid->ns.get();
    s.fluid_case = &p.fluid->fluid_case;
    s.probes = p.fluid->probes.get();
  }
  return s;
}

void Stepper::save(io::Checkpoint& c) const {
  const RunState s = state();
  if (s.dem) c.dem = s.dem->save_state();
  if (s.fluid) {
    c.fluid = fluid_checkpoint(*s.fluid);
    c.fluid_stepping = fluid_time_stepping(params_);
  }
  if (s.coupling) {
    const coupling::ConstraintMotion& m = s.coupling->last_constraint_motion();
    c.coupling = io::CouplingCheckpoint{m.velocity, m.omega};
  }
}

void Stepper::restore(const io::Checkpoint& c, const std::string& file) {
  const Parts p = parts();
  // Every check against the case before anything is restored.
  if (p.dem)
    if (const std::string why = p.dem->check_compatible(*c.dem); !why.empty())
      throw core::InputError(
          file, 0, "",
          fmt::format("checkpoint does not fit the case '{}': {}", params_.source_file, why));
  if (p.fluid) restore_fluid(*p.fluid->ns, c, file, params_);
  try {
    if (p.dem) p.dem->restore_state(*c.dem);
    if (p.coupling) {
      coupling::ConstraintMotion m;
      if (c.coupling) m = {c.coupling->constraint_velocity, c.coupling->constraint_omega};
      p.coupling->restore_constraint_motion(std::move(m));
    }
  } catch (const core::Error& e) {
    throw core::InputError(file, 0, "", std::string("invalid checkpoint: ") + e.what());
  }
}

}  // namespace tumble::app
