// The referee (docs/SIMULATOR.md, "Referee"): play modes, restarts, clearing, the clock,
// and the tally of touches, passes, shots and outs. It keeps no state of its own: it
// rules on the match state and moves bodies in the physics.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "simcore/field.h"
#include "simcore/match_config.h"
#include "simcore/match_record.h"
#include "simcore/match_state.h"
#include "simcore/physics.h"

namespace teamtune::simcore {

class Referee {
 public:
  // `recorder` (may be null) is told of every mode change, touch and placed ball.
  Referee(const MatchConfig& config, const Field& field, Physics& physics, MatchState& state,
          MatchRecorder* recorder);

  // The coin toss and the wait before the first kick-off.
  void start();
  // Rules on the step just simulated: which touches count (`touches`, `kicks`: bit i =
  // player i), goals and outs, restarts, the clock.
  void step(std::uint32_t touches, std::uint32_t kicks);
  // Enters `mode` as the referee would: ball placed and held, opponents cleared.
  void enter_mode(GameMode mode, Side side);
  // Whether `side` may play the ball now (a held ball only by the team to restart).
  bool restart_playable_by(Side side) const;
  // Puts a player at `position` (m, world frame, kept inside the walls) and stops it.
  void move_player(int player, const Eigen::Vector2d& position);

 private:
  double time() const;       // s, simulated
  double game_time() const;  // s, the match clock
  int player_count() const { return static_cast<int>(state_.players.size()); }
  std::uint32_t valid_touches(std::uint32_t touches) const;
  void step_restart(std::uint32_t valid, std::int64_t in_mode);
  void record_touches(std::uint32_t touches, std::uint32_t kicks);
  void resolve_open_kick(int toucher);
  // the behaviour profile's judgement of kicks (docs/ANALYSIS.md, "Behaviour profiles")
  void open_play(int kicker);
  void close_play(bool kept, bool scored);
  void place_ball_for_restart(const Eigen::Vector3d& spot);
  void check_goal_and_out();
  void clear_opponents(Side team_to_play, const Eigen::Vector2d& centre);
  void clear_all_near(const Eigen::Vector2d& centre);
  void keep_in_own_halves();
  void keep_out_of_penalty_area(Side intruders, Side area_of);
  void drop_ball();
  void tally_play_on();
  void advance_clock();

  const MatchConfig& config_;
  const Field& field_;
  Physics& physics_;
  MatchState& state_;
  MatchRecorder* recorder_;
  int half_steps_;
};

}  // namespace teamtune::simcore
