// An individual action: one player's part of a team action (Mainz Rolling Brains team
// description, RoboCup 2005, §2.1), which the agent's executor carries out with its
// skills.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace teamtune::evaluator {

enum class IndividualKind : std::uint8_t {
  kMoveTo,     // go to `point` and stay there
  kIntercept,  // get to the ball as early as possible
  kKick,       // kick the ball to `point` in `style`
  kDribble,    // take the ball along `point` (a direction, unit vector)
  kReceive,    // wait at `point` for a pass, then intercept it
  kMark,       // stay goal-side of opponent `unum`
  kBlock,      // stand between the ball and the own goal
  kGoalie,     // the goalkeeper's own behaviour
};

inline constexpr int kIndividualKinds = static_cast<int>(IndividualKind::kGoalie) + 1;

// "move_to", "intercept", "kick", ... (match records name the skills by these)
constexpr const char* individual_kind_name(IndividualKind kind) {
  switch (kind) {
    case IndividualKind::kMoveTo: return "move_to";
    case IndividualKind::kIntercept: return "intercept";
    case IndividualKind::kKick: return "kick";
    case IndividualKind::kDribble: return "dribble";
    case IndividualKind::kReceive: return "receive";
    case IndividualKind::kMark: return "mark";
    case IndividualKind::kBlock: return "block";
    case IndividualKind::kGoalie: return "goalie";
  }
  return "unknown";
}

enum class KickStyle : std::uint8_t {
  kPass,   // arrive at the target with a little pace
  kShot,   // as hard and flat as possible
  kClear,  // as far as possible, lofted
};

struct IndividualAction {
  IndividualKind kind = IndividualKind::kMoveTo;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  // m, own frame (a unit direction for kDribble)
  KickStyle style = KickStyle::kPass;
  int unum = 0;                                     // the opponent for kMark

  static IndividualAction move_to(const Eigen::Vector2d& p) { return {IndividualKind::kMoveTo, p, KickStyle::kPass, 0}; }
  static IndividualAction intercept() { return {IndividualKind::kIntercept, Eigen::Vector2d::Zero(), KickStyle::kPass, 0}; }
  static IndividualAction kick(const Eigen::Vector2d& target, KickStyle style) {
    return {IndividualKind::kKick, target, style, 0};
  }
  static IndividualAction dribble(const Eigen::Vector2d& direction) {
    return {IndividualKind::kDribble, direction, KickStyle::kPass, 0};
  }
  static IndividualAction receive(const Eigen::Vector2d& p) { return {IndividualKind::kReceive, p, KickStyle::kPass, 0}; }
  static IndividualAction mark(int opponent) {
    return {IndividualKind::kMark, Eigen::Vector2d::Zero(), KickStyle::kPass, opponent};
  }
  static IndividualAction block() { return {IndividualKind::kBlock, Eigen::Vector2d::Zero(), KickStyle::kPass, 0}; }
  static IndividualAction goalie() { return {IndividualKind::kGoalie, Eigen::Vector2d::Zero(), KickStyle::kPass, 0}; }
};

}  // namespace teamtune::evaluator
