/// Wall triangulation and output (see wall_mesh.hpp).
#include "io/wall_mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.hpp"
#include "io/hdf5_file.hpp"
#include "io/output_files.hpp"
#include "io/xdmf_text.hpp"

namespace tumble::io {

namespace fs = std::filesystem;
using core::Vec3;

namespace {

struct Box {
  Vec3 lo, hi;
};

Vec3 unit(const Vec3& v, const dem::WallSurface& w) {
  const double n = core::norm(v);
  if (!(n > 0) || !std::isfinite(n)) {
    throw core::Error(fmt::format("wall '{}': zero or invalid direction vector", w.name));
  }
  return v / n;
}

/// Two unit vectors with e1 x e2 = a for the unit vector a.
void basis(const Vec3& a, Vec3& e1, Vec3& e2) {
  // Cross with the coordinate axis least aligned with a.
  const double ax = std::abs(a.x), ay = std::abs(a.y), az = std::abs(a.z);
  const Vec3 c =
      (ax <= ay && ax <= az) ? Vec3{1, 0, 0} : (ay <= az ? Vec3{0, 1, 0} : Vec3{0, 0, 1});
  e1 = core::cross(a, c);
  e1 /= core::norm(e1);
  e2 = core::cross(a, e1);
}

/// Adds triangle (i, j, k) unless it is degenerate.
void add_triangle(WallMesh& m, std::int64_t i, std::int64_t j, std::int64_t k, int surface) {
  if (i == j || j == k || k == i) return;
  const Vec3 n = core::cross(m.vertices[j] - m.vertices[i], m.vertices[k] - m.vertices[i]);
  const double len = core::norm(n);
  if (!(len > 0)) return;
  m.triangles.push_back({i, j, k});
  m.surface.push_back(surface);
  m.normal.push_back(n / len);
}

std::int64_t add_vertex(WallMesh& m, const Vec3& x) {
  m.vertices.push_back(x);
  return static_cast<std::int64_t>(m.vertices.size()) - 1;
}

/// Plane through w.point with normal w.direction, clipped to `box`: a square in the plane that
/// covers the box is cut by the six half-spaces of the box, then fanned into triangles.
void triangulate_plane(const dem::WallSurface& w, const Box& box, int surface, WallMesh& m) {
  const Vec3 n = unit(w.direction, w);
  Vec3 u, v;
  basis(n, u, v);
  const Vec3 centre = 0.5 * (box.lo + box.hi);
  const double diag = core::norm(box.hi - box.lo);
  const Vec3 c = centre - core::dot(centre - w.point, n) * n;  // centre projected on the plane
  // Every point of plane-and-box lies within diag of c (triangle inequality), so this covers it.
  std::vector<Vec3> poly{c - diag * u - diag * v, c + diag * u - diag * v, c + diag * u + diag * v,
                         c - diag * u + diag * v};  // CCW about n
  const double eps = 1e-12 * diag;                  // keeps a plane that lies exactly on a box face
  std::vector<Vec3> next;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      // Inside where f >= 0: x_axis - lo (side 0) or hi - x_axis (side 1).
      auto f = [&](const Vec3& q) {
        return side == 0 ? q[axis] - box.lo[axis] : box.hi[axis] - q[axis];
      };
      next.clear();
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const Vec3& a = poly[i];
        const Vec3& b = poly[(i + 1) % poly.size()];
        const double fa = f(a), fb = f(b);
        const bool ina = fa >= -eps, inb = fb >= -eps;
        if (ina) next.push_back(a);
        if (ina != inb) next.push_back(a + (fa / (fa - fb)) * (b - a));
      }
      poly.swap(next);
      if (poly.empty()) return;
    }
  }
  // Drop vertices that coincide with their predecessor (from clipping at a shared corner).
  next.clear();
  for (const Vec3& q : poly) {
    if (next.empty() || core::norm(q - next.back()) > eps) next.push_back(q);
  }
  while (next.size() > 1 && core::norm(next.front() - next.back()) <= eps) next.pop_back();
  if (next.size() < 3) return;
  const std::int64_t first = static_cast<std::int64_t>(m.vertices.size());
  for (const Vec3& q : next) add_vertex(m, q);
  for (std::size_t i = 1; i + 1 < next.size(); ++i) {
    add_triangle(m, first, first + static_cast<std::int64_t>(i),
                 first + static_cast<std::int64_t>(i) + 1, surface);
  }
}

