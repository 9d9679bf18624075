// The physics floor of `teamtune bench` (simcore/physics_floor.h): the steps of the time
// asked for, timed.
#include "simcore/physics_floor.h"

#include <gtest/gtest.h>

namespace teamtune::simcore {
namespace {

TEST(PhysicsFloorTest, StepsTheSimulatedTimeAndTimesIt) {
  const MatchConfig config;
  const PhysicsFloor floor = physics_floor(config, 3.0, 1);
  EXPECT_EQ(floor.steps, static_cast<long>(3.0 / config.physics.step));
  EXPECT_GT(floor.wall_seconds, 0);
  const PhysicsFloor none = physics_floor(config, 0, 1);
  EXPECT_EQ(none.steps, 0);
}

}  // namespace
}  // namespace teamtune::simcore
