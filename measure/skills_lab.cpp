#include "measure/skills_lab.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <vector>

#include "agent/teams/chaser.h"
#include "agent/player_agent.h"
#include "agent/team.h"
#include "base/statistics.h"
#include "base/text.h"
#include "simcore/match.h"
#include "simcore/streams.h"

namespace teamtune::measure {
namespace {

using simcore::GameMode;
using simcore::Match;
using simcore::Side;

// Decides one fixed individual action, for skill scenes.
class FixedDecider final : public agent::Decider {
 public:
  std::unique_ptr<agent::Decider> clone() const override { return std::make_unique<FixedDecider>(*this); }
  explicit FixedDecider(evaluator::IndividualAction action) : action_(action) {}
  evaluator::IndividualAction decide(const agent::WorldModel&) override { return action_; }

 private:
  evaluator::IndividualAction action_;
};

class Passive final : public agent::Agent {
 public:
  std::unique_ptr<agent::Agent> clone() const override { return std::make_unique<Passive>(*this); }
  agent::Commands think(const agent::Percept&) override { return {}; }
};

class KickOnce final : public agent::Agent {
 public:
  std::unique_ptr<agent::Agent> clone() const override { return std::make_unique<KickOnce>(*this); }
  KickOnce(double angle, double power) : angle_(angle), power_(power) {}
  agent::Commands think(const agent::Percept&) override {
    agent::Commands commands;
    commands.set_kick(angle_, power_);
    return commands;
  }

 private:
  double angle_;
  double power_;
};

// The truth of recent steps, for comparing with percepts taken a little earlier.
class TruthRing {
 public:
  struct Frame {
    std::int64_t step = -1;
    std::array<Eigen::Vector3d, 23> positions{};
    Eigen::Vector3d ball_velocity = Eigen::Vector3d::Zero();
  };
  void push(const Match& match) {
    Frame& f = frames_[static_cast<std::size_t>(match.state().step) % frames_.size()];
    f.step = match.state().step;
    const int bodies = std::min<int>(match.physics().body_count(), 23);
    for (int b = 0; b < bodies; ++b) f.positions[b] = match.physics().position(b);
    f.ball_velocity = match.physics().velocity(simcore::kBallBody);
  }
  const Frame* at(std::int64_t step) const {
    const Frame& f = frames_[static_cast<std::size_t>(step) % frames_.size()];
    return f.step == step ? &f : nullptr;
  }

 private:
  std::array<Frame, 64> frames_{};
};

std::int64_t step_of(double t, const simcore::MatchConfig& config) { return std::llround(t / config.physics.step); }

// A chaser whose percepts and commands also feed a world model of its own, which the
// lab compares with the truth. The chaser does not use that model, so the matches,
// and with them the samples, do not change when the world model does.
class ShadowedChaser final : public agent::Agent {
 public:
  std::unique_ptr<agent::Agent> clone() const override { return std::make_unique<ShadowedChaser>(*this); }
  using Observer = std::function<void(const agent::WorldModel&, const agent::Percept&)>;
  explicit ShadowedChaser(Observer observer) : observer_(std::move(observer)) {}
  agent::Commands think(const agent::Percept& percept) override {
    world_.update(percept);
    const agent::Commands commands = chaser_.think(percept);
    world_.note_sent(commands);
    if (observer_) observer_(world_, percept);
    return commands;
  }

