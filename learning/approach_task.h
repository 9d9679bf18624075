// The approach task of the Mainz Rolling Brains team description, RoboCup 2005, §4: a
// simulated two-wheeled robot intercepts a rolling ball so that it can kick it towards a
// target (docs/LEARNING.md).
//
// Like Flentge's own simulation, the model is kinematic: the wheel speeds take effect at
// once (no acceleration) and the robot and the ball pass through each other (no
// collisions). The figures come from the 2004-2005 RoboCup 3D server (docs/SIMULATOR.md):
// the ball's radius and rolling drag, the kick margin and the kick rule "the ball is
// kicked in the direction from the centre of the robot to the ball".
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "pitch/field_geometry.h"
#include "base/random.h"

namespace teamtune::base {
class JsonReader;
class JsonWriter;
}  // namespace teamtune::base

namespace teamtune::learning {

// Noise on what the controller sees and on what the wheels do, all scaled by `level`
// (0 exact). Level 1 stands for the errors of a 2005 agent's world model: a ball seen
// every 0.2 s with centimetre errors and a velocity estimated from two percepts.
struct NoiseConfig {
  double level = 0;                     // multiplier of every sigma below
  double position_sigma = 0.01;         // m, ball position error per axis ...
  double position_sigma_per_metre = 0.01;  // ... plus this much per metre of distance
  double velocity_sigma = 0.1;          // m/s, ball velocity error per axis
  double heading_sigma = 2.0;           // deg, error of the robot's own heading
  double wheel_sigma = 0.05;            // each wheel speed x N(1, wheel_sigma) per decision
};

struct ApproachTaskConfig {
  // robot: a two-wheeled robot of the sphere agent's size and speed
  double robot_radius = pitch::kStandardField.player_radius;  // m, the 2005 agent's radius
  double wheel_base = 0.44;             // m, distance between the wheels (on the rim)
  double max_wheel_speed = 1.6;         // m/s, ~ the sphere agent's top speed (1.616 m/s)
  // ball
  double ball_radius = pitch::kStandardField.ball_radius;  // m
  double ball_time_constant = 2.0;      // s, rolling speed decays as exp(-t / this)
  // kick condition
  double kick_margin = 0.07;            // m, largest gap between robot and ball surfaces
  double kick_angle = 22.5;             // deg, largest angle between heading and ball
  double target_tolerance = 15.0;       // deg, largest angle between kick and target direction
  // timing
  double physics_step = 0.01;           // s, the server's step; the kick rule is checked every step
  double decision_interval = 0.1;       // s, a new wheel command this often (whole physics steps)
  double time_limit = 10.0;             // s, an episode without a kick ends here
  double failure_penalty = 10.0;        // s, extra cost of an episode that ends without a kick
  // start distribution (robot at the origin, uniformly random heading)
  double ball_distance_min = 0.5;       // m, robot centre to ball centre
  double ball_distance_max = 3.0;       // m
  double ball_speed_max = 1.0;          // m/s, uniform speed in [0, this], uniform direction
  double target_distance = 10.0;        // m from the ball's start, uniform direction
  double region_radius = 6.0;           // m, the episode ends when the ball leaves this circle
  NoiseConfig noise;

