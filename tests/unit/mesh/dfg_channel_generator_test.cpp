/// DFG channel generator: the fluid volume 2.5 H^2 - pi R^2 H and the cylinder area pi D H
/// are approached at second order, cylinder vertices lie on the circle on every level, the
/// planar inflow/outflow areas are H^2 exactly, the parts are the benchmark's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "mesh/dfg_channel_generator.hpp"
#include "mesh/mesh_quality.hpp"

using namespace tumble::mesh;

namespace {

constexpr double kPi = std::numbers::pi;
// The benchmark's numbers (shared/reference/dfg3d.md), not the generator's constants.
constexpr double kL = 2.5, kH = 0.41, kD = 0.1, kXc = 0.5, kYc = 0.2;

double volume(const MeshLevel& m) {
  double v = 0;
  for (double x : m.elem_volume) v += x;
  return v;
}

double part_area(const MeshLevel& m, const std::string& name) {
  const Index id = m.boundary_id(name);
  EXPECT_NE(id, kNone) << name;
  double a = 0;
  for (Index f : m.boundary_faces)
    if (m.face_boundary[f] == id) a += m.face_area[f];
  return a;
}

DfgSpec small_spec() {
  DfgSpec s;
  s.n_ring = 2;
  s.n_radial = 2;
  s.n_upstream = 2;
  s.n_downstream = 6;
  s.n_z = 2;
  return s;
}

}  // namespace

TEST(DfgChannelGenerator, VolumeAndCylinderAreaConvergeAtSecondOrder) {
  const DfgSpec spec = small_spec();
  const GeneratedMesh g = make_dfg_channel(spec);
  const Index n0 = g.coarse.num_elements();
  EXPECT_EQ(n0, (4 * 2 * 2 + 2 * (2 + 6)) * 2);
  const MeshHierarchy h(g.coarse, 3, g.projections);
  const double v_exact = kL * kH * kH - kPi * 0.25 * kD * kD * kH;
  const double a_cyl = kPi * kD * kH;
  // z = 0 and z = H have the cylinder's hole; y = 0 and y = H are full rectangles.
  const double a_walls = 2 * kL * kH + 2 * (kL * kH - kPi * 0.25 * kD * kD);
  std::vector<double> ev, ec, ew;
  for (int l = 0; l < h.num_levels(); ++l) {
    const MeshLevel& m = h.level(l);
    EXPECT_EQ(m.num_elements(), n0 << (3 * l));
    ev.push_back(std::abs(volume(m) - v_exact));
    ec.push_back(std::abs(part_area(m, "cylinder") - a_cyl));
    ew.push_back(std::abs(part_area(m, "walls") - a_walls));
    // The planar inflow/outflow rectangles are tiled exactly: sums of O(100..10^4) face
    // areas of size ~1e-3, round-off ~1e-16 each.
    EXPECT_NEAR(part_area(m, "inflow"), kH * kH, 1e-14) << "level " << l;
    EXPECT_NEAR(part_area(m, "outflow"), kH * kH, 1e-14) << "level " << l;
    // Cylinder vertices are projected onto the circle: round-off of coordinates ~0.5 only.
    const Index cyl = m.boundary_id("cylinder");
    double dev = 0;
    for (Index f : m.boundary_faces)
      if (m.face_boundary[f] == cyl)
        for (Index v : m.face_vertices[f]) {
          const auto& x = m.vertices[v];
          dev = std::max(dev, std::abs(std::hypot(x.x - kXc, x.y - kYc) - 0.5 * kD));
        }
    EXPECT_LE(dev, 1e-15) << "level " << l;
    const double q = compute_quality(m).min_scaled_jacobian;
    std::printf(
        "  level %d: %d elements, volume error %.3e, cylinder area error %.3e, "
        "walls area error %.3e, min scaled Jacobian %.4f\n",
        l, m.num_elements(), ev.back(), ec.back(), ew.back(), q);
    // O-grid corners of 45 degrees give 0.70 on the coarse level; refinement keeps the coarse
    // corner angles and only moves cylinder vertices by the sagitta.
    EXPECT_GT(q, 0.6) << "level " << l;
  }
  // Chord error of the inscribed polygon: (R^2/2)(2 pi - n sin(2 pi / n)) ~ n^-2, so the
  // observed orders must approach 2 (> 1.8 allowed for the coarse pair).
  for (int l = 1; l < h.num_levels(); ++l) {
    const double pv = std::log2(ev[l - 1] / ev[l]), pc = std::log2(ec[l - 1] / ec[l]);
    const double pw = std::log2(ew[l - 1] / ew[l]);
    std::printf("  levels %d/%d: order volume %.3f, cylinder %.3f, walls %.3f\n", l - 1, l, pv, pc,
                pw);
    EXPECT_GT(pv, 1.8);
    EXPECT_GT(pc, 1.8);
    EXPECT_GT(pw, 1.8);
  }
}

