/// Fluid checkpoint: the state of the Navier-Stokes solver (DESIGN.md section 2, seed
/// (P1)-(P2), (P29)) needed to continue a run bit for bit, in HDF5: time, macro step count,
/// the last macro step size, the Q1~ face velocity (three components) and the Q0 kinematic
/// pressure on the finest level, the velocity of the previous macro step (the time term of the
/// momentum residual used by the volume-integral forces) and any further named arrays, plus a
/// signature of the mesh so that restarting on another mesh is a clear error. Doubles are
/// stored as IEEE F64LE, so they read back exactly. Layout (format "tumble-fluid-checkpoint",
/// version 1), in a group (the /fluid group of a run checkpoint, io/checkpoint_file.hpp, which
/// writes the file atomically):
///   attrs     format, version, time, steps, dt,
///             mesh_vertices, mesh_faces, mesh_elements, mesh_levels (int64)
///   datasets  mesh_lo, mesh_hi (3) (bounding box of the finest vertices),
///             velocity_x, velocity_y, velocity_z (F), pressure (E),
///             previous_velocity_x/_y/_z (F) or absent, extra/<name> (any length)
/// Reference: HDF5 1.10.
#pragma once

#include <hdf5.h>

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/vec3.hpp"
#include "mesh/mesh_hierarchy.hpp"

namespace tumble::io {

/// What a fluid state was computed on.
struct MeshSignature {
  std::int64_t vertices = 0;  ///< finest level
  std::int64_t faces = 0;     ///< finest level = velocity DoFs per component
  std::int64_t elements = 0;  ///< finest level = pressure DoFs
  std::int64_t levels = 0;    ///< levels of the hierarchy (refinements + 1)
  core::Vec3 lo, hi;          ///< bounding box of the finest level's vertices
};

/// Signature of the finest level of `h`.
MeshSignature mesh_signature(const mesh::MeshHierarchy& h);
/// Signature of one level (levels = `levels`).
MeshSignature mesh_signature(const mesh::MeshLevel& m, std::int64_t levels);

/// Empty string when `a` and `b` match (counts equal, boxes equal to 1e-12 of the diagonal),
/// else a sentence naming the first difference ("the checkpoint has 4096 elements, the mesh
/// 32768").
std::string signature_mismatch(const MeshSignature& checkpoint, const MeshSignature& mesh);

/// The step-size rules of a fluid or coupled run ([fluid.time]); a restart must use the same.
struct FluidTimeStepping {
  double dt = 0.0;     ///< fluid.time.dt [s]
  std::string scheme;  ///< fluid.time.scheme (fluid::to_string of the TimeScheme)
  double cfl = 0.0;    ///< fluid.time.cfl; 0 = none
};

/// Empty when `checkpoint` and `case_stepping` are the same, else a sentence naming the
/// first difference ("time step fluid.time.dt differs: 0.1 s in the checkpoint, 0.05 s in the
/// case"). Compared exactly (a restart with another step is not the same run).
std::string stepping_mismatch(const FluidTimeStepping& checkpoint,
                              const FluidTimeStepping& case_stepping);

/// The attributes dt, scheme, cfl of a group (the /time_stepping of fluid and coupled run
/// checkpoints); read: core::Error when one is missing.
void write_fluid_stepping(hid_t loc, const FluidTimeStepping& s);
FluidTimeStepping read_fluid_stepping(hid_t loc);

struct FluidCheckpoint {
  double time = 0.0;       ///< simulated time [s]
  std::int64_t steps = 0;  ///< macro steps done
  double dt = 0.0;         ///< size of the last macro step [s] (0 before the first)
  MeshSignature mesh;
  std::array<std::vector<double>, 3> velocity;           ///< face values, F each [m/s]
  std::vector<double> pressure;                          ///< kinematic p / rho, E [m^2/s^2]
  std::array<std::vector<double>, 3> previous_velocity;  ///< F each, or all empty
  std::map<std::string, std::vector<double>> extra;      ///< further named arrays
};

inline constexpr std::int64_t kFluidCheckpointVersion = 1;

/// Writes `c` into the (new, empty) group or file `loc`. Throws core::Error when a velocity
/// component does not have c.mesh.faces values, the pressure not c.mesh.elements, the previous
/// velocity is neither empty nor of the velocity's size, an extra name is empty or contains
/// '/', or on an HDF5 failure.
void write_fluid_state(hid_t loc, const FluidCheckpoint& c);
/// Reads what write_fluid_state() wrote; core::Error naming the problem otherwise.
FluidCheckpoint read_fluid_state(hid_t loc);

}  // namespace tumble::io
