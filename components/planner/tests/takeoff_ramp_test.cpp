#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "mav_planner/takeoff_ramp.hpp"

namespace mav::planner {
namespace {

TEST(TakeoffRamp, RisesLinearlyFromTheStartSpeedToTheCruise) {
  const TakeoffRamp r{0.75, 4.0};
  EXPECT_DOUBLE_EQ(takeoff_speed_mps(r, 3.0, 0.0), 0.75);
  EXPECT_DOUBLE_EQ(takeoff_speed_mps(r, 3.0, 1.0), 0.75 + 2.25 / 4.0);
  EXPECT_DOUBLE_EQ(takeoff_speed_mps(r, 3.0, 2.0), 1.875);
  EXPECT_DOUBLE_EQ(takeoff_speed_mps(r, 3.0, 4.0), 3.0);
  EXPECT_DOUBLE_EQ(takeoff_speed_mps(r, 3.0, 100.0), 3.0);
  EXPECT_DOUBLE_EQ(takeoff_speed_mps(r, 3.0, -1.0), 0.75);  // before the first plan
  EXPECT_DOUBLE_EQ(takeoff_speed_mps(r, 3.0, std::numeric_limits<double>::quiet_NaN()), 0.75);
}

TEST(TakeoffRamp, NeverAboveTheCruiseAndOffWithoutARamp) {
  EXPECT_DOUBLE_EQ(takeoff_speed_mps(TakeoffRamp{2.0, 4.0}, 1.5, 0.0), 1.5);
  EXPECT_DOUBLE_EQ(takeoff_speed_mps(TakeoffRamp{2.0, 4.0}, 1.5, 3.0), 1.5);
  EXPECT_DOUBLE_EQ(takeoff_speed_mps(TakeoffRamp{0.75, 0.0}, 1.5, 0.0), 1.5);
}

TEST(TakeoffRamp, RefusesSpeedsAndDurationsOutOfRange) {
  EXPECT_NO_THROW((TakeoffRamp{}.validate()));
  EXPECT_THROW((TakeoffRamp{0.0, 4.0}.validate()), std::invalid_argument);
  EXPECT_THROW((TakeoffRamp{11.0, 4.0}.validate()), std::invalid_argument);
  EXPECT_THROW((TakeoffRamp{1.0, -1.0}.validate()), std::invalid_argument);
  EXPECT_THROW((TakeoffRamp{std::numeric_limits<double>::quiet_NaN(), 4.0}.validate()), std::invalid_argument);
}

}  // namespace
}  // namespace mav::planner
