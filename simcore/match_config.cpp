#include "simcore/match_config.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

namespace teamtune::simcore {
namespace {

using nlohmann::json;

std::string describe(const json& value) { return value.dump(); }

// Visits every field with its dotted key and allowed range. One list serves reading,
// writing and the unknown-key check, so they cannot disagree.
template <class Visitor, class Config>
void visit_fields(Visitor&& v, Config& c) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  v("field.length", c.field.length, 20.0, 300.0);
  v("field.width", c.field.width, 10.0, 200.0);
  v("field.random_size", c.field.random_size);
  v("field.border", c.field.border, 1.0, 50.0);
  v("field.goal_width", c.field.goal_width, 0.5, 20.0);
  v("field.goal_depth", c.field.goal_depth, 0.3, 10.0);
  v("field.goal_height", c.field.goal_height, 0.2, 5.0);
  v("field.line_width", c.field.line_width, 0.01, 1.0);
  v("field.penalty_area_depth", c.field.penalty_area_depth, 1.0, 50.0);
  v("field.penalty_area_width", c.field.penalty_area_width, 1.0, 150.0);
  v("field.height", c.field.height, 1.0, 1000.0);
  v("ball.radius", c.ball.radius, 0.01, 1.0);
  v("ball.mass", c.ball.mass, 0.01, 10.0);
  v("ball.random_mass", c.ball.random_mass);
  v("ball.drag", c.ball.drag, 0.0, 100.0);
  v("ball.angular_drag", c.ball.angular_drag, 0.0, 100.0);
  v("player.per_team", c.player.per_team, 1, 11);
  v("player.radius", c.player.radius, 0.05, 2.0);
  v("player.mass", c.player.mass, 1.0, 1000.0);
  v("player.drag", c.player.drag, 0.0, 1000.0);
  v("player.angular_drag", c.player.angular_drag, 0.0, 1000.0);
  v("player.max_speed", c.player.max_speed, 0.1, 100.0);
  v("player.battery", c.player.battery, 0.0, 100.0);
  v("player.consumption", c.player.consumption, 1.0, kInf);
  v("contact.bounce", c.contact.bounce, 0.0, 1.0);
  v("contact.bounce_velocity", c.contact.bounce_velocity, 0.0, 100.0);
  v("drive.max_power", c.drive.max_power, 0.0, 1000.0);
  v("drive.force_factor", c.drive.force_factor, 0.0, 100.0);
  v("drive.sigma", c.drive.sigma, 0.0, 1.0);
  v("drive.ground_tolerance", c.drive.ground_tolerance, 0.0, 1.0);
  v("kick.margin", c.kick.margin, 0.0, 2.0);
  v("kick.force_factor", c.kick.force_factor, 0.0, 100.0);
  v("kick.torque_factor", c.kick.torque_factor, 0.0, 10.0);
  v("kick.steps", c.kick.steps, 1, 1000);
  v("kick.min_power", c.kick.min_power, 0.0, 1000.0);
  v("kick.max_power", c.kick.max_power, 0.0, 1000.0);
  v("kick.power_sigma", c.kick.power_sigma, 0.0, 100.0);
  v("kick.min_angle", c.kick.min_angle, 0.0, 90.0);
  v("kick.max_angle", c.kick.max_angle, 0.0, 90.0);
  v("kick.angle_sigma_edge", c.kick.angle_sigma_edge, 0.0, 90.0);
  v("kick.angle_sigma_middle", c.kick.angle_sigma_middle, 0.0, 90.0);
  v("kick.direction_sigma", c.kick.direction_sigma, 0.0, 3.2);
  v("kick.height_tolerance", c.kick.height_tolerance, 0.0, 1.0);
  v("vision.interval", c.vision.interval, 0.01, 10.0);
  v("vision.sense_latency", c.vision.sense_latency, 0.0, 10.0);
  v("vision.action_latency", c.vision.action_latency, 0.0, 10.0);
  v("vision.distance_sigma", c.vision.distance_sigma, 0.0, 100.0);
  v("vision.theta_sigma", c.vision.theta_sigma, 0.0, 90.0);
  v("vision.phi_sigma", c.vision.phi_sigma, 0.0, 90.0);
  v("vision.calibration", c.vision.calibration, 0.0, 1.0);
  v("vision.noise", c.vision.noise, 0.0, 100.0);
  v("vision.min_distance", c.vision.min_distance, 0.0, 10.0);
  v("vision.agent_state_every", c.vision.agent_state_every, 1, 1000);
  v("referee.half_seconds", c.referee.half_seconds, 0.01, 86400.0);
  v("referee.wait_before_kick_off", c.referee.wait_before_kick_off, 0.0, 600.0);
  v("referee.goal_pause", c.referee.goal_pause, 0.0, 600.0);
  v("referee.restart_pause", c.referee.restart_pause, 0.0, 600.0);
  v("referee.drop_ball_time", c.referee.drop_ball_time, 0.01, 86400.0);
  v("referee.free_kick_distance", c.referee.free_kick_distance, 0.0, 100.0);
  v("referee.clear_margin", c.referee.clear_margin, 0.0, 10.0);
  v("physics.step", c.physics.step, 0.0001, 0.1);
  v("physics.gravity", c.physics.gravity, 0.0, 100.0);
}

const json* find_path(const json& root, const std::string& dotted) {
  const json* node = &root;
  std::stringstream parts(dotted);
  std::string part;
  while (std::getline(parts, part, '.')) {
    if (!node->is_object()) return nullptr;
    auto it = node->find(part);
    if (it == node->end()) return nullptr;
    node = &*it;
  }
  return node;
}

[[noreturn]] void fail(const std::string& source, const std::string& key, const std::string& value,
                       const std::string& reason) {
  throw std::invalid_argument(source + ": " + key + " = " + value + ": " + reason);
}

struct Reader {
  const json& root;
  const std::string& source;