/// Axial range [s0, s1] of the line p + s a inside the box (slab method); when the line misses
/// the box, the range of the box corners projected on the axis.
std::array<double, 2> axial_range(const Vec3& p, const Vec3& a, const Box& box) {
  double s0 = -std::numeric_limits<double>::infinity();
  double s1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (a[k] == 0.0) {
      if (p[k] < box.lo[k] || p[k] > box.hi[k]) {  // parallel to the slab and outside it
        s0 = 1;
        s1 = 0;
      }
      continue;
    }
    double t0 = (box.lo[k] - p[k]) / a[k], t1 = (box.hi[k] - p[k]) / a[k];
    if (t0 > t1) std::swap(t0, t1);
    s0 = std::max(s0, t0);
    s1 = std::min(s1, t1);
  }
  if (s0 < s1) return {s0, s1};
  s0 = std::numeric_limits<double>::infinity();
  s1 = -s0;
  for (int c = 0; c < 8; ++c) {
    const Vec3 q{(c & 1) ? box.hi.x : box.lo.x, (c & 2) ? box.hi.y : box.lo.y,
                 (c & 4) ? box.hi.z : box.lo.z};
    const double s = core::dot(q - p, a);
    s0 = std::min(s0, s);
    s1 = std::max(s1, s);
  }
  return {s0, s1};
}

/// Surface of revolution through rings (s_j, r_j) about the axis p + s a; r_j <= 0 is a single
/// apex vertex. Wound so the normal points away from the axis, flipped when particles are
/// inside.
void triangulate_rings(const dem::WallSurface& w, const std::vector<std::array<double, 2>>& rings,
                       int segments, int surface, WallMesh& m) {
  const Vec3 a = unit(w.direction, w);
  Vec3 e1, e2;
  basis(a, e1, e2);
  const std::size_t nr = rings.size();
  std::vector<std::int64_t> start(nr);  // first vertex of each ring
  std::vector<bool> apex(nr);
  for (std::size_t j = 0; j < nr; ++j) {
    const double s = rings[j][0], r = rings[j][1];
    const Vec3 c = w.point + s * a;
    apex[j] = !(r > 0);
    start[j] = static_cast<std::int64_t>(m.vertices.size());
    if (apex[j]) {
      add_vertex(m, c);
      continue;
    }
    for (int k = 0; k < segments; ++k) {
      const double t = 2.0 * std::numbers::pi * k / segments;
      add_vertex(m, c + r * (std::cos(t) * e1 + std::sin(t) * e2));
    }
  }
  auto idx = [&](std::size_t j, int k) { return apex[j] ? start[j] : start[j] + (k % segments); };
  for (std::size_t j = 0; j + 1 < nr; ++j) {
    for (int k = 0; k < segments; ++k) {
      // (j,k) -> (j,k+1) runs along +theta, (j,k) -> (j+1,k) along +s: theta x s is outward.
      const std::int64_t v00 = idx(j, k), v01 = idx(j, k + 1);
      const std::int64_t v10 = idx(j + 1, k), v11 = idx(j + 1, k + 1);
      if (w.inside) {
        add_triangle(m, v00, v10, v01, surface);
        add_triangle(m, v01, v10, v11, surface);
      } else {
        add_triangle(m, v00, v01, v10, surface);
        add_triangle(m, v01, v11, v10, surface);
      }
    }
  }
}

}  // namespace

