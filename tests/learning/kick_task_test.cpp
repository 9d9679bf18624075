// The kick task in the match simulator: its table of starts measured in matches, how a
// start is drawn from it, and episodes of the agent's own kick_to.
#include "learning/kick_task.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "learning/approach_learning.h"

namespace teamtune::learning {
namespace {

TEST(KickTaskTest, TheMeasuredStartsAreMostlyRollingBallsAtSeveralMetres) {
  const auto starts = measured_kick_starts();
  ASSERT_GT(starts.size(), 1000u);
  int rolling = 0;
  int near = 0;
  for (const MeasuredKickStart& start : starts) {
    EXPECT_GT(start.distance, 0);
    EXPECT_GE(start.speed, 0);
    EXPECT_LE(std::abs(start.direction), 180);
    rolling += start.speed > 0.1 ? 1 : 0;
    near += start.distance <= 2 ? 1 : 0;
  }
  // docs/LEARNING.md, "The kick task": 97 % rolling, 22 % within 2 m
  const auto share = [&](int count) { return static_cast<double>(count) / static_cast<double>(starts.size()); };
  EXPECT_GT(share(rolling), 0.9);
  EXPECT_GT(share(near), 0.1);
  EXPECT_LT(share(near), 0.4);
}

// A drawn start is a row of the table: its distance, speed and direction of motion.
TEST(KickTaskTest, ADrawnStartPlacesAMeasuredRow) {
  const auto starts = measured_kick_starts();
  KickTaskConfig config;
  for (int i = 0; i < 50; ++i) {
    base::Random random(episode_seed(7, StreamPurpose::kKickStarts, i));
    const KickStart start = draw_kick_start(config, random);
    const Eigen::Vector2d to_ball = start.ball - start.player;
    const double speed = start.ball_velocity.norm();
    const double direction = std::atan2(to_ball.x() * start.ball_velocity.y() - to_ball.y() * start.ball_velocity.x(),
                                        to_ball.dot(start.ball_velocity)) * 180 / std::numbers::pi;
    bool found = false;
    for (const MeasuredKickStart& row : starts) {
      if (std::abs(row.distance - to_ball.norm()) < 1e-9 && std::abs(row.speed - speed) < 1e-9 &&
          (row.speed == 0 || std::abs(std::remainder(row.direction - direction, 360.0)) < 1e-6)) {
        found = true;
        break;
      }
    }
    EXPECT_TRUE(found) << "start " << i << " is not a row of the table";
    const double target_distance = (start.target - start.ball).norm();
    EXPECT_GE(target_distance, config.target_min);
    EXPECT_LE(target_distance, config.target_max);
    EXPECT_LE(std::abs(start.target.x()), 48);
    EXPECT_LE(std::abs(start.target.y()), 30);
  }
  // a still ball: the same start, at rest
  config.still = true;
  base::Random a(episode_seed(7, StreamPurpose::kKickStarts, 3));
  base::Random b(episode_seed(7, StreamPurpose::kKickStarts, 3));
  KickTaskConfig rolling;
  const KickStart still_start = draw_kick_start(config, a);
  const KickStart rolling_start = draw_kick_start(rolling, b);
  EXPECT_EQ(still_start.ball, rolling_start.ball);
  EXPECT_EQ(still_start.target, rolling_start.target);
  EXPECT_EQ(still_start.ball_velocity, Eigen::Vector2d::Zero());
  // training's mix (still_share): each start still or rolling, at about that share; the
  // place and target as without it
  KickTaskConfig mixed;
  mixed.still_share = 0.5;
  int still_count = 0;
  int moving_rows = 0;
  for (int i = 0; i < 200; ++i) {
    base::Random m(episode_seed(7, StreamPurpose::kKickStarts, i));
    base::Random r(episode_seed(7, StreamPurpose::kKickStarts, i));
    const KickStart mixed_start = draw_kick_start(mixed, m);
    const KickStart plain = draw_kick_start(rolling, r);
    EXPECT_EQ(mixed_start.ball, plain.ball);
    EXPECT_EQ(mixed_start.target, plain.target);
    if (plain.ball_velocity.norm() == 0) continue;
    ++moving_rows;
    if (mixed_start.ball_velocity.norm() == 0) ++still_count;
    else EXPECT_EQ(mixed_start.ball_velocity, plain.ball_velocity);
  }
  EXPECT_NEAR(static_cast<double>(still_count) / moving_rows, 0.5, 0.1) << still_count << " of " << moving_rows;
  EXPECT_EQ(mixed.to_json().at("still_share"), 0.5);
}

TEST(KickTaskTest, ABallJustInFrontOnTheKickLineIsKickedSoonAndOnTarget) {
  KickTaskConfig config;
  KickStart start;
  start.player = {0, 0};
  start.ball = {0.6, 0};
  start.target = {12.6, 0};
  const KickEpisode episode = run_kick_episode(config, start, 5);
  EXPECT_EQ(episode.outcome, KickOutcome::kKicked);
  EXPECT_LT(episode.seconds, 3.0);  // the hand-coded skill stops 0.35 m behind the ball first: 2 s
  EXPECT_TRUE(episode.on_target);
  // unjudged, the same kick
  const KickEpisode unjudged = run_kick_episode(config, start, 5, false);
  EXPECT_EQ(unjudged.outcome, KickOutcome::kKicked);
  EXPECT_EQ(unjudged.seconds, episode.seconds);
  EXPECT_FALSE(unjudged.on_target);
}

TEST(KickTaskTest, ABallRollingOverTheTouchLineEndsTheEpisode) {
  KickTaskConfig config;
  KickStart start;
  start.player = {0, 30};
  start.ball = {0, 32};
  start.ball_velocity = {0, 6};
  start.target = {10, 20};
  const KickEpisode episode = run_kick_episode(config, start, 5);
  EXPECT_EQ(episode.outcome, KickOutcome::kBallOut);
  EXPECT_FALSE(episode.on_target);
}

TEST(KickTaskTest, TheSameSeedGivesTheSameEpisodesAndHarshNoiseCostsKicks) {
  KickTaskConfig config;
  const std::vector<KickEpisode> first = evaluate_hand_coded_kick(config, 3, 40);
  const std::vector<KickEpisode> again = evaluate_hand_coded_kick(config, 3, 40);
  ASSERT_EQ(first.size(), 40u);
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].outcome, again[i].outcome);
    EXPECT_EQ(first[i].seconds, again[i].seconds);
    EXPECT_EQ(first[i].on_target, again[i].on_target);
    if (first[i].on_target) {
      EXPECT_EQ(first[i].outcome, KickOutcome::kKicked);
    }
    if (first[i].outcome == KickOutcome::kTimeLimit) {
      EXPECT_GE(first[i].seconds, config.time_limit);
    }
  }
  const KickSummary clean = summarise(first);
  config.noise = 10;
  const KickSummary harsh = summarise(evaluate_hand_coded_kick(config, 3, 40));
  EXPECT_GT(clean.success_rate, 0.7);
  EXPECT_LT(harsh.success_rate, clean.success_rate);
  EXPECT_EQ(clean.kicked + clean.misdirected + clean.time_limit + clean.ball_out, clean.episodes);
  EXPECT_LE(clean.median_time_to_kick, config.time_limit);
}