 private:
  agent::ChaserAgent chaser_;
  agent::WorldModel world_;
  Observer observer_;
};

struct MatchObservation {
  const Match* match = nullptr;
  const TruthRing* truth = nullptr;
};

// Full chaser-vs-chaser matches; `observe` sees every left field player's world model
// after each percept, with the truth of the recent steps.
void observed_matches(double noise, int matches, double half_seconds,
                      const std::function<void(const MatchObservation&, const agent::WorldModel&,
                                               const agent::Percept&)>& observe,
                      const std::function<void(const Match&)>& after_step = {}) {
  simcore::MatchConfig config;
  config.vision.noise = noise;
  config.referee.half_seconds = half_seconds;
  const agent::TeamSpec chaser = agent::parse_team_spec("chaser");
  for (int m = 0; m < matches; ++m) {
    MatchObservation observation;
    TruthRing truth;
    observation.truth = &truth;
    Match::AgentList left;
    for (int unum = 1; unum <= config.player.per_team; ++unum) {
      left.push_back(std::make_unique<ShadowedChaser>(
          [&observation, &observe](const agent::WorldModel& w, const agent::Percept& p) {
            if (p.game.unum != 1) observe(observation, w, p);
          }));
    }
    Match::AgentList right;
    for (int unum = 1; unum <= config.player.per_team; ++unum) right.push_back(agent::make_agent(chaser, unum));
    Match match(config, static_cast<std::uint64_t>(1000 + m), std::move(left), std::move(right), "chaser", "chaser");
    observation.match = &match;
    truth.push(match);
    while (!match.finished()) {
      match.step();
      truth.push(match);
      if (after_step) after_step(match);
    }
  }
}

// rolling without slip in the direction of v
Eigen::Vector3d rolling_spin(const Eigen::Vector2d& v, double radius) { return {-v.y() / radius, v.x() / radius, 0}; }

Eigen::Vector2d random_direction(base::Random& random) {
  const double a = random.uniform(-std::numbers::pi, std::numbers::pi);
  return {std::cos(a), std::sin(a)};
}

}  // namespace

std::string SkillTarget::text() const { return (at_most ? "<= " : ">= ") + base::exact_text(bound) + unit; }

simcore::MatchConfig scene_config() {
  simcore::MatchConfig config;
  config.player.per_team = 1;
  config.referee.half_seconds = 3600;
  return config;
}

std::unique_ptr<agent::Agent> fixed_action_agent(const evaluator::IndividualAction& action,
                                                 std::unique_ptr<agent::KickApproach> kick_approach) {
  return std::make_unique<agent::PlayerAgent>(std::make_unique<FixedDecider>(action), std::move(kick_approach));
}

std::unique_ptr<Match> player_and_ball(const simcore::MatchConfig& config, std::uint64_t seed,
                                       std::unique_ptr<agent::Agent> player, const Eigen::Vector2d& player_position,
                                       const Eigen::Vector2d& ball, const Eigen::Vector2d& velocity) {
  Match::AgentList left;
  left.push_back(std::move(player));
  Match::AgentList right;
  right.push_back(std::make_unique<Passive>());
  auto match = std::make_unique<Match>(config, seed, std::move(left), std::move(right), "player", "passive");
  match->set_mode(GameMode::kPlayOn, Side::kLeft);
  match->place_player(Side::kRight, 1, {0, -33});
  match->place_player(Side::kLeft, 1, player_position);
  match->place_ball({ball.x(), ball.y(), config.ball.radius}, {velocity.x(), velocity.y(), 0},
                    rolling_spin(velocity, config.ball.radius));
  return match;
}

LocalisationReport localisation(double noise, int matches, double half_seconds) {
  LocalisationReport report;
  report.noise = noise;
  double sum_sq = 0;
  double noise_sum = 0;
  observed_matches(noise, matches, half_seconds,
                   [&](const MatchObservation& o, const agent::WorldModel& world, const agent::Percept& p) {
                     if (p.game.play_mode == agent::PlayMode::kBeforeKickOff || !world.has_seen()) return;
                     const simcore::MatchConfig& config = o.match->config();
                     const TruthRing::Frame* frame = o.truth->at(step_of(p.vision.taken_at, config));
                     if (frame == nullptr) return;
                     const int index = o.match->player_index(Side::kLeft, p.game.unum);
                     const Eigen::Vector2d truth = frame->positions[simcore::player_body(index)].head<2>();
                     sum_sq += (world.self_position() - truth).squaredNorm();
                     noise_sum += world.noise_level();
                     ++report.samples;
                   });
  if (report.samples > 0) {
    report.rms_error = std::sqrt(sum_sq / static_cast<double>(report.samples));
    report.estimated_noise = noise_sum / static_cast<double>(report.samples);
  }
  return report;
}

BallTrackingReport ball_tracking(double noise, int matches, double half_seconds) {
  BallTrackingReport report;
  double sum_sq = 0;
  std::vector<double> prediction_errors;
  struct Pending {
    std::int64_t due = 0;
    std::int64_t made = 0;
    Eigen::Vector2d predicted;
  };
  std::vector<Pending> pending;
  observed_matches(
      noise, matches, half_seconds,
      [&](const MatchObservation& o, const agent::WorldModel& world, const agent::Percept& p) {
        const simcore::MatchState& state = o.match->state();
        if (state.mode != GameMode::kPlayOn || !world.ball_known()) return;
        const simcore::MatchConfig& config = o.match->config();
        const std::int64_t taken = step_of(p.vision.taken_at, config);
        if (state.last_touch_step > taken || taken - state.last_touch_step < 50 || state.mode_start_step > taken) {
          return;
        }
        const TruthRing::Frame* frame = o.truth->at(taken);
        if (frame == nullptr) return;
        sum_sq += (world.ball_velocity_at(p.vision.taken_at) - frame->ball_velocity.head<2>()).squaredNorm();
        ++report.velocity_samples;
        pending.push_back({taken + step_of(1.0, config), taken, world.ball_position_at(p.vision.taken_at + 1.0).head<2>()});
      },
      [&](const Match& match) {
        const simcore::MatchState& state = match.state();
        for (std::size_t i = 0; i < pending.size();) {
          if (pending[i].due != state.step) {
            ++i;
            continue;
          }
          // only windows in which nobody touched the ball and play went on
          if (state.last_touch_step < pending[i].made && state.mode == GameMode::kPlayOn &&
              state.mode_start_step < pending[i].made) {
            prediction_errors.push_back((match.physics().position(simcore::kBallBody).head<2>() - pending[i].predicted).norm());
          }
          pending[i] = pending.back();
          pending.pop_back();
        }
      });
  if (report.velocity_samples > 0) report.velocity_rms_error = std::sqrt(sum_sq / static_cast<double>(report.velocity_samples));
  report.prediction_samples = static_cast<long>(prediction_errors.size());
  report.prediction_median_error = base::median(prediction_errors);
  return report;
}

KickToReport kick_to(int trials, bool rolling, std::uint64_t seed) {
  KickToReport report;
  report.rolling = rolling;
  report.trials = trials;
  base::Random random(seed);
  const simcore::MatchConfig config = scene_config();
  double time_sum = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const Eigen::Vector2d ball(random.uniform(-30, 30), random.uniform(-20, 20));
    Eigen::Vector2d target;
    do {
      target = ball + random_direction(random) * random.uniform(5, 25);
    } while (std::abs(target.x()) > 48 || std::abs(target.y()) > 30);
    const Eigen::Vector2d player = ball + random_direction(random) * random.uniform(1, 5);
    const Eigen::Vector2d velocity = rolling ? Eigen::Vector2d(random_direction(random) * random.uniform(0, 3))
                                             : Eigen::Vector2d::Zero();
    const std::unique_ptr<Match> scene =
        player_and_ball(config, seed * 1000 + static_cast<std::uint64_t>(trial),
                        fixed_action_agent(evaluator::IndividualAction::kick(target, evaluator::KickStyle::kPass)),
                        player, ball, velocity);
    Match& match = *scene;
    double kicked_at = -1;
    double closest = 1e9;
    while (match.time() < 20.0) {
      match.step();
      if (kicked_at < 0 && match.state().tally.teams[0].kicks > 0) kicked_at = match.time();
      if (kicked_at >= 0) {
        closest = std::min(closest, (match.physics().position(simcore::kBallBody).head<2>() - target).norm());
        if (match.time() > kicked_at + 8.0 || match.state().mode != GameMode::kPlayOn) break;
      } else if (match.time() > 10.0 || match.state().mode != GameMode::kPlayOn) {
        break;
      }
    }
    if (kicked_at >= 0) {
      ++report.kicked;
      time_sum += kicked_at;
      if (closest <= 1.5) ++report.on_target;
    }
  }
  if (report.kicked > 0) report.mean_time_to_kick = time_sum / report.kicked;
  return report;
}

