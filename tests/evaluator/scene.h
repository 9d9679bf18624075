// Hand-built world situations for the decision layer's tests.
#pragma once

#include <random>

#include "evaluator/world_situation.h"

namespace teamtune::evaluator::test {

// Everybody known, on a grid far from the ball unless placed: ours on our half, theirs
// on theirs, the ball at the centre at rest.
inline WorldSituation empty_scene() {
  WorldSituation w;
  w.self = 2;
  for (int i = 0; i < kMaxPlayers; ++i) {
    w.ours[i] = {true, Eigen::Vector2d(-45.0 + 3.0 * i, -30.0)};
    w.theirs[i] = {true, Eigen::Vector2d(45.0 - 3.0 * i, 30.0)};
  }
  w.ours[0].position = w.field.own_goal() + Eigen::Vector2d(0.5, 0);
  w.theirs[0].position = w.field.opponent_goal() - Eigen::Vector2d(0.5, 0);
  return w;
}

// A random scene: players anywhere on the field, a ball anywhere with some velocity.
inline WorldSituation random_scene(std::mt19937_64& random) {
  std::uniform_real_distribution<double> x(-50, 50), y(-32, 32), v(-4, 4);
  WorldSituation w = empty_scene();
  for (int i = 0; i < kMaxPlayers; ++i) {
    w.ours[i].position = {x(random), y(random)};
    w.theirs[i].position = {x(random), y(random)};
  }
  w.ball = {x(random), y(random)};
  w.ball_velocity = {v(random), v(random)};
  w.self = 2 + static_cast<int>(random() % 10);
  return w;
}

}  // namespace teamtune::evaluator::test
