#include "simcore/physics_floor.h"

#include <chrono>

#include "simcore/field.h"
#include "simcore/physics.h"
#include "simcore/streams.h"

namespace teamtune::simcore {

PhysicsFloor physics_floor(const MatchConfig& config, double seconds, std::uint64_t seed) {
  Random random(seed);
  const Field field = Field::draw(config, random);
  Physics physics(config, field, seed);
  const int players = 2 * config.player.per_team;
  for (int i = 0; i < players; ++i) {
    physics.set_position(player_body(i), {random.uniform(-1, 1) * field.half_length(),
                                          random.uniform(-1, 1) * field.half_width(), config.player.radius});
  }
  const double max_force = config.drive.max_power * config.drive.force_factor;
  PhysicsFloor floor;
  floor.steps = static_cast<long>(seconds / config.physics.step);
  const auto start = std::chrono::steady_clock::now();
  for (long s = 0; s < floor.steps; ++s) {
    for (int i = 0; i < players; ++i) {
      physics.add_force(player_body(i), {random.uniform(-1, 1) * max_force, random.uniform(-1, 1) * max_force, 0});
    }
    physics.step(config.physics.step);
  }
  floor.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return floor;
}

}  // namespace teamtune::simcore
