/// The memory estimate and guard (memory_estimate.hpp).
#include "app/memory_estimate.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include "app/mesh_setup.hpp"
#include "config/mesh_schema.hpp"
#include "core/error.hpp"
#include "dem/particle_init.hpp"

namespace tumble::app {

namespace {

double gib(double bytes) { return bytes / (1024.0 * 1024.0 * 1024.0); }

}  // namespace

std::int64_t coarse_elements(const config::CaseParams& params) {
  if (!params.mesh) return 0;
  const std::int64_t counted = config::schema::coarse_element_count(*params.mesh);
  return counted > 0 ? counted : generate_coarse_mesh(params).coarse.num_elements();
}

double MemoryEstimate::total() const { return kBaseBytes + mesh_bytes + particle_bytes; }

std::string MemoryEstimate::describe(double machine_bytes) const {
  return fmt::format(
      "about {:.2g} GiB ({} elements on all mesh levels {:.2g} GiB, {} particles "
      "{:.2g} GiB) of the machine's {:.1f} GiB",
      gib(total()), elements, gib(mesh_bytes), particles, gib(particle_bytes), gib(machine_bytes));
}

MemoryEstimate estimate_memory(const config::CaseParams& params, std::int64_t coarse_elements,
                               std::int64_t particles) {
  MemoryEstimate e;
  if (params.mesh) {
    std::int64_t level = coarse_elements;
    for (int l = 0; l <= params.mesh->refinements; ++l) {
      e.elements += level;
      level *= 8;
    }
  }
  e.particles = particles;
  e.mesh_bytes = kBytesPerElement * static_cast<double>(e.elements);
  if (params.mesh && params.fluid && params.fluid->time.scheme == fluid::TimeScheme::steady) {
    std::int64_t finest = coarse_elements;
    for (int l = 0; l < params.mesh->refinements; ++l) finest *= 8;
    const double vectors = 2.0 * params.fluid->steady.restart + 1.0;
    e.mesh_bytes += vectors * kKrylovBytesPerElement * static_cast<double>(finest);
  }
  e.particle_bytes = kBytesPerParticle * static_cast<double>(particles);
  return e;
}

double machine_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size) : 0.0;
}

void check_memory(const config::CaseParams& params, const MemoryEstimate& e, double machine_bytes) {
  if (!(machine_bytes > 0) || e.total() <= machine_bytes) return;
  const bool mesh = e.mesh_bytes >= e.particle_bytes;
  const std::string key = !mesh                          ? "dem"
                          : params.mesh->refinements > 0 ? "mesh.refinements"
                                                         : "mesh";
  throw core::InputError(
      params.source_file, params.line_of(key), key,
      fmt::format("the case needs {}: it cannot run on this machine; {}", e.describe(machine_bytes),
                  mesh ? "fewer refinements or a coarser mesh need 8 times less per level"
                       : "fewer particles need less"));
}

MemoryEstimate check_case_memory(const config::CaseParams& params) {
  const auto particles =
      params.has_dem
          ? static_cast<std::int64_t>(dem::make_initial_particles(params.dem, params).size())
          : 0;
  const MemoryEstimate e = estimate_memory(params, coarse_elements(params), particles);
  check_memory(params, e, machine_memory());
  return e;
}

}  // namespace tumble::app
