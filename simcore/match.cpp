#include "simcore/match.h"

#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace teamtune::simcore {

const char* game_mode_name(GameMode mode) {
  switch (mode) {
    case GameMode::kBeforeKickOff: return "before_kick_off";
    case GameMode::kKickOff: return "kick_off";
    case GameMode::kPlayOn: return "play_on";
    case GameMode::kKickIn: return "kick_in";
    case GameMode::kCornerKick: return "corner_kick";
    case GameMode::kGoalKick: return "goal_kick";
    case GameMode::kGoal: return "goal";
    case GameMode::kGameOver: return "game_over";
  }
  return "unknown";
}

agent::PlayMode play_mode_for(GameMode mode, Side mode_side, Side viewer) {
  using agent::PlayMode;
  const bool ours = mode_side == viewer;
  switch (mode) {
    case GameMode::kBeforeKickOff: return PlayMode::kBeforeKickOff;
    case GameMode::kKickOff: return ours ? PlayMode::kKickOffOurs : PlayMode::kKickOffTheirs;
    case GameMode::kPlayOn: return PlayMode::kPlayOn;
    case GameMode::kKickIn: return ours ? PlayMode::kKickInOurs : PlayMode::kKickInTheirs;
    case GameMode::kCornerKick: return ours ? PlayMode::kCornerKickOurs : PlayMode::kCornerKickTheirs;
    case GameMode::kGoalKick: return ours ? PlayMode::kGoalKickOurs : PlayMode::kGoalKickTheirs;
    case GameMode::kGoal: return ours ? PlayMode::kGoalOurs : PlayMode::kGoalTheirs;
    case GameMode::kGameOver: return PlayMode::kGameOver;
  }
  return PlayMode::kPlayOn;
}

namespace {

Match::AgentList make_team(const agent::TeamSpec& team, int players) {
  Match::AgentList agents;
  for (int unum = 1; unum <= players; ++unum) agents.push_back(agent::make_agent(team, unum));
  return agents;
}

}  // namespace

Match::Match(const MatchConfig& config, std::uint64_t seed, const agent::TeamSpec& left,
             const agent::TeamSpec& right, const RecordOptions& options)
    : Match(config, seed, make_team(left, config.player.per_team), make_team(right, config.player.per_team),
            left.name, right.name, options) {}

Match::Match(const MatchConfig& config, std::uint64_t seed, AgentList left, AgentList right, std::string left_name,
             std::string right_name, const RecordOptions& options)
    : config_(config), seed_(seed), options_(options), team_names_{std::move(left_name), std::move(right_name)} {
  const int per_team = config_.player.per_team;
  if (static_cast<int>(left.size()) != per_team || static_cast<int>(right.size()) != per_team) {
    throw std::invalid_argument("a team needs exactly player.per_team = " + std::to_string(per_team) + " agents");
  }
  state_.referee_random = Random(stream_seed(seed, StreamPurpose::kReferee));
  Random field_random(stream_seed(seed, StreamPurpose::kFieldAndBall));
  field_ = Field::draw(config_, field_random);
  geometry_ = field_geometry(config_, field_);
  physics_ = std::make_unique<Physics>(config_, field_, stream_seed(seed, StreamPurpose::kPhysicsEngine));
  interval_steps_ = steps_of(config_.vision.interval, config_.physics);
  sense_latency_steps_ = steps_of(config_.vision.sense_latency, config_.physics);
  action_latency_steps_ = steps_of(config_.vision.action_latency, config_.physics);
  flags_ = {flag_table(geometry_, Side::kLeft), flag_table(geometry_, Side::kRight)};

  const int players = 2 * per_team;
  for (auto& agent : left) agents_.push_back(std::move(agent));
  for (auto& agent : right) agents_.push_back(std::move(agent));
  state_.links.resize(static_cast<std::size_t>(players));
  for (int i = 0; i < players; ++i) {
    stagger_.push_back(i * interval_steps_ / players);
    AgentLink& link = state_.links[static_cast<std::size_t>(i)];
    link.effectors = Random(stream_seed(seed, StreamPurpose::kEffectors, i));
    link.vision = Random(stream_seed(seed, StreamPurpose::kVision, i));
    link.calibration = {link.vision.uniform(-1, 1), link.vision.uniform(-1, 1), link.vision.uniform(-1, 1)};
    link.percepts.reserve(sense_latency_steps_ / interval_steps_ + 2);
    link.commands.reserve(action_latency_steps_ / interval_steps_ + 2);
  }
  if (options_.record) recorder_ = std::make_unique<MatchRecorder>(options_.every_steps, players);
  referee_ = std::make_unique<Referee>(config_, field_, *physics_, state_, recorder_.get());
  initialise();
}