InterceptReport intercept(int trials, std::uint64_t seed) {
  InterceptReport report;
  report.trials = trials;
  base::Random random(seed);
  const simcore::MatchConfig config = scene_config();
  const double reach = config.player.radius + config.ball.radius + config.kick.margin;
  const double tau = 1.4 * config.ball.mass / config.ball.drag;
  double time_sum = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const Eigen::Vector2d player(random.uniform(-30, 30), random.uniform(-20, 20));
    const Eigen::Vector2d heading = random_direction(random);
    const Eigen::Vector2d side(-heading.y(), heading.x());
    const double speed = random.uniform(2, 5);
    // the ball passes `offset` beside the player, having rolled part of its way
    const double offset = random.uniform(-2.5, 2.5);
    const double run_up = random.uniform(0.3, 0.7) * speed * tau;
    const Eigen::Vector2d ball = player + side * offset - heading * run_up;
    const std::unique_ptr<Match> scene =
        player_and_ball(config, seed * 1000 + static_cast<std::uint64_t>(trial),
                        fixed_action_agent(evaluator::IndividualAction::intercept()), player, ball, heading * speed);
    Match& match = *scene;
    while (match.time() < 6.0 && match.state().mode == GameMode::kPlayOn) {
      match.step();
      const Eigen::Vector3d gap = match.physics().position(simcore::kBallBody) -
                                  match.physics().position(simcore::player_body(0));
      if (gap.norm() <= reach) {
        ++report.intercepted;
        time_sum += match.time();
        break;
      }
    }
  }
  if (report.intercepted > 0) report.mean_time = time_sum / report.intercepted;
  return report;
}

