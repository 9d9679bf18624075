#include "evaluator/goal_functions.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace teamtune::evaluator {
namespace {

using namespace goal_parameters;

constexpr std::array<const char*, kGoalCount> kNames{
    "ball_near_opponent_goal", "ball_far_from_own_goal", "possession",       "free_pass_partners",
    "shot_chance",             "opponents_covered",      "players_in_attacking_area", "defensive_shape",
    "space_around_ball_holder", "maintain"};

double clamp01(double x) { return std::clamp(x, 0.0, 1.0); }

bool ours(const BallOutcome& r) { return r.control == Control::kOurs || r.control == Control::kGoal; }

double squared_distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (a + ab * t)).squaredNorm();
}

double free_pass_partners(const ResultingSituation& r, const WorldSituation& world) {
  if (!ours(r)) return 0.0;
  int free = 0;
  for (int j = 2; j <= world.players_per_team; ++j) {
    if (j == r.holder || !r.ours_known[j - 1]) continue;
    const Eigen::Vector2d& mate = r.ours[j - 1];
    bool open = true;
    for (int k = 0; k < world.players_per_team && open; ++k) {
      if (!r.theirs_known[k]) continue;
      const Eigen::Vector2d& o = r.theirs[k];
      open = (o - mate).squaredNorm() >= kFreeRadius * kFreeRadius &&
             squared_distance_to_segment(o, r.ball, mate) >= kLaneWidth * kLaneWidth;
    }
    if (open) ++free;
  }
  return clamp01(free / kFreePartnersFull);
}

// the share of the goal mouth an opponent-free shot from the ball would see, fading with distance
double shot_chance(const ResultingSituation& r, const WorldSituation& world) {
  if (r.control == Control::kGoal) return 1.0;
  if (!ours(r)) return 0.0;
  const pitch::FieldGeometry& field = world.field;
  const double distance = distance_to_goal(r.ball, field.half_length());
  if (distance >= kShotRange || r.ball.x() >= field.half_length()) return 0.0;
  const Eigen::Vector2d left(field.half_length(), field.goal_width / 2);
  const Eigen::Vector2d right(field.half_length(), -field.goal_width / 2);
  const double a_right = std::atan2(right.y() - r.ball.y(), right.x() - r.ball.x());
  const double a_left = std::atan2(left.y() - r.ball.y(), left.x() - r.ball.x());
  const double mouth = a_left - a_right;
  if (mouth <= 0) return 0.0;
  // blocked angular intervals, merged
  std::array<std::pair<double, double>, kMaxPlayers> blocked;
  int count = 0;
  for (int k = 0; k < world.players_per_team; ++k) {
    if (!r.theirs_known[k]) continue;
    const Eigen::Vector2d to = r.theirs[k] - r.ball;
    const double d = to.norm();
    if (d < 1e-6 || to.x() <= 0) continue;
    const double centre = std::atan2(to.y(), to.x());
    const double half = std::atan2(kBlockRadius, d);
    const double lo = std::max(a_right, centre - half);
    const double hi = std::min(a_left, centre + half);
    if (hi > lo) blocked[count++] = {lo, hi};
  }
  std::sort(blocked.begin(), blocked.begin() + count);
  double covered = 0;
  double reach = a_right;
  for (int i = 0; i < count; ++i) {
    const auto [lo, hi] = blocked[i];
    if (hi <= reach) continue;
    covered += hi - std::max(lo, reach);
    reach = hi;
  }
  return clamp01((mouth - covered) / mouth) * (1.0 - distance / kShotRange);
}

double opponents_covered(const ResultingSituation& r, const WorldSituation& world) {
  int field_players = 0;
  int covered = 0;
  for (int k = 1; k < world.players_per_team; ++k) {  // their field players: uniform numbers 2..n
    if (!r.theirs_known[k]) continue;
    ++field_players;
    for (int j = 1; j < world.players_per_team; ++j) {
      if (r.ours_known[j] && (r.ours[j] - r.theirs[k]).squaredNorm() < kCoverRadius * kCoverRadius) {
        ++covered;
        break;
      }
    }
  }
  return field_players > 0 ? static_cast<double>(covered) / field_players : 0.0;
}

double players_in_attacking_area(const ResultingSituation& r, const WorldSituation& world) {
  int n = 0;
  for (int j = 1; j < world.players_per_team; ++j) {
    if (r.ours_known[j] && r.ours[j].x() > world.field.length / 6) ++n;
  }
  return clamp01(n / kAttackersFull);
}

double defensive_shape(const ResultingSituation& r, const WorldSituation& world) {
  int n = 0;
  for (int j = 1; j < world.players_per_team; ++j) {
    if (r.ours_known[j] && r.ours[j].x() < r.ball.x()) ++n;
  }
  return clamp01(n / kCoverFull);
}

double space_around_ball_holder(const ResultingSituation& r, const WorldSituation& world) {
  if (r.control != Control::kOurs) return 0.0;
  double nearest = kSpaceFull;
  for (int k = 0; k < world.players_per_team; ++k) {
    if (r.theirs_known[k]) nearest = std::min(nearest, (r.theirs[k] - r.ball).norm());
  }
  return clamp01(nearest / kSpaceFull);
}

}  // namespace

const char* goal_name(GoalId goal) { return kNames[static_cast<int>(goal)]; }

bool needs_players(GoalId goal) {
  switch (goal) {
    case GoalId::kBallNearOpponentGoal:
    case GoalId::kBallFarFromOwnGoal:
    case GoalId::kPossession:
    case GoalId::kMaintain: return false;
    default: return true;
  }
}

double goal_bound(GoalId goal, const BallOutcome& r, const WorldSituation& world, const TeamAction& action) {
  switch (goal) {
    case GoalId::kFreePassPartners: return ours(r) ? 1.0 : 0.0;
    case GoalId::kShotChance: {
      // shot_chance is a share <= 1 times this factor
      if (r.control == Control::kGoal) return 1.0;
      if (!ours(r)) return 0.0;
      const double distance = distance_to_goal(r.ball, world.field.half_length());
      if (distance >= kShotRange || r.ball.x() >= world.field.half_length()) return 0.0;
      return 1.0 - distance / kShotRange;
    }
    case GoalId::kOpponentsCovered:
    case GoalId::kPlayersInAttackingArea:
    case GoalId::kDefensiveShape: return 1.0;
    case GoalId::kSpaceAroundBallHolder: return r.control == Control::kOurs ? 1.0 : 0.0;
    default: return ball_goal_value(goal, r, world, action);
  }
}

std::optional<GoalId> goal_from_name(std::string_view name) {
  for (int i = 0; i < kGoalCount; ++i) {
    if (name == kNames[i]) return static_cast<GoalId>(i);
  }
  return std::nullopt;
}

double goal_value(GoalId goal, const ResultingSituation& r, const WorldSituation& world, const TeamAction& action) {
  switch (goal) {
    case GoalId::kBallNearOpponentGoal:
    case GoalId::kBallFarFromOwnGoal:
    case GoalId::kPossession:
    case GoalId::kMaintain: return ball_goal_value(goal, r, world, action);
    case GoalId::kFreePassPartners: return free_pass_partners(r, world);
    case GoalId::kShotChance: return shot_chance(r, world);
    case GoalId::kOpponentsCovered: return opponents_covered(r, world);
    case GoalId::kPlayersInAttackingArea: return players_in_attacking_area(r, world);
    case GoalId::kDefensiveShape: return defensive_shape(r, world);
    case GoalId::kSpaceAroundBallHolder: return space_around_ball_holder(r, world);
  }
  return 0.0;
}

}  // namespace teamtune::evaluator