  template <class T>
  void operator()(const std::string& key, T& field, T lo, T hi) {
    const json* value = find_path(root, key);
    if (value == nullptr) return;
    if constexpr (std::is_same_v<T, int>) {
      if (!value->is_number_integer()) fail(source, key, describe(*value), "must be an integer");
      const auto number = value->get<long long>();
      if (number < lo || number > hi) {
        fail(source, key, describe(*value), "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      }
      field = static_cast<int>(number);
    } else {
      if (!value->is_number()) fail(source, key, describe(*value), "must be a number");
      const double number = value->get<double>();
      if (!std::isfinite(number) || number < lo || number > hi) {
        std::ostringstream range;
        range << "must be in [" << lo << ", " << hi << "]";
        fail(source, key, describe(*value), range.str());
      }
      field = number;
    }
  }
  void operator()(const std::string& key, bool& field) {
    const json* value = find_path(root, key);
    if (value == nullptr) return;
    if (!value->is_boolean()) fail(source, key, describe(*value), "must be true or false");
    field = value->get<bool>();
  }
};

struct Writer {
  json& root;
  template <class T>
  void operator()(const std::string& key, const T& field, T, T) {
    root[pointer_of(key)] = field;
  }
  void operator()(const std::string& key, const bool& field) { root[pointer_of(key)] = field; }
  // "field.length" -> /field/length
  static json::json_pointer pointer_of(const std::string& key) {
    std::string pointer(1, '/');
    pointer.append(key);
    for (char& c : pointer) {
      if (c == '.') c = '/';
    }
    return json::json_pointer(pointer);
  }
};

struct KeyCollector {
  std::set<std::string> keys;
  template <class T>
  void operator()(const std::string& key, const T&, T, T) { keys.insert(key); }
  void operator()(const std::string& key, const bool&) { keys.insert(key); }
};

void check_known_keys(const json& node, const std::string& prefix, const std::set<std::string>& known,
                      const std::string& source) {
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (known.count(key) != 0) continue;
    bool is_section = false;
    for (const std::string& k : known) {
      if (k.rfind(key + ".", 0) == 0) {
        is_section = true;
        break;
      }
    }
    if (!is_section) fail(source, key, describe(it.value()), "unknown key");
    if (!it.value().is_object()) fail(source, key, describe(it.value()), "must be an object (a section)");
    check_known_keys(it.value(), key, known, source);
  }
}

}  // namespace

int steps_of(double seconds, const PhysicsConfig& physics) {
  return static_cast<int>(std::lround(seconds / physics.step));
}

MatchConfig MatchConfig::from_json(const json& overrides, const std::string& source) {
  if (!overrides.is_object()) fail(source, "(document)", describe(overrides).substr(0, 40), "must be a JSON object");
  MatchConfig config;
  KeyCollector collector;
  visit_fields(collector, config);
  check_known_keys(overrides, "", collector.keys, source);
  Reader reader{overrides, source};
  visit_fields(reader, config);
  config.validate(source);
  return config;
}

MatchConfig MatchConfig::from_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open the match config file");
  json document;
  try {
    document = json::parse(in);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(path + ": not valid JSON (byte " + std::to_string(e.byte) + ")");
  }
  return from_json(document, path);
}

json MatchConfig::to_json() const {
  json root = json::object();
  Writer writer{root};
  visit_fields(writer, *this);
  return root;
}

void MatchConfig::validate(const std::string& source) const {
  auto whole_steps = [&](const std::string& key, double seconds) {
    const double steps = seconds / physics.step;
    if (std::abs(steps - std::round(steps)) > 1e-9 * std::max(1.0, steps)) {
      std::ostringstream value;
      value << seconds;
      fail(source, key, value.str(), "must be a whole number of physics.step");
    }
  };
  whole_steps("vision.interval", vision.interval);
  whole_steps("vision.sense_latency", vision.sense_latency);
  whole_steps("vision.action_latency", vision.action_latency);
  whole_steps("referee.half_seconds", referee.half_seconds);
  whole_steps("referee.wait_before_kick_off", referee.wait_before_kick_off);
  whole_steps("referee.goal_pause", referee.goal_pause);
  whole_steps("referee.restart_pause", referee.restart_pause);
  whole_steps("referee.drop_ball_time", referee.drop_ball_time);
  if (kick.min_power > kick.max_power) {
    fail(source, "kick.min_power", std::to_string(kick.min_power), "must not exceed kick.max_power");
  }
  if (kick.min_angle > kick.max_angle) {
    fail(source, "kick.min_angle", std::to_string(kick.min_angle), "must not exceed kick.max_angle");
  }
  if (field.goal_width >= field.width) {
    fail(source, "field.goal_width", std::to_string(field.goal_width), "must be less than field.width");
  }
  if (field.penalty_area_depth >= field.length / 2) {
    fail(source, "field.penalty_area_depth", std::to_string(field.penalty_area_depth),
         "must be less than half of field.length");
  }
}

}  // namespace teamtune::simcore
