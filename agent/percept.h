// What an agent perceives: the technical layer's input (docs/SIMULATOR.md,
// "Perception"; docs/AGENT.md).
//
// Everything is in the team's own frame: +x towards the opponent goal, +y to the
// left when facing it, z up. The simulator mirrors x and y for the right team, so
// agent code never asks which side it plays on.
#pragma once

#include <array>
#include <cstdint>

#include "pitch/field_geometry.h"

namespace teamtune::agent {

// The referee's play mode as the perceiving team sees it ("ours" = its own team).
enum class PlayMode : std::uint8_t {
  kBeforeKickOff,
  kKickOffOurs,
  kKickOffTheirs,
  kPlayOn,
  kKickInOurs,
  kKickInTheirs,
  kCornerKickOurs,
  kCornerKickTheirs,
  kGoalKickOurs,
  kGoalKickTheirs,
  kGoalOurs,    // we scored; the goal pause is running
  kGoalTheirs,  // they scored
  kGameOver,
};

// The 8 landmarks, named in the team's own frame (the 2005 server named them
// by the left team's frame; teamtune, like the server from 2007, flips them).
enum class Flag : std::uint8_t {
  kOwnCornerRight,   // (-L/2, -W/2)
  kOwnCornerLeft,    // (-L/2, +W/2)
  kOppCornerRight,   // (+L/2, -W/2)
  kOppCornerLeft,    // (+L/2, +W/2)
  kOwnGoalPostRight, // (-L/2, -goal_width/2)
  kOwnGoalPostLeft,  // (-L/2, +goal_width/2)
  kOppGoalPostRight, // (+L/2, -goal_width/2)
  kOppGoalPostLeft,  // (+L/2, +goal_width/2)
};
inline constexpr int kFlagCount = 8;
inline constexpr int kMaxPlayersPerTeam = 11;

// A direction and distance from the agent's centre, as the vision perceptor reports it.
struct Polar {
  double distance = 0;   // m
  double theta = 0;      // deg, horizontal angle, 0 towards the opponent goal, + to the left
  double phi = 0;        // deg, elevation above the horizontal plane
};

struct PlayerSighting {
  bool teammate = false;
  std::uint8_t unum = 0;  // uniform number 1..11
  Polar where;
};

// One vision percept: taken at `taken_at`, delivered to the agent 0.1 s later.
struct Vision {
  double taken_at = 0;  // s of simulated time
  std::array<bool, kFlagCount> flag_seen{};
  std::array<Polar, kFlagCount> flags{};
  bool ball_seen = false;
  Polar ball;
  int player_count = 0;
  std::array<PlayerSighting, 2 * kMaxPlayersPerTeam> players{};
};

// Game state and field geometry, sent with every percept.
struct GameState {
  double time = 0;           // s, simulated time (runs also before kick-off)
  double game_time = 0;      // s, the match clock (stops before kick-off and after game over)
  int half = 1;              // 1 or 2
  PlayMode play_mode = PlayMode::kBeforeKickOff;
  int score_ours = 0;
  int score_theirs = 0;
  bool left_side = true;     // informational only: the frame is already our own
  int unum = 1;              // our uniform number; 1 is the goalie
  int players_per_team = 11;
  pitch::FieldGeometry field;         // the pitch as drawn for this match
  double kick_margin = 0.07;         // m, kickable if centre distance <= radii + margin
  double step = 0.01;                // s, simulator step
  double action_latency = 0.1;       // s from sending a command to its effect
};

// The agent's own state (the AgentState perceptor, every 10th percept).
struct AgentStateSense {
  bool present = false;
  double battery = 100;     // %
  double temperature = 23;  // degrees C, constant as in the 2005 server
};

struct Percept {
  GameState game;
  Vision vision;
  AgentStateSense self;
};

}  // namespace teamtune::agent
