// The world situation s^W (Mainz Rolling Brains team description, RoboCup 2005, §2.2):
// everything the decision layer looks at, as plain data. The agent fills it from its
// world model; the simulator can fill it from the truth (the oracle of the coordination
// metric). Own frame: +x attacks.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "pitch/field_geometry.h"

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

struct WorldSituation {
  double time = 0;                 // s, the moment the decision is for
  pitch::FieldGeometry field;
  Restart restart = Restart::kNone;
  bool kick_off = false;           // the restart is a kick-off
  int players_per_team = 11;
  int self = 1;                    // the deciding player's uniform number
  Eigen::Vector2d ball = Eigen::Vector2d::Zero();           // m
  Eigen::Vector2d ball_velocity = Eigen::Vector2d::Zero();  // m/s
  double ball_height = pitch::kStandardField.ball_radius;  // m, centre height
  std::array<PlayerInfo, kMaxPlayers> ours{};    // by uniform number - 1 (ours[self - 1] is the decider)
  std::array<PlayerInfo, kMaxPlayers> theirs{};  // by uniform number - 1
  std::int32_t previous_action = -1;             // code of the team action held so far (-1: none)
};

}  // namespace teamtune::evaluator
