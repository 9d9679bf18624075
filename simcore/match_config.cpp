#include "simcore/match_config.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "base/field_error.h"
#include "base/files.h"
#include "base/json_fields.h"
#include "base/text.h"

namespace teamtune::simcore {
namespace {

using nlohmann::json;

// Every field with its key and allowed range, by section. One list serves reading,
// writing and the unknown-key check (base/json_fields.h), so they cannot disagree.
template <class Fields, class Config>
void bind(Fields& f, Config& c) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  f.section("field", [&] {
    f.field("length", c.field.length, base::Bounds{20.0, 300.0});
    f.field("width", c.field.width, base::Bounds{10.0, 200.0});
    f.field("random_size", c.field.random_size);
    f.field("border", c.field.border, base::Bounds{1.0, 50.0});
    f.field("goal_width", c.field.goal_width, base::Bounds{0.5, 20.0});
    f.field("goal_depth", c.field.goal_depth, base::Bounds{0.3, 10.0});
    f.field("goal_height", c.field.goal_height, base::Bounds{0.2, 5.0});
    f.field("line_width", c.field.line_width, base::Bounds{0.01, 1.0});
    f.field("penalty_area_depth", c.field.penalty_area_depth, base::Bounds{1.0, 50.0});
    f.field("penalty_area_width", c.field.penalty_area_width, base::Bounds{1.0, 150.0});
    f.field("height", c.field.height, base::Bounds{1.0, 1000.0});
  });
  f.section("ball", [&] {
    f.field("radius", c.ball.radius, base::Bounds{0.01, 1.0});
    f.field("mass", c.ball.mass, base::Bounds{0.01, 10.0});
    f.field("random_mass", c.ball.random_mass);
    f.field("drag", c.ball.drag, base::Bounds{0.0, 100.0});
    f.field("angular_drag", c.ball.angular_drag, base::Bounds{0.0, 100.0});
  });
  f.section("player", [&] {
    f.field("per_team", c.player.per_team, base::Bounds{1, 11});
    f.field("radius", c.player.radius, base::Bounds{0.05, 2.0});
    f.field("mass", c.player.mass, base::Bounds{1.0, 1000.0});
    f.field("drag", c.player.drag, base::Bounds{0.0, 1000.0});
    f.field("angular_drag", c.player.angular_drag, base::Bounds{0.0, 1000.0});
    f.field("max_speed", c.player.max_speed, base::Bounds{0.1, 100.0});
    f.field("battery", c.player.battery, base::Bounds{0.0, 100.0});
    f.field("consumption", c.player.consumption, base::Bounds{1.0, kInf});
  });
  f.section("contact", [&] {
    f.field("bounce", c.contact.bounce, base::Bounds{0.0, 1.0});
    f.field("bounce_velocity", c.contact.bounce_velocity, base::Bounds{0.0, 100.0});
  });
  f.section("drive", [&] {
    f.field("max_power", c.drive.max_power, base::Bounds{0.0, 1000.0});
    f.field("force_factor", c.drive.force_factor, base::Bounds{0.0, 100.0});
    f.field("sigma", c.drive.sigma, base::Bounds{0.0, 1.0});
    f.field("ground_tolerance", c.drive.ground_tolerance, base::Bounds{0.0, 1.0});
  });
  f.section("kick", [&] {
    f.field("margin", c.kick.margin, base::Bounds{0.0, 2.0});
    f.field("force_factor", c.kick.force_factor, base::Bounds{0.0, 100.0});
    f.field("torque_factor", c.kick.torque_factor, base::Bounds{0.0, 10.0});
    f.field("steps", c.kick.steps, base::Bounds{1, 1000});
    f.field("min_power", c.kick.min_power, base::Bounds{0.0, 1000.0});
    f.field("max_power", c.kick.max_power, base::Bounds{0.0, 1000.0});
    f.field("power_sigma", c.kick.power_sigma, base::Bounds{0.0, 100.0});
    f.field("min_angle", c.kick.min_angle, base::Bounds{0.0, 90.0});
    f.field("max_angle", c.kick.max_angle, base::Bounds{0.0, 90.0});
    f.field("angle_sigma_edge", c.kick.angle_sigma_edge, base::Bounds{0.0, 90.0});
    f.field("angle_sigma_middle", c.kick.angle_sigma_middle, base::Bounds{0.0, 90.0});
    f.field("direction_sigma", c.kick.direction_sigma, base::Bounds{0.0, 3.2});
    f.field("height_tolerance", c.kick.height_tolerance, base::Bounds{0.0, 1.0});
  });
  f.section("vision", [&] {
    f.field("interval", c.vision.interval, base::Bounds{0.01, 10.0});
    f.field("sense_latency", c.vision.sense_latency, base::Bounds{0.0, 10.0});
    f.field("action_latency", c.vision.action_latency, base::Bounds{0.0, 10.0});
    f.field("distance_sigma", c.vision.distance_sigma, base::Bounds{0.0, 100.0});
    f.field("theta_sigma", c.vision.theta_sigma, base::Bounds{0.0, 90.0});
    f.field("phi_sigma", c.vision.phi_sigma, base::Bounds{0.0, 90.0});
    f.field("calibration", c.vision.calibration, base::Bounds{0.0, 1.0});
    f.field("noise", c.vision.noise, base::Bounds{0.0, 100.0});
    f.field("min_distance", c.vision.min_distance, base::Bounds{0.0, 10.0});
    f.field("agent_state_every", c.vision.agent_state_every, base::Bounds{1, 1000});
  });
  f.section("referee", [&] {
    f.field("half_seconds", c.referee.half_seconds, base::Bounds{0.01, 86400.0});
    f.field("wait_before_kick_off", c.referee.wait_before_kick_off, base::Bounds{0.0, 600.0});
    f.field("goal_pause", c.referee.goal_pause, base::Bounds{0.0, 600.0});
    f.field("restart_pause", c.referee.restart_pause, base::Bounds{0.0, 600.0});
    f.field("drop_ball_time", c.referee.drop_ball_time, base::Bounds{0.01, 86400.0});
    f.field("free_kick_distance", c.referee.free_kick_distance, base::Bounds{0.0, 100.0});
    f.field("clear_margin", c.referee.clear_margin, base::Bounds{0.0, 10.0});
  });
  f.section("physics", [&] {
    f.field("step", c.physics.step, base::Bounds{0.0001, 0.1});
    f.field("gravity", c.physics.gravity, base::Bounds{0.0, 100.0});
  });
}

// A sphere's drag, and how its mass is named in messages.
struct SphereDrag {
  std::string key;  // "ball", "player" (with the caller's prefix)
  double drag = 0;
  double angular_drag = 0;
  double mass = 0;
  double radius = 0;
  std::string mass_named;
};

// `limit` to four significant digits, rounded down, so that the value named is within it.
std::string limit_text(double limit) {
  const int digits = std::max(0, 3 - static_cast<int>(std::floor(std::log10(limit))));
  const double scale = std::pow(10.0, digits);
  std::string text = base::fixed_text(std::floor(limit * scale) / scale, digits);
  if (digits > 0) text.erase(text.find_last_not_of('0') + 1);
  if (text.back() == '.') text.pop_back();
  return text;
}

// Drag is an explicit force, -c v (torque -k w), applied before each step: the step
// changes v by -c dt / m times v. Beyond 1 that reverses the motion within one step,
// and beyond 2 it grows every step until ODE aborts, so the limit is 1.
void check_drag(const SphereDrag& sphere, double step, const std::string& source) {
  const std::string step_named = "physics.step " + base::exact_text(step) + " s";
  if (sphere.drag * step > sphere.mass) {
    throw base::field_error(source, sphere.key + ".drag", base::exact_text(sphere.drag),
                            "must be at most " + limit_text(sphere.mass / step) + " with " + sphere.mass_named +
                                " and " + step_named +
                                " (mass / step): stronger drag reverses the motion within one step and the "
                                "integration diverges");
  }
  const double inertia = 0.4 * sphere.mass * sphere.radius * sphere.radius;  // a solid sphere's
  if (sphere.angular_drag * step > inertia) {
    throw base::field_error(source, sphere.key + ".angular_drag", base::exact_text(sphere.angular_drag),
                            "must be at most " + limit_text(inertia / step) + " with " + sphere.mass_named + ", " +
                                sphere.key + ".radius " + base::exact_text(sphere.radius) + " m and " + step_named +
                                " (0.4 mass radius^2 / step): stronger drag reverses the spin within one step and "
                                "the integration diverges");
  }
}

}  // namespace

