// The calibrated kick model: vertical angle and power -> where the ball comes to rest.
//
// The table is data (agent/data/kick_calibration.json), measured on the simulator by
//   teamtune skills --calibrate-kick agent/data/kick_calibration.json
// and compiled into the agent.
#pragma once

#include <string>
#include <vector>

namespace teamtune::agent {

struct KickChoice {
  double vertical_angle = 0;  // deg
  double power = 100;
  double rest_distance = 0;   // m the ball is expected to travel
};

class KickModel {
 public:
  // the table compiled into the binary
  static const KickModel& calibrated();
  // parses a calibration document; throws std::invalid_argument naming `source`
  static KickModel from_json_text(const std::string& text, const std::string& source);

  // distance to rest of a kick at a table angle (interpolated in power)
  double rest_distance(double vertical_angle, double power) const;
  // the flattest kick whose ball comes to rest `distance` metres away (at most the farthest kick)
  KickChoice for_distance(double distance) const;
  // the kick that goes farthest at the given angle
  KickChoice strongest(double vertical_angle) const;
  double max_distance() const;

  const std::vector<double>& angles() const { return angles_; }
  const std::vector<double>& powers() const { return powers_; }

 private:
  std::vector<double> angles_;                  // deg, ascending
  std::vector<double> powers_;                  // ascending
  std::vector<std::vector<double>> distances_;  // [angle][power], m
};

}  // namespace teamtune::agent
