#include "evaluator/evaluator.h"

#include <algorithm>
#include <array>
#include <queue>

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
  // the row of this situation: the weight of its player goals, and its goals of nonzero
  // weight in goal order, apart by whether they need the players' end positions
  struct Weighted {
    GoalId goal;
    double weight;
  };
  std::array<Weighted, kGoalCount> ball_goals{};
  std::array<Weighted, kGoalCount> player_goals{};
  int ball_goal_count = 0;
  int player_goal_count = 0;
  double player_weight = 0;  // of the goals that need the players' end positions
  for (int g = 0; g < kGoalCount; ++g) {
    const auto goal = static_cast<GoalId>(g);
    const double w = weights.get(d.situation, goal);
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

  // An outline of every candidate first: its ball outcomes and an upper bound of p, for
  // which the kick's preparation, the ball's travel and the races are left out. Then
  // branch and bound, most promising first (the bounds hold for weights >= 0, which
  // weights files and the tuner's bounds guarantee). The first bound: the goals that look
  // only at the ball, control and action exactly, the others at their maximum 1. Once it
  // cannot beat the best, no later candidate can. A candidate that comes up with only its
  // outline is predicted (leaving the race against their interceptors for later), one
  // whose race was left for later gets it computed; either goes back in line with the
  // bound of its better p. Ties go to the lower code, as if rated in catalogue order.
  // `every` predicts every candidate fully at once.
  std::vector<Outline> outlines(every ? 0 : candidates.size());
  std::vector<Prediction> predictions;
  predictions.reserve(candidates.size());  // never reallocated: references into it stay valid
  std::vector<int> predicted(candidates.size(), -1);  // index in predictions, -1 while only outlined
  d.candidates.reserve(candidates.size());
  // per candidate: the sums of the weighted goals that need no players, of the success
  // and (with expected utility) of the failure outcome
  std::vector<double> ball_part(candidates.size());
  std::vector<double> failure_ball_part(candidates.size());
  auto ball_goals_of = [&](const BallOutcome& outcome, const TeamAction& action) {
    double sum = 0;
    for (int i = 0; i < ball_goal_count; ++i) {
      sum += ball_goals[i].weight * ball_goal_value(ball_goals[i].goal, outcome, world, action);
    }
    return sum;
  };
  // p S (+ (1 - p) F with expected utility), S and F bounded alike. That is linear in p:
  // while p is only bounded by p_max, its maximum is at p = 0 or p_max. The slack covers
  // the rounding of summing in another order than utility() does.
  auto first_bound = [&](std::size_t c) {
    const Prediction* p = predicted[c] >= 0 ? &predictions[predicted[c]] : nullptr;
    const double p_max = p != nullptr ? p->success : outlines[c].success_max;
    const bool exact = p != nullptr && !p->pending;
    const double success = ball_part[c] + player_weight;
    if (!expected) return p_max * success * (1.0 + 1e-9);
    const double failure = failure_ball_part[c] + player_weight;
    const double at_p = p_max * success + (1.0 - p_max) * failure;
    return (exact ? at_p : std::max(failure, at_p)) * (1.0 + 1e-9);
  };
  auto predict_candidate = [&](std::size_t c, bool defer_race) {
    predicted[c] = static_cast<int>(predictions.size());
    predict_into(predictions.emplace_back(), candidates[c], d.situation, world, d.ball, defer_race);
  };
  const double kick_first = kick_first_max(d.situation, d.ball);
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const TeamAction& action = candidates[c];
    if (every) {
      predict_candidate(c, /*defer_race=*/false);
    } else {
      outlines[c] = outline(action, world, d.ball, kick_first);
    }
    const BallOutcome& success = every ? predictions[c].result : outlines[c].success;
    const BallOutcome& failure = every ? predictions[c].failure : outlines[c].failure;
    ball_part[c] = ball_goals_of(success, action);
    if (expected) failure_ball_part[c] = ball_goals_of(failure, action);
    d.candidates.push_back({action, every ? predictions[c].success : outlines[c].success_max, first_bound(c), false});
  }
  struct InLine {
    double bound;
    std::int32_t form_code;
    std::size_t index;
  };
  auto after = [](const InLine& a, const InLine& b) {
    if (a.bound != b.bound) return a.bound < b.bound;
    return a.form_code > b.form_code;
  };
  std::priority_queue<InLine, std::vector<InLine>, decltype(after)> line(after);
  for (std::size_t c = 0; c < candidates.size(); ++c) line.push({d.candidates[c].utility, candidates[c].form_code(), c});
  // A second, tighter bound (goal_bound: the player goals that the ball and control rule
  // out at 0) skips rating a candidate that cannot beat the best so far. It only skips
  // candidates that would not have changed the best, so the choice is the same. Its
  // slack covers the rounding of summing in another order.
  auto cannot_beat = [&](std::size_t c, double best) {
    const Prediction& p = predictions[predicted[c]];
    const TeamAction& action = candidates[c];
    double sum = ball_part[c];
    for (int i = 0; i < player_goal_count; ++i) {
      sum += player_goals[i].weight * goal_bound(player_goals[i].goal, p.result, world, action);
    }
    if (!expected) return p.success * sum * (1.0 + 1e-9) < best;
    double failure = failure_ball_part[c];
    for (int i = 0; i < player_goal_count; ++i) {
      failure += player_goals[i].weight * goal_bound(player_goals[i].goal, p.failure, world, action);
    }
    return (p.success * sum + (1.0 - p.success) * failure) * (1.0 + 1e-9) < best;
  };
  bool chosen = false;
  while (!line.empty()) {
    const InLine next = line.top();
    line.pop();
    RatedAction& rated = d.candidates[next.index];
    if (!every && chosen) {
      if (next.bound < d.utility) break;
      if (next.bound == d.utility && next.form_code > d.action.form_code()) continue;
    }
    if (predicted[next.index] < 0) {
      predict_candidate(next.index, /*defer_race=*/true);
      rated.probability = predictions.back().success;
      rated.utility = first_bound(next.index);
      line.push({rated.utility, next.form_code, next.index});
      continue;
    }
    Prediction& p = predictions[predicted[next.index]];
    if (p.pending) {
      resolve(p, world);
      rated.probability = p.success;
      rated.utility = first_bound(next.index);
      line.push({rated.utility, next.form_code, next.index});
      continue;
    }
    if (!every && chosen && cannot_beat(next.index, d.utility)) continue;
    rated.utility = utility(p, world, rated.action, weights, d.situation);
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
