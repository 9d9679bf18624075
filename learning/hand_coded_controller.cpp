#include "learning/hand_coded_controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace teamtune::learning {

double hand_coded_action(const Observation& observation, const ApproachTaskConfig& task,
                         const HandCodedConfig& config) {
  const double kick_distance = task.robot_radius + task.ball_radius + config.kick_point_margin * task.kick_margin;
  // the ball where the robot can meet it (robot frame: the robot is at the origin)
  const Observation predicted = predict_meeting(observation, task, config.prediction_iterations);
  const Eigen::Vector2d& ball = predicted.ball;
  Eigen::Vector2d kick_direction = observation.target - ball;
  if (kick_direction.norm() < 1e-9) kick_direction = ball;
  kick_direction.normalize();
  const Eigen::Vector2d kick_point = ball - kick_distance * kick_direction;

  // gamma: how far the robot is off the ray behind the kick point
  const Eigen::Vector2d from_kick_point = -kick_point;
  const double behind = std::atan2(-kick_direction.y(), -kick_direction.x());
  const double gamma = wrap_angle(std::atan2(from_kick_point.y(), from_kick_point.x()) - behind);
  const double quarter = 0.5 * std::numbers::pi;
  const double desired =
      std::atan2(kick_direction.y(), kick_direction.x()) + gamma + std::clamp(config.bend * gamma, -quarter, quarter);

  const double heading_error = wrap_angle(desired);  // the robot's heading is 0 in its frame
  const double turn_rate = config.steering_gain * heading_error;
  return std::clamp(turn_rate * task.wheel_base / (2.0 * task.max_wheel_speed), -1.0, 1.0);
}

}  // namespace teamtune::learning
