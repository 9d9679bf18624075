// The world model (Mainz Rolling Brains team description, RoboCup 2005, §3;
// docs/AGENT.md): every object the agent has seen, with times, and predictions to any
// time. It reads nothing but percepts and the agent's own commands.
//
// - Self: a Kalman filter over position and velocity. Its motion model is the rolling
//   sphere driven by the agent's own drive commands (known, with their effect times);
//   its measurement is the weighted-flag position: each seen flag gives a position,
//   weighted by the information matrix of its distance-dependent radial and tangential
//   errors. The vision noise level is estimated online from how well the flags agree.
// - Ball: the sightings since the last kick are fitted to the drag model (rolling or in
//   flight) by weighted least squares, so velocity comes from simulating the ball
//   forward from the kick; a sighting far off the fit starts a new segment (a kick or a
//   deflection was seen).
// - Teammates and opponents by uniform number: a constant-velocity Kalman filter each,
//   whose sightings are weighted by their distance-dependent accuracy.
//
// All positions are in the team's own frame (m), velocities in m/s, times in s.
#pragma once

#include <Eigen/Core>
#include <array>

#include "agent/commands.h"
#include "agent/percept.h"
#include "evaluator/physics_model.h"

namespace teamtune::agent {

struct PlayerEstimate {
  bool known = false;
  double seen_at = 0;  // s, vision time of the last sighting
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  // a constant-velocity Kalman filter, the same for both axes: covariance of (p, v)
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();

  // straight-line extrapolation, at most `horizon` seconds ahead of the sighting
  Eigen::Vector2d position_at(double t, double horizon = 1.0) const;
};

class WorldModel {
 public:
  WorldModel();

  void update(const Percept& percept);
  // The commands this cycle sends (they take effect one action latency from now).
  void note_sent(const Commands& commands);

  const GameState& game() const { return game_; }
  double now() const { return game_.time; }
  double vision_time() const { return vision_time_; }
  // the time this cycle's commands take effect: decisions are made for it
  double action_time() const { return game_.time + game_.action_latency; }
  bool has_seen() const { return localised_; }

  // self
  Eigen::Vector2d self_position() const { return self_state_.head<2>(); }  // at vision_time
  Eigen::Vector2d self_velocity() const { return self_state_.tail<2>(); }
  Eigen::Vector2d self_position_at(double t) const;
  Eigen::Vector2d self_velocity_at(double t) const;
  double position_sigma() const;  // m, filter's standard deviation of own position
  double noise_level() const;     // estimated vision noise multiplier (1 = default)
  const evaluator::model::Rolling& rolling() const { return rolling_; }

  // ball
  bool ball_known() const { return ball_.points > 0; }
  Eigen::Vector3d ball_position_at(double t) const;
  Eigen::Vector2d ball_velocity_at(double t) const;
  bool ball_in_flight() const { return ball_.flight; }
  double ball_segment_start() const { return ball_.t0; }  // time of the last seen kick
  Eigen::Vector3d ball_last_seen() const { return ball_.last_seen; }
  // The ball relative to us as its sightings show it (docs/LEARNING.md, "The learned
  // kick"): at `t`, the latest sighting moved on by the ball's estimated motion and ours;
  // our velocity at `t` from how the last two sightings (up to 0.5 s apart, no kick seen
  // between them) changed, under our own drive commands, else the filter's. Neither
  // carries the self-localisation's error, which the world-frame estimates do: close to
  // the ball, that error is most of theirs. Not `fresh` when the latest vision did not
  // see the ball.
  struct SeenBall {
    bool fresh = false;
    Eigen::Vector2d relative = Eigen::Vector2d::Zero();       // m, ball - self (team frame)
    Eigen::Vector2d self_velocity = Eigen::Vector2d::Zero();  // m/s
  };
  SeenBall ball_as_seen_at(double t) const;

  // players by uniform number 1..11
  const PlayerEstimate& teammate(int unum) const { return teammates_[unum - 1]; }
  const PlayerEstimate& opponent(int unum) const { return opponents_[unum - 1]; }

 private:
  using Vector4 = Eigen::Matrix<double, 4, 1>;
  using Matrix4 = Eigen::Matrix<double, 4, 4>;

  // The drive force (own frame, N) in force from `from` on.
  struct DriveChange {
    double from = 0;
    Eigen::Vector2d force = Eigen::Vector2d::Zero();
  };

  // A ball segment: weighted least squares of x = a + b g(t) per axis, g(t) = tau (1 - e^{-(t-t0)/tau}),
  // and in flight z + g k(t) = c + d h(t).
  struct BallTrack {
    int points = 0;
    bool flight = false;
    double t0 = 0;
    double tau = evaluator::model::kBallRollingTau;
    // sums of w, w g, w g^2, w x, w g x (x and y), and the vertical ones
    double sw = 0, swg = 0, swgg = 0;
    Eigen::Vector2d swx = Eigen::Vector2d::Zero(), swgx = Eigen::Vector2d::Zero();
    double swz = 0, swgz = 0;
    Eigen::Vector2d a = Eigen::Vector2d::Zero();  // position at t0
    Eigen::Vector2d b = Eigen::Vector2d::Zero();  // velocity at t0
    double c = 0, d = 0;                          // height and vertical velocity at t0
    Eigen::Vector2d guess = Eigen::Vector2d::Zero();  // velocity guessed at the start: a prior
    double vertical_guess = 0;
    double guess_weight = 0;                          // 1 / sigma^2 of that prior
    double last_t = 0;
    Eigen::Vector3d last_seen = Eigen::Vector3d::Zero();
    double last_weight = 0;
  };

  void localise(const Vision& vision);
  void predict_self(double to);
  void track_ball(const Vision& vision);
  void start_ball_segment(double t, const Eigen::Vector3d& seen, double weight, const Eigen::Vector2d& velocity,
                          double vertical_velocity, double velocity_sigma, bool flight);
  void add_ball_point(double t, const Eigen::Vector3d& seen, double weight);
  Eigen::Vector3d segment_position(const BallTrack& track, double t) const;
  void track_players(const Vision& vision);
  // drive force in force at time t
  Eigen::Vector2d drive_at(double t) const;
  // self state advanced from `from` to `to` under the drive schedule
  Vector4 advance(const Vector4& state, double from, double to) const;

  GameState game_;
  evaluator::model::Rolling rolling_;
  bool localised_ = false;
  double vision_time_ = 0;
  Vector4 self_state_ = Vector4::Zero();  // px, py, vx, vy at vision_time_
  Matrix4 self_cov_ = Matrix4::Identity();
  double noise_variance_ = 1.0;           // estimated multiplier squared
  std::array<DriveChange, 8> drives_{};   // ring of the latest drive changes, oldest first
  int drive_count_ = 0;
  BallTrack ball_;
  // the latest two ball sightings relative to us, and their vision times (-1: none)
  Eigen::Vector3d ball_relative_ = Eigen::Vector3d::Zero();
  double ball_relative_at_ = -1;
  Eigen::Vector3d previous_ball_relative_ = Eigen::Vector3d::Zero();
  double previous_ball_relative_at_ = -1;
  std::array<PlayerEstimate, kMaxPlayersPerTeam> teammates_{};
  std::array<PlayerEstimate, kMaxPlayersPerTeam> opponents_{};
};

}  // namespace teamtune::agent
