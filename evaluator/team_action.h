// Team actions a^T (seed §2.1): one plan for the whole team, from a small catalogue.
// Each names its main players; everyone else takes a formation position.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "evaluator/situation.h"
#include "evaluator/world_situation.h"

namespace teamtune::evaluator {

enum class TeamActionKind : std::uint8_t {
  kPass,           // player -> receiver, to its feet
  kPassIntoSpace,  // player -> receiver, into the space ahead of it
  kDribble,        // player takes the ball along a direction (variant: forward, left, right)
  kShoot,          // player shoots (variant: right post, centre, left post)
  kClear,          // player kicks the ball far upfield
  kPress,          // player goes for the ball; the others mark
  kFormation,      // nobody goes for the ball; everybody takes position
};
inline constexpr int kTeamActionKinds = 7;

enum Variant : std::uint8_t {
  kForward = 0, kLeft = 1, kRight = 2,            // dribble directions (own frame)
  kRightPost = 0, kCentre = 1, kLeftPost = 2,     // shot targets
};

struct TeamAction {
  TeamActionKind kind = TeamActionKind::kFormation;
  int player = 0;    // uniform number of the main player (0 for formation)
  int receiver = 0;  // of a pass
  int variant = 0;

  // A stable identity, ordered as the catalogue (kind, player, receiver, variant):
  // equal codes are the same plan, the lower code wins a tie.
  std::int32_t code() const { return (static_cast<int>(kind) << 16) | (player << 10) | (receiver << 4) | variant; }
  static TeamAction from_code(std::int32_t code);
  std::string name() const;  // e.g. "pass 5->7", "shoot 9 left_post"
  bool operator==(const TeamAction& other) const { return code() == other.code(); }
};

// The candidates for a tactical situation, in catalogue order.
std::vector<TeamAction> candidate_actions(TacticalSituation situation, const WorldSituation& world,
                                          const BallAnalysis& ball);

// Where a team action sends the ball: the pass target, dribble end, shot point, clearance.
Eigen::Vector2d ball_target(const TeamAction& action, const WorldSituation& world);

}  // namespace teamtune::evaluator
