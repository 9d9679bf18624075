#include "simcore/match.h"

#include <xxhash.h>

#include "evaluator/evaluator.h"
#include "evaluator/kinematics.h"

#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace teamtune::simcore {

// An agent with its plumbing: its streams, its fixed calibration error, and the
// percepts and commands in flight (FIFOs whose due steps only grow).
struct Match::AgentSlot {
  std::unique_ptr<agent::Agent> agent;
  Side side = Side::kLeft;
  int unum = 1;
  int stagger = 0;  // step offset of this agent's percepts within one interval
  Random effectors;
  Random vision;
  Eigen::Vector3d calibration = Eigen::Vector3d::Zero();  // in [-1, 1]^3
  int percepts_taken = 0;

  template <class T>
  struct Fifo {
    std::vector<T> items;
    std::vector<std::int64_t> due;
    int head = 0;
    int size = 0;
    void reserve(int capacity) {
      items.resize(capacity);
      due.resize(capacity);
    }
    T& push(std::int64_t when) {
      if (size == static_cast<int>(items.size())) throw std::logic_error("agent queue overflow");
      const int slot = (head + size) % static_cast<int>(items.size());
      due[slot] = when;
      ++size;
      return items[slot];
    }
    bool front_due(std::int64_t now) const { return size > 0 && due[head] <= now; }
    T& front() { return items[head]; }
    void pop() {
      head = (head + 1) % static_cast<int>(items.size());
      --size;
    }
  };
  Fifo<agent::Percept> percepts;
  Fifo<agent::Commands> commands;
};

struct Match::HashState {
  XXH64_state_t* state = XXH64_createState();
  HashState() { XXH64_reset(state, 0); }
  ~HashState() { XXH64_freeState(state); }
  HashState(const HashState&) = delete;
  HashState& operator=(const HashState&) = delete;
  template <class T>
  void add(const T& value) {
    XXH64_update(state, &value, sizeof(T));
  }
};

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
             const agent::TeamSpec& right, const MatchOptions& options)
    : Match(config, seed, make_team(left, config.player.per_team), make_team(right, config.player.per_team),
            left.name, right.name, options) {}

Match::Match(const MatchConfig& config, std::uint64_t seed, AgentList left, AgentList right, std::string left_name,
             std::string right_name, const MatchOptions& options)
    : config_(config),
      seed_(seed),
      options_(options),
      team_names_{std::move(left_name), std::move(right_name)},
      referee_random_(stream_seed(seed, StreamPurpose::kReferee)) {
  const int per_team = config_.player.per_team;
  if (static_cast<int>(left.size()) != per_team || static_cast<int>(right.size()) != per_team) {
    throw std::invalid_argument("a team needs exactly player.per_team = " + std::to_string(per_team) + " agents");
  }
  Random field_random(stream_seed(seed, StreamPurpose::kFieldAndBall));
  field_ = Field::draw(config_, field_random);
  physics_ = std::make_unique<Physics>(config_, field_, stream_seed(seed, StreamPurpose::kPhysicsEngine));
  interval_steps_ = steps_of(config_.vision.interval, config_.physics);
  sense_latency_steps_ = steps_of(config_.vision.sense_latency, config_.physics);
  action_latency_steps_ = steps_of(config_.vision.action_latency, config_.physics);
  half_steps_ = steps_of(config_.referee.half_seconds, config_.physics);
  flags_ = {flag_table(config_, field_, Side::kLeft), flag_table(config_, field_, Side::kRight)};

  const int players = 2 * per_team;
  agents_.resize(players);
  for (int i = 0; i < players; ++i) {
    AgentSlot& slot = agents_[i];
    slot.agent = i < per_team ? std::move(left[i]) : std::move(right[i - per_team]);
    slot.side = i < per_team ? Side::kLeft : Side::kRight;
    slot.unum = i % per_team + 1;
    slot.stagger = i * interval_steps_ / players;
    slot.effectors = Random(stream_seed(seed, StreamPurpose::kEffectors, i));
    slot.vision = Random(stream_seed(seed, StreamPurpose::kVision, i));
    slot.calibration = {slot.vision.uniform(-1, 1), slot.vision.uniform(-1, 1), slot.vision.uniform(-1, 1)};
    slot.percepts.reserve(sense_latency_steps_ / interval_steps_ + 2);
    slot.commands.reserve(action_latency_steps_ / interval_steps_ + 2);
  }
  hash_ = std::make_unique<HashState>();
  if (options_.record) recorder_ = std::make_unique<MatchRecorder>(options_.record_every_steps, players);
  initialise();
}

