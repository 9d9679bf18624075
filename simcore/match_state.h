// The mutable state of one match (MatchConfig is the immutable part). Everything that
// changes during a match lives here, in the physics (Physics::save) and in the agents'
// own objects (agent::Agent::clone), so that a match can be saved and restored bit for
// bit (Match::snapshot).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "agent/agent.h"
#include "agent/commands.h"
#include "agent/percept.h"
#include "simcore/field.h"
#include "simcore/state_hash.h"
#include "simcore/streams.h"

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

// Items in flight, each due at a step: a ring whose due steps only grow (percepts are
// taken, and commands sent, in step order), sized once so that stepping never allocates.
template <class T>
class DueQueue {
 public:
  void reserve(int capacity) {
    items_.resize(static_cast<std::size_t>(capacity));
    due_.resize(static_cast<std::size_t>(capacity));
  }
  T& push(std::int64_t when) {
    if (size_ == static_cast<int>(items_.size())) throw std::logic_error("agent queue overflow");
    const int slot = (head_ + size_) % static_cast<int>(items_.size());
    due_[static_cast<std::size_t>(slot)] = when;
    ++size_;
    return items_[static_cast<std::size_t>(slot)];
  }
  bool front_due(std::int64_t now) const { return size_ > 0 && due_[static_cast<std::size_t>(head_)] <= now; }
  T& front() { return items_[static_cast<std::size_t>(head_)]; }
  void pop() {
    head_ = (head_ + 1) % static_cast<int>(items_.size());
    --size_;
  }

 private:
  std::vector<T> items_;
  std::vector<std::int64_t> due_;
  int head_ = 0;
  int size_ = 0;
};

// Between the simulator and one agent: the agent's own streams (effector noise, vision
// noise), its fixed vision calibration error, and the percepts and commands in flight.
struct AgentLink {
  Random effectors;
  Random vision;
  Eigen::Vector3d calibration = Eigen::Vector3d::Zero();  // in [-1, 1]^3
  int percepts_taken = 0;
  DueQueue<agent::Percept> percepts;   // taken, delivered sense_latency later
  DueQueue<agent::Commands> commands;  // sent, in effect action_latency later
};

// A kick aimed at the opponent goal: its line crosses the goal line within the posts
// widened by kShotMargin on each side. What a shot-quality model looks at is taken as
// the ball is kicked, in the kicking team's frame (docs/SIMULATOR.md, "Shots").
inline constexpr double kShotMargin = 1.0;  // m beside each post
inline constexpr double kShotCarry = 0.8;   // ... with a kick that would roll this share of the way there
struct ShotAttempt {
  Side team = Side::kLeft;
  int player = -1;              // the kicker's player index
  int unum = 0;                 // ... and uniform number
  double time = 0;              // s of game time
  double distance = 0;          // m, ball to the goal centre
  double angle = 0;             // rad, the goal mouth as seen from the ball
  double goalie_gap = 0;        // m, the opponent goalie from the line of the kick (ahead of the ball)
  int blockers = 0;             // opponent field players within 1 m of that line, ahead of the ball
  double elevation = 0;         // deg, the kick's vertical angle as it took effect
  bool on_target = false;       // the line crosses within the posts
  bool goal = false;            // it went in before anybody else touched the ball
};

// A behaviour profile cell: one tactical situation and one kind of team action, as a
// team's field players decided them (docs/ANALYSIS.md, "Behaviour profiles").
struct ProfileCell {
  int decisions = 0;   // field players' decisions of this situation and kind
  int kicks = 0;       // kicks taken while the kicker's own latest decision was of it
  int kept = 0;        // ... after which the team touched the ball next (or scored)
  int on_target = 0;   // ... that were shot attempts on target, or went in
};

// Cells by number, as the agents report them (agent::DecisionReport), situation-major;
// empty for a team without a decision layer. The names are the agent's
// (agent::situation_label, agent::action_kind_label).
struct BehaviourProfile {
  int kinds = 0;
  std::vector<ProfileCell> cells;  // cells[situation * kinds + kind]

  ProfileCell* cell(int situation, int kind) {
    if (situation < 0 || kind < 0 || kind >= kinds) return nullptr;
    const std::size_t at = static_cast<std::size_t>(situation * kinds + kind);
    return at < cells.size() ? &cells[at] : nullptr;
  }
};

// The last kick a profile has not judged yet: made under the kicker's decision, judged by
// the next touch of another player, a goal or the ball placed for a restart.
struct OpenPlay {
  int kicker = -1;      // player index, -1 for none
  int situation = -1;
  int kind = -1;
  bool shot_on_target = false;  // the kick was a shot attempt on target
};

struct TeamTally {
  int kicks = 0;
  int passes_attempted = 0;
  int passes_completed = 0;
  int shots = 0;
  int outs = 0;                    // times the team put the ball out of play
  double possession_seconds = 0;   // play-on time with this team the last to touch the ball
  double attacking_third_seconds = 0;  // play-on time with the ball in this team's attacking third
  // the expected goals of its shot attempts: filled by the shot-quality model
  // (measure/shot_quality.h), which the match itself does not run
  double expected_goals = 0;
  // coordination (teams with a decision layer)
  int decisions = 0;               // team decisions taken by its players
  int agreement_samples = 0;       // decision instants for which all field players decided in play
  int agreement_hits = 0;          // ... at which all of them held the same team action
  // filled by the oracle observer (measure/oracle.h), which the match itself does not run
  int oracle_samples = 0;          // decisions also taken on the true state
  int oracle_hits = 0;             // ... that the true state would have chosen too
  BehaviourProfile profile;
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
  double play_on_seconds = 0;
  std::vector<ShotAttempt> shot_attempts;  // in the order they were kicked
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
  std::vector<AgentLink> links;                  // by player index
  Random referee_random;                         // the coin toss
  std::uint32_t kick_touches = 0;                // players whose kick took effect this step
  int pending_shot = -1;                         // the shot attempt whose ball is untouched since
  OpenPlay open_play;                            // the kick the behaviour profile judges next
  StateHash hash;                                // the running state hash
  std::vector<std::uint64_t> hash_checkpoints;   // its digest after each simulated second
  std::uint64_t final_hash = 0;                  // the digest at the end
};

}  // namespace teamtune::simcore
