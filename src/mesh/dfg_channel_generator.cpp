/// DFG channel generator: 2D block layout (O-grid ring, upstream and downstream blocks),
/// extrusion in z, boundary parts and the cylinder projection (see dfg_channel_generator.hpp).
#include "mesh/dfg_channel_generator.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "core/error.hpp"

namespace tumble::mesh {

namespace {

using Point2 = std::array<double, 2>;

enum Part : Index { kInflow = 0, kOutflow = 1, kWalls = 2, kCylinder = 3 };

struct Edge2 {
  Index a, b;
  Index part;
};

/// The 2D layout in (x, y): points, counter-clockwise quads, tagged boundary edges.
struct Layout {
  std::vector<Point2> points;
  std::vector<std::array<Index, 4>> quads;
  std::vector<Edge2> edges;
};

Layout make_layout(const DfgSpec& spec) {
  const int n = spec.n_ring, m = spec.n_radial, nu = spec.n_upstream, nd = spec.n_downstream;
  const double h = kDfgHeight, xc = kDfgCylinderX, yc = kDfgCylinderY, rc = kDfgCylinderRadius;
  const double x0 = xc - 0.5 * h, x1 = xc + 0.5 * h;
  const int np = 4 * n;
  Layout lay;

  // y of the block grid lines and of the square's vertical sides at the fraction f of the
  // height: uniform below and above the cylinder's centre line, which is a grid line for even
  // n_ring (the mesh near the cylinder is then mirror-symmetric about y = yc; see the header).
  auto grid_y = [&](double f) { return f <= 0.5 ? 2.0 * f * yc : yc + (2.0 * f - 1.0) * (h - yc); };

  // --- ring: vertex (p, k), p counter-clockwise from the square's corner (x0, 0) ---
  auto ring = [np](int p, int k) { return static_cast<Index>(k * np + p % np); };
  const std::array<Point2, 4> corner = {{{x0, 0.0}, {x1, 0.0}, {x1, h}, {x0, h}}};
  const double growth = 0.5 * h / rc;  // q^M: outer/inner radius of the log-polar layers
  const double q = std::pow(growth, 1.0 / m);
  lay.points.resize(static_cast<std::size_t>(np) * (m + 1));
  for (int p = 0; p < np; ++p) {
    const int side = p / n;
    const double t = static_cast<double>(p % n) / n;
    const Point2& a = corner[side];
    const Point2& b = corner[(side + 1) % 4];
    Point2 sq = {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])};
    if (side == 1 || side == 3) sq[1] = grid_y(sq[1] / h);
    // Uniform in angle from -135 degrees (the direction of a corner of a square centred on
    // the cylinder): mirror-symmetric about y = yc.
    const double th = -0.75 * std::numbers::pi + 2.0 * std::numbers::pi * p / np;
    for (int k = 0; k < m; ++k) {
      const double r = rc * std::pow(q, k);  // circles about the cylinder axis
      lay.points[ring(p, k)] = {xc + r * std::cos(th), yc + r * std::sin(th)};
    }
    lay.points[ring(p, m)] = sq;
  }
  for (int p = 0; p < np; ++p) {
    for (int k = 0; k < m; ++k)
      lay.quads.push_back({ring(p, k), ring(p, k + 1), ring(p + 1, k + 1), ring(p + 1, k)});
    lay.edges.push_back({ring(p, 0), ring(p + 1, 0), kCylinder});
    const int side = p / n;
    if (side == 0 || side == 2) lay.edges.push_back({ring(p, m), ring(p + 1, m), kWalls});
  }

