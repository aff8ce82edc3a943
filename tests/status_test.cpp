#include <gtest/gtest.h>

#include "crustfill/crustfill.h"

using namespace crustfill;

TEST(Status, NamesAreDistinctAndStable) {
  EXPECT_STREQ(statusName(Status::Ok), "ok");
  EXPECT_STREQ(statusName(Status::ParseError), "parse-error");
  EXPECT_STRNE(statusName(Status::AllCoplanar), statusName(Status::AllCollinear));
}

TEST(FillStrategy, RoundTripsThroughItsName) {
  for (FillStrategy s : {FillStrategy::Angle, FillStrategy::Length, FillStrategy::Neighbours,
                         FillStrategy::MinWeight, FillStrategy::None}) {
    FillStrategy parsed = FillStrategy::None;
    ASSERT_TRUE(parseFillStrategy(fillStrategyName(s), parsed));
    EXPECT_EQ(parsed, s);
  }
  FillStrategy out;
  EXPECT_FALSE(parseFillStrategy("bogus", out));
}
