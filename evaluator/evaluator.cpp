#include "evaluator/evaluator.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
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

namespace {

// The row of the weights of one situation as decide() uses it: its goals of nonzero
// weight in goal order, apart by whether they need the players' end positions (which only
// settle() gives), and the summed weight of those that do.
struct GoalRow {
  struct Weighted {
    GoalId goal;
    double weight;
  };

  GoalRow(const Weights& weights, TacticalSituation situation) {
    for (int g = 0; g < kGoalCount; ++g) {
      const auto goal = static_cast<GoalId>(g);
      const double w = weights.get(situation, goal);
      if (needs_players(goal)) player_weight += w;
      if (w != 0) {
        if (needs_players(goal)) {
          player_goals[player_goal_count++] = {goal, w};
        } else {
          ball_goals[ball_goal_count++] = {goal, w};
        }
      }
    }
  }

  // The weighted sum of the goals that look only at the ball, control and action: exact
  // on an outline.
  double ball_goals_of(const BallOutcome& outcome, const WorldSituation& world, const TeamAction& action) const {
    double sum = 0;
    for (int i = 0; i < ball_goal_count; ++i) {
      sum += ball_goals[i].weight * ball_goal_value(ball_goals[i].goal, outcome, world, action);
    }
    return sum;
  }

  // `sum` plus the weighted goal_bound of each player goal, added in goal order after it.
  double plus_player_bounds(double sum, const BallOutcome& outcome, const WorldSituation& world,
                            const TeamAction& action) const {
    for (int i = 0; i < player_goal_count; ++i) {
      sum += player_goals[i].weight * goal_bound(player_goals[i].goal, outcome, world, action);
    }
    return sum;
  }

  std::array<Weighted, kGoalCount> ball_goals{};
  std::array<Weighted, kGoalCount> player_goals{};
  int ball_goal_count = 0;
  int player_goal_count = 0;
  double player_weight = 0;  // of the goals that need the players' end positions
};

// The choice among one decision's candidates, by branch and bound; it fills in the
// decision's candidates, action and utility.
//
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
//
// The member functions are defined inline, as the lambdas they replace were, so that GCC
// inlines them into decide(): as calls they cost 2 % more instructions per decision.
// `every` and whether a best is chosen yet are a parameter and a local rather than
// members, since members are reloaded after every call out of this file (the object
// escapes through its vectors): as members they cost 0.4 % more.
class Search {
 public:
  Search(const WorldSituation& world, const Weights& weights, const std::vector<TeamAction>& candidates, bool every,
         Decision& d)
      : world_(world),
        weights_(weights),
        row_(weights, d.situation),
        candidates_(candidates),
        expected_(weights.settings().expected_utility),
        d_(d),
        outlines_(every ? 0 : candidates.size()),
        predicted_(candidates.size(), -1),
        ball_part_(candidates.size()),
        failure_ball_part_(candidates.size()) {
    predictions_.reserve(candidates.size());  // never reallocated: references into it stay valid
    d_.candidates.reserve(candidates.size());
  }

  // Outlines every candidate (`every`: predicts it) and puts it in the decision's
  // candidates with its first bound.
  void bound_all(bool every);
  // Takes the candidates in the order of their bounds until no bound can beat the best
  // (`every`: rates them all).
  void choose(bool every);

 private:
  struct InLine {
    double bound;
    std::int32_t form_code;
    std::size_t index;
  };
  // the priority queue's order: the highest bound first, ties to the lower code
  struct AfterInLine {
    bool operator()(const InLine& a, const InLine& b) const {
      if (a.bound != b.bound) return a.bound < b.bound;
      return a.form_code > b.form_code;
    }
  };
  using Line = std::priority_queue<InLine, std::vector<InLine>, AfterInLine>;

  double first_bound(std::size_t c) const;
  void predict_candidate(std::size_t c, bool defer_race);
  bool sharpen(std::size_t c);
  bool cannot_beat(std::size_t c, double best) const;
  void rate(std::size_t c, bool first);

