#include <gtest/gtest.h>

#include "mitori/contact/cone.hpp"

namespace mitori::contact {
namespace {

TEST(Cone, UnitBoxLpFindsTheOptimum) {
  Eigen::MatrixXd a(1, 2);
  a << 1, -1;  // x >= y
  Eigen::VectorXd c(2);
  c << 1, 1;
  Eigen::VectorXd x;
  EXPECT_NEAR(maximize_in_unit_box(a, c, &x), 2.0, 1e-12);
  EXPECT_NEAR(x(0), 1.0, 1e-12);
  EXPECT_NEAR(x(1), 1.0, 1e-12);
  c << -1, 1;  // maximise y - x subject to y <= x: 0
  EXPECT_NEAR(maximize_in_unit_box(a, c, nullptr), 0.0, 1e-12);
}

TEST(Cone, ImplicitEqualitiesFromAPositiveCombination) {
  Eigen::MatrixXd a(4, 3);
  a << 1, 0, 0,   //
      0, 1, 0,    //
      -1, -1, 0,  //
      0, 0, 1;
  const auto eq = implicit_equalities(a);
  EXPECT_TRUE(eq[0]);
  EXPECT_TRUE(eq[1]);
  EXPECT_TRUE(eq[2]);
  EXPECT_FALSE(eq[3]);
  EXPECT_EQ(cone_dofs(a), (ConeDofs{0, 1, 2, 3, 2}));
}

TEST(Cone, RankHonoursTheTolerance) {
  Eigen::MatrixXd a(2, 3);
  a << 1, 0, 0, 1, 1e-12, 0;  // the same row up to rounding noise
  EXPECT_EQ(numerical_rank(a), 1);
  a(1, 1) = 1e-6;  // a real difference
  EXPECT_EQ(numerical_rank(a), 2);
}

}  // namespace
}  // namespace mitori::contact
