// One match: the immutable config, the mutable state, the physics and 2 x n agents.
//
// Each step (0.01 s): due commands take effect, effector forces apply, physics steps,
// the referee rules, the clock runs, percepts due are taken, percepts due are delivered
// and the agents think, in the fixed order left 1..n, right 1..n.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agent/agent.h"
#include "agent/team.h"
#include "pitch/field_geometry.h"
#include "simcore/field.h"
#include "simcore/match_config.h"
#include "simcore/match_record.h"
#include "simcore/match_result.h"
#include "simcore/match_state.h"
#include "simcore/physics.h"
#include "simcore/referee.h"
#include "simcore/vision.h"

namespace teamtune::simcore {

struct RecordOptions {
  bool record = false;         // keep a match record (MatchRecorder) for the replay viewer
  int every_steps = 4;         // frame interval: 4 steps = 25 Hz
};

class Match;

// Told of every decision a field player takes, as the match notes it, for measurements
// made from outside the match (the oracle agreement, measure/oracle.h). It must not
// change the match: matches with and without observers are bit-identical.
class DecisionObserver {
 public:
  virtual ~DecisionObserver() = default;
  virtual void decided(const Match& match, int player, const agent::DecisionReport& report) = 0;
};

// A match's whole state at one moment, to continue it from there later (Match::restore).
struct MatchSnapshot {
  MatchState state;
  PhysicsState physics;
  std::vector<std::unique_ptr<agent::Agent>> agents;
  std::optional<MatchRecorder> recorder;
};

class Match {
 public:
  using AgentList = std::vector<std::unique_ptr<agent::Agent>>;

  Match(const MatchConfig& config, std::uint64_t seed, const agent::TeamSpec& left, const agent::TeamSpec& right,
        const RecordOptions& options = {});
  // With agents made by the caller (one per uniform number, goalie first).
  Match(const MatchConfig& config, std::uint64_t seed, AgentList left, AgentList right, std::string left_name,
        std::string right_name, const RecordOptions& options = {});
  ~Match();
  Match(const Match&) = delete;
  Match& operator=(const Match&) = delete;

  void step();
  bool finished() const { return state_.mode == GameMode::kGameOver; }
  // Steps to the end and returns the result.
  MatchResult run();
  MatchResult result() const;

  // The state between two steps; restoring it (in this match, as often as wanted) makes
  // the match go on bit for bit as it went on from there. Observers are not part of it.
  MatchSnapshot snapshot() const;
  void restore(const MatchSnapshot& snapshot);
  void set_decision_observer(DecisionObserver* observer) { observer_ = observer; }

  const MatchConfig& config() const { return config_; }
  std::uint64_t seed() const { return seed_; }
  const std::string& team_name(Side side) const { return team_names_[index_of(side)]; }
  const Field& field() const { return field_; }
  // The pitch as the agents are told it.
  const pitch::FieldGeometry& geometry() const { return geometry_; }
  const MatchState& state() const { return state_; }
  const Physics& physics() const { return *physics_; }
  const MatchRecorder* recorder() const { return recorder_.get(); }
  double time() const { return static_cast<double>(state_.step) * config_.physics.step; }  // s
  double game_time() const { return static_cast<double>(state_.game_steps) * config_.physics.step; }  // s
  int player_count() const { return static_cast<int>(state_.players.size()); }
  int player_index(Side side, int unum) const { return index_of(side) * config_.player.per_team + unum - 1; }
  // The game state a percept of `player` carries now.
  agent::GameState game_state_for(int player) const;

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
  void initialise();
  // effectors
  void apply_due_commands();
  void apply_drive(int player, const Eigen::Vector3d& drive);
  bool apply_kick(int player, const agent::KickCommand& kick);
  void note_kick(int player, double direction, double elevation, double impulse);
  void apply_beam(int player, const Eigen::Vector2d& beam);
  void apply_effector_forces();
  // perception and agents
  void take_percepts();
  void deliver_percepts();
  // coordination metrics
  void note_decision(int player);
  void count_vote(Side side, const agent::DecisionReport& report);
  void hash_checkpoint();

  const MatchConfig config_;
  const std::uint64_t seed_;
  const RecordOptions options_;
  std::string team_names_[2];
  Field field_;
  pitch::FieldGeometry geometry_;
  std::unique_ptr<Physics> physics_;
  MatchState state_;
  AgentList agents_;  // by player index
  std::array<FlagTable, 2> flags_{};  // flag positions as each team names them
  std::unique_ptr<MatchRecorder> recorder_;
  std::unique_ptr<Referee> referee_;
  DecisionObserver* observer_ = nullptr;
  double wall_seconds_ = 0;
  // durations in steps
  int interval_steps_ = 20;
  int sense_latency_steps_ = 10;
  int action_latency_steps_ = 10;
  std::vector<int> stagger_;  // by player: step offset of its percepts within one interval
};

}  // namespace teamtune::simcore
