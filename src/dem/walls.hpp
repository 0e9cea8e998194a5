/// Analytic wall surfaces for particle-wall contact (DESIGN.md section 3): infinite plane,
/// cylinder (particles inside or outside), and a surface of revolution r(s) given as a
/// piecewise-linear table (the tube). An axis-aligned box container is expanded into its six
/// inward-facing planes. Each surface has a material, a work of adhesion W_PW and a velocity;
/// the contact laws treat it as a sphere of infinite radius.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/vec3.hpp"
#include "dem/dem_settings.hpp"

namespace tumble::dem {

using core::Vec3;

enum class SurfaceKind { plane, cylinder, revolution };

struct WallSurface {
  SurfaceKind kind = SurfaceKind::plane;
  std::string name;    ///< wall name (box faces get suffixes "-x", "+x", ...)
  int wall_index = 0;  ///< index of the [[dem.walls]] entry it came from
  int material = 0;    ///< material index
  double work_of_adhesion = 0;
  Vec3 velocity{};
  Vec3 point{};             ///< plane: a point; cylinder/revolution: a point on the axis
  Vec3 direction{0, 0, 1};  ///< plane: unit normal into the particle side; else unit axis
  double radius = 0;        ///< cylinder radius
  bool inside = true;       ///< cylinder/revolution: particles inside the surface
  std::vector<std::array<double, 2>> profile;  ///< revolution: (s, r) with increasing s

  /// Signed distance from x to the surface, positive on the particle side, and the unit
  /// normal at the closest surface point pointing towards the particle side.
  double distance(const Vec3& x, Vec3& normal) const;
};

/// Expands the configured walls into surfaces; material names resolved against `materials`.
std::vector<WallSurface> make_wall_surfaces(const DemParams& params);

}  // namespace tumble::dem
