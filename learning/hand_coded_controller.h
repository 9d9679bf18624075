// The hand-coded baseline for the approach task: steer along a "move-to-pose" vector
// field (in the manner of the univector fields of two-wheeled soccer robots) towards the
// kick point behind the ball's predicted position, with the outer wheel at full speed.
//
// With c the kick point (robot centre on the line ball -> target, one kick distance
// behind the ball), u the desired kick direction and gamma the angle by which the robot
// is off the ray from c backwards along -u, the desired heading is
//   heading(u) + gamma + clamp(bend * gamma, +-90 deg):
// for bend = 1 and small gamma that is the circular arc through the robot that meets c
// tangentially to u; the clamp sends a robot in front of the ball around it sideways.
// The ball is predicted with the rolling model to the time the robot needs to reach it.
#pragma once

#include "learning/approach_task.h"

namespace teamtune::learning {

struct HandCodedConfig {
  double bend = 0.5;            // 1: circular arcs into the kick point; less is flatter
  double steering_gain = 8.0;   // rad/s of turning per rad of heading error
  double kick_point_margin = 0.3;  // of the kick margin: aim this far into the kickable band
  int prediction_iterations = 2;   // fixed-point iterations of the ball's meeting time
};

// The action in [-1, 1] for an observation.
double hand_coded_action(const Observation& observation, const ApproachTaskConfig& task,
                         const HandCodedConfig& config = {});

}  // namespace teamtune::learning
