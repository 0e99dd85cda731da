// The shared geometry of the interface target (autonomy/interface/autonomy/geometry.hpp).
#include "autonomy/geometry.hpp"

#include <gtest/gtest.h>

using namespace adit;

TEST(Geometry, WrapPiStaysInMinusPiToPiWithPiAtTheBoundary) {
  EXPECT_NEAR(wrapPi(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(wrapPi(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_EQ(wrapPi(kPi), kPi);
  EXPECT_EQ(wrapPi(-kPi), kPi);  // the boundary belongs to +pi
  EXPECT_EQ(wrapPi(3 * kPi), kPi);
  EXPECT_EQ(wrapPi(0.25), 0.25);  // exact inside the range
  EXPECT_NEAR(wrapPi(1e6 + 0.5), std::remainder(1e6 + 0.5, 2 * kPi), 0);
  for (double a = -20; a < 20; a += 0.37) {
    const double w = wrapPi(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-12);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-12);
  }
}

TEST(Geometry, YawOfAndDegreesAgreeWithTheirDefinitions) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(radians(30.0), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(radians(10.0), Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(degrees(yawOf(q)), 30.0, 1e-12);
  EXPECT_EQ(radians(180.0), kPi);
  autonomy::StateEstimate x;
  x.p_WB = {1, 2, 3};
  x.q_WB = q;
  EXPECT_TRUE(T_WB(x).isApprox(Eigen::Translation3d(x.p_WB) * q));
}
