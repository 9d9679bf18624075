#include "learning/approach_task.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>

#include "base/field_error.h"
#include "base/json_fields.h"
#include "base/text.h"

namespace teamtune::learning {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

Eigen::Vector2d unit(double radians) { return {std::cos(radians), std::sin(radians)}; }

// the vector v in the frame of a robot with this heading
Eigen::Vector2d to_robot_frame(const Eigen::Vector2d& v, double heading) {
  const double c = std::cos(heading);
  const double s = std::sin(heading);
  return {c * v.x() + s * v.y(), -s * v.x() + c * v.y()};
}

double angle_between(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  return std::atan2(from.x() * to.y() - from.y() * to.x(), from.dot(to));
}

}  // namespace

double wrap_angle(double radians) {
  double wrapped = std::remainder(radians, 2.0 * std::numbers::pi);
  if (wrapped <= -std::numbers::pi) wrapped += 2.0 * std::numbers::pi;
  return wrapped;
}

namespace {

template <class Fields, class Config>
void bind(Fields& f, Config& c) {
  f.field("robot_radius", c.robot_radius);
  f.field("wheel_base", c.wheel_base);
  f.field("max_wheel_speed", c.max_wheel_speed);
  f.field("ball_radius", c.ball_radius);
  f.field("ball_time_constant", c.ball_time_constant);
  f.field("kick_margin", c.kick_margin);
  f.field("kick_angle", c.kick_angle);
  f.field("target_tolerance", c.target_tolerance);
  f.field("physics_step", c.physics_step);
  f.field("decision_interval", c.decision_interval);
  f.field("time_limit", c.time_limit);
  f.field("failure_penalty", c.failure_penalty);
  f.field("ball_distance_min", c.ball_distance_min);
  f.field("ball_distance_max", c.ball_distance_max);
  f.field("ball_speed_max", c.ball_speed_max);
  f.field("target_distance", c.target_distance);
  f.field("region_radius", c.region_radius);
  f.section("noise", [&] {
    f.field("level", c.noise.level);
    f.field("position_sigma", c.noise.position_sigma);
    f.field("position_sigma_per_metre", c.noise.position_sigma_per_metre);
    f.field("velocity_sigma", c.noise.velocity_sigma);
    f.field("heading_sigma", c.noise.heading_sigma);
    f.field("wheel_sigma", c.noise.wheel_sigma);
  });
}

}  // namespace

void bind_fields(base::JsonReader& fields, ApproachTaskConfig& config) { bind(fields, config); }
void bind_fields(base::JsonWriter& fields, const ApproachTaskConfig& config) { bind(fields, config); }

ApproachTaskConfig ApproachTaskConfig::from_json(const nlohmann::json& document, const std::string& source) {
  ApproachTaskConfig config = base::read_document<ApproachTaskConfig>(document, source);
  config.check(source);
  return config;
}

nlohmann::json ApproachTaskConfig::to_json() const {
  return base::write_document(*this);
}

void ApproachTaskConfig::check(const std::string& source, std::string_view prefix) const {
  const auto fail = [&](std::string_view key, double value, std::string_view reason) {
    return base::field_error(source, std::string(prefix) + std::string(key), base::exact_text(value), reason);
  };
  // Upper bounds far beyond any robot, ball or noise of the task: past them the features
  // and their squares overflow, and the learner met NaN (heap corruption at noise 1e200).
  const auto at_most = [&](const char* key, double value, double most) {
    if (value > most) throw fail(key, value, "must be at most " + base::exact_text(most));
  };
  auto positive = [&](const char* key, double value, double most) {
    if (!(value > 0) || !std::isfinite(value)) throw fail(key, value, "must be positive");
    at_most(key, value, most);
  };
  auto non_negative = [&](const char* key, double value, double most) {
    if (!(value >= 0) || !std::isfinite(value)) throw fail(key, value, "must be >= 0");
    at_most(key, value, most);
  };
  positive("robot_radius", robot_radius, 10);
  positive("wheel_base", wheel_base, 10);
  positive("max_wheel_speed", max_wheel_speed, 100);
  positive("ball_radius", ball_radius, 10);
  positive("ball_time_constant", ball_time_constant, 1000);
  non_negative("kick_margin", kick_margin, 10);
  positive("kick_angle", kick_angle, std::numeric_limits<double>::max());
  positive("target_tolerance", target_tolerance, std::numeric_limits<double>::max());
  if (kick_angle > 180) throw fail("kick_angle", kick_angle, "must be <= 180 degrees");
  if (target_tolerance > 180) {
    throw fail("target_tolerance", target_tolerance, "must be <= 180 degrees");
  }
  positive("physics_step", physics_step, 1);
  if (physics_step < 1e-4) throw fail("physics_step", physics_step, "must be at least 0.0001");
  positive("decision_interval", decision_interval, 10);
  positive("time_limit", time_limit, 3600);
  non_negative("failure_penalty", failure_penalty, 1e6);
  const double steps = decision_interval / physics_step;
  if (std::abs(steps - std::round(steps)) > 1e-9 * steps) {
    throw fail("decision_interval", decision_interval, "must be a whole number of physics steps");
  }
  const double limit_steps = time_limit / physics_step;
  if (std::abs(limit_steps - std::round(limit_steps)) > 1e-9 * limit_steps) {
    throw fail("time_limit", time_limit, "must be a whole number of physics steps");
  }
  const double kick_distance = robot_radius + ball_radius + kick_margin;
  if (!(ball_distance_min > kick_distance)) {
    throw fail("ball_distance_min", ball_distance_min,
                      "must exceed robot_radius + ball_radius + kick_margin");
  }
  if (!(ball_distance_max >= ball_distance_min)) {
    throw fail("ball_distance_max", ball_distance_max, "must be >= ball_distance_min");
  }
  at_most("ball_distance_max", ball_distance_max, 1000);
  non_negative("ball_speed_max", ball_speed_max, 100);
  positive("target_distance", target_distance, 1000);
  if (!(region_radius > ball_distance_max)) {
    throw fail("region_radius", region_radius, "must exceed ball_distance_max");
  }
  at_most("region_radius", region_radius, 1000);
  non_negative("noise.level", noise.level, 100);
  non_negative("noise.position_sigma", noise.position_sigma, 10);
  non_negative("noise.position_sigma_per_metre", noise.position_sigma_per_metre, 10);
  non_negative("noise.velocity_sigma", noise.velocity_sigma, 100);
  non_negative("noise.heading_sigma", noise.heading_sigma, 360);
  non_negative("noise.wheel_sigma", noise.wheel_sigma, 10);
}