Match::~Match() = default;

void Match::initialise() {
  const int per_team = config_.player.per_team;
  state_.players.resize(2 * per_team);
  state_.decisions.resize(2 * per_team);
  for (TeamTally& team : state_.tally.teams) {
    team.profile.kinds = agent::action_kind_count();
    team.profile.cells.assign(static_cast<std::size_t>(agent::situation_count() * team.profile.kinds), {});
  }
  for (int i = 0; i < 2 * per_team; ++i) {
    PlayerState& player = state_.players[i];
    player.side = i < per_team ? Side::kLeft : Side::kRight;
    player.unum = i % per_team + 1;
    player.battery = config_.player.battery;
    // until the agents beam: in a row along the own half's right side line
    const Eigen::Vector2d own(-1.0 - 2.0 * player.unum, -field_.half_width() + 1.0);
    const Eigen::Vector2d world = to_world_frame(own, player.side);
    physics_->set_position(player_body(i), {world.x(), world.y(), config_.player.radius});
  }
  referee_->start();
  if (recorder_) recorder_->frame(state_, *physics_, time(), game_time());
}

MatchResult Match::run() {
  const auto start = std::chrono::steady_clock::now();
  while (!finished()) step();
  wall_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result();
}

void Match::step() {
  if (finished()) return;
  apply_due_commands();
  apply_effector_forces();
  const std::uint32_t kicks = state_.kick_touches;
  state_.kick_touches = 0;
  const std::uint32_t touches = physics_->step(config_.physics.step) | kicks;
  ++state_.step;
  referee_->step(touches, kicks);
  if (state_.step % steps_of(1.0, config_.physics) == 0) hash_checkpoint();
  if (finished()) {
    hash_checkpoint();
    state_.final_hash = state_.hash.digest();
  }
  take_percepts();
  deliver_percepts();
  if (recorder_ && (state_.step % recorder_->every_steps() == 0 || finished())) {
    recorder_->frame(state_, *physics_, time(), game_time());
  }
}

void Match::hash_checkpoint() {
  StateHash& h = state_.hash;
  h.add(state_.step);
  h.add(state_.game_steps);
  h.add(state_.half);
  h.add(state_.mode);
  h.add(state_.mode_side);
  h.add(state_.score);
  h.add(state_.last_toucher);
  for (int body = 0; body < physics_->body_count(); ++body) {
    const Eigen::Vector3d p = physics_->position(body);
    const Eigen::Vector3d v = physics_->velocity(body);
    const Eigen::Vector3d w = physics_->angular_velocity(body);
    const double values[9] = {p.x(), p.y(), p.z(), v.x(), v.y(), v.z(), w.x(), w.y(), w.z()};
    h.add(values, sizeof(values));
  }
  state_.hash_checkpoints.push_back(h.digest());
}

// ---- effectors -------------------------------------------------------------------

void Match::apply_due_commands() {
  for (int i = 0; i < player_count(); ++i) {
    AgentLink& link = state_.links[static_cast<std::size_t>(i)];
    while (link.commands.front_due(state_.step)) {
      const agent::Commands& commands = link.commands.front();
      if (commands.has_beam) apply_beam(i, commands.beam);
      if (commands.has_drive) apply_drive(i, commands.drive);
      if (commands.has_kick && apply_kick(i, commands.kick)) state_.kick_touches |= std::uint32_t{1} << i;
      link.commands.pop();
    }
  }
}

void Match::apply_drive(int player, const Eigen::Vector3d& drive) {
  const DriveConfig& c = config_.drive;
  Eigen::Vector3d d = drive.allFinite() ? drive : Eigen::Vector3d::Zero();
  const double length = d.norm();
  if (length > c.max_power) d *= c.max_power / length;
  Random& random = state_.links[static_cast<std::size_t>(player)].effectors;
  for (int axis = 0; axis < 3; ++axis) d[axis] *= random.normal(1.0, c.sigma);
  state_.players[player].drive_force = to_world_frame(Eigen::Vector3d(d * c.force_factor), state_.players[player].side);
}

