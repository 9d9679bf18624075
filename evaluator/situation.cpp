#include "evaluator/situation.h"

#include <array>

#include "evaluator/kinematics.h"

namespace teamtune::evaluator {
namespace {

constexpr std::array<const char*, kSituationCount> kNames{
    "own_restart",    "their_restart",    "ours_defence",  "ours_midfield", "ours_attack",  "loose_defence",
    "loose_midfield", "loose_attack",     "theirs_defence", "theirs_midfield", "theirs_attack"};

// ball positions sampled ahead for the reach race
constexpr int kSamples = 24;
constexpr double kSampleStep = 0.2;  // s

}  // namespace

const char* situation_name(TacticalSituation situation) { return kNames[static_cast<int>(situation)]; }

std::optional<TacticalSituation> situation_from_name(std::string_view name) {
  for (int i = 0; i < kSituationCount; ++i) {
    if (name == kNames[i]) return static_cast<TacticalSituation>(i);
  }
  return std::nullopt;
}

BallAnalysis analyse_ball(const WorldSituation& world) {
  const model::Rolling rolling = model::player_rolling(world.field.player_radius);
  const double reach = world.field.player_radius + world.field.ball_radius;
  std::array<Eigen::Vector2d, kSamples> path;
  for (int k = 0; k < kSamples; ++k) path[k] = ball_after(world.ball, world.ball_velocity, k * kSampleStep);
  // the earliest time at which the player can be at the ball: the first root of
  // need(t) - t, found between path samples and interpolated linearly so that it moves
  // continuously with the player's and the ball's positions
  auto first_time = [&](const PlayerInfo& p, Eigen::Vector2d* where) {
    double late = 0;  // need - t at the previous sample
    for (int k = 0; k < kSamples; ++k) {
      const double t = k * kSampleStep;
      const double need = reach_time(p.position, path[k], reach, rolling);
      if (need <= t) {
        if (where != nullptr) *where = path[k];
        if (k == 0) return 0.0;
        return t - kSampleStep + kSampleStep * late / (late - (need - t));
      }
      late = need - t;
    }
    if (where != nullptr) *where = path.back();
    return reach_time(p.position, path.back(), reach, rolling);
  };
  BallAnalysis a;
  for (int unum = 2; unum <= world.players_per_team; ++unum) {
    const PlayerInfo& p = world.ours[unum - 1];
    if (!p.known) continue;
    Eigen::Vector2d where;
    const double t = first_time(p, &where);
    if (t < a.our_time) {
      a.our_second = a.our_first;
      a.our_second_time = a.our_time;
      a.our_first = unum;
      a.our_time = t;
      a.meeting_point = where;
    } else if (t < a.our_second_time) {
      a.our_second = unum;
      a.our_second_time = t;
    }
  }
  for (int unum = 1; unum <= world.players_per_team; ++unum) {
    const PlayerInfo& p = world.theirs[unum - 1];
    if (!p.known) continue;
    const double t = first_time(p, nullptr);
    if (t < a.their_time) {
      a.their_first = unum;
      a.their_time = t;
    }
  }
  if (a.our_time + kPossessionMargin < a.their_time) {
    a.possession = Possession::kOurs;
  } else if (a.their_time + kPossessionMargin < a.our_time) {
    a.possession = Possession::kTheirs;
  } else {
    a.possession = Possession::kLoose;
  }
  return a;
}

TacticalSituation classify(const WorldSituation& world, const BallAnalysis& ball) {
  if (world.restart == Restart::kOurs) return TacticalSituation::kOwnRestart;
  if (world.restart == Restart::kTheirs) return TacticalSituation::kTheirRestart;
  const double third = world.field.length / 6;
  const int zone = world.ball.x() < -third ? 0 : (world.ball.x() > third ? 2 : 1);
  const int row = ball.possession == Possession::kOurs ? 0 : (ball.possession == Possession::kLoose ? 1 : 2);
  return static_cast<TacticalSituation>(static_cast<int>(TacticalSituation::kOursDefence) + 3 * row + zone);
}

}  // namespace teamtune::evaluator
