#include "simcore/referee.h"

#include <algorithm>
#include <cmath>

namespace teamtune::simcore {

Referee::Referee(const MatchConfig& config, const Field& field, Physics& physics, MatchState& state,
                 MatchRecorder* recorder)
    : config_(config),
      field_(field),
      physics_(physics),
      state_(state),
      recorder_(recorder),
      half_steps_(steps_of(config.referee.half_seconds, config.physics)) {}

double Referee::time() const { return static_cast<double>(state_.step) * config_.physics.step; }
double Referee::game_time() const { return static_cast<double>(state_.game_steps) * config_.physics.step; }

void Referee::start() {
  state_.first_kick_off = state_.referee_random.bernoulli(0.5) ? Side::kLeft : Side::kRight;
  enter_mode(GameMode::kBeforeKickOff, state_.first_kick_off);
}

bool Referee::restart_playable_by(Side side) const {
  switch (state_.mode) {
    case GameMode::kPlayOn:
    case GameMode::kGoal: return true;
    case GameMode::kKickOff: return side == state_.mode_side;
    case GameMode::kKickIn:
    case GameMode::kCornerKick:
    case GameMode::kGoalKick:
      return side == state_.mode_side &&
             state_.step - state_.mode_start_step >= steps_of(config_.referee.restart_pause, config_.physics);
    case GameMode::kBeforeKickOff:
    case GameMode::kGameOver: return false;
  }
  return false;
}

void Referee::step(std::uint32_t touches, std::uint32_t kicks) {
  const RefereeConfig& rules = config_.referee;
  const std::int64_t in_mode = state_.step - state_.mode_start_step;
  // the clock runs for the step just simulated if it was simulated in a running mode
  const bool clock_ran = state_.mode != GameMode::kBeforeKickOff && state_.mode != GameMode::kGameOver;

  const std::uint32_t valid = valid_touches(touches);
  if (physics_.ball_held()) {
    physics_.set_position(kBallBody, state_.restart_spot);
    physics_.set_velocity(kBallBody, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  }
  if (state_.mode != GameMode::kBeforeKickOff && state_.mode != GameMode::kGameOver) {
    record_touches(valid, kicks & valid);
  }

  switch (state_.mode) {
    case GameMode::kBeforeKickOff:
      if (in_mode >= steps_of(rules.wait_before_kick_off, config_.physics)) {
        enter_mode(GameMode::kKickOff, state_.half == 1 ? state_.first_kick_off : other(state_.first_kick_off));
      }
      break;
    case GameMode::kKickOff:
      if (valid != 0) {
        enter_mode(GameMode::kPlayOn, state_.mode_side);
      } else if (in_mode >= steps_of(rules.drop_ball_time, config_.physics)) {
        drop_ball();
      } else {
        keep_in_own_halves();
        clear_opponents(state_.mode_side, Eigen::Vector2d::Zero());
      }
      break;
    case GameMode::kPlayOn: check_goal_and_out(); break;
    case GameMode::kKickIn:
    case GameMode::kCornerKick:
    case GameMode::kGoalKick: step_restart(valid, in_mode); break;
    case GameMode::kGoal:
      if (in_mode >= steps_of(rules.goal_pause, config_.physics)) {
        state_.restart_spot = {0, 0, config_.ball.radius};
        enter_mode(GameMode::kKickOff, other(state_.mode_side));
      }
      break;
    case GameMode::kGameOver: return;
  }

  if (state_.mode == GameMode::kPlayOn) tally_play_on();
  if (clock_ran) advance_clock();
}

// touches that count: while a ball is held only the team to play may touch it
std::uint32_t Referee::valid_touches(std::uint32_t touches) const {
  std::uint32_t valid = 0;
  for (int i = 0; i < player_count(); ++i) {
    if ((touches >> i & 1U) != 0 && (!physics_.ball_held() || restart_playable_by(state_.players[i].side))) {
      valid |= std::uint32_t{1} << i;
    }
  }
  return valid;
}

// A kick-in, corner or goal kick: taken by a valid touch, else dropped after the drop-ball
// time; until then the opponents are kept away from the spot.
void Referee::step_restart(std::uint32_t valid, std::int64_t in_mode) {
  const int drop_ball_steps = steps_of(config_.referee.drop_ball_time, config_.physics);
  if (state_.restart_taken) {
    // a goal kick is in play once the ball has left the penalty area
    keep_out_of_penalty_area(other(state_.mode_side), state_.mode_side);
    const Eigen::Vector3d ball = physics_.position(kBallBody);
    const double area_line = field_.half_length() - config_.field.penalty_area_depth;
    const bool in_area = frame_sign(state_.mode_side) * ball.x() < -area_line &&
                         std::abs(ball.y()) < config_.field.penalty_area_width / 2;
    if (!in_area) {
      enter_mode(GameMode::kPlayOn, state_.mode_side);
    } else if (in_mode >= drop_ball_steps) {
      drop_ball();
    } else {
      check_goal_and_out();
    }
  } else if (valid != 0) {
    physics_.set_ball_held(false);
    if (state_.mode == GameMode::kGoalKick) {
      state_.restart_taken = true;
    } else {
      enter_mode(GameMode::kPlayOn, state_.mode_side);
    }
  } else if (in_mode >= drop_ball_steps) {
    drop_ball();
  } else {
    const Eigen::Vector3d& spot = state_.restart_spot;
    clear_opponents(state_.mode_side, {spot.x(), spot.y()});
    if (state_.mode == GameMode::kGoalKick) keep_out_of_penalty_area(other(state_.mode_side), state_.mode_side);
  }
}

// possession, and territory: the ball in the third a team attacks
void Referee::tally_play_on() {
  const double dt = config_.physics.step;
  state_.tally.play_on_seconds += dt;
  if (state_.last_toucher >= 0) {
    state_.tally.teams[index_of(state_.players[state_.last_toucher].side)].possession_seconds += dt;
  }
  const double x = physics_.position(kBallBody).x();
  const double third = field_.length / 6;  // from the centre line
  if (x > third) state_.tally.teams[index_of(Side::kLeft)].attacking_third_seconds += dt;
  if (x < -third) state_.tally.teams[index_of(Side::kRight)].attacking_third_seconds += dt;
}

void Referee::advance_clock() {
  ++state_.game_steps;
  if (state_.half == 1 && state_.game_steps >= half_steps_) {
    state_.half = 2;
    enter_mode(GameMode::kBeforeKickOff, other(state_.first_kick_off));
  } else if (state_.half == 2 && state_.game_steps >= 2 * static_cast<std::int64_t>(half_steps_)) {
    enter_mode(GameMode::kGameOver, state_.mode_side);
  }
}

void Referee::record_touches(std::uint32_t touches, std::uint32_t kicks) {
  if (touches == 0) return;
  // several touches in one step: the lowest player index is the one recorded
  int toucher = -1;
  for (int i = 0; i < player_count(); ++i) {
    if ((touches >> i & 1U) != 0) {
      toucher = i;
      break;
    }
  }
  resolve_open_kick(toucher);
  const bool kicked = (kicks >> toucher & 1U) != 0;
  const OpenPlay& play = state_.open_play;
  if (play.kicker >= 0 && (play.kicker != toucher || kicked)) {
    // the kicker's own next kick keeps the ball as a teammate's touch does (a dribble)
    close_play(state_.players[play.kicker].side == state_.players[toucher].side, false);
  }
  if (kicked) open_play(toucher);
  const int pending = state_.pending_shot;
  if (pending >= 0 && state_.tally.shot_attempts[static_cast<std::size_t>(pending)].player != toucher) {
    state_.pending_shot = -1;
  }
  if (recorder_ != nullptr && (kicked || toucher != state_.last_toucher)) {
    recorder_->touch(time(), game_time(), toucher, kicked);
  }
  state_.last_toucher = toucher;
  state_.last_touch_step = state_.step;
  if (kicked) state_.open_kick = toucher;
}

// A kick counts in the cell of the kicker's own latest decision: the one whose command it
// is, since a kick takes effect 0.1 s after the decision and the next comes 0.2 s after it.
// The goalie's kicks and those of players without a decision layer count nowhere.
void Referee::open_play(int kicker) {
  state_.open_play = {};
  const agent::DecisionReport& decision = state_.decisions[static_cast<std::size_t>(kicker)];
  if (!decision.valid || decision.action_kind < 0) return;
  TeamTally& team = state_.tally.teams[index_of(state_.players[kicker].side)];
  ProfileCell* cell = team.profile.cell(decision.situation, decision.action_kind);
  if (cell == nullptr) return;
  ++cell->kicks;
  const int pending = state_.pending_shot;
  const bool on_target = pending >= 0 &&
                         state_.tally.shot_attempts[static_cast<std::size_t>(pending)].player == kicker &&
                         state_.tally.shot_attempts[static_cast<std::size_t>(pending)].on_target;
  state_.open_play = {kicker, decision.situation, decision.action_kind, on_target};
}

void Referee::close_play(bool kept, bool scored) {
  const OpenPlay play = state_.open_play;
  state_.open_play = {};
  if (play.kicker < 0) return;
  ProfileCell* cell =
      state_.tally.teams[index_of(state_.players[play.kicker].side)].profile.cell(play.situation, play.kind);
  if (kept) ++cell->kept;
  if (play.shot_on_target || scored) ++cell->on_target;
}

void Referee::resolve_open_kick(int toucher) {
  const int kicker = state_.open_kick;
  if (kicker < 0 || toucher == kicker) return;
  const PlayerState& from = state_.players[kicker];
  const PlayerState& to = state_.players[toucher];
  TeamTally& team = state_.tally.teams[index_of(from.side)];
  if (to.side == from.side) {
    ++team.passes_attempted;
    ++team.passes_completed;
  } else {
    // the opponents' goalie stopping the ball inside his penalty area was a shot
    const Eigen::Vector3d where = physics_.position(player_body(toucher));
    const double area_line = field_.half_length() - config_.field.penalty_area_depth;
    const bool goalie_save = to.unum == 1 && frame_sign(from.side) * where.x() > area_line &&
                             std::abs(where.y()) < config_.field.penalty_area_width / 2;
    if (goalie_save) {
      ++team.shots;
    } else {
      ++team.passes_attempted;
    }
  }
  state_.open_kick = -1;
}

void Referee::check_goal_and_out() {
  const int toucher = state_.last_toucher;
  const bool touched = toucher >= 0;
  const Side toucher_side = touched ? state_.players[toucher].side : state_.mode_side;
  const int kicker = state_.open_kick;
  state_.open_kick = -1;

  for (const Side goal_of : {Side::kLeft, Side::kRight}) {
    if (!physics_.ball_in_goal(goal_of)) continue;
    const Side scorer = other(goal_of);
    ++state_.score[index_of(scorer)];
    GoalEvent goal;
    goal.time = game_time();
    goal.half = state_.half;
    goal.team = scorer;
    goal.scorer = touched ? state_.players[toucher].unum : 0;
    goal.own_goal = touched && toucher_side != scorer;
    state_.tally.goals.push_back(goal);
    if (kicker >= 0 && state_.players[kicker].side == scorer) ++state_.tally.teams[index_of(scorer)].shots;
    if (state_.open_play.kicker >= 0) {
      const bool ours = state_.players[state_.open_play.kicker].side == scorer;
      close_play(ours, ours);
    }
    if (state_.pending_shot >= 0) {
      ShotAttempt& shot = state_.tally.shot_attempts[static_cast<std::size_t>(state_.pending_shot)];
      shot.goal = shot.team == scorer;
      state_.pending_shot = -1;
    }
    enter_mode(GameMode::kGoal, scorer);
    return;
  }

  const Eigen::Vector3d ball = physics_.position(kBallBody);
  const double r = config_.ball.radius;
  const double beyond_goal_line = std::abs(ball.x()) - (field_.half_length() + r);
  const double beyond_side_line = std::abs(ball.y()) - (field_.half_width() + r);
  if (beyond_goal_line <= 0 && beyond_side_line <= 0) {
    state_.open_kick = kicker;
    return;
  }
  ++state_.tally.teams[index_of(toucher_side)].outs;
  if (beyond_side_line > beyond_goal_line) {
    if (kicker >= 0) ++state_.tally.teams[index_of(state_.players[kicker].side)].passes_attempted;
    ++state_.tally.kick_ins;
    state_.restart_spot = {std::clamp(ball.x(), -field_.half_length(), field_.half_length()),
                           std::copysign(field_.half_width(), ball.y()), r};
    enter_mode(GameMode::kKickIn, other(toucher_side));
    return;
  }
  const Side goal_of = ball.x() < 0 ? Side::kLeft : Side::kRight;
  const double sign = ball.x() < 0 ? -1.0 : 1.0;
  if (kicker >= 0) {
    const Side kicking = state_.players[kicker].side;
    const bool wide_shot = kicking != goal_of && std::abs(ball.y()) <= config_.field.goal_width / 2 + 1.0;
    ++(wide_shot ? state_.tally.teams[index_of(kicking)].shots
                 : state_.tally.teams[index_of(kicking)].passes_attempted);
  }
  if (toucher_side != goal_of) {
    ++state_.tally.goal_kicks;
    state_.restart_spot = {sign * (field_.half_length() - 5.0), 0, r};
    enter_mode(GameMode::kGoalKick, goal_of);
  } else {
    ++state_.tally.corner_kicks;
    state_.restart_spot = {sign * (field_.half_length() - 0.05), std::copysign(field_.half_width() - 0.05, ball.y()), r};
    enter_mode(GameMode::kCornerKick, other(goal_of));
  }
}

void Referee::enter_mode(GameMode mode, Side side) {
  state_.mode = mode;
  state_.mode_side = side;
  state_.mode_start_step = state_.step;
  state_.restart_taken = false;
  const Eigen::Vector3d centre(0, 0, config_.ball.radius);
  switch (mode) {
    case GameMode::kBeforeKickOff: place_ball_for_restart(centre); break;
    case GameMode::kKickOff:
      place_ball_for_restart(centre);
      keep_in_own_halves();
      clear_opponents(side, Eigen::Vector2d::Zero());
      break;
    case GameMode::kKickIn:
    case GameMode::kCornerKick:
    case GameMode::kGoalKick:
      place_ball_for_restart(state_.restart_spot);
      clear_opponents(side, {state_.restart_spot.x(), state_.restart_spot.y()});
      if (mode == GameMode::kGoalKick) keep_out_of_penalty_area(other(side), side);
      break;
    case GameMode::kPlayOn: physics_.set_ball_held(false); break;
    case GameMode::kGoal:
    case GameMode::kGameOver: break;
  }
  if (recorder_ != nullptr) recorder_->event(time(), game_time(), mode, side, state_.score);
}

void Referee::place_ball_for_restart(const Eigen::Vector3d& spot) {
  state_.pending_shot = -1;
  close_play(false, false);
  if (recorder_ != nullptr) recorder_->placement(time());
  state_.restart_spot = spot;
  physics_.set_ball_held(true);
  physics_.set_position(kBallBody, spot);
  physics_.set_velocity(kBallBody, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  for (PlayerState& player : state_.players) player.kick_steps_left = 0;
}

void Referee::move_player(int player, const Eigen::Vector2d& position) {
  const double r = config_.player.radius;
  const double x_limit = field_.half_length() + config_.field.border - r;
  const double y_limit = field_.half_width() + config_.field.border - r;
  const int body = player_body(player);
  physics_.set_position(body, {std::clamp(position.x(), -x_limit, x_limit), std::clamp(position.y(), -y_limit, y_limit), r});
  physics_.set_velocity(body, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
}

void Referee::clear_opponents(Side team_to_play, const Eigen::Vector2d& centre) {
  const double radius = config_.referee.free_kick_distance;
  const double target = radius + config_.referee.clear_margin;
  for (int i = 0; i < player_count(); ++i) {
    const Side side = state_.players[i].side;
    if (side == team_to_play) continue;
    const Eigen::Vector3d p = physics_.position(player_body(i));
    Eigen::Vector2d away(p.x() - centre.x(), p.y() - centre.y());
    const double distance = away.norm();
    if (distance >= radius) continue;
    // straight out; a player on the spot itself is sent towards its own goal
    away = distance > 1e-9 ? Eigen::Vector2d(away / distance) : Eigen::Vector2d(-frame_sign(side), 0);
    move_player(i, centre + away * target);
  }
}

void Referee::clear_all_near(const Eigen::Vector2d& centre) {
  for (const Side side : {Side::kLeft, Side::kRight}) clear_opponents(other(side), centre);
}

void Referee::keep_in_own_halves() {
  const double r = config_.player.radius;
  for (int i = 0; i < player_count(); ++i) {
    const double sign = frame_sign(state_.players[i].side);
    const Eigen::Vector3d p = physics_.position(player_body(i));
    if (sign * p.x() > 0) move_player(i, {-sign * (r + 0.05), p.y()});
  }
}

void Referee::keep_out_of_penalty_area(Side intruders, Side area_of) {
  const double sign = frame_sign(area_of);  // the area lies at world x = -sign * (L/2 ...)
  const double area_line = field_.half_length() - config_.field.penalty_area_depth;
  const double half_width = config_.field.penalty_area_width / 2;
  const double out_to = area_line - config_.player.radius - config_.referee.clear_margin;
  for (int i = 0; i < player_count(); ++i) {
    if (state_.players[i].side != intruders) continue;
    const Eigen::Vector3d p = physics_.position(player_body(i));
    if (-sign * p.x() > area_line && std::abs(p.y()) < half_width) move_player(i, {-sign * out_to, p.y()});
  }
}

void Referee::drop_ball() {
  Eigen::Vector3d spot = state_.restart_spot;
  const double area_line = field_.half_length() - config_.field.penalty_area_depth;
  // a dropped ball is never placed inside a penalty area
  if (std::abs(spot.x()) > area_line && std::abs(spot.y()) < config_.field.penalty_area_width / 2) {
    spot.x() = std::copysign(area_line - 1.0, spot.x());
  }
  spot.z() = config_.ball.radius;
  ++state_.tally.drop_balls;
  place_ball_for_restart(spot);
  clear_all_near({spot.x(), spot.y()});
  enter_mode(GameMode::kPlayOn, state_.mode_side);
}

}  // namespace teamtune::simcore