Match::~Match() = default;

void Match::initialise() {
  const int per_team = config_.player.per_team;
  state_.players.resize(2 * per_team);
  state_.decisions.resize(2 * per_team);
  for (int i = 0; i < 2 * per_team; ++i) {
    PlayerState& player = state_.players[i];
    player.side = agents_[i].side;
    player.unum = agents_[i].unum;
    player.battery = config_.player.battery;
    // until the agents beam: in a row along the own half's right side line
    const Eigen::Vector2d own(-1.0 - 2.0 * player.unum, -field_.half_width() + 1.0);
    const Eigen::Vector2d world = to_world_frame(own, player.side);
    physics_->set_position(player_body(i), {world.x(), world.y(), config_.player.radius});
  }
  state_.first_kick_off = referee_random_.bernoulli(0.5) ? Side::kLeft : Side::kRight;
  enter_mode(GameMode::kBeforeKickOff, state_.first_kick_off);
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
  const std::uint32_t kicks = kick_touches_;
  kick_touches_ = 0;
  const std::uint32_t touches = physics_->step(config_.physics.step) | kicks;
  ++state_.step;
  referee_step(touches, kicks);
  if (state_.step % steps_of(1.0, config_.physics) == 0) hash_checkpoint();
  if (finished()) {
    hash_checkpoint();
    final_hash_ = XXH64_digest(hash_->state);
  }
  take_percepts();
  deliver_percepts();
  if (recorder_ && (state_.step % recorder_->every_steps() == 0 || finished())) {
    recorder_->frame(state_, *physics_, time(), game_time());
  }
}

void Match::hash_checkpoint() {
  HashState& h = *hash_;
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
    XXH64_update(h.state, values, sizeof(values));
  }
  hash_checkpoints_.push_back(XXH64_digest(h.state));
}

// ---- effectors -------------------------------------------------------------------

void Match::apply_due_commands() {
  for (int i = 0; i < player_count(); ++i) {
    AgentSlot& slot = agents_[i];
    while (slot.commands.front_due(state_.step)) {
      const agent::Commands& commands = slot.commands.front();
      if (commands.has_beam) apply_beam(i, commands.beam);
      if (commands.has_drive) apply_drive(i, commands.drive);
      if (commands.has_kick && apply_kick(i, commands.kick)) kick_touches_ |= std::uint32_t{1} << i;
      slot.commands.pop();
    }
  }
}

void Match::apply_drive(int player, const Eigen::Vector3d& drive) {
  const DriveConfig& c = config_.drive;
  Eigen::Vector3d d = drive.allFinite() ? drive : Eigen::Vector3d::Zero();
  const double length = d.norm();
  if (length > c.max_power) d *= c.max_power / length;
  Random& random = agents_[player].effectors;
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
    if (!restart_playable_by(kicker.side)) return false;
    physics_->set_ball_held(false);
  }
  Random& random = agents_[player].effectors;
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
  return true;
}

void Match::apply_beam(int player, const Eigen::Vector2d& beam) {
  if (state_.mode != GameMode::kBeforeKickOff || !beam.allFinite()) return;
  const double r = config_.player.radius;
  const Eigen::Vector2d own(std::clamp(beam.x(), -field_.half_length() + r, 0.0),
                            std::clamp(beam.y(), -field_.half_width() + r, field_.half_width() - r));
  move_player(player, to_world_frame(own, state_.players[player].side));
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
  game.field_length = field_.length;
  game.field_width = field_.width;
  game.goal_width = config_.field.goal_width;
  game.goal_height = config_.field.goal_height;
  game.penalty_area_depth = config_.field.penalty_area_depth;
  game.penalty_area_width = config_.field.penalty_area_width;
  game.free_kick_distance = config_.referee.free_kick_distance;
  game.player_radius = config_.player.radius;
  game.ball_radius = config_.ball.radius;
  game.kick_margin = config_.kick.margin;
  game.step = config_.physics.step;
  game.action_latency = config_.vision.action_latency;
  return game;
}

void Match::take_percepts() {
  for (int i = 0; i < player_count(); ++i) {
    AgentSlot& slot = agents_[i];
    if ((state_.step - slot.stagger) % interval_steps_ != 0) continue;
    agent::Percept& percept = slot.percepts.push(state_.step + sense_latency_steps_);
    percept.game = game_state_for(i);
    take_vision(config_.vision, *physics_, flags_[index_of(slot.side)], i, slot.side, config_.player.per_team,
                slot.calibration, time(), slot.vision, percept.vision);
    percept.self.present = slot.percepts_taken % config_.vision.agent_state_every == 0;
    percept.self.battery = state_.players[i].battery;
    ++slot.percepts_taken;
  }
}

