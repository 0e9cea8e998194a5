/// VelocityChange (the steady-state criterion ||u^{n+1} - u^n|| / ||u^{n+1}||) on vectors with
/// hand-computed norms: a 3-4-5 triangle, a velocity that does not change, the zero cases, and
/// a size change.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fluid/velocity_change.hpp"

namespace {

using tumble::fluid::VelocityChange;
using V3 = std::array<tumble::linalg::Vector, 3>;

TEST(VelocityChange, RelativeEuclideanChangeOverAllComponents) {
  VelocityChange change(V3{{{0.0, 0.0}, {0.0}, {0.0}}});
  // u = (3, 0 | 0 | 4): ||u|| = 5, ||u - 0|| = 5 -> 1.
  EXPECT_DOUBLE_EQ(change.update(V3{{{3.0, 0.0}, {0.0}, {4.0}}}), 1.0);
  // u = (3, 1 | 0 | 4): difference (0, 1 | 0 | 0) -> 1 / sqrt(26).
  EXPECT_DOUBLE_EQ(change.update(V3{{{3.0, 1.0}, {0.0}, {4.0}}}), 1.0 / std::sqrt(26.0));
  EXPECT_EQ(change.update(V3{{{3.0, 1.0}, {0.0}, {4.0}}}), 0.0);  // steady
}

TEST(VelocityChange, ZeroVelocities) {
  VelocityChange change(V3{{{0.0}, {0.0}, {0.0}}});
  EXPECT_EQ(change.update(V3{{{0.0}, {0.0}, {0.0}}}), 0.0);  // at rest: no change
  change.update(V3{{{1.0}, {0.0}, {0.0}}});
  // A velocity that collapses to zero changed by 100 % of nothing: +inf, never "steady".
  EXPECT_EQ(change.update(V3{{{0.0}, {0.0}, {0.0}}}), std::numeric_limits<double>::infinity());
}

TEST(VelocityChange, SizeChangeIsAnError) {
  VelocityChange change(V3{{{0.0}, {0.0}, {0.0}}});
  EXPECT_THROW(change.update(V3{{{0.0, 1.0}, {0.0}, {0.0}}}), std::invalid_argument);
}

}  // namespace
