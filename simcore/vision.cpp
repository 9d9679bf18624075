#include "simcore/vision.h"

#include <cmath>
#include <numbers>

#include "agent/field.h"

namespace teamtune::simcore {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

}  // namespace

FlagTable flag_table(const pitch::FieldGeometry& geometry, Side side) {
  FlagTable table;
  for (int i = 0; i < agent::kFlagCount; ++i) {
    const Eigen::Vector2d own = agent::flag_position(static_cast<agent::Flag>(i), geometry);
    const Eigen::Vector2d world = to_world_frame(own, side);
    table[i] = {world.x(), world.y(), 0};
  }
  return table;
}

void take_vision(const VisionConfig& config, const Physics& physics, const FlagTable& flags, int viewer,
                 Side side, int per_team, const Eigen::Vector3d& calibration, double time, Random& random,
                 agent::Vision& out) {
  const double noise = config.noise;
  const Eigen::Vector3d eye = physics.position(player_body(viewer));
  const Eigen::Vector3d offset = calibration * (config.calibration * noise);
  const double distance_sigma = config.distance_sigma * noise / 100.0;
  const double theta_sigma = config.theta_sigma * noise;
  const double phi_sigma = config.phi_sigma * noise;

  // world position -> noisy polar sighting in the team's frame; false if too close
  auto sight = [&](const Eigen::Vector3d& world, agent::Polar& polar) {
    const Eigen::Vector3d relative = to_team_frame(Eigen::Vector3d(world - eye), side) + offset;
    const double distance = relative.norm();
    if (distance < config.min_distance) return false;
    const double theta = std::atan2(relative.y(), relative.x()) * kRadToDeg;
    const double phi = 90.0 - std::acos(relative.z() / distance) * kRadToDeg;
    polar.distance = distance + random.normal() * distance_sigma * distance;
    polar.theta = theta + random.normal() * theta_sigma;
    polar.phi = phi + random.normal() * phi_sigma;
    return true;
  };

  out.taken_at = time;
  for (int i = 0; i < agent::kFlagCount; ++i) out.flag_seen[i] = sight(flags[i], out.flags[i]);
  out.ball_seen = sight(physics.position(kBallBody), out.ball);
  out.player_count = 0;
  const int players = 2 * per_team;
  for (int i = 0; i < players; ++i) {
    if (i == viewer) continue;
    agent::PlayerSighting& seen = out.players[out.player_count];
    if (!sight(physics.position(player_body(i)), seen.where)) continue;
    const Side team = i < per_team ? Side::kLeft : Side::kRight;
    seen.teammate = team == side;
    seen.unum = static_cast<std::uint8_t>(i % per_team + 1);
    ++out.player_count;
  }
}

}  // namespace teamtune::simcore