nlohmann::json calibrate_kicks(int seeds) {
  const std::vector<double> angles{0, 10, 20, 30, 40, 50};
  std::vector<double> powers;
  for (int p = 5; p <= 100; p += 5) powers.push_back(p);
  const simcore::MatchConfig config = scene_config();
  nlohmann::json rest = nlohmann::json::array();
  for (double angle : angles) {
    std::vector<double> row;
    for (double power : powers) {
      double sum = 0;
      for (int s = 0; s < seeds; ++s) {
        Match::AgentList left;
        left.push_back(std::make_unique<KickOnce>(angle, power));
        Match::AgentList right;
        right.push_back(std::make_unique<Passive>());
        Match match(config, static_cast<std::uint64_t>(7000 + s), std::move(left), std::move(right), "kick", "none");
        match.set_mode(GameMode::kPlayOn, Side::kLeft);
        match.place_player(Side::kRight, 1, {0, -33});
        const Eigen::Vector3d start(-40, 0, config.ball.radius);
        match.place_ball(start);
        const double drop = config.player.radius - config.ball.radius;
        match.place_player(Side::kLeft, 1, {start.x() - std::sqrt(0.36 * 0.36 - drop * drop), 0});
        bool moving = false;
        while (match.time() < 25.0 && match.state().mode == GameMode::kPlayOn) {
          match.step();
          const double speed = match.physics().velocity(simcore::kBallBody).norm();
          if (speed > 0.5) moving = true;
          if (moving && speed < 0.02) break;
        }
        sum += (match.physics().position(simcore::kBallBody) - start).head<2>().norm();
      }
      row.push_back(std::round(100.0 * sum / seeds) / 100.0);
    }
    rest.push_back(row);
  }
  return {{"format", "teamtune-kick-calibration"},
          {"version", 1},
          {"generated_by", "teamtune skills --calibrate-kick agent/data/kick_calibration.json"},
          {"seeds", seeds},
          {"units", "angles in degrees, rest_distance in metres from the kick spot to where the ball stops"},
          {"angles", angles},
          {"powers", powers},
          {"rest_distance", rest}};
}

}  // namespace teamtune::measure