  // --- upstream block: (i, j), i = 0..nu along x, j = 0..n along y; i = nu is the square ---
  const Index base_up = static_cast<Index>(lay.points.size());
  auto up = [&](int i, int j) {
    return i == nu ? ring(np - j, m) : static_cast<Index>(base_up + i * (n + 1) + j);
  };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j <= n; ++j)
      lay.points.push_back({i == 0 ? 0.0 : x0 * i / nu, j == n ? h : grid_y(double(j) / n)});
  // --- downstream block: i = 0 is the square, i = nd the outflow ---
  const Index base_dn = static_cast<Index>(lay.points.size());
  auto dn = [&](int i, int j) {
    return i == 0 ? ring(n + j, m) : static_cast<Index>(base_dn + (i - 1) * (n + 1) + j);
  };
  for (int i = 1; i <= nd; ++i)
    for (int j = 0; j <= n; ++j)
      lay.points.push_back({i == nd ? kDfgLength : x1 + (kDfgLength - x1) * i / nd,
                            j == n ? h : grid_y(double(j) / n)});
  auto block = [&](auto&& vid, int ni, Index first_part, Index last_part) {
    for (int i = 0; i < ni; ++i) {
      for (int j = 0; j < n; ++j)
        lay.quads.push_back({vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1)});
      lay.edges.push_back({vid(i, 0), vid(i + 1, 0), kWalls});
      lay.edges.push_back({vid(i, n), vid(i + 1, n), kWalls});
    }
    for (int j = 0; j < n; ++j) {
      if (first_part != kNone) lay.edges.push_back({vid(0, j), vid(0, j + 1), first_part});
      if (last_part != kNone) lay.edges.push_back({vid(ni, j), vid(ni, j + 1), last_part});
    }
  };
  block(up, nu, kInflow, kNone);
  block(dn, nd, kNone, kOutflow);
  return lay;
}

void check_count(int value, const char* name) {
  if (value < 1)
    throw core::Error(std::string("DFG channel: ") + name + " must be >= 1, got " +
                      std::to_string(value));
}

}  // namespace

GeneratedMesh make_dfg_channel(const DfgSpec& spec) {
  check_count(spec.n_ring, "n_ring");
  check_count(spec.n_radial, "n_radial");
  check_count(spec.n_upstream, "n_upstream");
  check_count(spec.n_downstream, "n_downstream");
  check_count(spec.n_z, "n_z");
  const Layout lay = make_layout(spec);

  const Index n2 = static_cast<Index>(lay.points.size());
  const int nz = spec.n_z;
  std::vector<core::Vec3> vertices;
  vertices.reserve(static_cast<std::size_t>(n2) * (nz + 1));
  for (int l = 0; l <= nz; ++l) {
    const double z = l == nz ? kDfgHeight : kDfgHeight * l / nz;
    for (const Point2& p : lay.points) vertices.push_back({p[0], p[1], z});
  }
  std::vector<std::array<Index, 8>> hexes;
  std::vector<BoundaryQuad> boundary;
  hexes.reserve(lay.quads.size() * static_cast<std::size_t>(nz));
  for (Index l = 0; l < nz; ++l) {
    const Index lo = l * n2, hi = (l + 1) * n2;
    for (const auto& q : lay.quads)
      hexes.push_back(
          {q[0] + lo, q[1] + lo, q[2] + lo, q[3] + lo, q[0] + hi, q[1] + hi, q[2] + hi, q[3] + hi});
    for (const Edge2& e : lay.edges)
      boundary.push_back({{e.a + lo, e.b + lo, e.b + hi, e.a + hi}, e.part});
  }
  const Index top = nz * n2;
  for (const auto& q : lay.quads) {
    boundary.push_back({{q[0], q[3], q[2], q[1]}, kWalls});
    boundary.push_back({{q[0] + top, q[1] + top, q[2] + top, q[3] + top}, kWalls});
  }

  GeneratedMesh out;
  out.coarse = build_mesh_level(std::move(vertices), std::move(hexes), boundary,
                                {{"inflow"}, {"outflow"}, {"walls"}, {"cylinder"}});
  out.projections.resize(4);
  out.projections[kCylinder] = [](const core::Vec3& x) {
    const double dx = x.x - kDfgCylinderX, dy = x.y - kDfgCylinderY;
    const double rho = std::hypot(dx, dy);
    if (!(rho > 0)) return x;  // the axis is inside the obstacle, never a mesh point
    const double s = kDfgCylinderRadius / rho;
    return core::Vec3{kDfgCylinderX + s * dx, kDfgCylinderY + s * dy, x.z};
  };
  return out;
}

}  // namespace tumble::mesh