// The floor: straight behind the ball it is the run to the kick spot; from in front, the
// way round the ball is longer; and no hand-coded episode beats it.
TEST(KickTaskTest, TheStillBallFloorIsTheShortestWayAndNoEpisodeBeatsIt) {
  KickStart behind;
  behind.player = {-5, 0};
  behind.target = {10, 0};
  const double straight = still_kick_floor(behind);
  EXPECT_GT(straight, 0.4 + (5 - 0.4) / 1.62);
  EXPECT_LT(straight, 0.4 + (5 - 0.3) / 1.61 + 0.41);
  KickStart in_front = behind;
  in_front.player = {5, 0};
  EXPECT_GT(still_kick_floor(in_front), straight + 0.4 / 1.62) << "round the ball: half a circle more";
  KickStart beside = behind;
  beside.player = {0, 5};
  EXPECT_GT(still_kick_floor(beside), straight - 0.01);
  EXPECT_LT(still_kick_floor(beside), still_kick_floor(in_front));

  KickTaskConfig config;
  config.still = true;
  const std::vector<KickEpisode> episodes = evaluate_hand_coded_kick(config, 3, 40);
  int kicked = 0;
  for (std::size_t i = 0; i < episodes.size(); ++i) {
    if (episodes[i].outcome != KickOutcome::kKicked) continue;
    base::Random random(episode_seed(3, StreamPurpose::kKickStarts, static_cast<int>(i)));
    EXPECT_GE(episodes[i].seconds, still_kick_floor(draw_kick_start(config, random))) << "episode " << i;
    ++kicked;
  }
  EXPECT_GT(kicked, 30);
  EXPECT_GT(mean_still_kick_floor(config, 3, episodes), 1.0);
}

}  // namespace
}  // namespace teamtune::learning
