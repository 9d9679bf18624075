// What the agent assumes about the simulation: the 2005 server's documented figures
// (docs/SIMULATOR.md), not values read from the simulator. If a match config changes them,
// the agent's predictions are off, as a real team's would be. At the end, the figures of
// our own skills (agent/skills.cpp) that the decision layer's prediction models: defined
// once here so that the prediction cannot drift from the skill.
#pragma once

#include <cmath>

namespace teamtune::evaluator::model {

inline constexpr double kPlayerMass = 75.0;          // kg
inline constexpr double kPlayerDrag = 12.0;          // N per m/s
inline constexpr double kPlayerAngularDrag = 12.0;   // N m per rad/s
inline constexpr double kForcePerDrive = 4.2;        // N per drive unit
inline constexpr double kMaxDrive = 100.0;           // drive vector length
inline constexpr double kMaxDriveForce = kForcePerDrive * kMaxDrive;  // N
inline constexpr double kBallMass = 0.43;            // kg
inline constexpr double kBallDrag = 0.3;             // N per m/s
inline constexpr double kGravity = 9.81;             // m/s^2
inline constexpr double kVisionInterval = 0.2;       // s between percepts
inline constexpr double kDistanceSigma = 0.0965;     // vision distance noise per 100 m
inline constexpr double kThetaSigma = 0.148;         // deg
inline constexpr double kPhiSigma = 0.1225;          // deg

// A sphere rolling without slip under linear and angular drag obeys
// 1.4 m dv/dt = F - R v with R = c + k / r^2: velocity relaxes to F / R with time
// constant tau = 1.4 m / R.
struct Rolling {
  double resistance;  // N per m/s
  double tau;         // s

  // velocity after `dt` under constant force `force` (per axis, any units of force)
  template <class V>
  V velocity_after(const V& v, const V& force, double dt) const {
    const double decay = std::exp(-dt / tau);
    return force / resistance + (v - force / resistance) * decay;
  }
  // displacement during `dt` under constant force
  template <class V>
  V displacement(const V& v, const V& force, double dt) const {
    const double decay = std::exp(-dt / tau);
    const V terminal = force / resistance;
    return terminal * dt + (v - terminal) * (tau * (1.0 - decay));
  }
  double terminal_speed() const { return kMaxDriveForce / resistance; }
};

inline Rolling player_rolling(double radius) {
  const double resistance = kPlayerDrag + kPlayerAngularDrag / (radius * radius);
  return {resistance, 1.4 * kPlayerMass / resistance};
}

// Where a full-power flat kick comes to rest (docs/SIMULATOR.md, the kick table): the
// longest pass or shot the decision layer plans.
inline constexpr double kMaxKickRest = 26.0;  // m

// Ball speed time constants: rolling (with the rolling inertia) and in flight.
inline constexpr double kBallRollingTau = 1.4 * kBallMass / kBallDrag;  // s
inline constexpr double kBallFlightTau = kBallMass / kBallDrag;         // s

// Centre distance (m) within which a player is at the ball, touching it: the interception
// skill plans to get there, and the decision layer's races to the ball and along its path
// count a player there from it. (A kick reaches a little further, by the kick margin.)
inline constexpr double ball_reach(double player_radius, double ball_radius) { return player_radius + ball_radius; }

// The pass skill kicks a pass `distance` m long to come to rest pass_rest(distance) m
// from the kick, so that it still rolls when it reaches its target. Not capped here: the
// skill's kick table stops at its farthest kick, the prediction at kMaxKickRest.
inline constexpr double kPassPace = 1.15;  // m of rest distance per m to the target
inline constexpr double kPassExtra = 2.0;  // m more
inline constexpr double pass_rest(double distance) { return kPassPace * distance + kPassExtra; }

}  // namespace teamtune::evaluator::model
