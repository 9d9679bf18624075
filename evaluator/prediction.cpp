#include "evaluator/prediction.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "evaluator/formation.h"
#include "evaluator/kinematics.h"

namespace teamtune::evaluator {
namespace {

constexpr double kKickPreparation = 0.5;   // s from reaching the ball to the kick, approaching on the kick line
constexpr double kTurnAround = 2.0;        // s more to get round the ball to kick back the way the player came
constexpr double kTurnReach = 3.0;         // m: from further away the approach can curve onto the kick line
constexpr double kInterceptScale = 0.3;    // s: logistic scale of an interception race
constexpr double kPossessionScale = 0.4;   // s: ... of the race for the ball before the kick
constexpr double kReceiveScale = 0.4;      // s: ... of the receiver's race to a pass into space
constexpr double kDribbleSpeed = 1.2;      // m/s the ball moves with a dribbling player
constexpr double kShotSpread = 0.035;      // rad: kick noise (0.02) plus alignment error
constexpr double kShotReach = 0.95 * model::kMaxKickRest;  // m: from further a shot stops short of the line
constexpr double kClearSuccess = 0.9;      // a lofted clearance is rarely blocked
constexpr double kClearFlight = 2.5;       // s
constexpr double kPressScale = 0.5;        // s: logistic scale of pressing
constexpr double kPressAdvantage = 0.7;    // s: the ball carrier must stop to kick, which a presser gains
constexpr double kFormationHorizon = 2.0;  // s looked ahead for a formation move

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

void to_settle(ResultingSituation& r, TacticalSituation as, int with_ball) {
  r.settle_as = as;
  r.with_ball = with_ball;
}

TacticalSituation attacking_situation_at(const Eigen::Vector2d& ball, const pitch::FieldGeometry& field) {
  const double third = field.length / 6;
  if (ball.x() < -third) return TacticalSituation::kOursDefence;
  return ball.x() > third ? TacticalSituation::kOursAttack : TacticalSituation::kOursMidfield;
}

TacticalSituation defending_situation_at(const Eigen::Vector2d& ball, const pitch::FieldGeometry& field) {
  const double third = field.length / 6;
  if (ball.x() < -third) return TacticalSituation::kTheirsDefence;
  return ball.x() > third ? TacticalSituation::kTheirsAttack : TacticalSituation::kTheirsMidfield;
}

// Seconds from our holder reaching the ball to its kick towards `target`. The kick goes
// from the player's centre through the ball, so the player must come from behind the
// ball: kicking on in the direction it arrives from is quick, kicking back means going
// round the ball (the kick_to skill). Close to the ball that costs up to kTurnAround;
// from further away the approach curves onto the line at little cost.
double kick_preparation(const WorldSituation& world, const BallAnalysis& ball, const Eigen::Vector2d& start,
                        const Eigen::Vector2d& target) {
  if (ball.our_first == 0) return kKickPreparation;
  const Eigen::Vector2d approach = start - world.ours[ball.our_first - 1].position;
  const Eigen::Vector2d kick = target - start;
  const double distance = approach.norm();
  if (distance < 1e-6 || kick.norm() < 1e-6) return kKickPreparation;
  const double turn = std::acos(std::clamp(approach.dot(kick) / (distance * kick.norm()), -1.0, 1.0));
  return kKickPreparation + kTurnAround * (turn / std::numbers::pi) * std::exp(-distance / kTurnReach);
}

// the probability that our holder gets to the ball, and kicks it after `preparation`,
// before they get there (1 at our restarts)
double first_to_ball(TacticalSituation situation, const BallAnalysis& ball, double preparation) {
  if (situation == TacticalSituation::kOwnRestart) return 1.0;
  return logistic(ball.their_time - ball.our_time - (preparation - kKickPreparation), kPossessionScale);
}

}  // namespace

double path_safety(const WorldSituation& world, const PathRace& race) {
  const Eigen::Vector2d& from = race.from;
  const std::array<Eigen::Vector2d, kPathSamples>& points = race.points;
  const std::array<double, kPathSamples>& times = race.times;
  const model::Rolling rolling = model::player_rolling(world.field.player_radius);
  const double reach = model::ball_reach(world.field.player_radius, world.field.ball_radius);
  const double vmax = rolling.terminal_speed();
  const double last = times[kPathSamples - 1];
  // an opponent that cannot be within this lead of the ball anywhere is skipped: its
  // chance of intercepting is below 0.03 %
  const double hopeless = 8.0 * kInterceptScale;
  double safety = 1.0;
  for (int i = 0; i < world.players_per_team; ++i) {
    const PlayerInfo& o = world.theirs[i];
    if (!o.known) continue;
    // a lower bound of its reach time anywhere on the path: straight-line distance at full speed
    const Eigen::Vector2d ab = points[kPathSamples - 1] - from;
    const double length2 = ab.squaredNorm();
    const double t = length2 > 0 ? std::clamp((o.position - from).dot(ab) / length2, 0.0, 1.0) : 0.0;
    const double gap = (o.position - (from + ab * t)).norm() - reach;
    if (gap / vmax - last > hopeless) continue;
    // margin = min over k of reach_time - times[k]. reach_time_floor - times[k] bounds
    // each term from below exactly (kinematics.h), so the sample with the lowest bound is
    // computed first and every other only if its bound could still lower the minimum:
    // the same minimum, mostly without the exp.
    std::array<double, kPathSamples> beyond;
    std::array<double, kPathSamples> floor;
    int first = 0;
    for (int k = 0; k < kPathSamples; ++k) {
      beyond[k] = reach_distance(o.position, points[k], reach);
      floor[k] = reach_time_floor(beyond[k], rolling) - times[k];
      if (floor[k] < floor[first]) first = k;
    }
    double margin = std::min(1e9, reach_time_beyond(beyond[first], rolling) - times[first]);
    for (int k = 0; k < kPathSamples; ++k) {
      if (k == first || !(floor[k] < margin)) continue;
      margin = std::min(margin, reach_time_beyond(beyond[k], rolling) - times[k]);
    }
    safety *= logistic(margin, kInterceptScale);
  }
  return safety;
}

PathRace kick_race(const KickPath& kick) {
  PathRace race;
  race.from = kick.from;
  const Eigen::Vector2d path = kick.to - kick.from;
  const double length = path.norm();
  for (int k = 0; k < kPathSamples; ++k) {
    const double s = length * (k + 1) / kPathSamples;
    race.points[k] = kick.from + path * ((k + 1.0) / kPathSamples);
    race.times[k] = kick.departure + ball_travel_time(s, kick.rest);
  }
  return race;
}

namespace {

// p = before * path_safety * after for the race in p (p.race, or p.kick when kicked):
// now, or (defer) when resolve() is called
void race_for_success(Prediction& p, const WorldSituation& world, double before, double after, bool defer) {
  p.pending = true;
  p.before = before;
  p.after = after;
  p.success = before * after;
  if (!defer) resolve(p, world);
}

}  // namespace

void resolve(Prediction& prediction, const WorldSituation& world) {
  if (!prediction.pending) return;
  const double safety = path_safety(world, prediction.kicked ? kick_race(prediction.kick) : prediction.race);
  prediction.success = prediction.before * safety * prediction.after;
  prediction.pending = false;
}

void settle(ResultingSituation& r, const WorldSituation& world) {
  if (r.settled) return;
  const model::Rolling rolling = model::player_rolling(world.field.player_radius);
  const double travel = rolling.terminal_speed() * r.duration;
  for (int i = 0; i < kMaxPlayers; ++i) {
    r.ours_known[i] = world.ours[i].known;
    r.theirs_known[i] = world.theirs[i].known;
    const int unum = i + 1;
    const Eigen::Vector2d& ours = world.ours[i].position;
    if (unum == r.with_ball) {
      r.ours[i] = r.ball;
    } else if (world.ours[i].known && unum <= world.players_per_team) {
      const Eigen::Vector2d spot = unum == 1 ? world.field.own_goal() + Eigen::Vector2d(1.0, 0)
                                             : formation_position(unum, r.ball, r.settle_as, world.field);
      const Eigen::Vector2d step = spot - ours;
      const double d = step.norm();
      r.ours[i] = d <= travel ? spot : Eigen::Vector2d(ours + step * (travel / d));
    }
    if (world.theirs[i].known && unum <= world.players_per_team) {
      const Eigen::Vector2d& theirs = world.theirs[i].position;
      const Eigen::Vector2d chase = r.ball - theirs;
      const double d = chase.norm();
      const double go = std::clamp(d - 2.0, 0.0, travel);
      r.theirs[i] = d > 1e-9 ? Eigen::Vector2d(theirs + chase * (go / d)) : theirs;
    }
  }
  r.settled = true;
}

namespace {

// Where the kick starts (where our first player meets the ball, else the ball) and goes.
struct Aim {
  Eigen::Vector2d start;
  Eigen::Vector2d target;
};

Aim aim_of(const TeamAction& action, const WorldSituation& world, const BallAnalysis& ball) {
  return {ball.our_first != 0 ? ball.meeting_point : world.ball, ball_target(action, world)};
}

// The ball outcomes of success and failure: predict() and outline() both take them from here.
struct BallOutcomes {
  BallOutcome success;
  BallOutcome failure;
};

BallOutcomes ball_outcomes(const TeamAction& action, const WorldSituation& world, const BallAnalysis& ball,
                           const Aim& aim) {
  const Eigen::Vector2d& start = aim.start;
  const Eigen::Vector2d& target = aim.target;
  switch (action.kind) {
    case TeamActionKind::kPass: return {{target, Control::kOurs}, {start + (target - start) * 0.5, Control::kTheirs}};
    case TeamActionKind::kDribble:
      return {{target, Control::kOurs}, {start + (target - start) * 0.3, Control::kTheirs}};
    case TeamActionKind::kShoot: return {{target, Control::kGoal}, {target - Eigen::Vector2d(3.0, 0), Control::kTheirs}};
    case TeamActionKind::kClear: return {{target, Control::kLoose}, {start, Control::kTheirs}};
    case TeamActionKind::kPress:
      return {{ball.meeting_point, Control::kOurs}, {world.ball + Eigen::Vector2d(-3.0, 0), Control::kTheirs}};
    case TeamActionKind::kFormation: break;
  }
  const BallOutcome held{ball_after(world.ball, world.ball_velocity, kFormationHorizon),
                         ball.possession == Possession::kOurs
                             ? Control::kOurs
                             : (ball.possession == Possession::kTheirs ? Control::kTheirs : Control::kLoose)};
  return {held, held};
}

// where a pass `distance` m long comes to rest (the pass skill), at most the strongest kick's roll
double pass_rest_capped(double distance) { return std::min(model::pass_rest(distance), model::kMaxKickRest); }

// the probability that a shot `distance` metres from `target` stays inside the posts (the
// kick's lateral error grows with the distance)
double shot_on_target(double distance, const Eigen::Vector2d& target, const pitch::FieldGeometry& field) {
  const double spread = kShotSpread * distance + 0.05;
  const double open = field.goal_width / 2 - field.ball_radius;
  return normal_cdf((open - target.y()) / spread) - normal_cdf((-open - target.y()) / spread);
}

double press_success(const BallAnalysis& ball) {
  return logistic(ball.their_time + kPressAdvantage - ball.our_time, kPressScale);
}

}  // namespace

double kick_first_max(TacticalSituation situation, const BallAnalysis& ball) {
  return first_to_ball(situation, ball, kKickPreparation);
}

// Each factor of predict()'s p that is left out is at most 1, and the kick's preparation
// is at least kKickPreparation, which first_to_ball falls with.
Outline outline(const TeamAction& action, const WorldSituation& world, const BallAnalysis& ball, double kick_first) {
  const Aim aim = aim_of(action, world, ball);
  const BallOutcomes outcomes = ball_outcomes(action, world, ball, aim);
  Outline o{outcomes.success, outcomes.failure, 0.0};
  switch (action.kind) {
    case TeamActionKind::kPass: {
      const double distance = (aim.target - aim.start).norm();
      o.success_max = distance >= pass_rest_capped(distance) ? 0.0 : kick_first;
      break;
    }
    case TeamActionKind::kDribble: o.success_max = kick_first; break;
    case TeamActionKind::kShoot: {
      const double distance = (aim.target - aim.start).norm();
      o.success_max =
          distance >= kShotReach ? 0.0 : kick_first * shot_on_target(distance, aim.target, world.field);
      break;
    }
    case TeamActionKind::kClear: o.success_max = kick_first * kClearSuccess; break;
    case TeamActionKind::kPress: o.success_max = press_success(ball); break;
    case TeamActionKind::kFormation: o.success_max = 1.0; break;
  }
  return o;
}

Prediction predict(const TeamAction& action, TacticalSituation situation, const WorldSituation& world,
                   const BallAnalysis& ball, bool defer_race) {
  Prediction p;
  predict_into(p, action, situation, world, ball, defer_race);
  return p;
}

namespace {

// What the prediction of every kind of team action starts from: the action in its
// situation, where its kick starts and goes, and when our holder kicks.
struct Predicting {
  const TeamAction& action;
  TacticalSituation situation;
  const WorldSituation& world;
  const BallAnalysis& ball;
  const Aim& aim;
  double preparation;  // s from our holder reaching the ball to the kick (kick_preparation)
  double kick_time;    // s from now
  bool defer_race;
};

void predict_pass(Prediction& p, const Predicting& c) {
  const pitch::FieldGeometry& field = c.world.field;
  const model::Rolling rolling = model::player_rolling(field.player_radius);
  const Eigen::Vector2d& start = c.aim.start;
  const Eigen::Vector2d& target = c.aim.target;
  ResultingSituation& ok = p.result;
  ResultingSituation& lost = p.failure;
  const double distance = (target - start).norm();
  const double rest = pass_rest_capped(distance);
  const double arrival = c.kick_time + ball_travel_time(distance, rest);
  // out of range, or a race against the interceptors (and of the receiver, into space)
  double receive = 1.0;
  if (c.action.form == kIntoSpace) {
    const PlayerInfo& r = c.world.ours[c.action.receiver - 1];
    const double receiver =
        reach_time(r.position, target, model::ball_reach(field.player_radius, field.ball_radius), rolling);
    receive = logistic(arrival + 0.3 - receiver, kReceiveScale);
  }
  if (distance >= rest) {
    p.success = 0.0;
  } else {
    p.kicked = true;
    p.kick = {start, target, c.kick_time, rest};
    race_for_success(p, c.world, first_to_ball(c.situation, c.ball, c.preparation), receive, c.defer_race);
  }
  ok.duration = std::min(arrival, 10.0);
  ok.holder = c.action.receiver;
  to_settle(ok, attacking_situation_at(target, field), c.action.receiver);
  lost.duration = ok.duration * 0.6;
  to_settle(lost, defending_situation_at(lost.ball, field), 0);
}

void predict_dribble(Prediction& p, const Predicting& c) {
  const Eigen::Vector2d& start = c.aim.start;
  const Eigen::Vector2d& target = c.aim.target;
  ResultingSituation& ok = p.result;
  ResultingSituation& lost = p.failure;
  const Eigen::Vector2d path = target - start;
  const double length = path.norm();
  p.race.from = start;
  for (int k = 0; k < kPathSamples; ++k) {
    p.race.points[k] = start + path * ((k + 1.0) / kPathSamples);
    p.race.times[k] = c.kick_time + length * (k + 1) / kPathSamples / kDribbleSpeed;
  }
  race_for_success(p, c.world, first_to_ball(c.situation, c.ball, c.preparation), 1.0, c.defer_race);
  ok.duration = c.kick_time + length / kDribbleSpeed;
  ok.holder = c.action.player;
  to_settle(ok, attacking_situation_at(target, c.world.field), c.action.player);
  lost.duration = ok.duration * 0.5;
  to_settle(lost, defending_situation_at(lost.ball, c.world.field), 0);
}

void predict_shot(Prediction& p, const Predicting& c) {
  const Eigen::Vector2d& start = c.aim.start;
  const Eigen::Vector2d& target = c.aim.target;
  ResultingSituation& ok = p.result;
  ResultingSituation& lost = p.failure;
  const double distance = (target - start).norm();
  const double rest = model::kMaxKickRest;
  // a shot that would stop short of the line cannot score; one that reaches it, only
  // if on target and kicked before they get to the ball
  if (distance >= kShotReach) {
    p.success = 0.0;
  } else {
    p.kicked = true;
    p.kick = {start, target, c.kick_time, rest};
    const double before =
        first_to_ball(c.situation, c.ball, c.preparation) * shot_on_target(distance, target, c.world.field);
    race_for_success(p, c.world, before, 1.0, c.defer_race);
  }
  ok.duration = c.kick_time + ball_travel_time(distance, rest);
  to_settle(ok, TacticalSituation::kOursAttack, 0);
  lost.duration = ok.duration;
  to_settle(lost, TacticalSituation::kTheirsDefence, 0);
}

void predict_clear(Prediction& p, const Predicting& c) {
  p.success = first_to_ball(c.situation, c.ball, c.preparation) * kClearSuccess;
  p.result.duration = c.kick_time + kClearFlight;
  to_settle(p.result, TacticalSituation::kLooseMidfield, 0);
  p.failure.duration = c.kick_time;
  to_settle(p.failure, defending_situation_at(c.aim.start, c.world.field), 0);
}

void predict_press(Prediction& p, const Predicting& c) {
  ResultingSituation& ok = p.result;
  ResultingSituation& lost = p.failure;
  p.success = press_success(c.ball);
  ok.duration = c.ball.our_time;
  ok.holder = c.action.player;
  to_settle(ok, attacking_situation_at(ok.ball, c.world.field), c.action.player);
  lost.duration = c.ball.our_time;
  to_settle(lost, defending_situation_at(lost.ball, c.world.field), 0);
}

void predict_formation(Prediction& p, const Predicting& c) {
  p.success = 1.0;
  p.result.duration = kFormationHorizon;
  to_settle(p.result, c.situation, 0);
  p.failure = p.result;
}

}  // namespace

void predict_into(Prediction& p, const TeamAction& action, TacticalSituation situation, const WorldSituation& world,
                  const BallAnalysis& ball, bool defer_race) {
  const Aim aim = aim_of(action, world, ball);
  const double preparation = kick_preparation(world, ball, aim.start, aim.target);
  const Predicting c{action, situation, world, ball, aim, preparation, ball.our_time + preparation, defer_race};
  const BallOutcomes outcomes = ball_outcomes(action, world, ball, aim);
  static_cast<BallOutcome&>(p.result) = outcomes.success;
  static_cast<BallOutcome&>(p.failure) = outcomes.failure;
  switch (action.kind) {
    case TeamActionKind::kPass: predict_pass(p, c); break;
    case TeamActionKind::kDribble: predict_dribble(p, c); break;
    case TeamActionKind::kShoot: predict_shot(p, c); break;
    case TeamActionKind::kClear: predict_clear(p, c); break;
    case TeamActionKind::kPress: predict_press(p, c); break;
    case TeamActionKind::kFormation: predict_formation(p, c); break;
  }
}

}  // namespace teamtune::evaluator
