// Wall triangulation: areas of the clipped planes, cylinders and surfaces of revolution equal
// the closed forms of the exact polygons / inscribed polyhedra; vertices lie on the analytic
// surfaces; every triangle's normal points to the particle side; walls.h5 / walls.xdmf read
// back with the HDF5 C API.
#include "io/wall_mesh.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>

#include "core/error.hpp"

namespace fs = std::filesystem;
using tumble::core::Vec3;
using tumble::dem::SurfaceKind;
using tumble::dem::WallSurface;
using tumble::io::triangulate_walls;
using tumble::io::WallMesh;

namespace {

constexpr double pi = std::numbers::pi;

tumble::dem::DemParams domain(Vec3 lo, Vec3 hi) {
  tumble::dem::DemParams p;
  p.domain_min = lo;
  p.domain_max = hi;
  return p;
}

WallSurface plane(Vec3 point, Vec3 normal) {
  WallSurface w;
  w.kind = SurfaceKind::plane;
  w.name = "plane";
  w.point = point;
  w.direction = normal;
  return w;
}

double area(const WallMesh& m, int surface = -1) {
  double a = 0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    if (surface >= 0 && m.surface[t] != surface) continue;
    const auto& tri = m.triangles[t];
    a += 0.5 * tumble::core::norm(tumble::core::cross(m.vertices[tri[1]] - m.vertices[tri[0]],
                                                      m.vertices[tri[2]] - m.vertices[tri[0]]));
  }
  return a;
}

/// Geometric normal of triangle t (from the winding), unit.
Vec3 winding_normal(const WallMesh& m, std::size_t t) {
  const auto& tri = m.triangles[t];
  const Vec3 n = tumble::core::cross(m.vertices[tri[1]] - m.vertices[tri[0]],
                                     m.vertices[tri[2]] - m.vertices[tri[0]]);
  return n / tumble::core::norm(n);
}

Vec3 centroid(const WallMesh& m, std::size_t t) {
  const auto& tri = m.triangles[t];
  return (m.vertices[tri[0]] + m.vertices[tri[1]] + m.vertices[tri[2]]) / 3.0;
}

void expect_consistent(const WallMesh& m) {
  ASSERT_EQ(m.surface.size(), m.triangles.size());
  ASSERT_EQ(m.normal.size(), m.triangles.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    for (auto v : m.triangles[t]) ASSERT_LT(static_cast<std::size_t>(v), m.vertices.size());
    // The stored normal is the winding normal (round-off only: 1e-12).
    EXPECT_LT(tumble::core::norm(m.normal[t] - winding_normal(m, t)), 1e-12);
  }
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

// Plane z = 0.25 in [0,1]x[0,2]x[0,3]: the rectangle 1 x 2. Area to 1e-14 (round-off of a
// few clipping interpolations on O(1) numbers); every vertex on the plane and in the box.
TEST(WallMesh, AxisPlaneClippedToDomainIsTheCrossSection) {
  const auto params = domain({0, 0, 0}, {1, 2, 3});
  const WallSurface w = plane({5, 5, 0.25}, {0, 0, 2});  // non-unit normal is normalised
  const WallMesh m = triangulate_walls(std::span(&w, 1), params);
  expect_consistent(m);
  EXPECT_NEAR(area(m), 2.0, 1e-14);
  for (const Vec3& v : m.vertices) {
    EXPECT_NEAR(v.z, 0.25, 1e-15);
    EXPECT_GE(v.x, -1e-15);
    EXPECT_LE(v.x, 1 + 1e-15);
    EXPECT_GE(v.y, -1e-15);
    EXPECT_LE(v.y, 2 + 1e-15);
  }
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    EXPECT_NEAR(tumble::core::dot(m.normal[t], Vec3{0, 0, 1}), 1.0, 1e-15);
  }
}

// Plane through the centre of the unit cube with normal (1,1,1): a regular hexagon of side
// sqrt(2)/2, area 3 sqrt(3)/4. A plane on a face of the domain is kept (area 1); a plane
// outside the domain gives nothing.
TEST(WallMesh, ObliqueFaceAndOutsidePlanes) {
  const auto params = domain({0, 0, 0}, {1, 1, 1});
  const WallSurface hex = plane({0.5, 0.5, 0.5}, {1, 1, 1});
  const WallMesh mh = triangulate_walls(std::span(&hex, 1), params);
  expect_consistent(mh);
  EXPECT_EQ(mh.vertices.size(), 6u);
  EXPECT_NEAR(area(mh), 3.0 * std::sqrt(3.0) / 4.0, 1e-14);
  const WallSurface face = plane({0, 0, 0}, {1, 0, 0});
  EXPECT_NEAR(area(triangulate_walls(std::span(&face, 1), params)), 1.0, 1e-14);
  const WallSurface out = plane({0, 0, 1.5}, {0, 0, -1});
  EXPECT_TRUE(triangulate_walls(std::span(&out, 1), params).triangles.empty());
}

