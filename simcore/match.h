// One match: the immutable config, the mutable state, the physics and 2 x n agents.
//
// Each step (0.01 s): due commands take effect, effector forces apply, physics steps,
// the referee rules, the clock runs, percepts due are taken, percepts due are delivered
// and the agents think, in the fixed order left 1..n, right 1..n.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "agent/agent.h"
#include "agent/team.h"
#include "evaluator/world_situation.h"
#include "simcore/field.h"
#include "simcore/match_config.h"
#include "simcore/match_record.h"
#include "simcore/match_result.h"
#include "simcore/match_state.h"
#include "simcore/physics.h"
#include "simcore/random.h"
#include "simcore/vision.h"

namespace teamtune::simcore {

struct MatchOptions {
  bool record = false;       // keep a match record (MatchRecorder) for the replay viewer
  int record_every_steps = 4;  // frame interval: 4 steps = 25 Hz
  // every n-th decision of a player is taken again on the true state (oracle agreement;
  // 0: never). Each costs one more decision, so not every one is checked.
  int oracle_every = 10;
};

class Match {
 public:
  using AgentList = std::vector<std::unique_ptr<agent::Agent>>;

  Match(const MatchConfig& config, std::uint64_t seed, const agent::TeamSpec& left, const agent::TeamSpec& right,
        const MatchOptions& options = {});
  // With agents made by the caller (one per uniform number, goalie first).
  Match(const MatchConfig& config, std::uint64_t seed, AgentList left, AgentList right, std::string left_name,
        std::string right_name, const MatchOptions& options = {});
  ~Match();
  Match(const Match&) = delete;
  Match& operator=(const Match&) = delete;

  void step();
  bool finished() const { return state_.mode == GameMode::kGameOver; }
  // Steps to the end and returns the result.
  MatchResult run();
  MatchResult result() const;

  const MatchConfig& config() const { return config_; }
  const Field& field() const { return field_; }
  const MatchState& state() const { return state_; }
  const Physics& physics() const { return *physics_; }
  const MatchRecorder* recorder() const { return recorder_.get(); }
  double time() const { return static_cast<double>(state_.step) * config_.physics.step; }  // s
  double game_time() const { return static_cast<double>(state_.game_steps) * config_.physics.step; }  // s
  int player_count() const { return static_cast<int>(state_.players.size()); }
  int player_index(Side side, int unum) const { return index_of(side) * config_.player.per_team + unum - 1; }

  // Scene set-up for tests and tools (world frame).
  void place_ball(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero(),
                  const Eigen::Vector3d& angular_velocity = Eigen::Vector3d::Zero());
  void place_player(Side side, int unum, const Eigen::Vector2d& position,
                    const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero());
  // Enters a mode as the referee would (ball placed and held, opponents cleared).
  void set_mode(GameMode mode, Side side);
  void set_last_toucher(Side side, int unum) { state_.last_toucher = player_index(side, unum); }
  // Skips the match clock forward, e.g. to reach half-time in a test.
  void set_game_time(double seconds) { state_.game_steps = steps_of(seconds, config_.physics); }

 private:
  struct AgentSlot;
  struct HashState;

  void initialise();
  // effectors (match.cpp)
  void apply_due_commands();
  void apply_drive(int player, const Eigen::Vector3d& drive);
  bool apply_kick(int player, const agent::KickCommand& kick);
  void apply_beam(int player, const Eigen::Vector2d& beam);
  void apply_effector_forces();
  // perception and agents (match.cpp)
  void take_percepts();
  void deliver_percepts();
  agent::GameState game_state_for(int player) const;
  // coordination metrics (match.cpp)
  void note_decision(int player);
  void count_vote(Side side, const agent::DecisionReport& report);
  evaluator::WorldSituation true_situation(int player, std::int32_t previous_action, double t) const;
  // referee (referee.cpp)
  void referee_step(std::uint32_t touches, std::uint32_t kicks);
  void record_touches(std::uint32_t touches, std::uint32_t kicks);
  void resolve_open_kick(int toucher);
  void enter_mode(GameMode mode, Side side);
  void place_ball_for_restart(const Eigen::Vector3d& spot);
  void check_goal_and_out();
  void clear_opponents(Side team_to_play, const Eigen::Vector2d& centre);
  void clear_all_near(const Eigen::Vector2d& centre);
  void keep_in_own_halves();
  void keep_out_of_penalty_area(Side intruders, Side area_of);
  void move_player(int player, const Eigen::Vector2d& position);
  void drop_ball();
  bool restart_playable_by(Side side) const;
  void advance_clock();
  void hash_checkpoint();

  const MatchConfig config_;
  const std::uint64_t seed_;
  const MatchOptions options_;
  std::string team_names_[2];
  Random referee_random_;
  Field field_;
  std::unique_ptr<Physics> physics_;
  MatchState state_;
  std::vector<AgentSlot> agents_;
  std::array<FlagTable, 2> flags_{};  // flag positions as each team names them
  std::unique_ptr<HashState> hash_;
  std::vector<std::uint64_t> hash_checkpoints_;
  std::unique_ptr<MatchRecorder> recorder_;
  std::uint32_t kick_touches_ = 0;  // players whose kick took effect this step
  double wall_seconds_ = 0;
  std::uint64_t final_hash_ = 0;
  // durations in steps
  int interval_steps_ = 20;
  int sense_latency_steps_ = 10;
  int action_latency_steps_ = 10;
  int half_steps_ = 30000;
};

}  // namespace teamtune::simcore
