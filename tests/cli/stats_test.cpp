#include "cli/stats.hpp"

#include <gtest/gtest.h>

using namespace adit;

TEST(Stats, ClopperPearsonMatchesPublishedValues) {
  Interval r = clopperPearson(0, 30);
  EXPECT_EQ(r.lo, 0.0);
  EXPECT_NEAR(r.hi, 0.1157, 5e-5);  // 1 - 0.025^(1/30)
  r = clopperPearson(3, 100);
  EXPECT_NEAR(r.lo, 0.00619, 5e-5);
  EXPECT_NEAR(r.hi, 0.08518, 5e-5);
  r = clopperPearson(100, 100);
  EXPECT_NEAR(r.lo, 0.96378, 5e-5);  // 0.025^(1/100)
  EXPECT_EQ(r.hi, 1.0);
  r = clopperPearson(5, 10);
  EXPECT_NEAR(r.lo, 0.18709, 5e-5);
  EXPECT_NEAR(r.hi, 0.81291, 5e-5);
  EXPECT_THROW(clopperPearson(3, 2), std::invalid_argument);
}

TEST(Stats, IncompleteBetaIsTheBinomialTail) {
  // P(X >= 3) for X ~ Bin(10, 0.2) = I_0.2(3, 8)
  EXPECT_NEAR(incompleteBeta(3, 8, 0.2), 0.3222004736, 1e-9);
  EXPECT_NEAR(incompleteBeta(1, 1, 0.37), 0.37, 1e-12);
}

TEST(Stats, SprtDecidesEachWayAndWaitsInBetween) {
  Sprt t;
  t.p0 = 0.05;
  t.p1 = 0.20;
  EXPECT_EQ(t.decide(0, 5), "continue");
  EXPECT_EQ(t.decide(0, 60), "accept H0");  // no near miss in 60 runs: rate below 5 %
  EXPECT_EQ(t.decide(6, 12), "accept H1");  // half the runs: well above 20 %
}
