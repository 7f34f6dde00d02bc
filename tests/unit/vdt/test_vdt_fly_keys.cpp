#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fly_keys.hpp"

using vdt::cli::FlyAction;
using vdt::cli::FlyKeys;

TEST(FlyKeys, KeysStepTheIntentWithinLimits) {
  FlyKeys keys;
  EXPECT_EQ(keys.press('w'), FlyAction::SendVelocity);
  EXPECT_DOUBLE_EQ(keys.intent().forward_mps, 0.5);
  for (int i = 0; i < 20; ++i) keys.press(FlyKeys::kUp);
  EXPECT_DOUBLE_EQ(keys.intent().forward_mps, 3.0) << "held at the firmware limit";
  for (int i = 0; i < 10; ++i) keys.press('R');
  EXPECT_DOUBLE_EQ(keys.intent().down_mps, -1.5);
  keys.press(' ');
  EXPECT_DOUBLE_EQ(keys.intent().forward_mps, 0.0);
  EXPECT_DOUBLE_EQ(keys.intent().down_mps, 0.0);
}

TEST(FlyKeys, DiscreteCommandsAndQuit) {
  FlyKeys keys;
  keys.press('d');
  EXPECT_EQ(keys.press('t'), FlyAction::Takeoff);
  EXPECT_DOUBLE_EQ(keys.intent().right_mps, 0.0) << "a takeoff clears the velocity intent";
  EXPECT_EQ(keys.press('l'), FlyAction::Land);
  EXPECT_EQ(keys.press('h'), FlyAction::Hold);
  EXPECT_EQ(keys.press('x'), FlyAction::TransitionFw);
  EXPECT_EQ(keys.press('c'), FlyAction::TransitionMc);
  EXPECT_EQ(keys.press(27), FlyAction::Quit);
  EXPECT_EQ(keys.press('z'), FlyAction::None);
}

TEST(FlyKeys, ForwardIsAlongTheHeading) {
  FlyKeys keys;
  keys.press('w');
  keys.press('w');  // 1 m/s forward
  keys.press('d');  // 0.5 m/s right
  auto north = keys.velocity_ned(0.0);
  EXPECT_NEAR(north.x(), 1.0, 1e-12);
  EXPECT_NEAR(north.y(), 0.5, 1e-12);
  auto east = keys.velocity_ned(std::numbers::pi / 2);  // heading east: forward is +y, right is -x (south)
  EXPECT_NEAR(east.x(), -0.5, 1e-12);
  EXPECT_NEAR(east.y(), 1.0, 1e-12);
}
