// The mutable state of one match (MatchConfig is the immutable part).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "agent/agent.h"
#include "agent/percept.h"
#include "simcore/field.h"

namespace teamtune::simcore {

// The referee's play mode in the world frame; `MatchState::mode_side` says for whom.
enum class GameMode : std::uint8_t {
  kBeforeKickOff,
  kKickOff,     // mode_side kicks off
  kPlayOn,
  kKickIn,      // mode_side throws in
  kCornerKick,  // mode_side takes the corner
  kGoalKick,    // mode_side takes the goal kick
  kGoal,        // mode_side scored; the goal pause runs
  kGameOver,
};
const char* game_mode_name(GameMode mode);

// The mode as a team perceives it.
agent::PlayMode play_mode_for(GameMode mode, Side mode_side, Side viewer);

struct PlayerState {
  Side side = Side::kLeft;
  int unum = 1;
  Eigen::Vector3d drive_force = Eigen::Vector3d::Zero();  // N, world frame, in force until changed
  double battery = 100;                                     // %
  int kick_steps_left = 0;                                  // steps the current kick still pushes
  Eigen::Vector3d kick_force = Eigen::Vector3d::Zero();     // N, world frame
  Eigen::Vector3d kick_torque = Eigen::Vector3d::Zero();    // N m
};

struct GoalEvent {
  double time = 0;        // s of game time
  int half = 1;
  Side team = Side::kLeft;  // the team credited with the goal
  int scorer = 0;         // uniform number of the last toucher (0 if nobody touched)
  bool own_goal = false;  // the last toucher played for the other team
};

struct TeamTally {
  int kicks = 0;
  int passes_attempted = 0;
  int passes_completed = 0;
  int shots = 0;
  int outs = 0;                    // times the team put the ball out of play
  double possession_seconds = 0;   // play-on time with this team the last to touch the ball
  // coordination (teams with a decision layer)
  int decisions = 0;               // team decisions taken by its players
  int agreement_samples = 0;       // decision instants for which all field players decided in play
  int agreement_hits = 0;          // ... at which all of them held the same team action
  int oracle_samples = 0;          // decisions also taken on the true state
  int oracle_hits = 0;             // ... that the true state would have chosen too
};

// The field players' decisions for one decision instant, as they come in.
struct InstantVotes {
  double instant = -1;      // s, the decision instant
  int count = 0;            // field players that decided for it
  std::int32_t team_action = -1;  // the first one's team action
  bool same = true;         // all so far chose it
  bool in_play = true;      // all were taken outside kick-off set-up, goal pause and game over
};

struct Tally {
  std::array<TeamTally, 2> teams{};
  int kick_ins = 0;
  int corner_kicks = 0;
  int goal_kicks = 0;
  int drop_balls = 0;
  std::vector<GoalEvent> goals;
};

struct MatchState {
  std::int64_t step = 0;        // steps simulated
  std::int64_t game_steps = 0;  // steps the match clock has run
  int half = 1;
  GameMode mode = GameMode::kBeforeKickOff;
  Side mode_side = Side::kLeft;
  std::int64_t mode_start_step = 0;
  Side first_kick_off = Side::kLeft;  // the coin toss
  std::array<int, 2> score{};
  bool restart_taken = false;   // a goal kick was touched; play on once the ball leaves the area
  int last_toucher = -1;        // player index, -1 before the first touch
  std::int64_t last_touch_step = -1;  // step of the last touch (or kick)
  int open_kick = -1;           // player index of the last kick not yet resolved as pass/shot
  Eigen::Vector3d restart_spot = Eigen::Vector3d::Zero();  // m, where a held ball is kept
  std::vector<PlayerState> players;
  std::vector<agent::DecisionReport> decisions;  // each player's latest decision
  std::array<InstantVotes, 2> votes{};           // per team, the decision instant being voted
  Tally tally;
};

}  // namespace teamtune::simcore
