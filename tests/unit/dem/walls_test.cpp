/// Wall surfaces: signed distances and normals against closed-form geometry (planes, a
/// cylinder from inside and outside, a surface of revolution that is a cylinder or a cone).
#include <gtest/gtest.h>

#include <cmath>

#include "dem/walls.hpp"

using tumble::core::Vec3;
using namespace tumble::dem;

namespace {
tumble::dem::DemParams params_with(tumble::dem::WallParams w) {
  tumble::dem::DemParams p;
  tumble::dem::MaterialParams m;
  m.name = "steel";
  p.materials.push_back(m);
  w.material = "steel";
  p.walls.push_back(w);
  return p;
}
// Round-off of a few operations on O(1) coordinates.
constexpr double kTol = 1e-14;
}  // namespace

TEST(Walls, BoxExpandsIntoSixInwardPlanes) {
  tumble::dem::WallParams w;
  w.name = "box";
  w.kind = tumble::dem::WallKind::box;
  w.box_min = {0, 0, 0};
  w.box_max = {1, 2, 3};
  const auto s = make_wall_surfaces(params_with(w));
  ASSERT_EQ(s.size(), 6u);
  const Vec3 x{0.25, 1.5, 1.0};
  const double expected[6] = {0.25, 0.75, 1.5, 0.5, 1.0, 2.0};
  for (int k = 0; k < 6; ++k) {
    Vec3 n;
    EXPECT_NEAR(s[k].distance(x, n), expected[k], kTol) << s[k].name;
    EXPECT_NEAR(norm(n), 1.0, kTol);
    // The normal points into the box: moving along it increases the distance.
    Vec3 n2;
    EXPECT_GT(s[k].distance(x + 0.01 * n, n2), expected[k]);
  }
}

TEST(Walls, CylinderInsideAndOutside) {
  tumble::dem::WallParams w;
  w.name = "tube";
  w.kind = tumble::dem::WallKind::cylinder;
  w.point = {1, 1, 0};
  w.axis = {0, 0, 2};  // not unit: must be normalised
  w.radius = 0.5;
  auto s = make_wall_surfaces(params_with(w));
  Vec3 n;
  EXPECT_NEAR(s[0].distance({1.3, 1.0, 7.0}, n), 0.2, kTol);
  EXPECT_NEAR(n.x, -1.0, kTol);
  w.inside = false;
  s = make_wall_surfaces(params_with(w));
  EXPECT_NEAR(s[0].distance({1.0, 2.0, -3.0}, n), 0.5, kTol);
  EXPECT_NEAR(n.y, 1.0, kTol);
}

TEST(Walls, RevolutionWithConstantProfileIsACylinder) {
  tumble::dem::WallParams w;
  w.name = "rev";
  w.kind = tumble::dem::WallKind::revolution;
  w.point = {0, 0, 0};
  w.axis = {0, 0, 1};
  w.profile = {{-1.0, 0.4}, {0.0, 0.4}, {2.0, 0.4}};
  const auto s = make_wall_surfaces(params_with(w));
  Vec3 n;
  const double d = s[0].distance({0.1, 0.2, 0.5}, n);
  EXPECT_NEAR(d, 0.4 - std::sqrt(0.05), kTol);
  EXPECT_NEAR(n.z, 0.0, kTol);
  EXPECT_NEAR(n.x, -0.1 / std::sqrt(0.05), kTol);
  // A point outside the tube (penetrated) has a negative distance, normal still inward.
  EXPECT_NEAR(s[0].distance({0.5, 0.0, 1.0}, n), -0.1, kTol);
  EXPECT_NEAR(n.x, -1.0, kTol);
}

TEST(Walls, RevolutionConeDistanceIsPerpendicular) {
  // r(s) = 1 - s/2 for s in [0, 1]: the distance from an interior point to the cone is the
  // perpendicular distance in the meridional plane, (r(s) - rho) cos(atan(1/2)).
  tumble::dem::WallParams w;
  w.name = "cone";
  w.kind = tumble::dem::WallKind::revolution;
  w.axis = {0, 0, 1};
  w.profile = {{0.0, 1.0}, {1.0, 0.5}};
  const auto s = make_wall_surfaces(params_with(w));
  Vec3 n;
  const double rho = 0.3, z = 0.5;
  const double expected = (1.0 - z / 2 - rho) * std::cos(std::atan(0.5));
  EXPECT_NEAR(s[0].distance({0.0, rho, z}, n), expected, kTol);
  EXPECT_NEAR(norm(n), 1.0, kTol);
  EXPECT_LT(n.y, 0.0);  // points towards the axis
  EXPECT_LT(n.z, 0.0);  // and towards the narrow end, perpendicular to the cone
  EXPECT_NEAR(n.z / n.y, 0.5, kTol);
}