bool Match::apply_kick(int player, const agent::KickCommand& kick) {
  const KickConfig& c = config_.kick;
  PlayerState& kicker = state_.players[player];
  if (kicker.kick_steps_left > 0) return false;
  const Eigen::Vector3d self = physics_->position(player_body(player));
  const Eigen::Vector3d ball = physics_->position(kBallBody);
  if (self.z() > config_.player.radius + c.height_tolerance) return false;
  if ((ball - self).norm() > config_.player.radius + config_.ball.radius + c.margin) return false;
  if (physics_->ball_held()) {
    if (!referee_->restart_playable_by(kicker.side)) return false;
    physics_->set_ball_held(false);
  }
  Random& random = state_.links[static_cast<std::size_t>(player)].effectors;
  const double theta = std::atan2(ball.y() - self.y(), ball.x() - self.x()) + random.normal(0, c.direction_sigma);
  const double angle = std::isfinite(kick.vertical_angle) ? std::clamp(kick.vertical_angle, c.min_angle, c.max_angle)
                                                          : c.min_angle;
  // vertical noise: angle_sigma_edge at both ends of the range, rising linearly to the middle
  const double middle = (c.min_angle + c.max_angle) / 2;
  const double half_range = (c.max_angle - c.min_angle) / 2;
  const double closeness = half_range > 0 ? 1.0 - std::abs(angle - middle) / half_range : 0.0;
  const double angle_sigma = c.angle_sigma_edge + (c.angle_sigma_middle - c.angle_sigma_edge) * closeness;
  const double phi = (angle + random.normal(0, angle_sigma)) * std::numbers::pi / 180.0;
  const double requested = std::isfinite(kick.power) ? kick.power : c.min_power;
  const double power = std::clamp(requested, c.min_power, c.max_power) + random.normal(0, c.power_sigma);
  const double force = c.force_factor * std::max(0.0, power);
  kicker.kick_force = force * Eigen::Vector3d(std::cos(theta) * std::cos(phi), std::sin(theta) * std::cos(phi),
                                              std::sin(phi));
  // topspin about z x direction; the 2005 server's (F_y, F_x, 0) was a bug, fixed in
  // 0.5.2, that bent every kick towards the world's x axis (docs/SIMULATOR.md)
  kicker.kick_torque = c.torque_factor / (2 * std::numbers::pi) *
                       Eigen::Vector3d(-kicker.kick_force.y(), kicker.kick_force.x(), 0);
  kicker.kick_steps_left = c.steps;
  ++state_.tally.teams[index_of(kicker.side)].kicks;
  note_kick(player, theta, phi, force * c.steps * config_.physics.step);
  return true;
}

// A kick aimed at the goal, hard enough to reach the goal line, is a shot attempt; a kick
// that takes effect ends the attempt before it (the ball has been touched).
void Match::note_kick(int player, double direction, double elevation, double impulse) {
  state_.pending_shot = -1;
  const PlayerState& kicker = state_.players[player];
  const Side side = kicker.side;
  const Eigen::Vector2d ball = to_team_frame(Eigen::Vector2d(physics_->position(kBallBody).head<2>()), side);
  const Eigen::Vector2d aim = to_team_frame(Eigen::Vector2d(std::cos(direction), std::sin(direction)), side);
  const double goal_line = field_.half_length();
  if (aim.x() <= 0 || ball.x() >= goal_line) return;
  const double reach = (goal_line - ball.x()) / aim.x();  // along the line, to the goal line
  const double crossing = ball.y() + reach * aim.y();
  const double half_goal = config_.field.goal_width / 2;
  if (std::abs(crossing) > half_goal + kShotMargin) return;
  // A rolling ball kicked with impulse J comes to rest J / drag further on (its
  // rolling mass, 1.4 m, cancels out); the kick's topspin takes it some 14 % beyond,
  // and a dribble's touch not a fifth of the way
  const double carry = impulse * std::cos(elevation) / std::max(config_.ball.drag, 1e-9);
  if (carry < kShotCarry * reach) return;

  ShotAttempt shot;
  shot.team = side;
  shot.player = player;
  shot.unum = kicker.unum;
  shot.time = game_time();
  shot.distance = (Eigen::Vector2d(goal_line, 0) - ball).norm();
  const Eigen::Vector2d to_left_post = Eigen::Vector2d(goal_line, half_goal) - ball;
  const Eigen::Vector2d to_right_post = Eigen::Vector2d(goal_line, -half_goal) - ball;
  shot.angle = std::abs(std::atan2(to_left_post.x() * to_right_post.y() - to_left_post.y() * to_right_post.x(),
                                   to_left_post.dot(to_right_post)));
  shot.on_target = std::abs(crossing) < half_goal;
  shot.elevation = elevation * 180.0 / std::numbers::pi;
  // a goalie behind the ball, or none, leaves the line as open as a far one
  constexpr double kOpen = 10.0;  // m
  shot.goalie_gap = kOpen;
  for (int i = 0; i < player_count(); ++i) {
    const PlayerState& other = state_.players[i];
    if (other.side == side) continue;
    const Eigen::Vector2d offset =
        to_team_frame(Eigen::Vector2d(physics_->position(player_body(i)).head<2>()), side) - ball;
    const double along = offset.dot(aim);
    if (along <= 0 || along > reach) continue;
    const double off_line = std::abs(aim.x() * offset.y() - aim.y() * offset.x());
    if (other.unum == 1) {
      shot.goalie_gap = std::min(off_line, kOpen);
    } else if (off_line < 1.0) {
      ++shot.blockers;
    }
  }
  state_.tally.shot_attempts.push_back(shot);
  state_.pending_shot = static_cast<int>(state_.tally.shot_attempts.size()) - 1;
}

