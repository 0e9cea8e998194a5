/// Wall surfaces: signed distance and normal for planes, cylinders and surfaces of
/// revolution, and the expansion of configured walls (a box container -> six planes).
#include "dem/walls.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace tumble::dem {

namespace {

/// Any unit vector orthogonal to the unit vector a.
Vec3 any_orthogonal(const Vec3& a) {
  const Vec3 t = std::abs(a.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 o = core::reject(t, a);
  return o / core::norm(o);
}

/// Unit radial direction of x about the axis (point p, unit direction a) and the radius.
Vec3 radial(const Vec3& x, const Vec3& p, const Vec3& a, double& s, double& rho) {
  const Vec3 d = x - p;
  s = core::dot(d, a);
  const Vec3 r = d - s * a;
  rho = core::norm(r);
  return rho > 0 ? r / rho : any_orthogonal(a);
}

double distance_revolution(const WallSurface& w, const Vec3& x, Vec3& normal) {
  double s = 0, rho = 0;
  const Vec3 er = radial(x, w.point, w.direction, s, rho);
  // Closest point of the meridional polyline (s_k, r_k) to (s, rho).
  double best = std::numeric_limits<double>::infinity();
  double qs = 0, qr = 0, seg_ns = 0, seg_nr = 1;
  for (std::size_t k = 0; k + 1 < w.profile.size(); ++k) {
    const double s0 = w.profile[k][0], r0 = w.profile[k][1];
    const double ds = w.profile[k + 1][0] - s0, dr = w.profile[k + 1][1] - r0;
    const double len2 = ds * ds + dr * dr;
    double t = len2 > 0 ? ((s - s0) * ds + (rho - r0) * dr) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    const double cs = s0 + t * ds, cr = r0 + t * dr;
    const double d2 = (s - cs) * (s - cs) + (rho - cr) * (rho - cr);
    if (d2 < best) {
      best = d2;
      qs = cs;
      qr = cr;
      const double len = std::sqrt(len2);
      seg_ns = len > 0 ? -dr / len : 0.0;  // outward normal of the segment in (s, r)
      seg_nr = len > 0 ? ds / len : 1.0;
    }
  }
  const double dist = std::sqrt(best);
  // Inside when the point lies on the axis side of the segment (against its outward normal).
  const bool point_inside = (s - qs) * seg_ns + (rho - qr) * seg_nr < 0;
  double ns, nr;
  if (dist > 1e-300) {
    ns = (s - qs) / dist;
    nr = (rho - qr) / dist;
  } else {
    ns = -seg_ns;
    nr = -seg_nr;
    if (!w.inside) {
      ns = -ns;
      nr = -nr;
    }
  }
  const bool on_particle_side = w.inside ? point_inside : !point_inside;
  if (!on_particle_side) {
    ns = -ns;
    nr = -nr;
  }
  normal = ns * w.direction + nr * er;
  return on_particle_side ? dist : -dist;
}

Vec3 unit(const Vec3& v, const char* what, const std::string& name) {
  const double n = core::norm(v);
  if (!(n > 0)) throw core::Error("wall '" + name + "': " + what + " must be a non-zero vector");
  return v / n;
}

}  // namespace

double WallSurface::distance(const Vec3& x, Vec3& n) const {
  switch (kind) {
    case SurfaceKind::plane:
      n = direction;
      return core::dot(x - point, direction);
    case SurfaceKind::cylinder: {
      double s = 0, rho = 0;
      const Vec3 er = radial(x, point, direction, s, rho);
      if (inside) {
        n = -er;
        return radius - rho;
      }
      n = er;
      return rho - radius;
    }
    case SurfaceKind::revolution:
      return distance_revolution(*this, x, n);
  }
  return 0.0;
}

std::vector<WallSurface> make_wall_surfaces(const DemParams& params) {
  std::vector<WallSurface> out;
  auto material_index = [&](const std::string& name, const std::string& wall) {
    for (std::size_t m = 0; m < params.materials.size(); ++m)
      if (params.materials[m].name == name) return static_cast<int>(m);
    throw core::Error("wall '" + wall + "': unknown material '" + name + "'");
  };
  for (std::size_t wi = 0; wi < params.walls.size(); ++wi) {
    const WallParams& w = params.walls[wi];
    WallSurface base;
    base.name = w.name;
    base.wall_index = static_cast<int>(wi);
    base.material = material_index(w.material, w.name);
    base.work_of_adhesion = w.work_of_adhesion;
    base.velocity = w.velocity;
    switch (w.kind) {
      case WallKind::plane:
        base.kind = SurfaceKind::plane;
        base.point = w.point;
        base.direction = unit(w.normal, "normal", w.name);
        out.push_back(base);
        break;
      case WallKind::box: {
        static const char* names[3][2] = {{"-x", "+x"}, {"-y", "+y"}, {"-z", "+z"}};
        for (int axis = 0; axis < 3; ++axis)
          for (int side = 0; side < 2; ++side) {
            WallSurface f = base;
            f.kind = SurfaceKind::plane;
            f.name = w.name + names[axis][side];
            f.point = side == 0 ? w.box_min : w.box_max;
            Vec3 n{};
            n[axis] = side == 0 ? 1.0 : -1.0;
            f.direction = n;
            out.push_back(f);
          }
        break;
      }
      case WallKind::cylinder:
      case WallKind::revolution:  // both: an axis through `point`, particles inside or outside
        base.point = w.point;
        base.direction = unit(w.axis, "axis", w.name);
        base.inside = w.inside;
        if (w.kind == WallKind::cylinder) {
          base.kind = SurfaceKind::cylinder;
          base.radius = w.radius;
        } else {
          base.kind = SurfaceKind::revolution;
          base.profile = w.profile;
          if (base.profile.size() < 2)
            throw core::Error("wall '" + w.name + "': profile needs at least two points");
        }
        out.push_back(base);
        break;
    }
  }
  return out;
}

}  // namespace tumble::dem
