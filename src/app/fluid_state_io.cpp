/// The fluid state in a checkpoint (fluid_state_io.hpp).
#include "app/fluid_state_io.hpp"

#include <fmt/format.h>

#include <utility>

#include "core/enum_names.hpp"
#include "core/error.hpp"
#include "io/fluid_checkpoint.hpp"

namespace tumble::app {

io::FluidCheckpoint fluid_checkpoint(const fluid::NavierStokes& ns) {
  fluid::FluidState s = ns.save_state();
  io::FluidCheckpoint c;
  c.time = s.time;
  c.steps = s.steps;
  c.dt = s.last_dt;
  c.mesh = io::mesh_signature(ns.mesh());
  c.velocity = std::move(s.velocity);
  c.pressure = std::move(s.kinematic_pressure);
  c.previous_velocity = std::move(s.previous_velocity);
  return c;
}

fluid::FluidState fluid_state(const io::FluidCheckpoint& c) {
  fluid::FluidState s;
  s.time = c.time;
  s.steps = static_cast<long>(c.steps);
  s.last_dt = c.dt;
  s.velocity = c.velocity;
  s.kinematic_pressure = c.pressure;
  s.previous_velocity = c.previous_velocity;
  return s;
}

io::FluidTimeStepping fluid_time_stepping(const config::CaseParams& params) {
  const config::FluidParams& fp = *params.fluid;
  io::FluidTimeStepping s;
  s.dt = fp.time.dt;
  s.scheme = std::string(core::to_string(fp.time.scheme));
  s.cfl = fp.time.cfl.value_or(0.0);
  return s;
}

void restore_fluid(fluid::NavierStokes& ns, const io::Checkpoint& c, const std::string& file,
                   const config::CaseParams& params) {
  auto not_fitting = [&](const std::string& why) {
    return core::InputError(
        file, 0, "",
        fmt::format("checkpoint does not fit the case '{}': {}", params.source_file, why));
  };
  if (const std::string why = io::signature_mismatch(c.fluid->mesh, io::mesh_signature(ns.mesh()));
      !why.empty())
    throw not_fitting("it was written for another mesh: " + why);
  if (const std::string why = io::stepping_mismatch(c.fluid_stepping, fluid_time_stepping(params));
      !why.empty())
    throw not_fitting(why);
  try {
    ns.restore_state(fluid_state(*c.fluid));
  } catch (const core::Error& e) {
    throw core::InputError(file, 0, "", std::string("invalid checkpoint: ") + e.what());
  }
}

}  // namespace tumble::app
