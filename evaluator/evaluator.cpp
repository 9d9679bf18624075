#include "evaluator/evaluator.h"

#include <algorithm>
#include <array>

#include "evaluator/formation.h"

namespace teamtune::evaluator {

double weighted_goals(const ResultingSituation& result, const WorldSituation& world, const TeamAction& action,
                      const Weights& weights, TacticalSituation situation) {
  double sum = 0;
  for (int g = 0; g < kGoalCount; ++g) {
    const double w = weights.get(situation, static_cast<GoalId>(g));
    if (w != 0) sum += w * goal_value(static_cast<GoalId>(g), result, world, action);
  }
  return sum;
}

double utility(Prediction& prediction, const WorldSituation& world, const TeamAction& action,
               const Weights& weights, TacticalSituation situation) {
  double u = 0;
  if (prediction.success > 0) {
    settle(prediction.result, world);
    u = prediction.success * weighted_goals(prediction.result, world, action, weights, situation);
  }
  if (!weights.settings().expected_utility || prediction.success >= 1) return u;
  settle(prediction.failure, world);
  return u + (1.0 - prediction.success) * weighted_goals(prediction.failure, world, action, weights, situation);
}

Decision decide(const WorldSituation& world, const Weights& weights, bool every) {
  Decision d;
  d.ball = analyse_ball(world);
  d.situation = classify(world, d.ball);
  const std::vector<TeamAction> candidates = candidate_actions(d.situation, world, d.ball);
  // the row of this situation: its sums, and its goals of nonzero weight in goal order,
  // apart by whether they need the players' end positions
  struct Weighted {
    GoalId goal;
    double weight;
  };
  std::array<Weighted, kGoalCount> ball_goals{};
  std::array<Weighted, kGoalCount> player_goals{};
  int ball_goal_count = 0;
  int player_goal_count = 0;
  double weight_sum = 0;
  double player_weight = 0;  // of the goals that need the players' end positions
  for (int g = 0; g < kGoalCount; ++g) {
    const auto goal = static_cast<GoalId>(g);
    const double w = weights.get(d.situation, goal);
    weight_sum += w;
    if (needs_players(goal)) player_weight += w;
    if (w != 0) {
      if (needs_players(goal)) {
        player_goals[player_goal_count++] = {goal, w};
      } else {
        ball_goals[ball_goal_count++] = {goal, w};
      }
    }
  }
  const bool expected = weights.settings().expected_utility;

  // p of every candidate first; then branch and bound, most promising first (both bounds
  // hold for weights >= 0, which weights files and the tuner's bounds guarantee). The bound:
  // the goals that look only at the ball, control and action exactly, the others at
  // their maximum 1. Once the bound cannot beat the best, no later candidate can. Ties
  // go to the lower code, as if rated in catalogue order.
  std::vector<Prediction> predictions;
  predictions.reserve(candidates.size());
  d.candidates.reserve(candidates.size());
  std::vector<double> ball_part(candidates.size());  // sum of the weighted goals that need no players
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const TeamAction& action = candidates[c];
    predictions.push_back(predict(action, d.situation, world, d.ball));
    const Prediction& p = predictions.back();
    double bound = weight_sum;
    if (!expected) {
      double cheap = player_weight;
      for (int i = 0; i < ball_goal_count; ++i) {
        const double term = ball_goals[i].weight * goal_value(ball_goals[i].goal, p.result, world, action);
        cheap += term;
        ball_part[c] += term;
      }
      bound = p.success * cheap;
    }
    d.candidates.push_back({action, p.success, bound, false});
  }
  std::vector<std::size_t> order(candidates.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (d.candidates[a].utility != d.candidates[b].utility) return d.candidates[a].utility > d.candidates[b].utility;
    return candidates[a].form_code() < candidates[b].form_code();
  });
  // A second, tighter bound (goal_bound: the player goals that the ball and control rule
  // out at 0) skips rating a candidate that cannot beat the best so far. It only skips
  // candidates that would not have changed the best, so the search takes the same path
  // and makes the same choice. Its slack covers the rounding of summing in another order.
  auto cannot_beat = [&](std::size_t c, double best) {
    const Prediction& p = predictions[c];
    const TeamAction& action = candidates[c];
    double sum = ball_part[c];
    for (int i = 0; i < player_goal_count; ++i) {
      sum += player_goals[i].weight * goal_bound(player_goals[i].goal, p.result, world, action);
    }
    return p.success * sum * (1.0 + 1e-9) < best;
  };
  bool chosen = false;
  for (const std::size_t i : order) {
    RatedAction& rated = d.candidates[i];
    if (!every && chosen) {
      if (rated.utility < d.utility) break;
      if (rated.utility == d.utility && rated.action.form_code() > d.action.form_code()) continue;
      if (!expected && cannot_beat(i, d.utility)) continue;
    }
    rated.utility = utility(predictions[i], world, rated.action, weights, d.situation);
    rated.rated = true;
    const bool better = rated.utility > d.utility || (rated.utility == d.utility && rated.action.form_code() < d.action.form_code());
    if (!chosen || better) {
      d.action = rated.action;
      d.utility = rated.utility;
      chosen = true;
    }
  }
  return d;
}

namespace {

// Our field players other than `busy` each mark the nearest free opponent field player,
// taken in order of uniform number: every player computes the same assignment.
int marked_opponent(int unum, int busy, const WorldSituation& world) {
  std::array<bool, kMaxPlayers> taken{};
  for (int j = 2; j <= world.players_per_team; ++j) {
    if (j == busy || !world.ours[j - 1].known) continue;
    int best = 0;
    double best_distance = 1e9;
    for (int k = 2; k <= world.players_per_team; ++k) {
      if (taken[k - 1] || !world.theirs[k - 1].known) continue;
      const double d = (world.theirs[k - 1].position - world.ours[j - 1].position).norm();
      if (d < best_distance) {
        best_distance = d;
        best = k;
      }
    }
    if (best != 0) taken[best - 1] = true;
    if (j == unum) return best;
  }
  return 0;
}

}  // namespace

IndividualAction individual_action(const TeamAction& action, TacticalSituation situation, int unum,
                                   const WorldSituation& world) {
  if (unum == 1) return IndividualAction::goalie();
  const Eigen::Vector2d target = ball_target(action, world);
  const Eigen::Vector2d formation = formation_position(unum, world.ball, situation, world.field);
  switch (action.kind) {
    case TeamActionKind::kPass:
      if (unum == action.player) return IndividualAction::kick(target, KickStyle::kPass);
      if (unum == action.receiver) return IndividualAction::receive(target);
      break;
    case TeamActionKind::kDribble:
      if (unum == action.player) return IndividualAction::dribble((target - world.ball).normalized());
      break;
    case TeamActionKind::kShoot:
      if (unum == action.player) return IndividualAction::kick(target, KickStyle::kShot);
      break;
    case TeamActionKind::kClear:
      if (unum == action.player) return IndividualAction::kick(target, KickStyle::kClear);
      break;
    case TeamActionKind::kPress: {
      if (unum == action.player) return IndividualAction::intercept();
      const int opponent = marked_opponent(unum, action.player, world);
      if (opponent != 0) return IndividualAction::mark(opponent);
      break;
    }
    case TeamActionKind::kFormation: break;
  }
  return IndividualAction::move_to(formation);
}

}  // namespace teamtune::evaluator