int ApproachTaskConfig::steps_per_decision() const {
  return static_cast<int>(std::lround(decision_interval / physics_step));
}

int ApproachTaskConfig::time_limit_steps() const {
  return static_cast<int>(std::lround(time_limit / physics_step));
}

KickGeometry kick_geometry(const Observation& observation, const ApproachTaskConfig& config) {
  KickGeometry geometry;
  const double distance = observation.ball.norm();
  geometry.gap = distance - config.robot_radius - config.ball_radius;
  geometry.ball_angle = std::atan2(observation.ball.y(), observation.ball.x());
  geometry.target_angle = angle_between(observation.ball, observation.target - observation.ball);
  return geometry;
}

Observation observe_exactly(const ApproachState& state) {
  Observation observation;
  observation.ball = to_robot_frame(state.ball_position - state.robot_position, state.robot_heading);
  observation.ball_velocity = to_robot_frame(state.ball_velocity, state.robot_heading);
  observation.target = to_robot_frame(state.target - state.robot_position, state.robot_heading);
  return observation;
}

bool kickable(const KickGeometry& geometry, const ApproachTaskConfig& config) {
  return geometry.gap >= 0 && geometry.gap < config.kick_margin && std::abs(geometry.ball_angle) < config.kick_angle * kDegree &&
         std::abs(geometry.target_angle) < config.target_tolerance * kDegree;
}

Observation predict_meeting(const Observation& observation, const ApproachTaskConfig& config, int iterations) {
  const double kick_distance = config.robot_radius + config.ball_radius + config.kick_margin;
  const double tau = config.ball_time_constant;
  Observation predicted = observation;
  for (int i = 0; i < iterations; ++i) {
    const double meeting_time = std::max(0.0, predicted.ball.norm() - kick_distance) / config.max_wheel_speed;
    const double decay = std::exp(-meeting_time / tau);
    predicted.ball = observation.ball + tau * (1.0 - decay) * observation.ball_velocity;
    predicted.ball_velocity = decay * observation.ball_velocity;
  }
  return predicted;
}

const char* outcome_name(Outcome outcome) {
  switch (outcome) {
    case Outcome::kRunning: return "running";
    case Outcome::kKicked: return "kicked";
    case Outcome::kTimeLimit: return "time_limit";
    case Outcome::kBallLeftRegion: return "ball_left_region";
  }
  return "unknown";
}

WheelSpeeds wheel_speeds(double action, double max_wheel_speed) {
  const double clipped = std::clamp(action, -1.0, 1.0);
  const double difference = 2.0 * max_wheel_speed * clipped;  // v_right - v_left
  if (difference >= 0) return {max_wheel_speed - difference, max_wheel_speed};
  return {max_wheel_speed, max_wheel_speed + difference};
}