WallMesh triangulate_walls(std::span<const dem::WallSurface> walls, const dem::DemParams& params,
                           int segments) {
  if (segments < 3) throw core::Error("wall output: segments must be at least 3");
  const Box domain{params.domain_min, params.domain_max};
  WallMesh m;
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const dem::WallSurface& w = walls[i];
    const int surface = static_cast<int>(i);
    switch (w.kind) {
      case dem::SurfaceKind::plane: {
        Box box = domain;
        const auto wi = static_cast<std::size_t>(w.wall_index);
        if (w.wall_index >= 0 && wi < params.walls.size() &&
            params.walls[wi].kind == dem::WallKind::box) {
          for (int k = 0; k < 3; ++k) {
            box.lo[k] = std::max(box.lo[k], params.walls[wi].box_min[k]);
            box.hi[k] = std::min(box.hi[k], params.walls[wi].box_max[k]);
          }
        }
        if (box.lo.x <= box.hi.x && box.lo.y <= box.hi.y && box.lo.z <= box.hi.z) {
          triangulate_plane(w, box, surface, m);
        }
        break;
      }
      case dem::SurfaceKind::cylinder: {
        if (!(w.radius > 0)) {
          throw core::Error(fmt::format("wall '{}': cylinder radius must be > 0", w.name));
        }
        const auto [s0, s1] = axial_range(w.point, unit(w.direction, w), domain);
        if (s0 < s1) triangulate_rings(w, {{s0, w.radius}, {s1, w.radius}}, segments, surface, m);
        break;
      }
      case dem::SurfaceKind::revolution:
        if (w.profile.size() >= 2) triangulate_rings(w, w.profile, segments, surface, m);
        break;
    }
  }
  return m;
}

bool write_walls(const fs::path& directory, const WallMesh& mesh,
                 std::span<const dem::WallSurface> walls) {
  const std::size_t nt = mesh.triangles.size();
  const std::size_t nv = mesh.vertices.size();
  if (nt == 0) return false;
  std::vector<std::int32_t> wall_index(nt), material(nt);
  std::vector<Vec3> velocity(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto s = static_cast<std::size_t>(mesh.surface[t]);
    if (s >= walls.size()) throw core::Error("wall output: mesh does not match the wall list");
    wall_index[t] = walls[s].wall_index;
    material[t] = walls[s].material;
    velocity[t] = walls[s].velocity;
  }
  create_output_directory(directory);
  const fs::path h5path = directory / "walls.h5";
  {
    h5::File file = h5::create_file(h5path);
    const hid_t f = file.get();
    h5::write_dataset(f, "vertices", &mesh.vertices.front().x, {nv, 3});
    h5::write_dataset(f, "triangles", mesh.triangles.front().data(), {nt, 3});
    h5::write_dataset(f, "surface", mesh.surface.data(), {nt});
    h5::write_dataset(f, "wall_index", wall_index.data(), {nt});
    h5::write_dataset(f, "material", material.data(), {nt});
    h5::write_dataset(f, "normal", &mesh.normal.front().x, {nt, 3});
    h5::write_dataset(f, "velocity", &velocity.front().x, {nt, 3});
    file.close(fmt::format("cannot close '{}'", h5path.string()));
  }
  sync_path(h5path);

  using xdmf::Center;
  using xdmf::Number;
  constexpr int in = 6;
  const std::string rel = "walls.h5";
  std::string g = "    <Grid Name=\"walls\" GridType=\"Uniform\">\n";
  g += fmt::format(
      "{:{}}<Topology TopologyType=\"Triangle\" NumberOfElements=\"{}\" "
      "NodesPerElement=\"3\">\n",
      "", in, nt);
  g += xdmf::hdf_item(rel, "/triangles", Number::int64, {nt, 3}, in + 2);
  g += fmt::format("{:{}}</Topology>\n", "", in);
  g += fmt::format("{:{}}<Geometry GeometryType=\"XYZ\">\n", "", in);
  g += xdmf::hdf_item(rel, "/vertices", Number::float64, {nv, 3}, in + 2);
  g += fmt::format("{:{}}</Geometry>\n", "", in);
  g += xdmf::attribute("surface", false, Center::cell, rel, "/surface", Number::int32, nt, in);
  g +=
      xdmf::attribute("wall_index", false, Center::cell, rel, "/wall_index", Number::int32, nt, in);
  g += xdmf::attribute("material", false, Center::cell, rel, "/material", Number::int32, nt, in);
  g += xdmf::attribute("normal", true, Center::cell, rel, "/normal", Number::float64, nt, in);
  g += xdmf::attribute("velocity", true, Center::cell, rel, "/velocity", Number::float64, nt, in);
  g += "    </Grid>\n";
  write_text_file_atomic(directory / "walls.xdmf", xdmf::document(g));
  return true;
}

}  // namespace tumble::io
