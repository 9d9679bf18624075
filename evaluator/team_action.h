// Team actions a^T (Mainz Rolling Brains team description, RoboCup 2005, §2.1): one plan
// for the whole team, from a small catalogue.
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
  kPass,       // player -> receiver (form: to its feet, or into the space ahead of it)
  kDribble,    // player takes the ball along (form:) forward, left or right
  kShoot,      // player shoots at (form:) the right post, the centre or the left post
  kClear,      // player kicks the ball far upfield
  kPress,      // player goes for the ball; the others mark
  kFormation,  // nobody goes for the ball; everybody takes position
};
inline constexpr int kTeamActionKinds = 6;
const char* kind_name(TeamActionKind kind);  // "pass", "dribble", ...

// The forms of a team action: the details only its main player carries out.
enum Form : std::uint8_t {
  kToFeet = 0, kIntoSpace = 1,                 // passes
  kForward = 0, kLeft = 1, kRight = 2,         // dribble directions (own frame)
  kRightPost = 0, kCentre = 1, kLeftPost = 2,  // shot targets
};

// A team action names who does what (the 2005 team description §2.1): pass 5 -> 7,
// dribble 9, shoot 9. Its form (to feet or into space; the dribble's direction; the
// shot's target) concerns only the player with the ball, who plays the best-rated form;
// the rest of the team acts the same whichever form it is. So two players hold the same
// team action when kind, player and receiver agree (code()), and the catalogue rates
// every form.
struct TeamAction {
  TeamActionKind kind = TeamActionKind::kFormation;
  int player = 0;    // uniform number of the main player (0 for formation)
  int receiver = 0;  // of a pass
  int form = 0;

  // A stable identity, ordered as the catalogue (kind, player, receiver): equal codes are
  // the same plan, the lower code wins a tie.
  std::int32_t code() const { return (static_cast<int>(kind) << 16) | (player << 10) | (receiver << 4); }
  // the code with the form, for telling the forms apart (catalogue order within a plan)
  std::int32_t form_code() const { return code() | form; }
  static TeamAction from_code(std::int32_t code);
  std::string name() const;       // e.g. "pass 5->7", "shoot 9"
  std::string form_name() const;  // e.g. "into_space", "left_post"; empty for clear, press, formation
  bool operator==(const TeamAction& other) const { return code() == other.code(); }
};

// The candidates for a tactical situation, one per form, in catalogue order.
std::vector<TeamAction> candidate_actions(TacticalSituation situation, const WorldSituation& world,
                                          const BallAnalysis& ball);

// Where a team action (in its form) sends the ball: the pass target, dribble end, shot
// point, clearance.
Eigen::Vector2d ball_target(const TeamAction& action, const WorldSituation& world);

}  // namespace teamtune::evaluator
