// The weights steer the team: an attacking weights file (only ball near the opponent goal
// and shot chance) and a defensive one (only ball far from the own goal and defensive
// shape), each over the same 20 seeds against the same opponent, on both sides. Slow.
//
// Head to head the two cancel out: over 20 matches neither got a shot away (docs/DECISION.md),
// so the difference is measured against chaser, which lets both play. The ball's position
// is measured where the attacking goals aim it: within shot range of the opponent goal.
#include <gtest/gtest.h>

#include <iostream>

#include "agent/team.h"
#include "evaluator/goal_functions.h"
#include "simcore/match.h"

namespace teamtune::simcore {
namespace {

agent::TeamSpec team_with_only(std::initializer_list<evaluator::GoalId> goals, const std::string& name) {
  evaluator::Weights weights;
  for (int s = 0; s < evaluator::kSituationCount; ++s) {
    for (const evaluator::GoalId g : goals) weights.set(static_cast<evaluator::TacticalSituation>(s), g, 1.0);
  }
  return {name, true, weights, nullptr};
}

struct Play {
  int shots = 0;
  double ball_x = 0;          // m, mean over play-on time in the team's own frame (+x: towards the opponent goal)
  double attacking_third = 0;  // share of play-on time with the ball in the opponent's third
  double near_goal = 0;        // share of play-on time with the ball within kShotRange of the opponent goal centre
};

Play play(const agent::TeamSpec& team, int seeds) {
  const agent::TeamSpec chaser = agent::parse_team_spec("chaser");
  const MatchConfig config;
  Play p;
  long samples = 0;
  for (int i = 0; i < seeds; ++i) {
    const bool left = i % 2 == 0;
    Match match(config, static_cast<std::uint64_t>(900 + i), left ? team : chaser, left ? chaser : team);
    const double sign = left ? 1.0 : -1.0;  // the world frame is the left team's
    while (!match.finished()) {
      match.step();
      if (match.state().step % 50 == 0 && match.state().mode == GameMode::kPlayOn) {
        const Eigen::Vector3d ball = sign * match.physics().position(kBallBody);
        const Eigen::Vector2d to_goal(config.field.length / 2 - ball.x(), ball.y());
        p.ball_x += ball.x();
        p.attacking_third += ball.x() > config.field.length / 6 ? 1.0 : 0.0;
        p.near_goal += to_goal.norm() < evaluator::goal_parameters::kShotRange ? 1.0 : 0.0;
        ++samples;
      }
    }
    p.shots += match.result().tally.teams[index_of(left ? Side::kLeft : Side::kRight)].shots;
  }
  p.ball_x /= static_cast<double>(samples);
  p.attacking_third /= static_cast<double>(samples);
  p.near_goal /= static_cast<double>(samples);
  return p;
}

TEST(WeightsMatter, AttackingWeightsShootMoreAndKeepTheBallNearerTheirGoal) {
  using evaluator::GoalId;
  const int seeds = 20;
  const Play attacking = play(team_with_only({GoalId::kBallNearOpponentGoal, GoalId::kShotChance}, "attacking"), seeds);
  const Play defensive = play(team_with_only({GoalId::kBallFarFromOwnGoal, GoalId::kDefensiveShape}, "defensive"), seeds);
  std::cout << "against chaser over " << seeds << " matches each: shots attacking " << attacking.shots
            << ", defensive " << defensive.shots << "; mean ball x attacking " << attacking.ball_x << " m, defensive "
            << defensive.ball_x << " m; ball in the attacking third " << attacking.attacking_third << " vs "
            << defensive.attacking_third << "; within shot range of their goal " << attacking.near_goal << " vs "
            << defensive.near_goal << "\n";
  RecordProperty("attacking_shots", attacking.shots);
  RecordProperty("defensive_shots", defensive.shots);
  EXPECT_GT(attacking.shots, defensive.shots);
  EXPECT_GT(attacking.near_goal, defensive.near_goal);
  // The mean x is reported, not asserted: the defensive file keeps the ball longer (safe
  // passes, no shot that would end in a goal kick), and which file holds it further up on
  // average has gone either way with other noise draws. docs/DECISION.md.
}

}  // namespace
}  // namespace teamtune::simcore