  const WorldSituation& world_;
  const Weights& weights_;
  const GoalRow row_;  // of the decision's situation
  const std::vector<TeamAction>& candidates_;
  const bool expected_;  // the weights' expected utility
  Decision& d_;
  std::vector<Outline> outlines_;
  std::vector<Prediction> predictions_;
  std::vector<int> predicted_;  // per candidate: its index in predictions_, -1 while only outlined
  // per candidate: the sums of the weighted goals that need no players, of the success
  // and (with expected utility) of the failure outcome
  std::vector<double> ball_part_;
  std::vector<double> failure_ball_part_;
};

inline void Search::bound_all(bool every) {
  const double kick_first = kick_first_max(d_.situation, d_.ball);
  for (std::size_t c = 0; c < candidates_.size(); ++c) {
    const TeamAction& action = candidates_[c];
    if (every) {
      predict_candidate(c, /*defer_race=*/false);
    } else {
      outlines_[c] = outline(action, world_, d_.ball, kick_first);
    }
    const BallOutcome& success = every ? predictions_[c].result : outlines_[c].success;
    const BallOutcome& failure = every ? predictions_[c].failure : outlines_[c].failure;
    ball_part_[c] = row_.ball_goals_of(success, world_, action);
    if (expected_) failure_ball_part_[c] = row_.ball_goals_of(failure, world_, action);
    // filled field by field: built whole and pushed, GCC stored p and the bound apart and
    // copied them with one 16-byte load, a store-forwarding stall (docs/PERFORMANCE.md)
    RatedAction& rated = d_.candidates.emplace_back();
    rated.action = action;
    rated.probability = every ? predictions_[c].success : outlines_[c].success_max;
    rated.utility = first_bound(c);
    rated.rated = false;
  }
}

inline void Search::choose(bool every) {
  Line line;
  for (std::size_t c = 0; c < candidates_.size(); ++c) {
    line.push({d_.candidates[c].utility, candidates_[c].form_code(), c});
  }
  bool chosen = false;  // d_.action and d_.utility are the best so far
  while (!line.empty()) {
    const InLine next = line.top();
    line.pop();
    if (!every && chosen) {
      if (next.bound < d_.utility) break;  // nor can any later bound
      if (next.bound == d_.utility && next.form_code > d_.action.form_code()) continue;  // the tie is the best's
    }
    if (sharpen(next.index)) {
      line.push({d_.candidates[next.index].utility, next.form_code, next.index});
      continue;
    }
    if (!every && chosen && cannot_beat(next.index, d_.utility)) continue;
    rate(next.index, /*first=*/!chosen);
    chosen = true;
  }
}

// p S (+ (1 - p) F with expected utility), S and F bounded alike. That is linear in p:
// while p is only bounded by p_max, its maximum is at p = 0 or p_max. The slack covers
// the rounding of summing in another order than utility() does.
inline double Search::first_bound(std::size_t c) const {
  const Prediction* p = predicted_[c] >= 0 ? &predictions_[predicted_[c]] : nullptr;
  const double p_max = p != nullptr ? p->success : outlines_[c].success_max;
  const bool exact = p != nullptr && !p->pending;
  const double success = ball_part_[c] + row_.player_weight;
  if (!expected_) return p_max * success * (1.0 + 1e-9);
  const double failure = failure_ball_part_[c] + row_.player_weight;
  const double at_p = p_max * success + (1.0 - p_max) * failure;
  return (exact ? at_p : std::max(failure, at_p)) * (1.0 + 1e-9);
}

inline void Search::predict_candidate(std::size_t c, bool defer_race) {
  predicted_[c] = static_cast<int>(predictions_.size());
  predict_into(predictions_.emplace_back(), candidates_[c], d_.situation, world_, d_.ball, defer_race);
}

// Gives a candidate a better p and its first bound with it: a prediction (the race against
// their interceptors deferred) when it has only its outline, else that race when it was
// deferred. False when its p is exact already.
inline bool Search::sharpen(std::size_t c) {
  RatedAction& rated = d_.candidates[c];
  if (predicted_[c] < 0) {
    predict_candidate(c, /*defer_race=*/true);
    rated.probability = predictions_.back().success;
  } else if (Prediction& p = predictions_[predicted_[c]]; p.pending) {
    resolve(p, world_);
    rated.probability = p.success;
  } else {
    return false;
  }
  rated.utility = first_bound(c);
  return true;
}

// A second, tighter bound (goal_bound: the player goals that the ball and control rule
// out at 0) skips rating a candidate that cannot beat the best so far. It only skips
// candidates that would not have changed the best, so the choice is the same. Its
// slack covers the rounding of summing in another order.
inline bool Search::cannot_beat(std::size_t c, double best) const {
  const Prediction& p = predictions_[predicted_[c]];
  const TeamAction& action = candidates_[c];
  const double sum = row_.plus_player_bounds(ball_part_[c], p.result, world_, action);
  if (!expected_) return p.success * sum * (1.0 + 1e-9) < best;
  const double failure = row_.plus_player_bounds(failure_ball_part_[c], p.failure, world_, action);
  return (p.success * sum + (1.0 - p.success) * failure) * (1.0 + 1e-9) < best;
}

// Rates a candidate with its exact p and keeps it if it is the `first` rated or beats the
// best so far.
inline void Search::rate(std::size_t c, bool first) {
  RatedAction& rated = d_.candidates[c];
  rated.utility = utility(predictions_[predicted_[c]], world_, rated.action, weights_, d_.situation);
  rated.rated = true;
  const bool better =
      rated.utility > d_.utility || (rated.utility == d_.utility && rated.action.form_code() < d_.action.form_code());
  if (first || better) {
    d_.action = rated.action;
    d_.utility = rated.utility;
  }
}

}  // namespace

Decision decide(const WorldSituation& world, const Weights& weights, bool every) {
  Decision d;
  d.ball = analyse_ball(world);
  d.situation = classify(world, d.ball);
  const std::vector<TeamAction> candidates = candidate_actions(d.situation, world, d.ball);
  Search search(world, weights, candidates, every, d);
  search.bound_all(every);
  search.choose(every);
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