ApproachState draw_start(const ApproachTaskConfig& config, base::Random& random) {
  ApproachState state;
  state.robot_heading = random.uniform(-std::numbers::pi, std::numbers::pi);
  const double distance = random.uniform(config.ball_distance_min, config.ball_distance_max);
  state.ball_position = distance * unit(random.uniform(-std::numbers::pi, std::numbers::pi));
  const double speed = random.uniform(0, config.ball_speed_max);
  state.ball_velocity = speed * unit(random.uniform(-std::numbers::pi, std::numbers::pi));
  state.target = state.ball_position + config.target_distance * unit(random.uniform(-std::numbers::pi, std::numbers::pi));
  return state;
}

ApproachEpisode::ApproachEpisode(const ApproachTaskConfig& config, const ApproachState& start,
                                 std::uint64_t noise_seed)
    : config_(config),
      state_(start),
      noise_(noise_seed),
      ball_decay_per_step_(std::exp(-config.physics_step / config.ball_time_constant)),
      ball_travel_per_step_(config.ball_time_constant * (1.0 - ball_decay_per_step_)) {}

Observation ApproachEpisode::observe() {
  const NoiseConfig& noise = config_.noise;
  if (noise.level == 0) return observe_exactly(state_);
  // the robot's belief: its heading off by a small angle, the ball's position and velocity
  // off by errors that grow with distance (a vision model's) and the target exact
  ApproachState believed = state_;
  believed.robot_heading += noise_.normal(0, noise.level * noise.heading_sigma * kDegree);
  const double distance = (state_.ball_position - state_.robot_position).norm();
  const double position_sigma =
      noise.level * (noise.position_sigma + noise.position_sigma_per_metre * distance);
  believed.ball_position += Eigen::Vector2d(noise_.normal(0, position_sigma), noise_.normal(0, position_sigma));
  const double velocity_sigma = noise.level * noise.velocity_sigma;
  believed.ball_velocity += Eigen::Vector2d(noise_.normal(0, velocity_sigma), noise_.normal(0, velocity_sigma));
  return observe_exactly(believed);
}

StepResult ApproachEpisode::step(double action) {
  StepResult result;
  if (finished()) {
    result.outcome = outcome_;
    return result;
  }
  WheelSpeeds wheels = wheel_speeds(action, config_.max_wheel_speed);
  if (config_.noise.level > 0) {
    const double sigma = config_.noise.level * config_.noise.wheel_sigma;
    wheels.left *= noise_.normal(1, sigma);
    wheels.right *= noise_.normal(1, sigma);
  }
  const int first_step = state_.step;
  const double region_squared = config_.region_radius * config_.region_radius;
  for (int s = 0; s < config_.steps_per_decision(); ++s) {
    advance_one_physics_step(wheels);
    if (kickable(kick_geometry(observe_exactly(state_), config_), config_)) {
      outcome_ = Outcome::kKicked;
    } else if (state_.ball_position.squaredNorm() > region_squared) {
      outcome_ = Outcome::kBallLeftRegion;
    } else if (state_.step >= config_.time_limit_steps()) {
      outcome_ = Outcome::kTimeLimit;
    }
    if (finished()) break;
  }
  result.seconds = (state_.step - first_step) * config_.physics_step;
  result.reward = -result.seconds;
  if (outcome_ == Outcome::kTimeLimit || outcome_ == Outcome::kBallLeftRegion) result.reward -= config_.failure_penalty;
  result.outcome = outcome_;
  return result;
}

double ApproachEpisode::seconds() const { return state_.step * config_.physics_step; }

double ApproachEpisode::kick_direction() const {
  const Eigen::Vector2d to_ball = state_.ball_position - state_.robot_position;
  return std::atan2(to_ball.y(), to_ball.x());
}

void ApproachEpisode::record_into(std::vector<ApproachState>* trajectory) {
  trajectory_ = trajectory;
  if (trajectory_ != nullptr) trajectory_->push_back(state_);
}

void ApproachEpisode::advance_one_physics_step(const WheelSpeeds& wheels) {
  const double h = config_.physics_step;
  // differential drive, exact for wheel speeds held over the step: an arc (or a line)
  const double speed = 0.5 * (wheels.left + wheels.right);
  const double turn_rate = (wheels.right - wheels.left) / config_.wheel_base;
  const double heading = state_.robot_heading;
  if (std::abs(turn_rate) < 1e-12) {
    state_.robot_position += speed * h * unit(heading);
  } else {
    const double next_heading = heading + turn_rate * h;
    const double radius = speed / turn_rate;
    state_.robot_position += Eigen::Vector2d(radius * (std::sin(next_heading) - std::sin(heading)),
                                             -radius * (std::cos(next_heading) - std::cos(heading)));
    state_.robot_heading = wrap_angle(next_heading);
  }
  // a rolling ball under linear drag: v(t) = v0 exp(-t / tau), exact per step
  state_.ball_position += ball_travel_per_step_ * state_.ball_velocity;
  state_.ball_velocity *= ball_decay_per_step_;
  ++state_.step;
  if (trajectory_ != nullptr) trajectory_->push_back(state_);
}

}  // namespace teamtune::learning