// A box container smaller than the domain: its six faces are clipped to the box, so the total
// area is 2(ab + bc + ca) and each face's normal points inwards (towards the box centre).
TEST(WallMesh, BoxFacesAreClippedToTheBox) {
  auto params = domain({-1, -1, -1}, {3, 3, 3});
  tumble::dem::WallParams box;
  box.kind = tumble::dem::WallKind::box;
  box.box_min = {0, 0, 0};
  box.box_max = {0.5, 1.0, 2.0};
  params.walls.push_back(box);
  std::vector<WallSurface> faces;
  for (int k = 0; k < 3; ++k) {
    for (int side = 0; side < 2; ++side) {
      Vec3 p = side ? box.box_max : box.box_min, n{};
      n[k] = side ? -1.0 : 1.0;
      faces.push_back(plane(p, n));
      faces.back().wall_index = 0;
    }
  }
  const WallMesh m = triangulate_walls(faces, params);
  expect_consistent(m);
  EXPECT_NEAR(area(m), 2.0 * (0.5 * 1.0 + 1.0 * 2.0 + 2.0 * 0.5), 1e-13);
  const Vec3 centre{0.25, 0.5, 1.0};
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    EXPECT_GT(tumble::core::dot(m.normal[t], centre - centroid(m, t)), 0.0);
  }
}

// Cylinder R = 0.5 about the z axis through (1,1), domain height 3: the inscribed n-gon prism
// has lateral area n * 2R sin(pi/n) * L exactly (1e-12 relative), which is 2 pi R L to
// pi^2/(6 n^2) = 1.8e-4 for n = 96. Vertices at distance R from the axis, z in {0, 3};
// normals point to the axis when particles are inside, away when outside.
TEST(WallMesh, CylinderIsInscribedPrismOverDomainHeight) {
  const auto params = domain({0, 0, 0}, {2, 2, 3});
  WallSurface w;
  w.kind = SurfaceKind::cylinder;
  w.point = {1, 1, 7};
  w.direction = {0, 0, -1};
  w.radius = 0.5;
  const int n = 96;
  for (bool inside : {true, false}) {
    w.inside = inside;
    const WallMesh m = triangulate_walls(std::span(&w, 1), params, n);
    expect_consistent(m);
    const double exact = n * 2 * 0.5 * std::sin(pi / n) * 3.0;
    EXPECT_NEAR(area(m), exact, 1e-12 * exact);
    EXPECT_NEAR(area(m) / (2 * pi * 0.5 * 3.0), 1.0, 2e-4);
    for (const Vec3& v : m.vertices) {
      EXPECT_NEAR(std::hypot(v.x - 1, v.y - 1), 0.5, 1e-15);
      EXPECT_TRUE(std::abs(v.z) < 1e-15 || std::abs(v.z - 3) < 1e-15) << v.z;
    }
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      const Vec3 c = centroid(m, t);
      const Vec3 to_axis{1 - c.x, 1 - c.y, 0};
      EXPECT_EQ(tumble::core::dot(m.normal[t], to_axis) > 0, inside);
    }
  }
}

// Revolution profile (s, r) = (0, 1), (2, 0.5), (3, 0) about an oblique axis: band j of the
// polyhedron is n planar isosceles trapezoids with parallel sides 2 r sin(pi/n) and height
// sqrt(ds^2 + (dr cos(pi/n))^2); the last band closes on an apex. Sum to 1e-12 relative.
TEST(WallMesh, RevolutionSurfaceMatchesPolyhedralArea) {
  const auto params = domain({-5, -5, -5}, {5, 5, 5});
  WallSurface w;
  w.kind = SurfaceKind::revolution;
  w.point = {0.1, 0.2, 0.3};
  w.direction = Vec3{1, 2, 2} / 3.0;
  w.profile = {{0, 1}, {2, 0.5}, {3, 0}};
  w.inside = true;
  const int n = 64;
  const WallMesh m = triangulate_walls(std::span(&w, 1), params, n);
  expect_consistent(m);
  double exact = 0;
  for (std::size_t j = 0; j + 1 < w.profile.size(); ++j) {
    const double ds = w.profile[j + 1][0] - w.profile[j][0];
    const double dr = w.profile[j + 1][1] - w.profile[j][1];
    const double h = std::sqrt(ds * ds + dr * dr * std::cos(pi / n) * std::cos(pi / n));
    exact += n * (w.profile[j][1] + w.profile[j + 1][1]) * std::sin(pi / n) * h;
  }
  EXPECT_NEAR(area(m), exact, 1e-12 * exact);
  EXPECT_EQ(m.vertices.size(), 2u * n + 1u);  // two rings and the apex
  EXPECT_EQ(m.triangles.size(), 3u * n);      // 2n in the frustum band, n in the cone
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const Vec3 c = centroid(m, t) - w.point;
    const Vec3 radial = c - tumble::core::dot(c, w.direction) * w.direction;
    EXPECT_LT(tumble::core::dot(m.normal[t], radial), 0.0);  // inside: towards the axis
  }
}