void Match::apply_beam(int player, const Eigen::Vector2d& beam) {
  if (state_.mode != GameMode::kBeforeKickOff || !beam.allFinite()) return;
  const double r = config_.player.radius;
  const Eigen::Vector2d own(std::clamp(beam.x(), -field_.half_length() + r, 0.0),
                            std::clamp(beam.y(), -field_.half_width() + r, field_.half_width() - r));
  referee_->move_player(player, to_world_frame(own, state_.players[player].side));
}

void Match::apply_effector_forces() {
  const double ground = config_.player.radius + config_.drive.ground_tolerance;
  for (int i = 0; i < player_count(); ++i) {
    PlayerState& player = state_.players[i];
    const int body = player_body(i);
    const double force = player.drive_force.norm();
    if (force > 0 && player.battery > 0 && physics_->position(body).z() <= ground) {
      physics_->add_force(body, player.drive_force);
      player.battery = std::max(0.0, player.battery - force / config_.player.consumption);
    }
    if (player.kick_steps_left > 0) {
      --player.kick_steps_left;
      if (!physics_->ball_held()) {
        physics_->add_force(kBallBody, player.kick_force);
        physics_->add_torque(kBallBody, player.kick_torque);
      }
    }
  }
}

// ---- perception and agents ------------------------------------------------------

agent::GameState Match::game_state_for(int player) const {
  const PlayerState& p = state_.players[player];
  agent::GameState game;
  game.time = time();
  game.game_time = game_time();
  game.half = state_.half;
  game.play_mode = play_mode_for(state_.mode, state_.mode_side, p.side);
  game.score_ours = state_.score[index_of(p.side)];
  game.score_theirs = state_.score[index_of(other(p.side))];
  game.left_side = p.side == Side::kLeft;
  game.unum = p.unum;
  game.players_per_team = config_.player.per_team;
  game.field = geometry_;
  game.kick_margin = config_.kick.margin;
  game.step = config_.physics.step;
  game.action_latency = config_.vision.action_latency;
  return game;
}

void Match::take_percepts() {
  for (int i = 0; i < player_count(); ++i) {
    if ((state_.step - stagger_[static_cast<std::size_t>(i)]) % interval_steps_ != 0) continue;
    AgentLink& link = state_.links[static_cast<std::size_t>(i)];
    const Side side = state_.players[i].side;
    agent::Percept& percept = link.percepts.push(state_.step + sense_latency_steps_);
    percept.game = game_state_for(i);
    take_vision(config_.vision, *physics_, flags_[index_of(side)], i, side, config_.player.per_team, link.calibration,
                time(), link.vision, percept.vision);
    percept.self.present = link.percepts_taken % config_.vision.agent_state_every == 0;
    percept.self.battery = state_.players[i].battery;
    ++link.percepts_taken;
  }
}

