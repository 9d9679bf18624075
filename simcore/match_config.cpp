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

// Every field with its key and allowed range, a function per section (Section is the
// section's config, or const). One list serves reading, writing and the unknown-key check
// (base/json_fields.h), so they cannot disagree.
template <class Fields, class Section>
void bind_field_config(Fields& f, Section& c) {
  f.field("length", c.length, base::Bounds{20.0, 300.0});
  f.field("width", c.width, base::Bounds{10.0, 200.0});
  f.field("random_size", c.random_size);
  f.field("border", c.border, base::Bounds{1.0, 50.0});
  f.field("goal_width", c.goal_width, base::Bounds{0.5, 20.0});
  f.field("goal_depth", c.goal_depth, base::Bounds{0.3, 10.0});
  f.field("goal_height", c.goal_height, base::Bounds{0.2, 5.0});
  f.field("line_width", c.line_width, base::Bounds{0.01, 1.0});
  f.field("penalty_area_depth", c.penalty_area_depth, base::Bounds{1.0, 50.0});
  f.field("penalty_area_width", c.penalty_area_width, base::Bounds{1.0, 150.0});
  f.field("height", c.height, base::Bounds{1.0, 1000.0});
}

template <class Fields, class Section>
void bind_ball_config(Fields& f, Section& c) {
  f.field("radius", c.radius, base::Bounds{0.01, 1.0});
  f.field("mass", c.mass, base::Bounds{0.01, 10.0});
  f.field("random_mass", c.random_mass);
  f.field("drag", c.drag, base::Bounds{0.0, 100.0});
  f.field("angular_drag", c.angular_drag, base::Bounds{0.0, 100.0});
}

template <class Fields, class Section>
void bind_player_config(Fields& f, Section& c) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  f.field("per_team", c.per_team, base::Bounds{1, 11});
  f.field("radius", c.radius, base::Bounds{0.05, 2.0});
  f.field("mass", c.mass, base::Bounds{1.0, 1000.0});
  f.field("drag", c.drag, base::Bounds{0.0, 1000.0});
  f.field("angular_drag", c.angular_drag, base::Bounds{0.0, 1000.0});
  f.field("max_speed", c.max_speed, base::Bounds{0.1, 100.0});
  f.field("battery", c.battery, base::Bounds{0.0, 100.0});
  f.field("consumption", c.consumption, base::Bounds{1.0, kInf});
}

template <class Fields, class Section>
void bind_contact_config(Fields& f, Section& c) {
  f.field("bounce", c.bounce, base::Bounds{0.0, 1.0});
  f.field("bounce_velocity", c.bounce_velocity, base::Bounds{0.0, 100.0});
}

template <class Fields, class Section>
void bind_drive_config(Fields& f, Section& c) {
  f.field("max_power", c.max_power, base::Bounds{0.0, 1000.0});
  f.field("force_factor", c.force_factor, base::Bounds{0.0, 100.0});
  f.field("sigma", c.sigma, base::Bounds{0.0, 1.0});
  f.field("ground_tolerance", c.ground_tolerance, base::Bounds{0.0, 1.0});
}

template <class Fields, class Section>
void bind_kick_config(Fields& f, Section& c) {
  f.field("margin", c.margin, base::Bounds{0.0, 2.0});
  f.field("force_factor", c.force_factor, base::Bounds{0.0, 100.0});
  f.field("torque_factor", c.torque_factor, base::Bounds{0.0, 10.0});
  f.field("steps", c.steps, base::Bounds{1, 1000});
  f.field("min_power", c.min_power, base::Bounds{0.0, 1000.0});
  f.field("max_power", c.max_power, base::Bounds{0.0, 1000.0});
  f.field("power_sigma", c.power_sigma, base::Bounds{0.0, 100.0});
  f.field("min_angle", c.min_angle, base::Bounds{0.0, 90.0});
  f.field("max_angle", c.max_angle, base::Bounds{0.0, 90.0});
  f.field("angle_sigma_edge", c.angle_sigma_edge, base::Bounds{0.0, 90.0});
  f.field("angle_sigma_middle", c.angle_sigma_middle, base::Bounds{0.0, 90.0});
  f.field("direction_sigma", c.direction_sigma, base::Bounds{0.0, 3.2});
  f.field("height_tolerance", c.height_tolerance, base::Bounds{0.0, 1.0});
}

template <class Fields, class Section>
void bind_vision_config(Fields& f, Section& c) {
  f.field("interval", c.interval, base::Bounds{0.01, 10.0});
  f.field("sense_latency", c.sense_latency, base::Bounds{0.0, 10.0});
  f.field("action_latency", c.action_latency, base::Bounds{0.0, 10.0});
  f.field("distance_sigma", c.distance_sigma, base::Bounds{0.0, 100.0});
  f.field("theta_sigma", c.theta_sigma, base::Bounds{0.0, 90.0});
  f.field("phi_sigma", c.phi_sigma, base::Bounds{0.0, 90.0});
  f.field("calibration", c.calibration, base::Bounds{0.0, 1.0});
  f.field("noise", c.noise, base::Bounds{0.0, 100.0});
  f.field("min_distance", c.min_distance, base::Bounds{0.0, 10.0});
  f.field("agent_state_every", c.agent_state_every, base::Bounds{1, 1000});
}

template <class Fields, class Section>
void bind_referee_config(Fields& f, Section& c) {
  f.field("half_seconds", c.half_seconds, base::Bounds{0.01, 86400.0});
  f.field("wait_before_kick_off", c.wait_before_kick_off, base::Bounds{0.0, 600.0});
  f.field("goal_pause", c.goal_pause, base::Bounds{0.0, 600.0});
  f.field("restart_pause", c.restart_pause, base::Bounds{0.0, 600.0});
  f.field("drop_ball_time", c.drop_ball_time, base::Bounds{0.01, 86400.0});
  f.field("free_kick_distance", c.free_kick_distance, base::Bounds{0.0, 100.0});
  f.field("clear_margin", c.clear_margin, base::Bounds{0.0, 10.0});
}

template <class Fields, class Section>
void bind_physics_config(Fields& f, Section& c) {
  f.field("step", c.step, base::Bounds{0.0001, 0.1});
  f.field("gravity", c.gravity, base::Bounds{0.0, 100.0});
}

template <class Fields, class Config>
void bind(Fields& f, Config& c) {
  f.section("field", [&] { bind_field_config(f, c.field); });
  f.section("ball", [&] { bind_ball_config(f, c.ball); });
  f.section("player", [&] { bind_player_config(f, c.player); });
  f.section("contact", [&] { bind_contact_config(f, c.contact); });
  f.section("drive", [&] { bind_drive_config(f, c.drive); });
  f.section("kick", [&] { bind_kick_config(f, c.kick); });
  f.section("vision", [&] { bind_vision_config(f, c.vision); });
  f.section("referee", [&] { bind_referee_config(f, c.referee); });
  f.section("physics", [&] { bind_physics_config(f, c.physics); });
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
