/// The memory a case needs, estimated before anything large is allocated, and the guard that
/// refuses a case that cannot fit in the machine's memory (docs/run-loop.md "Guards"): the
/// mesh hierarchy with its operators and solver data grow with the elements of all levels
/// (e0 (1 + 8 + ... + 8^L) from the coarse mesh's e0 and mesh.refinements), the particles with
/// their count. The per-element and per-particle costs are measured peak resident sizes of
/// tumble runs (below), so the estimate is good to some 10 %, not an exact figure.
#pragma once

#include <cstdint>
#include <string>

#include "config/case_params.hpp"

namespace tumble::app {

struct MemoryEstimate {
  std::int64_t elements = 0;   ///< elements of all mesh levels
  std::int64_t particles = 0;  ///< initial particle count
  double mesh_bytes = 0;       ///< mesh hierarchy, operators, solvers, fluid state (and the
                               ///< steady solver's FGMRES vectors, kKrylovBytes)
  double particle_bytes = 0;   ///< particle state, neighbour lists, contact histories
  double total() const;        ///< with the program's own base size
  std::string describe(double machine_bytes) const;  ///< "about 1.2 GiB (...) of 23.4 GiB"
};

/// Measured costs (docs/run-loop.md "Guards"; peak resident sizes of one-step runs on this
/// 2-core VM, `/usr/bin/time -f %M`): the ten Cate E4 demo (56,173 elements on 4 levels,
/// 219 MiB) and seed mesh (936,000 elements, 3.18 GiB) give 3.54 KiB per element of all levels
/// (the fluid with its multigrid operators and solvers; a DEM case's unused mesh needs less, so
/// this errs high) and a 24 MiB base; the DEM pile with 300 and 5,000 spheres gives 465 bytes per
/// particle in a loose fill, doubled here for the contact lists of a dense packing.
inline constexpr double kBytesPerElement = 3700;
/// The steady scheme's flexible GMRES keeps 2 restart + 1 vectors of all finest-level unknowns
/// (3 faces + 1 element value per element, with about 3 faces per element of a hexahedral
/// mesh): 10 doubles per finest element and vector.
inline constexpr double kKrylovBytesPerElement = 10 * 8;
inline constexpr double kBytesPerParticle = 1024;
inline constexpr double kBaseBytes = 32.0 * 1024 * 1024;

/// Elements of the case's coarse mesh, counted from the [mesh] keys (no mesh is built) except
/// for a Gmsh file, which is read (its size is bounded by the file's); 0 without a [mesh].
std::int64_t coarse_elements(const config::CaseParams& params);

/// The estimate for `params` with `coarse_elements` elements on the coarse mesh and
/// `particles` initial particles.
MemoryEstimate estimate_memory(const config::CaseParams& params, std::int64_t coarse_elements,
                               std::int64_t particles);

/// The machine's physical memory [bytes] (sysconf).
double machine_memory();

/// The estimate of the case (coarse_elements(), its initial particles) checked against the
/// machine's memory (check_memory); returns it.
MemoryEstimate check_case_memory(const config::CaseParams& params);

/// core::InputError on mesh.refinements (or mesh.cells / dem when the particles dominate)
/// when `e` exceeds `machine_bytes`: the case cannot fit, refused before any allocation.
void check_memory(const config::CaseParams& params, const MemoryEstimate& e, double machine_bytes);

}  // namespace tumble::app