  // Keys mirror the members (noise nested as "noise": {...}); a missing key keeps its
  // default. Unknown keys, wrong types and invalid values throw std::invalid_argument
  // "<source>: <key> = <value>: <reason>".
  static ApproachTaskConfig from_json(const nlohmann::json& document, const std::string& source);
  nlohmann::json to_json() const;
  // `prefix` goes before the keys in messages (e.g. "task." inside a policy file).
  void check(const std::string& source, std::string_view prefix = "") const;
  int steps_per_decision() const;
  int time_limit_steps() const;
};

// The config's members for base/json_fields.h: one list reads and writes it.
void bind_fields(base::JsonReader& fields, ApproachTaskConfig& config);
void bind_fields(base::JsonWriter& fields, const ApproachTaskConfig& config);

// The whole state of an episode, world frame.
struct ApproachState {
  Eigen::Vector2d robot_position{0, 0};  // m
  double robot_heading = 0;              // rad, counter-clockwise from +x
  Eigen::Vector2d ball_position{0, 0};   // m
  Eigen::Vector2d ball_velocity{0, 0};   // m/s
  Eigen::Vector2d target{0, 0};          // m
  int step = 0;                          // physics steps since the start
};

// What a controller sees, in the robot's frame (x ahead, y to the left), possibly noisy.
struct Observation {
  Eigen::Vector2d ball{0, 0};            // m, ball centre
  Eigen::Vector2d ball_velocity{0, 0};   // m/s
  Eigen::Vector2d target{0, 0};          // m
};

// The quantities of the kick condition (the 2005 team description, Fig. 2a).
struct KickGeometry {
  double gap = 0;          // m, d^B: distance between the robot's and the ball's surfaces
  double ball_angle = 0;   // rad, alpha^B: signed angle from the heading to the ball (left > 0)
  double target_angle = 0; // rad, a^T: signed angle from the kick direction (robot -> ball)
                           // to the desired kick direction (ball -> target)
};

KickGeometry kick_geometry(const Observation& observation, const ApproachTaskConfig& config);
// The exact observation of a state.
Observation observe_exactly(const ApproachState& state);
bool kickable(const KickGeometry& geometry, const ApproachTaskConfig& config);
// The observation with the ball moved along its rolling path to where the robot, driving
// straight at full speed, could meet it (`iterations` fixed-point steps of the meeting
// time t = max(0, distance - kick distance) / v_max), its velocity decayed to that time.
Observation predict_meeting(const Observation& observation, const ApproachTaskConfig& config, int iterations = 2);

enum class Outcome { kRunning, kKicked, kTimeLimit, kBallLeftRegion };
const char* outcome_name(Outcome outcome);

// The wheel speeds of an action: action = (v_right - v_left) / (2 v_max) in [-1, 1]; the
// outer wheel runs at v_max, the inner one at v_max (1 - 2 |action|). Positive turns left.
struct WheelSpeeds {
  double left = 0;   // m/s
  double right = 0;  // m/s
};
WheelSpeeds wheel_speeds(double action, double max_wheel_speed);

// A random start: robot at the origin with a uniform heading; ball, its velocity and the
// target as the config describes.
ApproachState draw_start(const ApproachTaskConfig& config, base::Random& random);

struct StepResult {
  double reward = 0;       // -(seconds elapsed), minus the failure penalty on a failure
  double seconds = 0;      // simulated seconds of this decision (shorter if the kick came early)
  Outcome outcome = Outcome::kRunning;
};

// One episode: the config is fixed, the state changes; observation and wheel noise come
// from the episode's own stream.
class ApproachEpisode {
 public:
  ApproachEpisode(const ApproachTaskConfig& config, const ApproachState& start, std::uint64_t noise_seed);

  // What the controller sees now (draws observation noise when the noise level is > 0).
  Observation observe();
  // Holds the wheel command of `action` (clipped to [-1, 1]) for one decision interval,
  // or until the kick condition holds, the ball leaves the region or time is up.
  StepResult step(double action);

  const ApproachState& state() const { return state_; }
  Outcome outcome() const { return outcome_; }
  bool finished() const { return outcome_ != Outcome::kRunning; }
  double seconds() const;
  // The kick direction (rad, world frame, robot centre -> ball) once kicked.
  double kick_direction() const;
  // Records the state after every physics step (and the start) into `trajectory`.
  void record_into(std::vector<ApproachState>* trajectory);

 private:
  void advance_one_physics_step(const WheelSpeeds& wheels);

  const ApproachTaskConfig& config_;
  ApproachState state_;
  base::Random noise_;
  Outcome outcome_ = Outcome::kRunning;
  std::vector<ApproachState>* trajectory_ = nullptr;
  double ball_decay_per_step_;    // exp(-h / tau)
  double ball_travel_per_step_;   // tau (1 - exp(-h / tau)): distance per step per m/s
};

// Angle in (-pi, pi].
double wrap_angle(double radians);

}  // namespace teamtune::learning
