// The approach half of kick_to refined by a policy (docs/LEARNING.md, "The learned kick").
// The kick itself stays the skill's own rule (in reach, behind the ball, aligned with the
// target within the skill's tolerance), judged on the ball as last seen relative to the
// player rather than on the world-frame estimate; what a policy chooses each cycle until
// then is a change of the learned kick's plan (Skills::kick_to: straight to the kick spot
// from behind the ball, a tight swing round it from elsewhere): its waypoint turned round
// the ball, and how hard to stop at the spot.
//
// Everything a policy sees is the player's own world model, at the time its command takes
// effect; nothing of the simulator's truth.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>

#include "agent/commands.h"
#include "agent/world_model.h"

namespace teamtune::agent {

// Features, each about [-1, 1], in the frame of the kick line through the ball where the
// player can meet it (its predicted position):
//   0  g / (g + 1 m): the gap between the player's and the ball's surfaces
//   1  beta / pi: where the player stands round the ball, counter-clockwise from the spot
//      straight behind it (0: on the kick line behind the ball, +-1: in front of it)
//   2  own velocity towards the ball / top speed
//   3  own velocity across (counter-clockwise) / top speed
//   4  ball velocity along the kick direction / 5 m/s (clipped)
//   5  ball velocity across the kick direction / 5 m/s (clipped)
inline constexpr int kKickFeatureCount = 6;
using KickFeatures = std::array<double, kKickFeatureCount>;

// An action, each component in [-1, 1]:
//   0  the waypoint of a swing round the ball turned round it by component x 45 degrees
//      (counter-clockwise positive); the kick spot, where the plan stops, is not turned
//      (off the kick line no kick is due)
//   1  how hard to stop at the kick spot behind the ball: Skills::stop_from's horizon is
//      0.2 s x 2^(component / 2), 0.14-0.28 s (a shorter one asks for more force per metre
//      and per m/s still to lose). Waypoints the plan swings past at speed are driven to by
//      go_to, as the hand-coded skill does.
inline constexpr int kKickActionCount = 2;
using KickAction = std::array<double, kKickActionCount>;

KickFeatures kick_features(const WorldModel& world, const Eigen::Vector2d& target);

// Where to go and how: pass `waypoint` at `speed` (Skills::go_to), or, at speed 0, come to
// rest there with Skills::stop_from over `horizon`.
struct ApproachPlan {
  Eigen::Vector2d waypoint = Eigen::Vector2d::Zero();  // m
  double speed = 0;                                     // m/s
  double horizon = 0;                                   // s
};

// The plan changed by `action` round the ball at `ball`.
ApproachPlan refined_approach(const ApproachPlan& plan, const Eigen::Vector2d& ball, const KickAction& action);

// The potential-based shaping of learning the approach (Ng, Harada & Russell 1999): minus
// a rough estimate of the seconds still needed, from the features: close the gap, go round
// the ball at kick distance to the kick line, at top speed.
double kick_shaping_potential(const KickFeatures& features, const WorldModel& world);

// Who picks the action: a trained policy, or a learner while it trains (which also reads
// the cycle's time and the field's sizes from the world model).
class KickApproach {
 public:
  virtual ~KickApproach() = default;
  virtual KickAction act(const KickFeatures& features, const WorldModel& world) = 0;
  // An approach in the same state (PlayerAgent::clone, for snapshots of a match).
  virtual std::unique_ptr<KickApproach> clone() const = 0;
};

}  // namespace teamtune::agent
