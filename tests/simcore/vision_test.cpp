// The vision perceptor: noise statistics, calibration, latency, stagger, mirroring.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "agent/field.h"
#include "simcore/vision.h"
#include "tests/simcore/scene.h"

namespace teamtune::simcore {
namespace {

using testing::passive_team;
using testing::ScriptedAgent;
using testing::step_seconds;

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// A match whose every agent records its percepts; nobody moves.
struct RecordedMatch {
  std::vector<std::vector<agent::Percept>> percepts;  // per player index
  std::unique_ptr<Match> match;

  explicit RecordedMatch(const MatchConfig& config, std::uint64_t seed = 21) : percepts(2 * config.player.per_team) {
    Match::AgentList teams[2];
    for (int i = 0; i < 2 * config.player.per_team; ++i) {
      teams[i / config.player.per_team].push_back(std::make_unique<ScriptedAgent>([this, i](const agent::Percept& p) {
        percepts[i].push_back(p);
        return agent::Commands{};
      }));
    }
    match = std::make_unique<Match>(config, seed, std::move(teams[0]), std::move(teams[1]), "rec", "rec");
    match->set_mode(GameMode::kPlayOn, Side::kLeft);
  }
  int index(Side side, int unum) const { return match->player_index(side, unum); }
  Eigen::Vector3d eye(Side side, int unum) const { return match->physics().position(player_body(index(side, unum))); }
};

agent::Polar exact_polar(const Eigen::Vector3d& world_target, const Eigen::Vector3d& eye, Side side) {
  const Eigen::Vector3d rel = to_team_frame(Eigen::Vector3d(world_target - eye), side);
  const double d = rel.norm();
  return {d, std::atan2(rel.y(), rel.x()) * kRadToDeg, 90.0 - std::acos(rel.z() / d) * kRadToDeg};
}

double standard_deviation(const std::vector<double>& values) {
  double mean = 0;
  for (double v : values) mean += v;
  mean /= static_cast<double>(values.size());
  double sum_sq = 0;
  for (double v : values) sum_sq += (v - mean) * (v - mean);
  return std::sqrt(sum_sq / static_cast<double>(values.size() - 1));
}

class VisionNoiseTest : public ::testing::TestWithParam<double> {};

TEST_P(VisionNoiseTest, NoiseStatisticsMatchTheConfiguredSigmas) {
  MatchConfig config;
  config.vision.noise = GetParam();
  RecordedMatch rec(config);
  rec.match->place_player(Side::kLeft, 1, {-20, -10});
  step_seconds(*rec.match, 160.0);
  const auto& seen = rec.percepts[rec.index(Side::kLeft, 1)];
  ASSERT_GT(seen.size(), 700U);
  const auto flag = static_cast<int>(agent::Flag::kOppCornerLeft);
  const double distance = exact_polar(flag_table(rec.match->geometry(), Side::kLeft)[flag],
                                      rec.eye(Side::kLeft, 1), Side::kLeft)
                              .distance;
  std::vector<double> d;
  std::vector<double> theta;
  std::vector<double> phi;
  for (const agent::Percept& p : seen) {
    ASSERT_TRUE(p.vision.flag_seen[flag]);
    d.push_back(p.vision.flags[flag].distance);
    theta.push_back(p.vision.flags[flag].theta);
    phi.push_back(p.vision.flags[flag].phi);
  }
  // the standard deviation of a sample of n normals has a relative error of ~1/sqrt(2n), 2.6 % here
  const double tolerance = 0.12;
  const double noise = config.vision.noise;
  EXPECT_NEAR(standard_deviation(d), config.vision.distance_sigma * noise * distance / 100, tolerance * 0.0965 * noise * distance / 100);
  EXPECT_NEAR(standard_deviation(theta), config.vision.theta_sigma * noise, tolerance * config.vision.theta_sigma * noise);
  EXPECT_NEAR(standard_deviation(phi), config.vision.phi_sigma * noise, tolerance * config.vision.phi_sigma * noise);
}

INSTANTIATE_TEST_SUITE_P(Multipliers, VisionNoiseTest, ::testing::Values(1.0, 10.0));

TEST(VisionTest, NoiseZeroIsExact) {
  MatchConfig config;
  config.vision.noise = 0;
  RecordedMatch rec(config);
  rec.match->place_player(Side::kLeft, 3, {-7, 12});
  rec.match->place_ball({4, -3, config.ball.radius});
  step_seconds(*rec.match, 1.0);
  const auto& seen = rec.percepts[rec.index(Side::kLeft, 3)];
  ASSERT_FALSE(seen.empty());
  const agent::Polar expected = exact_polar(rec.match->physics().position(kBallBody), rec.eye(Side::kLeft, 3), Side::kLeft);
  EXPECT_NEAR(seen.back().vision.ball.distance, expected.distance, 1e-9);
  EXPECT_NEAR(seen.back().vision.ball.theta, expected.theta, 1e-9);
  EXPECT_NEAR(seen.back().vision.ball.phi, expected.phi, 1e-9);
}

// The mean error of close sightings is the agent's calibration offset: fixed, per agent.
TEST(VisionTest, CalibrationErrorIsConstantPerAgentAndWithinItsRange) {
  MatchConfig config;
  RecordedMatch rec(config);
  const double r = config.ball.radius;
  rec.match->place_ball({0, 0, r});
  rec.match->place_player(Side::kLeft, 2, {-1.0, 0});
  rec.match->place_player(Side::kLeft, 3, {0, 1.0});
  step_seconds(*rec.match, 120.0);
  auto offset = [&](int unum, std::size_t from, std::size_t to) {
    const auto& seen = rec.percepts[rec.index(Side::kLeft, unum)];
    const Eigen::Vector3d truth = rec.match->physics().position(kBallBody) - rec.eye(Side::kLeft, unum);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t i = from; i < to; ++i) sum += agent::to_cartesian(seen[i].vision.ball) - truth;
    return Eigen::Vector3d(sum / static_cast<double>(to - from));
  };
  const std::size_t n = rec.percepts[rec.index(Side::kLeft, 2)].size();
  ASSERT_GT(n, 500U);
  const Eigen::Vector3d first_half = offset(2, 0, n / 2);
  const Eigen::Vector3d second_half = offset(2, n / 2, n);
  // per-percept noise at 1 m is ~2.6 mm across, so each half's mean is good to ~0.2 mm
  EXPECT_LT((first_half - second_half).norm(), 0.0006);
  EXPECT_LT(first_half.cwiseAbs().maxCoeff(), config.vision.calibration + 0.0006);
  const Eigen::Vector3d other_agent = offset(3, 0, n);
  EXPECT_GT((other_agent - first_half).norm(), 0.001) << "each agent draws its own calibration error";
}

TEST(VisionTest, PerceptsArriveEveryIntervalAfterTheSenseLatencyStaggeredAcrossAgents) {
  MatchConfig config;
  RecordedMatch rec(config);
  step_seconds(*rec.match, 3.0);
  std::set<long> offsets;
  for (const auto& seen : rec.percepts) {
    ASSERT_GE(seen.size(), 13U);
    for (std::size_t i = 0; i < seen.size(); ++i) {
      EXPECT_NEAR(seen[i].game.time - seen[i].vision.taken_at, config.vision.sense_latency, 1e-9);
      if (i > 0) {
        EXPECT_NEAR(seen[i].vision.taken_at - seen[i - 1].vision.taken_at, config.vision.interval, 1e-9);
      }
    }
    offsets.insert(std::lround(std::fmod(seen[0].vision.taken_at, config.vision.interval) / config.physics.step));
  }
  // 22 agents over the 20 steps of one interval
  EXPECT_GE(offsets.size(), 18U);
}

TEST(VisionTest, CommandsTakeEffectAfterTheActionLatency) {
  MatchConfig config;
  double sent_at = -1;
  auto driver = std::make_unique<ScriptedAgent>([&sent_at](const agent::Percept& p) {
    agent::Commands commands;
    if (sent_at < 0) {
      sent_at = p.game.time;
      commands.set_drive({100, 0, 0});
    }
    return commands;
  });
  Match::AgentList left = passive_team(config.player.per_team);
  left[0] = std::move(driver);
  Match match(config, 5, std::move(left), passive_team(config.player.per_team), "a", "b");
  match.set_mode(GameMode::kPlayOn, Side::kLeft);
  const int body = player_body(0);
  double started_at = -1;
  while (match.time() < 2.0) {
    match.step();
    if (started_at < 0 && match.physics().velocity(body).norm() > 1e-6) started_at = match.time();
  }
  ASSERT_GT(sent_at, 0);
  // the force acts during the step that begins `latency` after sending
  EXPECT_NEAR(started_at - sent_at, config.vision.action_latency + config.physics.step, 1e-9);
}

TEST(VisionTest, TheRightTeamSeesTheWorldMirrored) {
  MatchConfig config;
  config.vision.noise = 0;
  RecordedMatch rec(config);
  rec.match->place_ball({0, 0, config.ball.radius});
  rec.match->place_player(Side::kLeft, 4, {-10, -5});
  rec.match->place_player(Side::kRight, 4, {10, 5});
  step_seconds(*rec.match, 1.0);
  const agent::Percept& left = rec.percepts[rec.index(Side::kLeft, 4)].back();
  const agent::Percept& right = rec.percepts[rec.index(Side::kRight, 4)].back();
  // symmetric places see the ball alike, ahead and to the left
  EXPECT_NEAR(left.vision.ball.theta, right.vision.ball.theta, 1e-6);
  EXPECT_NEAR(left.vision.ball.distance, right.vision.ball.distance, 1e-6);
  EXPECT_NEAR(right.vision.ball.theta, std::atan2(5.0, 10.0) * kRadToDeg, 1e-3);
  // the right team's opponent goal is the world's left goal
  const auto post = static_cast<int>(agent::Flag::kOppGoalPostLeft);
  const double half_length = rec.match->field().half_length();
  const Eigen::Vector3d world_post(-half_length, -config.field.goal_width / 2, 0);
  const agent::Polar expected = exact_polar(world_post, rec.eye(Side::kRight, 4), Side::kRight);
  EXPECT_NEAR(right.vision.flags[post].theta, expected.theta, 1e-9);
  EXPECT_NEAR(right.vision.flags[post].distance, expected.distance, 1e-9);
  EXPECT_GT(agent::to_cartesian(right.vision.flags[post]).x(), 0) << "ahead, towards +x of its own frame";
  // players: team and number
  int teammates = 0;
  int opponents = 0;
  for (int i = 0; i < right.vision.player_count; ++i) {
    (right.vision.players[i].teammate ? teammates : opponents) += 1;
  }
  EXPECT_EQ(teammates, config.player.per_team - 1);
  EXPECT_EQ(opponents, config.player.per_team);
  EXPECT_EQ(right.game.play_mode, agent::PlayMode::kPlayOn);
  EXPECT_FALSE(right.game.left_side);
}

}  // namespace
}  // namespace teamtune::simcore
