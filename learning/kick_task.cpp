#include "learning/kick_task.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <string>

#include "pitch/field_geometry.h"
#include "base/statistics.h"
#include "evaluator/individual_action.h"
#include "evaluator/physics_model.h"
#include "learning/approach_learning.h"
#include "measure/skills_lab.h"
#include "simcore/match.h"
#include "simcore/match_config.h"
#include "simcore/streams.h"

namespace teamtune::learning {

extern const char* const kKickStartsJson;

namespace {

constexpr const char* kKickStartsSource = "learning/data/kick_starts.json";

std::vector<MeasuredKickStart> parse_kick_starts(const char* text) {
  std::vector<MeasuredKickStart> starts;
  try {
    const nlohmann::json document = nlohmann::json::parse(text);
    if (document.at("format") != "teamtune-kick-starts" || document.at("version") != 1) {
      throw std::invalid_argument(std::string(kKickStartsSource) + ": not a version 1 table of kick starts");
    }
    for (const auto& row : document.at("starts")) {
      starts.push_back({row.at(0).get<double>(), row.at(1).get<double>(), row.at(2).get<double>()});
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string(kKickStartsSource) + ": " + e.what());
  }
  if (starts.empty()) throw std::invalid_argument(std::string(kKickStartsSource) + ": no starts");
  return starts;
}

Eigen::Vector2d unit(double radians) { return {std::cos(radians), std::sin(radians)}; }

// Where a start's ball and target may lie: inside the field's lines with a margin.
bool inside_field(const Eigen::Vector2d& point) { return std::abs(point.x()) <= 48 && std::abs(point.y()) <= 30; }

}  // namespace

std::span<const MeasuredKickStart> measured_kick_starts() {
  static const std::vector<MeasuredKickStart> starts = parse_kick_starts(kKickStartsJson);
  return starts;
}

KickStart draw_kick_start(const KickTaskConfig& config, base::Random& random) {
  const std::span<const MeasuredKickStart> table = measured_kick_starts();
  const auto row = std::min(table.size() - 1, static_cast<std::size_t>(random.uniform() * static_cast<double>(table.size())));
  const MeasuredKickStart& measured = table[row];
  KickStart start;
  double towards_ball = 0;
  // a ball outside the field would end the episode at once (a throw-in, not a kick)
  do {
    start.player = {random.uniform(-30, 30), random.uniform(-20, 20)};
    towards_ball = random.uniform(-std::numbers::pi, std::numbers::pi);
    start.ball = start.player + unit(towards_ball) * measured.distance;
  } while (!inside_field(start.ball));
  do {
    start.target = start.ball + unit(random.uniform(-std::numbers::pi, std::numbers::pi)) *
                                    random.uniform(config.target_min, config.target_max);
  } while (!inside_field(start.target));
  const bool still = config.still || (config.still_share > 0 && random.uniform() < config.still_share);
  const double speed = still ? 0.0 : measured.speed;
  start.ball_velocity = unit(towards_ball + measured.direction * std::numbers::pi / 180.0) * speed;
  return start;
}

KickEpisode run_kick_episode(const KickTaskConfig& config, const KickStart& start, std::uint64_t match_seed,
                             bool judge_target, std::unique_ptr<agent::KickApproach> approach) {
  simcore::MatchConfig match_config = measure::scene_config();
  match_config.vision.noise = config.noise;
  const std::unique_ptr<simcore::Match> scene = measure::player_and_ball(
      match_config, match_seed,
      measure::fixed_action_agent(evaluator::IndividualAction::kick(start.target, evaluator::KickStyle::kPass),
                                  std::move(approach)),
      start.player, start.ball, start.ball_velocity);
  simcore::Match& match = *scene;
  KickEpisode episode;
  while (match.time() < config.time_limit) {
    match.step();
    if (match.state().tally.teams[0].kicks > 0) {
      episode.outcome = KickOutcome::kKicked;
      break;
    }
    if (match.state().mode != simcore::GameMode::kPlayOn) {
      episode.outcome = KickOutcome::kBallOut;
      break;
    }
  }
  episode.seconds = match.time();
  if (episode.outcome != KickOutcome::kKicked) return episode;
  // the kick's direction: where the ball goes in the next 0.2 s (the kick's force acts
  // for 0.1 s of it)
  const Eigen::Vector2d kicked_from = match.physics().position(simcore::kBallBody).head<2>();
  const Eigen::Vector2d wanted = start.target - kicked_from;
  for (int step = 0; step < 20 && match.state().mode == simcore::GameMode::kPlayOn; ++step) match.step();
  const Eigen::Vector2d went = match.physics().position(simcore::kBallBody).head<2>() - kicked_from;
  episode.direction_error =
      std::abs(std::atan2(wanted.x() * went.y() - wanted.y() * went.x(), wanted.dot(went))) * 180 / std::numbers::pi;
  if (episode.direction_error > config.direction_tolerance) episode.outcome = KickOutcome::kMisdirected;
  if (!judge_target || episode.outcome != KickOutcome::kKicked) return episode;
  if ((match.physics().position(simcore::kBallBody).head<2>() - start.target).norm() <= config.on_target_radius) {
    episode.on_target = true;
    return episode;
  }
  const double until = match.time() + config.follow_seconds;
  while (match.time() < until && match.state().mode == simcore::GameMode::kPlayOn) {
    if ((match.physics().position(simcore::kBallBody).head<2>() - start.target).norm() <= config.on_target_radius) {
      episode.on_target = true;
      break;
    }
    match.step();
  }
  return episode;
}

const char* kick_outcome_name(KickOutcome outcome) {
  switch (outcome) {
    case KickOutcome::kKicked: return "kicked";
    case KickOutcome::kMisdirected: return "misdirected";
    case KickOutcome::kTimeLimit: return "time_limit";
    case KickOutcome::kBallOut: return "ball_out";
  }
  return "unknown";
}

KickSummary summarise(const std::vector<KickEpisode>& episodes) {
  KickSummary summary;
  summary.episodes = static_cast<int>(episodes.size());
  std::vector<double> times;
  double direction_error_sum = 0;
  int kicks = 0;
  for (const KickEpisode& episode : episodes) {
    if (episode.outcome == KickOutcome::kKicked || episode.outcome == KickOutcome::kMisdirected) {
      direction_error_sum += episode.direction_error;
      ++kicks;
    }
    switch (episode.outcome) {
      case KickOutcome::kKicked:
        ++summary.kicked;
        times.push_back(episode.seconds);
        break;
      case KickOutcome::kMisdirected: ++summary.misdirected; break;
      case KickOutcome::kTimeLimit: ++summary.time_limit; break;
      case KickOutcome::kBallOut: ++summary.ball_out; break;
    }
    if (episode.on_target) ++summary.on_target;
  }
  if (summary.episodes > 0) {
    summary.success_rate = static_cast<double>(summary.kicked) / summary.episodes;
    summary.on_target_rate = static_cast<double>(summary.on_target) / summary.episodes;
  }
  if (kicks > 0) summary.mean_direction_error = direction_error_sum / kicks;
  if (!times.empty()) {
    summary.mean_time_to_kick = base::mean(times);
    summary.median_time_to_kick = base::median(times);
  }
  return summary;
}

nlohmann::json KickTaskConfig::to_json() const {
  return {{"noise", noise},
          {"still", still},
          {"still_share", still_share},
          {"time_limit", time_limit},
          {"target_min", target_min},
          {"target_max", target_max},
          {"direction_tolerance", direction_tolerance}};
}

nlohmann::json KickSummary::to_json() const {
  return {{"episodes", episodes},
          {"kicked", kicked},
          {"misdirected", misdirected},
          {"mean_direction_error", mean_direction_error},
          {"on_target", on_target},
          {"time_limit", time_limit},
          {"ball_out", ball_out},
          {"success_rate", success_rate},
          {"on_target_rate", on_target_rate},
          {"mean_time_to_kick", mean_time_to_kick},
          {"median_time_to_kick", median_time_to_kick}};
}

double still_kick_floor(const KickStart& start) {
  constexpr double kFirstCommand = 0.4;  // s
  const pitch::FieldGeometry& field = pitch::kStandardField;
  const evaluator::model::Rolling rolling = evaluator::model::player_rolling(field.player_radius);
  // horizontal distances between the centres (the ball's is below the player's): at
  // contact, and behind the ball where a kick is in reach (the skill's reach: surfaces
  // plus the kick margin, less 5 mm)
  const double surfaces = field.player_radius + field.ball_radius;
  const double drop = field.player_radius - field.ball_radius;
  const double contact = std::sqrt(surfaces * surfaces - drop * drop);
  const double reach = surfaces + simcore::KickConfig{}.margin - 0.005;
  const double spot_distance = std::sqrt(reach * reach - drop * drop);
  const Eigen::Vector2d direction = (start.target - start.ball).normalized();
  const Eigen::Vector2d player = start.player - start.ball;  // ball frame
  const Eigen::Vector2d spot = -direction * spot_distance;
  // the straight way, unless it passes closer to the ball than contact
  const Eigen::Vector2d way = spot - player;
  const double along = std::clamp(-player.dot(way) / way.squaredNorm(), 0.0, 1.0);
  double length = way.norm();
  if ((player + along * way).norm() < contact) {
    // tangent from the player, arc round the contact circle, tangent to the spot
    const double d = player.norm();
    const double gap = std::abs(std::remainder(std::atan2(player.y(), player.x()) - std::atan2(spot.y(), spot.x()),
                                               2 * std::numbers::pi));
    const double arc = gap - std::acos(std::min(1.0, contact / d)) - std::acos(contact / spot_distance);
    length = std::sqrt(std::max(0.0, d * d - contact * contact)) +
             std::sqrt(spot_distance * spot_distance - contact * contact) + contact * std::max(0.0, arc);
  }
  return kFirstCommand + length / rolling.terminal_speed() + rolling.tau;
}

double mean_still_kick_floor(const KickTaskConfig& config, std::uint64_t seed, const std::vector<KickEpisode>& kicked) {
  KickTaskConfig still = config;
  still.still = true;
  double sum = 0;
  int count = 0;
  for (std::size_t i = 0; i < kicked.size(); ++i) {
    if (kicked[i].outcome != KickOutcome::kKicked) continue;
    base::Random random(episode_seed(seed, StreamPurpose::kKickStarts, static_cast<int>(i)));
    sum += still_kick_floor(draw_kick_start(still, random));
    ++count;
  }
  return count > 0 ? sum / count : 0;
}

std::vector<KickEpisode> evaluate_kick(const KickTaskConfig& config, std::uint64_t seed, int episodes,
                                       const std::function<std::unique_ptr<agent::KickApproach>()>& make_approach) {
  std::vector<KickEpisode> results;
  for (int i = 0; i < episodes; ++i) {
    base::Random random(episode_seed(seed, StreamPurpose::kKickStarts, i));
    const KickStart start = draw_kick_start(config, random);
    results.push_back(
        run_kick_episode(config, start, episode_seed(seed, StreamPurpose::kKickMatch, i), true, make_approach()));
  }
  return results;
}

std::vector<KickEpisode> evaluate_hand_coded_kick(const KickTaskConfig& config, std::uint64_t seed, int episodes) {
  return evaluate_kick(config, seed, episodes, [] { return std::unique_ptr<agent::KickApproach>(); });
}

}  // namespace teamtune::learning