void bind_fields(base::JsonReader& fields, MatchConfig& config) { bind(fields, config); }
void bind_fields(base::JsonWriter& fields, const MatchConfig& config) { bind(fields, config); }

int steps_of(double seconds, const PhysicsConfig& physics) {
  return static_cast<int>(std::lround(seconds / physics.step));
}

MatchConfig MatchConfig::from_json(const json& overrides, const std::string& source) {
  MatchConfig config = base::read_document<MatchConfig>(overrides, source);
  config.check(source);
  return config;
}

MatchConfig MatchConfig::from_file(const std::string& path) {
  return from_json(base::read_json_file(path, "the match config file"), path);
}

json MatchConfig::to_json() const {
  return base::write_document(*this);
}

void MatchConfig::check(const std::string& source, std::string_view prefix) const {
  const auto fail = [&](std::string_view key, double value, std::string_view reason) {
    return base::field_error(source, std::string(prefix) + std::string(key), base::exact_text(value), reason);
  };
  auto whole_steps = [&](const std::string& key, double seconds) {
    const double steps = seconds / physics.step;
    if (std::abs(steps - std::round(steps)) > 1e-9 * std::max(1.0, steps)) {
      throw fail(key, seconds, "must be a whole number of physics.step");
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
    throw fail("kick.min_power", kick.min_power, "must not exceed kick.max_power");
  }
  if (kick.min_angle > kick.max_angle) {
    throw fail("kick.min_angle", kick.min_angle, "must not exceed kick.max_angle");
  }
  if (field.goal_width >= field.width) {
    throw fail("field.goal_width", field.goal_width, "must be less than field.width");
  }
  if (field.penalty_area_depth >= field.length / 2) {
    throw fail("field.penalty_area_depth", field.penalty_area_depth, "must be less than half of field.length");
  }
  const std::string key_prefix(prefix);
  if (ball.random_mass) {
    check_drag({key_prefix + "ball", ball.drag, ball.angular_drag, kLightestRandomBall, ball.radius,
                "the lightest ball of ball.random_mass, " + base::exact_text(kLightestRandomBall) + " kg"},
               physics.step, source);
  } else {
    check_drag({key_prefix + "ball", ball.drag, ball.angular_drag, ball.mass, ball.radius,
                "ball.mass " + base::exact_text(ball.mass) + " kg"},
               physics.step, source);
  }
  check_drag({key_prefix + "player", player.drag, player.angular_drag, player.mass, player.radius,
              "player.mass " + base::exact_text(player.mass) + " kg"},
             physics.step, source);
}

}  // namespace teamtune::simcore
