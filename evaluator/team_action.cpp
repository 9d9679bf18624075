#include "evaluator/team_action.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace teamtune::evaluator {
namespace {

constexpr double kIntoSpaceDistance = 10.0;  // m ahead of the receiver a pass into space goes
constexpr double kDribbleLength = 6.0;   // m
constexpr double kDribbleSide = std::numbers::pi / 3;  // rad off forward for left and right
constexpr double kClearLength = 25.0;    // m
constexpr double kShotPostInset = 0.6;   // m inside the post that a post shot aims at
constexpr double kFieldInset = 1.0;      // m inside the lines that targets are kept

Eigen::Vector2d inside(const Eigen::Vector2d& p, const pitch::FieldGeometry& field) {
  return {std::clamp(p.x(), -field.half_length() + kFieldInset, field.half_length() - kFieldInset),
          std::clamp(p.y(), -field.half_width() + kFieldInset, field.half_width() - kFieldInset)};
}

}  // namespace

const char* kind_name(TeamActionKind kind) {
  switch (kind) {
    case TeamActionKind::kPass: return "pass";
    case TeamActionKind::kDribble: return "dribble";
    case TeamActionKind::kShoot: return "shoot";
    case TeamActionKind::kClear: return "clear";
    case TeamActionKind::kPress: return "press";
    case TeamActionKind::kFormation: return "formation";
  }
  return "?";
}

TeamAction TeamAction::from_code(std::int32_t code) {
  TeamAction a;
  a.kind = static_cast<TeamActionKind>((code >> 16) & 0xff);
  a.player = (code >> 10) & 0x3f;
  a.receiver = (code >> 4) & 0x3f;
  a.form = code & 0xf;
  return a;
}

std::string TeamAction::name() const {
  const std::string text = kind_name(kind);
  switch (kind) {
    case TeamActionKind::kPass: return text + " " + std::to_string(player) + "->" + std::to_string(receiver);
    case TeamActionKind::kDribble:
    case TeamActionKind::kShoot:
    case TeamActionKind::kClear:
    case TeamActionKind::kPress: return text + " " + std::to_string(player);
    case TeamActionKind::kFormation: return text;
  }
  return text;
}

std::string TeamAction::form_name() const {
  static constexpr std::array<const char*, 2> kPasses{"to_feet", "into_space"};
  static constexpr std::array<const char*, 3> kDirections{"forward", "left", "right"};
  static constexpr std::array<const char*, 3> kTargets{"right_post", "centre", "left_post"};
  switch (kind) {
    case TeamActionKind::kPass: return kPasses[std::min(form, 1)];
    case TeamActionKind::kDribble: return kDirections[std::min(form, 2)];
    case TeamActionKind::kShoot: return kTargets[std::min(form, 2)];
    default: return "";
  }
}

std::vector<TeamAction> candidate_actions(TacticalSituation situation, const WorldSituation& world,
                                          const BallAnalysis& ball) {
  std::vector<TeamAction> candidates;
  candidates.reserve(2 * kMaxPlayers + 8);  // passes to everyone in two forms, and the rest: one allocation
  const int holder = ball.our_first;
  // with the ball, or racing for it, our first player's ball actions (loose shares them
  // with ours, so that players who see the race a little differently can still choose the
  // same plan); without it, our first player's pressing; at their restarts only holding
  // formation, since nobody may come near the ball before they kick (docs/DECISION.md).
  const bool ours = situation == TacticalSituation::kOwnRestart || situation == TacticalSituation::kOursDefence ||
                    situation == TacticalSituation::kOursMidfield || situation == TacticalSituation::kOursAttack;
  const bool loose = situation == TacticalSituation::kLooseDefence ||
                     situation == TacticalSituation::kLooseMidfield || situation == TacticalSituation::kLooseAttack;
  if ((ours || loose) && holder != 0) {
    for (int j = 2; j <= world.players_per_team; ++j) {
      if (j == holder || !world.ours[j - 1].known) continue;
      candidates.push_back({TeamActionKind::kPass, holder, j, kToFeet});
      candidates.push_back({TeamActionKind::kPass, holder, j, kIntoSpace});
    }
    for (int v : {kForward, kLeft, kRight}) candidates.push_back({TeamActionKind::kDribble, holder, 0, v});
    for (int v : {kRightPost, kCentre, kLeftPost}) candidates.push_back({TeamActionKind::kShoot, holder, 0, v});
    // a clearance from further up would fly over their goal line: a goal kick for them
    if (world.ball.x() + kClearLength < world.field.half_length() - kFieldInset) {
      candidates.push_back({TeamActionKind::kClear, holder, 0, 0});
    }
  }
  if (!ours && !(loose && holder != 0) && situation != TacticalSituation::kTheirRestart) {
    if (ball.our_first != 0) candidates.push_back({TeamActionKind::kPress, ball.our_first, 0, 0});
  }
  if (situation == TacticalSituation::kTheirRestart || candidates.empty()) {
    candidates.push_back({TeamActionKind::kFormation, 0, 0, 0});
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const TeamAction& a, const TeamAction& b) { return a.form_code() < b.form_code(); });
  return candidates;
}

Eigen::Vector2d ball_target(const TeamAction& action, const WorldSituation& world) {
  const pitch::FieldGeometry& field = world.field;
  const Eigen::Vector2d ball = world.ball;
  switch (action.kind) {
    case TeamActionKind::kPass:
      if (action.form == kToFeet) return world.ours[action.receiver - 1].position;
      return inside(world.ours[action.receiver - 1].position + Eigen::Vector2d(kIntoSpaceDistance, 0), field);
    case TeamActionKind::kDribble: {
      const double angle = action.form == kLeft ? kDribbleSide : (action.form == kRight ? -kDribbleSide : 0.0);
      return inside(ball + kDribbleLength * Eigen::Vector2d(std::cos(angle), std::sin(angle)), field);
    }
    case TeamActionKind::kShoot: {
      const double post = field.goal_width / 2 - kShotPostInset;
      const double y = action.form == kLeftPost ? post : (action.form == kRightPost ? -post : 0.0);
      return {field.half_length(), y};
    }
    case TeamActionKind::kClear:
      // upfield, towards the wing the ball is on
      return inside(ball + Eigen::Vector2d(kClearLength, ball.y() >= 0 ? 8.0 : -8.0), field);
    case TeamActionKind::kPress:
    case TeamActionKind::kFormation: return ball;
  }
  return ball;
}

}  // namespace teamtune::evaluator
