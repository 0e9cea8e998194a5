/// The speed of an element's flow: |u_T| with u_T the mean of the velocity at its six faces
/// (the Q1~ element mean). Used for the CFL time step (NavierStokes::cfl_time_step) and the
/// convective time scale of the steady solver's Schur approximation (steady_solve.hpp).
#pragma once

#include <array>

#include "core/vec3.hpp"
#include "linalg/csr_matrix.hpp"
#include "mesh/mesh_level.hpp"

namespace tumble::fluid {

inline double element_speed(const mesh::MeshLevel& m, const std::array<linalg::Vector, 3>& u,
                            mesh::Index e) {
  core::Vec3 mean;
  for (const mesh::Index f : m.elem_faces[e]) mean += core::Vec3{u[0][f], u[1][f], u[2][f]};
  return core::norm(mean / 6.0);
}

}  // namespace tumble::fluid