void Match::deliver_percepts() {
  for (int i = 0; i < player_count(); ++i) {
    AgentLink& link = state_.links[static_cast<std::size_t>(i)];
    while (link.percepts.front_due(state_.step)) {
      agent::Percept& percept = link.percepts.front();
      percept.game.time = time();  // "now" for the agent; the rest is as of vision.taken_at
      agent::Commands commands = agents_[static_cast<std::size_t>(i)]->think(percept);
      link.percepts.pop();
      link.commands.push(state_.step + action_latency_steps_) = commands;
      note_decision(i);
    }
  }
}

void Match::note_decision(int player) {
  const agent::DecisionReport report = agents_[static_cast<std::size_t>(player)]->decision_report();
  if (!report.valid || report.time != time()) return;
  state_.decisions[player] = report;
  if (recorder_) recorder_->decision(time(), player, report);
  const PlayerState& p = state_.players[player];
  if (p.unum == 1) return;  // the goalie plays its own part
  TeamTally& team = state_.tally.teams[index_of(p.side)];
  ++team.decisions;
  if (ProfileCell* cell = team.profile.cell(report.situation, report.action_kind)) ++cell->decisions;
  count_vote(p.side, report);
  if (observer_ != nullptr) observer_->decided(*this, player, report);
}

// Team agreement: at each decision instant, did all field players choose the same team
// action? They decide for it on their own staggered percepts, so the instant is counted
// once the last of them has.
void Match::count_vote(Side side, const agent::DecisionReport& report) {
  InstantVotes& votes = state_.votes[index_of(side)];
  if (votes.instant != report.instant) votes = {report.instant, 0, report.team_action, true, true};
  ++votes.count;
  votes.same = votes.same && report.team_action == votes.team_action;
  votes.in_play = votes.in_play && state_.mode != GameMode::kBeforeKickOff && state_.mode != GameMode::kGoal &&
                  state_.mode != GameMode::kGameOver;
  if (votes.count != config_.player.per_team - 1 || !votes.in_play) return;
  TeamTally& team = state_.tally.teams[index_of(side)];
  ++team.agreement_samples;
  if (votes.same) ++team.agreement_hits;
}

// ---- scene set-up ---------------------------------------------------------------

void Match::place_ball(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                       const Eigen::Vector3d& angular_velocity) {
  physics_->set_ball_held(false);
  physics_->set_position(kBallBody, position);
  physics_->set_velocity(kBallBody, velocity, angular_velocity);
}

void Match::place_player(Side side, int unum, const Eigen::Vector2d& position, const Eigen::Vector3d& velocity) {
  const int body = player_body(player_index(side, unum));
  physics_->set_position(body, {position.x(), position.y(), config_.player.radius});
  physics_->set_velocity(body, velocity, Eigen::Vector3d::Zero());
}

void Match::set_mode(GameMode mode, Side side) {
  state_.restart_spot = physics_->position(kBallBody);
  referee_->enter_mode(mode, side);
}

// ---- saving and restoring -------------------------------------------------------

MatchSnapshot Match::snapshot() const {
  MatchSnapshot snapshot;
  snapshot.state = state_;
  snapshot.physics = physics_->save();
  for (const auto& agent : agents_) snapshot.agents.push_back(agent->clone());
  if (recorder_) snapshot.recorder = *recorder_;
  return snapshot;
}

void Match::restore(const MatchSnapshot& snapshot) {
  if (snapshot.agents.size() != agents_.size() || snapshot.recorder.has_value() != (recorder_ != nullptr)) {
    throw std::invalid_argument("match: the snapshot is of another match");
  }
  state_ = snapshot.state;
  physics_->restore(snapshot.physics);
  for (std::size_t i = 0; i < agents_.size(); ++i) agents_[i] = snapshot.agents[i]->clone();
  if (recorder_) *recorder_ = *snapshot.recorder;
}

// ---- results ----------------------------------------------------------------------

MatchResult Match::result() const {
  MatchResult result;
  result.seed = seed_;
  result.left_team = team_names_[0];
  result.right_team = team_names_[1];
  result.score = state_.score;
  result.goals = state_.tally.goals;
  result.tally = state_.tally;
  result.field_length = field_.length;
  result.field_width = field_.width;
  result.hash = finished() ? state_.final_hash
                            : (state_.hash_checkpoints.empty() ? 0 : state_.hash_checkpoints.back());
  result.hash_checkpoints = state_.hash_checkpoints;
  result.simulated_seconds = time();
  result.game_seconds = game_time();
  result.wall_seconds = wall_seconds_;
  return result;
}

}  // namespace teamtune::simcore
