// The world situation s^W (Mainz Rolling Brains team description, RoboCup 2005, §2.2):
// everything the decision layer looks at, as plain data. The agent fills it from its
// world model; the simulator can fill it from the truth (the oracle of the coordination
// metric). Own frame: +x attacks.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace teamtune::evaluator {

inline constexpr int kMaxPlayers = 11;  // per team; uniform number 1 is the goalie

enum class Restart : std::uint8_t {
  kNone,    // play on
  kOurs,    // our kick-off, kick-in, corner or goal kick
  kTheirs,  // theirs
};

struct PlayerInfo {
  bool known = false;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m, predicted to the decision's time
};

struct FieldInfo {
  double length = 105;             // m
  double width = 68;               // m
  double goal_width = 7.32;        // m
  double penalty_area_depth = 16.5;   // m
  double penalty_area_width = 40.32;  // m
  double free_kick_distance = 9.15;   // m
  double player_radius = 0.22;     // m
  double ball_radius = 0.111;      // m

  double half_length() const { return length / 2; }
  double half_width() const { return width / 2; }
  Eigen::Vector2d opponent_goal() const { return {length / 2, 0}; }
  Eigen::Vector2d own_goal() const { return {-length / 2, 0}; }
};

struct WorldSituation {
  double time = 0;                 // s, the moment the decision is for
  FieldInfo field;
  Restart restart = Restart::kNone;
  bool kick_off = false;           // the restart is a kick-off
  int players_per_team = 11;
  int self = 1;                    // the deciding player's uniform number
  Eigen::Vector2d ball = Eigen::Vector2d::Zero();           // m
  Eigen::Vector2d ball_velocity = Eigen::Vector2d::Zero();  // m/s
  double ball_height = 0.111;      // m, centre height
  std::array<PlayerInfo, kMaxPlayers> ours{};    // by uniform number - 1 (ours[self - 1] is the decider)
  std::array<PlayerInfo, kMaxPlayers> theirs{};  // by uniform number - 1
  std::int32_t previous_action = -1;             // code of the team action held so far (-1: none)
};

}  // namespace teamtune::evaluator