TEST(DfgChannelGenerator, CoarseVolumeIsThatOfTheInscribedRegularPolygon) {
  // The layout puts 4 n_ring cylinder points equally spaced in angle around the circle, so the
  // elements tile the channel minus the prism over the inscribed regular polygon, of area
  // (4 n_ring / 2) R^2 sin(2 pi / (4 n_ring)): the coarse volume must equal that to round-off.
  const DfgSpec spec = small_spec();
  const GeneratedMesh g = make_dfg_channel(spec);
  const double r = 0.5 * kD;
  const int np = 4 * spec.n_ring;
  const double polygon = 0.5 * np * r * r * std::sin(2 * kPi / np);
  // Sum of 64 element volumes ~6e-3 each: round-off ~1e-17 each.
  EXPECT_NEAR(volume(g.coarse), kL * kH * kH - polygon * kH, 1e-15);
}

TEST(DfgChannelGenerator, RingIsMirrorSymmetricAboutTheCylinderCentreLine) {
  // The lift of the benchmark is the small difference of the forces on the cylinder's two
  // halves (about 0.4 % of either), so the mesh near the cylinder must not favour one half:
  // every vertex within the last circular layer (radius R q^(M-1), q^M = 0.205 / 0.05) has its
  // mirror image about y = 0.2, on the coarse level and after refinement (the cylinder's
  // projection is radial, hence symmetric too). y = 0.2 is a grid line of the blocks for even
  // n_ring.
  DfgSpec spec;
  spec.n_z = 1;
  const GeneratedMesh g = make_dfg_channel(spec);
  const MeshHierarchy h(g.coarse, 1, g.projections);
  const double r_last =
      0.5 * kD * std::pow(0.5 * kH / (0.5 * kD), (spec.n_radial - 1.0) / spec.n_radial);
  for (int l = 0; l < 2; ++l) {
    const MeshLevel& m = h.level(l);
    int inner = 0;
    for (const auto& x : m.vertices) {
      if (std::hypot(x.x - kXc, x.y - kYc) > r_last * (1 + 1e-9)) continue;
      ++inner;
      bool found = false;
      for (const auto& y : m.vertices)
        if (std::abs(y.x - x.x) < 1e-12 && std::abs(y.y - (2 * kYc - x.y)) < 1e-12 &&
            std::abs(y.z - x.z) < 1e-12) {
          found = true;
          break;
        }
      EXPECT_TRUE(found) << "level " << l << ": no mirror image of (" << x.x << ", " << x.y << ", "
                         << x.z << ")";
    }
    EXPECT_GE(inner, 4 * spec.n_ring * spec.n_radial * 2);  // n_radial circles, two z planes
  }
  // The block grid: y = 0.2 is a vertex row at the inflow.
  int on_line = 0;
  for (const auto& x : g.coarse.vertices)
    if (x.x == 0.0 && x.y == kYc) ++on_line;
  EXPECT_EQ(on_line, 2);  // z = 0 and z = H
}

TEST(DfgChannelGenerator, DefaultSpecPartsAndQuality) {
  const GeneratedMesh g = make_dfg_channel(DfgSpec{});
  const MeshLevel& m = g.coarse;
  EXPECT_EQ(m.num_elements(), 560);  // (4*4*5 + 4*(3+12)) * 4
  ASSERT_EQ(m.boundary_parts.size(), 4u);
  EXPECT_EQ(m.boundary_parts[0].name, "inflow");
  EXPECT_EQ(m.boundary_parts[1].name, "outflow");
  EXPECT_EQ(m.boundary_parts[2].name, "walls");
  EXPECT_EQ(m.boundary_parts[3].name, "cylinder");
  ASSERT_EQ(g.projections.size(), 4u);
  EXPECT_FALSE(g.projections[0]);
  EXPECT_FALSE(g.projections[1]);
  EXPECT_FALSE(g.projections[2]);
  ASSERT_TRUE(g.projections[3]);
  const tumble::core::Vec3 y = g.projections[3]({0.5, 0.3, 0.1});
  EXPECT_NEAR(y.x, 0.5, 1e-16);
  EXPECT_NEAR(y.y, 0.25, 1e-16);
  EXPECT_EQ(y.z, 0.1);
  // Every boundary face lies on its plane / circle.
  for (Index f : m.boundary_faces) {
    const Index part = m.face_boundary[f];
    for (Index v : m.face_vertices[f]) {
      const auto& x = m.vertices[v];
      if (part == 0) {
        EXPECT_EQ(x.x, 0.0);
      } else if (part == 1) {
        EXPECT_EQ(x.x, kL);
      } else if (part == 2) {
        EXPECT_TRUE(x.y == 0.0 || x.y == kH || x.z == 0.0 || x.z == kH) << x.x << " " << x.y;
      } else {
        EXPECT_NEAR(std::hypot(x.x - kXc, x.y - kYc), 0.5 * kD, 1e-16);
      }
    }
  }
  const MeshQuality q = compute_quality(m);
  std::printf(
      "  default coarse level: %d elements, min scaled Jacobian %.4f, max aspect "
      "ratio %.2f\n",
      m.num_elements(), q.min_scaled_jacobian, q.max_aspect_ratio);
  EXPECT_GT(q.min_scaled_jacobian, 0.65);
}

TEST(DfgChannelGenerator, InvalidSpecsAreRejected) {
  for (int k = 0; k < 5; ++k) {
    DfgSpec s;
    (k == 0   ? s.n_ring
     : k == 1 ? s.n_radial
     : k == 2 ? s.n_upstream
     : k == 3 ? s.n_downstream
              : s.n_z) = 0;
    EXPECT_THROW(make_dfg_channel(s), tumble::core::Error) << k;
  }
}
