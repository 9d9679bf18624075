// MatchConfig: every figure of a match, immutable once loaded (docs/SIMULATOR.md).
//
// The defaults are those of the 2004-2005 RoboCup 3D server (docs/SIMULATOR.md). A JSON
// file may override any of them; keys mirror the member names below, nested by
// section, e.g. {"ball": {"mass": 0.42}, "referee": {"half_seconds": 60}}.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>

#include "pitch/field_geometry.h"

namespace teamtune::base {
class JsonReader;
class JsonWriter;
}  // namespace teamtune::base

namespace teamtune::simcore {

struct FieldConfig {
  double length = pitch::kStandardField.length;  // m, goal line to goal line
  double width = pitch::kStandardField.width;    // m, side line to side line
  bool random_size = false;     // draw length floor(U(100,110.9)) and width floor(U(64,75.9)) per seed
  double border = 5;            // m, walls this far outside the lines
  double goal_width = pitch::kStandardField.goal_width;  // m
  double goal_depth = 2.0;      // m
  double goal_height = 0.5;     // m (2004-2005; FIFA is 2.44)
  double line_width = 0.08;     // m, thickness of goal side walls and crossbar
  double penalty_area_depth = pitch::kStandardField.penalty_area_depth;  // m from the goal line
  double penalty_area_width = pitch::kStandardField.penalty_area_width;  // m
  double height = 40;           // m, the field box that decides whether the ball is in play
};

// The range of ball.random_mass, kg.
inline constexpr double kLightestRandomBall = 0.41;
inline constexpr double kHeaviestRandomBall = 0.45;

struct BallConfig {
  double radius = pitch::kStandardField.ball_radius;  // m
  double mass = 0.43;           // kg
  // draw U(kLightestRandomBall, kHeaviestRandomBall) kg per seed, as the server did per run
  bool random_mass = false;
  double drag = 0.3;            // N per m/s, linear drag force -drag * v
  double angular_drag = 0.0;    // N m per rad/s
};

struct PlayerConfig {
  int per_team = 11;            // 1..11; uniform number 1 is the goalie
  double radius = pitch::kStandardField.player_radius;  // m
  double mass = 75;             // kg
  double drag = 12;             // N per m/s
  double angular_drag = 12;     // N m per rad/s
  double max_speed = 10;        // m/s, velocity cap
  double battery = 100;         // % at kick-off
  double consumption = 432000;  // battery drop per step = |F| / consumption
};

struct ContactConfig {
  double bounce = 0.8;          // restitution
  double bounce_velocity = 2.0; // m/s, minimum incoming speed for a bounce
};

struct DriveConfig {
  double max_power = 100;       // the drive vector is clipped to this length
  double force_factor = 4.2;    // N per unit of drive
  double sigma = 0.005;         // each component x N(1, sigma)
  double ground_tolerance = 0.001;  // m, drive works while centre height <= radius + this
};

struct KickConfig {
  double margin = 0.07;         // m, kickable when centre distance <= radii + margin
  double force_factor = 0.7;    // N per unit of power
  double torque_factor = 0.1;
  int steps = 10;               // the force acts for this many steps; no re-kick meanwhile
  double min_power = 1;
  double max_power = 100;
  double power_sigma = 0.4;     // power + N(0, power_sigma)
  double min_angle = 0;         // deg, vertical angle range
  double max_angle = 50;        // deg
  double angle_sigma_edge = 0.9;    // deg, vertical angle noise at the ends of the range
  double angle_sigma_middle = 4.5;  // deg, ... rising linearly to this in the middle
  double direction_sigma = 0.02;    // rad, horizontal direction noise
  double height_tolerance = 0.01;   // m, kicks work while centre height <= radius + this
};

struct VisionConfig {
  double interval = 0.2;        // s between two percepts of one agent; agents staggered
  double sense_latency = 0.1;   // s from taking a percept to delivering it
  double action_latency = 0.1;  // s from a command to its effect
  double distance_sigma = 0.0965;   // distance noise N(0, distance_sigma) * d / 100
  double theta_sigma = 0.148;       // deg, horizontal angle noise
  double phi_sigma = 0.1225;        // deg, elevation noise
  double calibration = 0.005;       // m, fixed per-agent error U(+-calibration) per axis
  double noise = 1.0;               // multiplier of all vision noise: 0 exact, 1 default, 10 harsh
  double min_distance = 0.1;        // m, closer objects are not reported
  int agent_state_every = 10;       // the AgentState percept comes with every n-th vision percept
};

struct RefereeConfig {
  double half_seconds = 300;        // s of game time per half; 2 halves
  double wait_before_kick_off = 2;  // s in BeforeKickOff (beaming allowed), not game time
  double goal_pause = 3;            // s after a goal before the kick-off
  double restart_pause = 1;         // s a kick-in, corner or goal kick waits before play
  double drop_ball_time = 30;       // s a restart may stay untouched before a drop ball
  double free_kick_distance = pitch::kStandardField.free_kick_distance;  // m, opponents are cleared from this radius
  double clear_margin = 0.5;        // m beyond the radius where cleared players are put
};

struct PhysicsConfig {
  double step = 0.01;           // s, fixed simulation step
  double gravity = 9.81;        // m/s^2
};

struct MatchConfig {
  FieldConfig field;
  BallConfig ball;
  PlayerConfig player;
  ContactConfig contact;
  DriveConfig drive;
  KickConfig kick;
  VisionConfig vision;
  RefereeConfig referee;
  PhysicsConfig physics;

  // Reads a JSON override document; `source` names it in errors (e.g. the file path).
  // Unknown keys, wrong types and out-of-range values throw std::invalid_argument
  // "<source>: <key> = <value>: <reason>".
  static MatchConfig from_json(const nlohmann::json& overrides, const std::string& source);
  static MatchConfig from_file(const std::string& path);
  nlohmann::json to_json() const;
  // Checks the invariants between fields (e.g. timing is a whole number of steps, drag
  // the integration can follow: docs/FILE-FORMATS.md, "Limits of the physics");
  // `prefix` goes before the keys in messages (e.g. "match_config." in a run config).
  void check(const std::string& source, std::string_view prefix = "") const;
};

// The config's members for base/json_fields.h: one list reads and writes it, also where
// the config is part of another document (a run config, a worker request).
void bind_fields(base::JsonReader& fields, MatchConfig& config);
void bind_fields(base::JsonWriter& fields, const MatchConfig& config);

// A duration in whole simulation steps; the config guarantees exactness.
int steps_of(double seconds, const PhysicsConfig& physics);

}  // namespace teamtune::simcore
