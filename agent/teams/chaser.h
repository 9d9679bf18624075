// The `chaser` team, the reference opponent: every field player runs to the ball
// and kicks it towards the opponent goal; the goalie stays on its goal line in line
// with the ball and clears it when it can.
//
// It plays fair and simple: it sees only its percepts and works in relative
// coordinates (ball, goal posts and teammates as seen from itself), which vision
// gives most precisely close up. Its own velocity comes from its own drive commands
// through the rolling-sphere model, the ball's relative velocity from successive
// sightings, and both are predicted to the time its command takes effect.
#pragma once

#include <Eigen/Core>
#include <array>

#include "agent/agent.h"

namespace teamtune::agent {

class ChaserAgent final : public Agent {
 public:
  Commands think(const Percept& percept) override;
  std::unique_ptr<Agent> clone() const override { return std::make_unique<ChaserAgent>(*this); }

 private:
  // What one percept shows, relative to the agent (own frame, m).
  struct View {
    Eigen::Vector2d ball;
    double ball_height = 0;  // m, the ball's centre relative to ours (negative on the ground)
    Eigen::Vector2d opponent_goal;
    Eigen::Vector2d own_goal;
    bool opponent_goalie_seen = false;
    Eigen::Vector2d opponent_goalie = Eigen::Vector2d::Zero();
    int teammate_count = 0;
    std::array<Eigen::Vector2d, kMaxPlayersPerTeam> teammates{};
  };

  bool observe(const Percept& percept, View& view);
  Commands field_player(const GameState& game, const View& view, const Eigen::Vector2d& ball) const;
  Commands goalie(const GameState& game, const View& view, const Eigen::Vector2d& ball) const;
  // The drive that reaches `target` (relative) without overshooting, plus an extra velocity.
  Eigen::Vector3d drive_towards(const Eigen::Vector2d& target, const Eigen::Vector2d& extra) const;
  // A velocity away from teammates closer than the personal space, so the team does not pile up.
  static Eigen::Vector2d teammate_repulsion(const View& view);

  bool seen_ = false;
  double seen_at_ = 0;                                       // s, vision time of the last sighting
  Eigen::Vector2d last_ball_ = Eigen::Vector2d::Zero();      // m, relative, at seen_at_
  Eigen::Vector2d ball_velocity_ = Eigen::Vector2d::Zero();  // m/s, relative
  Eigen::Vector2d velocity_ = Eigen::Vector2d::Zero();       // m/s, own, from the drive model
  Eigen::Vector2d drive_force_ = Eigen::Vector2d::Zero();    // N, last commanded
};

}  // namespace teamtune::agent