TEST(WallMesh, RejectsBadInput) {
  const auto params = domain({0, 0, 0}, {1, 1, 1});
  WallSurface w = plane({0, 0, 0}, {0, 0, 0});
  EXPECT_THROW(triangulate_walls(std::span(&w, 1), params), tumble::core::Error);
  w.kind = SurfaceKind::cylinder;
  w.direction = {0, 0, 1};
  w.radius = 0;
  EXPECT_THROW(triangulate_walls(std::span(&w, 1), params), tumble::core::Error);
  w.radius = 0.1;
  EXPECT_THROW(triangulate_walls(std::span(&w, 1), params, 2), tumble::core::Error);
}

// walls.h5 holds the mesh exactly; walls.xdmf references its datasets with matching sizes.
TEST(WallMesh, WritesHdf5AndXdmf) {
  const fs::path dir = fs::path(TUMBLE_TEST_TMP) / "io_walls";
  fs::remove_all(dir);
  const auto params = domain({0, 0, 0}, {1, 1, 1});
  std::vector<WallSurface> walls{plane({0, 0, 0}, {0, 0, 1}), plane({0, 0, 0}, {1, 0, 0})};
  walls[1].material = 3;
  walls[1].wall_index = 1;
  walls[1].velocity = {0.25, 0, 0};
  const WallMesh m = triangulate_walls(walls, params);
  ASSERT_TRUE(tumble::io::write_walls(dir, m, walls));
  EXPECT_FALSE(tumble::io::write_walls(dir / "none", WallMesh{}, walls));
  EXPECT_FALSE(fs::exists(dir / "none" / "walls.xdmf"));

  const hid_t f = H5Fopen((dir / "walls.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  auto read = [&](const char* name, hid_t type, void* buf, std::vector<hsize_t>& dims) {
    const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    ASSERT_GE(d, 0) << name;
    const hid_t s = H5Dget_space(d);
    dims.resize(static_cast<std::size_t>(H5Sget_simple_extent_ndims(s)));
    H5Sget_simple_extent_dims(s, dims.data(), nullptr);
    H5Sclose(s);
    EXPECT_GE(H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf), 0);
    H5Dclose(d);
  };
  const std::size_t nt = m.triangles.size(), nv = m.vertices.size();
  std::vector<hsize_t> dims;
  std::vector<double> xyz(3 * nv);
  read("vertices", H5T_NATIVE_DOUBLE, xyz.data(), dims);
  EXPECT_EQ(dims, (std::vector<hsize_t>{nv, 3}));
  for (std::size_t i = 0; i < nv; ++i) {
    for (int c = 0; c < 3; ++c) EXPECT_EQ(xyz[3 * i + c], m.vertices[i][c]);
  }
  std::vector<std::int64_t> tri(3 * nt);
  read("triangles", H5T_NATIVE_INT64, tri.data(), dims);
  EXPECT_EQ(dims, (std::vector<hsize_t>{nt, 3}));
  for (std::size_t t = 0; t < nt; ++t) {
    for (int c = 0; c < 3; ++c) EXPECT_EQ(tri[3 * t + c], m.triangles[t][c]);
  }
  std::vector<std::int32_t> mat(nt), wi(nt);
  std::vector<double> vel(3 * nt);
  read("material", H5T_NATIVE_INT32, mat.data(), dims);
  read("wall_index", H5T_NATIVE_INT32, wi.data(), dims);
  read("velocity", H5T_NATIVE_DOUBLE, vel.data(), dims);
  for (std::size_t t = 0; t < nt; ++t) {
    const bool second = m.surface[t] == 1;
    EXPECT_EQ(mat[t], second ? 3 : 0);
    EXPECT_EQ(wi[t], second ? 1 : 0);
    EXPECT_EQ(vel[3 * t], second ? 0.25 : 0.0);
  }
  H5Fclose(f);

  const std::string xml = slurp(dir / "walls.xdmf");
  EXPECT_NE(xml.find("TopologyType=\"Triangle\" NumberOfElements=\"" + std::to_string(nt) + "\""),
            std::string::npos);
  EXPECT_NE(xml.find("Dimensions=\"" + std::to_string(nv) +
                     " 3\" NumberType=\"Float\" "
                     "Precision=\"8\" Format=\"HDF\">walls.h5:/vertices<"),
            std::string::npos);
  const std::regex item(R"re(Format="HDF">walls\.h5:/(\w+)</DataItem>)re");
  int items = 0;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), item); it != std::sregex_iterator();
       ++it) {
    ++items;
  }
  EXPECT_EQ(items, 7);  // triangles, vertices + 5 cell attributes
}
