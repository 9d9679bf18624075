// The physics interface: bodies, contacts and stepping. The only implementation
// (physics_ode.cpp) is the only file of teamtune that includes <ode/ode.h>.
//
// Body 0 is the ball; body 1 + i is player i (left team 0..n-1, right team n..2n-1).
// ODE keeps process-global state, so one match steps at a time per process
// (docs/DETERMINISM.md): parallel matches run in separate worker processes.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include "base/field_error.h"

#include "simcore/field.h"
#include "simcore/match_config.h"

namespace teamtune::simcore {

inline constexpr int kBallBody = 0;
inline constexpr int player_body(int player_index) { return 1 + player_index; }

// Everything of the physics that changes during a match, exactly as the engine holds it
// (raw doubles: orientation too, which the spheres' inertia tensors are computed from).
struct PhysicsState {
  struct Body {
    std::array<double, 3> position{};
    std::array<double, 4> quaternion{};
    std::array<double, 12> rotation{};  // the engine's 3 x 4 matrix, derived from the quaternion
    std::array<double, 3> velocity{};
    std::array<double, 3> angular_velocity{};
  };
  std::vector<Body> bodies;
  bool ball_held = false;
  // the bodies in the order the engine's collision space lists them: it decides the order
  // of the contacts, and so the bits of the solution
  std::vector<int> collision_order;
};

// The integration ran away: a body moves or spins faster than anything in a match can
// (a config whose drag or masses slipped past MatchConfig::check's limits). The match
// stops with this error instead of an assertion inside ODE.
class PhysicsDiverged : public base::Failure {
 public:
  using base::Failure::Failure;
};
// Beyond these a step is refused: a kicked ball flies at some 20 m/s and spins at some
// hundred rad/s, while a diverging integration grows by a constant factor per step and
// reaches ODE's overflow only hundreds of steps after passing them.
inline constexpr double kMaxBodySpeed = 1e4;  // m/s
inline constexpr double kMaxBodySpin = 1e5;   // rad/s

class Physics {
 public:
  // Builds the world: ground, walls, goals (side walls, crossbar, goal-box sensors), the
  // ball at rest on the centre spot and 2 * config.player.per_team players at rest in
  // a row 2 m outside the right side line (place them).
  // `engine_seed` seeds ODE's own generator (dRandSetSeed) for this match.
  Physics(const MatchConfig& config, const Field& field, std::uint64_t engine_seed);
  ~Physics();
  Physics(const Physics&) = delete;
  Physics& operator=(const Physics&) = delete;

  int body_count() const;
  Eigen::Vector3d position(int body) const;         // m, world frame
  Eigen::Vector3d velocity(int body) const;         // m/s
  Eigen::Vector3d angular_velocity(int body) const; // rad/s
  void set_position(int body, const Eigen::Vector3d& position);
  void set_velocity(int body, const Eigen::Vector3d& velocity, const Eigen::Vector3d& angular_velocity);
  // Forces and torques accumulate until the next step.
  void add_force(int body, const Eigen::Vector3d& force);    // N, at the centre of mass
  void add_torque(int body, const Eigen::Vector3d& torque);  // N m

  // A held ball is kinematic: fixed in place, players bounce off it (restarts).
  void set_ball_held(bool held);
  bool ball_held() const;

  // One step of dt seconds: drag, collisions, integration, the speed cap.
  // Returns a bit mask of the players (bit i = player i) whose sphere touched the ball.
  // @throws PhysicsDiverged when a body is faster than kMaxBodySpeed or kMaxBodySpin,
  // or not finite, before the step.
  std::uint32_t step(double dt);

  // Whether the ball touches the goal-box sensor behind the goal line of `side`'s goal.
  bool ball_in_goal(Side goal_of) const;

  // The state between two steps, and its restoration: stepping on from a restored state
  // gives bit for bit what stepping on from the saved one gave.
  PhysicsState save() const;
  void restore(const PhysicsState& state);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace teamtune::simcore
