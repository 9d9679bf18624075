// What an agent sends back: the technical layer's output (docs/SIMULATOR.md,
// "Effectors").
// Commands take effect 0.1 s (the action latency) after they are sent.
#pragma once

#include <Eigen/Core>

namespace teamtune::agent {

struct KickCommand {
  double vertical_angle = 0;  // deg, clamped to [0, 50]
  double power = 100;         // clamped to [1, 100]; force 0.7 * power N for 0.1 s
};

// One cycle's commands. A drive stays in force until the next drive arrives.
struct Commands {
  bool has_drive = false;
  Eigen::Vector3d drive = Eigen::Vector3d::Zero();  // clipped to length 100; x 4.2 N
  bool has_kick = false;
  KickCommand kick;
  bool has_beam = false;
  Eigen::Vector2d beam = Eigen::Vector2d::Zero();  // m, own frame, own half, before kick-off only

  void set_drive(const Eigen::Vector3d& d) { has_drive = true; drive = d; }
  void set_kick(double vertical_angle, double power) {
    has_kick = true;
    kick = {vertical_angle, power};
  }
  void set_beam(const Eigen::Vector2d& b) { has_beam = true; beam = b; }
};

}  // namespace teamtune::agent