void Match::deliver_percepts() {
  for (int i = 0; i < player_count(); ++i) {
    AgentSlot& slot = agents_[i];
    while (slot.percepts.front_due(state_.step)) {
      agent::Percept& percept = slot.percepts.front();
      percept.game.time = time();  // "now" for the agent; the rest is as of vision.taken_at
      agent::Commands commands = slot.agent->think(percept);
      slot.percepts.pop();
      slot.commands.push(state_.step + action_latency_steps_) = commands;
      note_decision(i);
    }
  }
}

void Match::note_decision(int player) {
  const agent::DecisionReport report = agents_[player].agent->decision_report();
  if (!report.valid || report.time != time()) return;
  state_.decisions[player] = report;
  const PlayerState& p = state_.players[player];
  if (p.unum == 1) return;  // the goalie plays its own part
  TeamTally& team = state_.tally.teams[index_of(p.side)];
  ++team.decisions;
  count_vote(p.side, report);
  const evaluator::Weights* weights = agents_[player].agent->decision_weights();
  if (options_.oracle_every <= 0 || weights == nullptr || team.decisions % options_.oracle_every != 0) return;
  const evaluator::Decision truth = evaluator::decide(true_situation(player, report.previous_action, report.instant), *weights);
  ++team.oracle_samples;
  if (truth.action.code() == report.team_action) ++team.oracle_hits;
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

evaluator::WorldSituation Match::true_situation(int player, std::int32_t previous_action, double t) const {
  const PlayerState& me = state_.players[player];
  const Side side = me.side;
  const double ahead = t - time();
  evaluator::WorldSituation s;
  s.time = t;
  s.field.length = field_.length;
  s.field.width = field_.width;
  s.field.goal_width = config_.field.goal_width;
  s.field.penalty_area_depth = config_.field.penalty_area_depth;
  s.field.penalty_area_width = config_.field.penalty_area_width;
  s.field.free_kick_distance = config_.referee.free_kick_distance;
  s.field.player_radius = config_.player.radius;
  s.field.ball_radius = config_.ball.radius;
  const agent::PlayMode mode = play_mode_for(state_.mode, state_.mode_side, side);
  using agent::PlayMode;
  if (mode == PlayMode::kKickOffOurs || mode == PlayMode::kKickInOurs || mode == PlayMode::kCornerKickOurs ||
      mode == PlayMode::kGoalKickOurs) {
    s.restart = evaluator::Restart::kOurs;
  } else if (mode == PlayMode::kKickOffTheirs || mode == PlayMode::kKickInTheirs ||
             mode == PlayMode::kCornerKickTheirs || mode == PlayMode::kGoalKickTheirs) {
    s.restart = evaluator::Restart::kTheirs;
  }
  s.kick_off = state_.mode == GameMode::kKickOff;
  s.players_per_team = config_.player.per_team;
  s.self = me.unum;
  // the true state, carried forward to t as the agents' own predictions are
  const Eigen::Vector3d ball = to_team_frame(physics_->position(kBallBody), side);
  const Eigen::Vector3d ball_velocity = to_team_frame(physics_->velocity(kBallBody), side);
  s.ball = evaluator::ball_after(ball.head<2>(), ball_velocity.head<2>(), ahead);
  s.ball_velocity = ball_velocity.head<2>() * std::exp(-ahead / evaluator::model::kBallRollingTau);
  s.ball_height = ball.z();
  for (int i = 0; i < player_count(); ++i) {
    const PlayerState& p = state_.players[i];
    const Eigen::Vector3d position = to_team_frame(physics_->position(player_body(i)), side);
    const Eigen::Vector3d velocity = to_team_frame(physics_->velocity(player_body(i)), side);
    evaluator::PlayerInfo& info = p.side == side ? s.ours[p.unum - 1] : s.theirs[p.unum - 1];
    info = {true, Eigen::Vector2d(position.head<2>() + velocity.head<2>() * ahead)};
  }
  s.previous_action = previous_action;
  return s;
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
  enter_mode(mode, side);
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
  result.hash = finished() ? final_hash_ : (hash_checkpoints_.empty() ? 0 : hash_checkpoints_.back());
  result.hash_checkpoints = hash_checkpoints_;
  result.simulated_seconds = time();
  result.game_seconds = game_time();
  result.wall_seconds = wall_seconds_;
  return result;
}

}  // namespace teamtune::simcore
