#include "agent/world_model.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "agent/field.h"

namespace teamtune::agent {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRandomAcceleration = 0.5;     // m/s^2, unmodelled pushes in the self filter
constexpr double kSigmaFloor = 1e-4;            // m, keeps exact vision (noise 0) well-posed
constexpr double kCalibrationSigma = 0.003;     // m, the fixed per-axis offset (U(+-0.005) has sd 0.0029)
constexpr double kNoiseAdaptation = 0.05;       // weight of one percept in the noise-level average
constexpr double kResetInnovation = 1.0;        // m beyond 5 sigma: we were moved (beam, referee)
constexpr double kFlightMargin = 0.1;           // m above resting height that counts as in flight
constexpr double kKickResidual = 0.15;          // m of residual beyond 3 sigma that means a kick
constexpr double kKickGuessSigma = 3.0;         // m/s, the velocity guessed after a kick
// m/s, ... after a bounce or landing. With full grip a bounce leaves the ball with
// (5 v + 2 r w) / 7; a kick's topspin r w is close to v by the time the ball lands, so
// the horizontal speed carries on almost unchanged (measured: within a few per cent).
constexpr double kBounceGuessSigma = 0.5;
constexpr double kPlayerAcceleration = 1.5;     // m/s^2, a tracked player's unmodelled acceleration
constexpr double kPlayerJump = 3.0;             // m off the track: the referee moved it

// Variance of a sighting at horizontal distance d (radial and tangential parts, at noise 1).
double sighting_variance(double d) {
  const double radial = evaluator::model::kDistanceSigma * d / 100.0;
  const double tangential = d * evaluator::model::kThetaSigma * kDegToRad;
  return radial * radial + tangential * tangential;
}

}  // namespace

Eigen::Vector2d PlayerEstimate::position_at(double t, double horizon) const {
  const double dt = std::clamp(t - seen_at, 0.0, horizon);
  return position + velocity * dt;
}

WorldModel::WorldModel() : rolling_(evaluator::model::player_rolling(0.22)) {}

void WorldModel::note_sent(const Commands& commands) {
  if (!commands.has_drive) return;
  Eigen::Vector2d drive = commands.drive.head<2>();
  const double length = commands.drive.norm();
  if (length > evaluator::model::kMaxDrive) drive *= evaluator::model::kMaxDrive / length;
  if (drive_count_ == static_cast<int>(drives_.size())) {
    std::rotate(drives_.begin(), drives_.begin() + 1, drives_.end());
    --drive_count_;
  }
  drives_[drive_count_++] = {action_time(), drive * evaluator::model::kForcePerDrive};
}

Eigen::Vector2d WorldModel::drive_at(double t) const {
  for (int i = drive_count_ - 1; i >= 0; --i) {
    if (drives_[i].from <= t) return drives_[i].force;
  }
  return Eigen::Vector2d::Zero();
}

WorldModel::Vector4 WorldModel::advance(const Vector4& state, double from, double to) const {
  Vector4 s = state;
  double t = from;
  while (t < to) {
    // the next drive change after t, or the end
    double until = to;
    for (int i = 0; i < drive_count_; ++i) {
      if (drives_[i].from > t && drives_[i].from < until) until = drives_[i].from;
    }
    const Eigen::Vector2d force = drive_at(t);
    const Eigen::Vector2d v = s.tail<2>();
    s.head<2>() += rolling_.displacement(v, force, until - t);
    s.tail<2>() = rolling_.velocity_after(v, force, until - t);
    t = until;
  }
  return s;
}

Eigen::Vector2d WorldModel::self_position_at(double t) const {
  return advance(self_state_, vision_time_, t).head<2>();
}

Eigen::Vector2d WorldModel::self_velocity_at(double t) const {
  return advance(self_state_, vision_time_, t).tail<2>();
}

WorldModel::SeenBall WorldModel::ball_as_seen_at(double t) const {
  constexpr double kLongestGap = 0.5;  // s between the two sightings a velocity is taken from
  SeenBall seen;
  if (ball_relative_at_ != vision_time_) return seen;
  seen.fresh = true;
  const Eigen::Vector2d ball_seen_at = ball_position_at(vision_time_).head<2>();
  Eigen::Vector2d velocity = self_state_.tail<2>();
  const double before = previous_ball_relative_at_;
  if (before >= 0 && vision_time_ - before < kLongestGap && ball_.t0 <= before) {
    // our displacement between the sightings: the ball's, less the change of the sighting;
    // it is linear in our velocity v at `before`: d = d(v = 0) + v tau (1 - e^(-dt / tau))
    const Eigen::Vector2d ball_moved = ball_seen_at - ball_position_at(before).head<2>();
    const Eigen::Vector2d self_moved = ball_moved - (ball_relative_ - previous_ball_relative_).head<2>();
    const Vector4 from_rest = advance(Vector4::Zero(), before, vision_time_);
    const double k = rolling_.tau * (1 - std::exp(-(vision_time_ - before) / rolling_.tau));
    Vector4 start = Vector4::Zero();
    start.tail<2>() = (self_moved - from_rest.head<2>()) / k;
    velocity = advance(start, before, vision_time_).tail<2>();
  }
  Vector4 state = Vector4::Zero();
  state.tail<2>() = velocity;
  const Vector4 ahead = advance(state, vision_time_, t);
  const Eigen::Vector2d ball_moved = ball_position_at(t).head<2>() - ball_seen_at;
  seen.relative = ball_relative_.head<2>() + ball_moved - ahead.head<2>();
  seen.self_velocity = ahead.tail<2>();
  return seen;
}

double WorldModel::position_sigma() const { return std::sqrt(0.5 * (self_cov_(0, 0) + self_cov_(1, 1))); }

double WorldModel::noise_level() const { return std::sqrt(noise_variance_); }

void WorldModel::update(const Percept& percept) {
  if (percept.game.play_mode == PlayMode::kBeforeKickOff && game_.play_mode != PlayMode::kBeforeKickOff) {
    localised_ = false;  // we may beam; start afresh
  }
  game_ = percept.game;
  rolling_ = evaluator::model::player_rolling(game_.field.player_radius);
  localise(percept.vision);
  track_ball(percept.vision);
  track_players(percept.vision);
}

void WorldModel::predict_self(double to) {
  const double dt = to - vision_time_;
  if (dt <= 0) return;
  const double decay = std::exp(-dt / rolling_.tau);
  Matrix4 f = Matrix4::Identity();
  f(0, 2) = f(1, 3) = rolling_.tau * (1.0 - decay);
  f(2, 2) = f(3, 3) = decay;
  Matrix4 q = Matrix4::Zero();
  const double a2 = kRandomAcceleration * kRandomAcceleration;
  q(0, 0) = q(1, 1) = a2 * dt * dt * dt / 3.0;
  q(0, 2) = q(2, 0) = q(1, 3) = q(3, 1) = a2 * dt * dt / 2.0;
  q(2, 2) = q(3, 3) = a2 * dt;
  self_state_ = advance(self_state_, vision_time_, to);
  self_cov_ = f * self_cov_ * f.transpose() + q;
}

void WorldModel::localise(const Vision& vision) {
  // each seen flag: a position estimate with the information matrix of its errors
  Eigen::Matrix2d information = Eigen::Matrix2d::Zero();
  Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
  std::array<Eigen::Vector2d, kFlagCount> estimates;
  std::array<Eigen::Matrix2d, kFlagCount> infos;
  int seen = 0;
  for (int i = 0; i < kFlagCount; ++i) {
    if (!vision.flag_seen[i]) continue;
    const Eigen::Vector3d relative = to_cartesian(vision.flags[i]);
    const Eigen::Vector2d horizontal = relative.head<2>();
    const double d = horizontal.norm();
    const double radial = std::max(kSigmaFloor, evaluator::model::kDistanceSigma * d / 100.0) + kCalibrationSigma;
    const double tangential = std::max(kSigmaFloor, d * evaluator::model::kThetaSigma * kDegToRad) + kCalibrationSigma;
    const Eigen::Vector2d along = d > 0 ? Eigen::Vector2d(horizontal / d) : Eigen::Vector2d::UnitX();
    const Eigen::Vector2d across(-along.y(), along.x());
    const Eigen::Matrix2d info =
        along * along.transpose() / (radial * radial) + across * across.transpose() / (tangential * tangential);
    estimates[seen] = flag_position(static_cast<Flag>(i), game_.field) - horizontal;
    infos[seen] = info;
    information += info;
    weighted += info * estimates[seen];
    ++seen;
  }
  if (seen < 2) return;
  const Eigen::Matrix2d covariance = information.inverse();
  const Eigen::Vector2d measured = covariance * weighted;

  // how well the flags agree tells the noise level: E[chi^2] = k^2 (2n - 2)
  double chi2 = 0;
  for (int i = 0; i < seen; ++i) {
    const Eigen::Vector2d r = estimates[i] - measured;
    chi2 += r.dot(infos[i] * r);
  }
  const double observed = chi2 / (2.0 * seen - 2.0);
  noise_variance_ += kNoiseAdaptation * (std::clamp(observed, 1e-6, 1e6) - noise_variance_);
  const Eigen::Matrix2d measurement_cov = covariance * std::max(noise_variance_, 1e-6);

  const double t = vision.taken_at;
  if (!localised_) {
    self_state_ << measured, 0, 0;
    self_cov_.setZero();
    self_cov_.topLeftCorner<2, 2>() = measurement_cov;
    self_cov_(2, 2) = self_cov_(3, 3) = 1.0;
    vision_time_ = t;
    localised_ = true;
    return;
  }
  predict_self(t);
  vision_time_ = t;
  const Eigen::Vector2d innovation = measured - self_state_.head<2>();
  const Eigen::Matrix2d s = self_cov_.topLeftCorner<2, 2>() + measurement_cov;
  if (innovation.norm() > kResetInnovation + 5.0 * std::sqrt(s.trace())) {
    // moved by a beam or the referee: start again from the measurement
    self_state_ << measured, 0, 0;
    self_cov_.setZero();
    self_cov_.topLeftCorner<2, 2>() = measurement_cov;
    self_cov_(2, 2) = self_cov_(3, 3) = 1.0;
    return;
  }
  const Eigen::Matrix<double, 4, 2> gain = self_cov_.leftCols<2>() * s.inverse();
  self_state_ += gain * innovation;
  self_cov_ -= gain * self_cov_.topRows<2>();
}

Eigen::Vector3d WorldModel::segment_position(const BallTrack& track, double t) const {
  const double dt = std::max(0.0, t - track.t0);
  const double g = track.tau * (1.0 - std::exp(-dt / track.tau));
  const Eigen::Vector2d xy = track.a + track.b * g;
  if (!track.flight) return {xy.x(), xy.y(), game_.field.ball_radius};
  const double h = track.tau * (1.0 - std::exp(-dt / track.tau));
  const double k = track.tau * (dt - h);
  return {xy.x(), xy.y(), track.c + track.d * h - evaluator::model::kGravity * k};
}

void WorldModel::start_ball_segment(double t, const Eigen::Vector3d& seen, double weight,
                                    const Eigen::Vector2d& velocity, double vertical_velocity, double velocity_sigma,
                                    bool flight) {
  ball_ = BallTrack{};
  ball_.flight = flight;
  ball_.tau = flight ? evaluator::model::kBallFlightTau : evaluator::model::kBallRollingTau;
  ball_.t0 = t;
  ball_.guess = velocity;
  ball_.vertical_guess = vertical_velocity;
  ball_.guess_weight = 1.0 / (velocity_sigma * velocity_sigma);
  add_ball_point(t, seen, weight);
}

void WorldModel::add_ball_point(double t, const Eigen::Vector3d& seen, double weight) {
  BallTrack& s = ball_;
  const double dt = t - s.t0;
  const double g = s.tau * (1.0 - std::exp(-dt / s.tau));
  s.sw += weight;
  s.swg += weight * g;
  s.swgg += weight * g * g;
  s.swx += weight * seen.head<2>();
  s.swgx += weight * g * seen.head<2>();
  const double k = s.tau * (dt - g);
  const double lifted = seen.z() + evaluator::model::kGravity * k;
  s.swz += weight * lifted;
  s.swgz += weight * g * lifted;
  ++s.points;
  // solve with the prior on the velocity, which carries a one-point segment
  const double prior = s.guess_weight;
  Eigen::Matrix2d normal;
  normal << s.sw, s.swg, s.swg, s.swgg + prior;
  const Eigen::Matrix2d inverse = normal.inverse();
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::Vector2d rhs(s.swx[axis], s.swgx[axis] + prior * s.guess[axis]);
    const Eigen::Vector2d solution = inverse * rhs;
    s.a[axis] = solution[0];
    s.b[axis] = solution[1];
  }
  if (s.flight) {
    const Eigen::Vector2d solution = inverse * Eigen::Vector2d(s.swz, s.swgz + prior * s.vertical_guess);
    s.c = solution[0];
    s.d = solution[1];
  }
  s.last_t = t;
  s.last_seen = seen;
  s.last_weight = weight;
}

void WorldModel::track_ball(const Vision& vision) {
  if (!vision.ball_seen || !localised_) return;
  const double t = vision.taken_at;
  const Eigen::Vector3d relative = to_cartesian(vision.ball);
  previous_ball_relative_ = ball_relative_;
  previous_ball_relative_at_ = ball_relative_at_;
  ball_relative_ = relative;
  ball_relative_at_ = t;
  const Eigen::Vector3d seen(self_state_.x() + relative.x(), self_state_.y() + relative.y(),
                             game_.field.player_radius + relative.z());
  const double variance = noise_variance_ * sighting_variance(relative.norm()) + position_sigma() * position_sigma() +
                          kCalibrationSigma * kCalibrationSigma;
  const double weight = 1.0 / std::max(variance, 1e-8);
  const bool flight = seen.z() > game_.field.ball_radius + kFlightMargin + 3.0 * std::sqrt(variance);

  if (ball_.points == 0) {
    start_ball_segment(t, seen, weight, Eigen::Vector2d::Zero(), 0.0, kKickGuessSigma, flight);
    return;
  }
  const double dt = t - ball_.last_t;
  if (dt <= 0) return;
  const Eigen::Vector3d predicted = segment_position(ball_, t);
  const double residual = (seen - predicted).head<2>().norm();
  const bool kicked = ball_.points >= 2 && residual > kKickResidual + 3.0 * std::sqrt(variance);
  if (kicked) {
    // something changed the ball's course since the fit: restart from the last two
    // sightings. If the kick fell between them the next sighting disagrees too and the
    // segment restarts once more from two sightings after the kick.
    const BallTrack previous = ball_;
    const Eigen::Vector2d velocity = (seen - previous.last_seen).head<2>() / dt;
    const double vertical = (seen.z() - previous.last_seen.z()) / dt + 0.5 * evaluator::model::kGravity * dt;
    start_ball_segment(previous.last_t, previous.last_seen, previous.last_weight, velocity, vertical, kKickGuessSigma,
                       flight);
    add_ball_point(t, seen, weight);
    return;
  }
  if (flight != ball_.flight) {
    // a landing or a bounce: the horizontal motion goes on
    const Eigen::Vector2d carried = ball_velocity_at(t);
    const double vertical = flight ? (seen.z() - ball_.last_seen.z()) / dt + 0.5 * evaluator::model::kGravity * dt : 0.0;
    start_ball_segment(t, seen, weight, carried, vertical, kBounceGuessSigma, flight);
    return;
  }
  add_ball_point(t, seen, weight);
}

Eigen::Vector3d WorldModel::ball_position_at(double t) const {
  Eigen::Vector3d p = segment_position(ball_, t);
  if (ball_.flight && p.z() < game_.field.ball_radius) p.z() = game_.field.ball_radius;
  return p;
}

Eigen::Vector2d WorldModel::ball_velocity_at(double t) const {
  const double dt = std::max(0.0, t - ball_.t0);
  return ball_.b * std::exp(-dt / ball_.tau);
}

void WorldModel::track_players(const Vision& vision) {
  if (!localised_) return;
  const double t = vision.taken_at;
  const double self_variance = position_sigma() * position_sigma();
  for (int i = 0; i < vision.player_count; ++i) {
    const PlayerSighting& seen = vision.players[i];
    if (seen.unum < 1 || seen.unum > kMaxPlayersPerTeam) continue;
    PlayerEstimate& e = seen.teammate ? teammates_[seen.unum - 1] : opponents_[seen.unum - 1];
    const Eigen::Vector3d relative = to_cartesian(seen.where);
    const Eigen::Vector2d measured = self_state_.head<2>() + relative.head<2>();
    const double variance = noise_variance_ * sighting_variance(relative.norm()) + self_variance +
                            kCalibrationSigma * kCalibrationSigma;
    const double dt = t - e.seen_at;
    if (!e.known || dt <= 0 || dt > 1.0 || (measured - e.position_at(t)).norm() > kPlayerJump) {
      e.position = measured;
      e.velocity.setZero();
      e.covariance << variance, 0, 0, 1.0;
    } else {
      // predict (constant velocity, random acceleration), then correct with the sighting.
      // P = F C F^T + Q with F = [1 dt; 0 1], written out: Eigen's 2x2 product of matrices
      // filled by comma initialisers went through the stack and waited on store
      // forwarding. Each entry is the same sum of the same products (1 x and 0 x kept
      // where the product had them), so the same bits.
      const Eigen::Matrix2d& c = e.covariance;
      const double fc00 = c(0, 0) + dt * c(1, 0);
      const double fc01 = c(0, 1) + dt * c(1, 1);
      const double fc10 = 0.0 * c(0, 0) + c(1, 0);
      const double fc11 = 0.0 * c(0, 1) + c(1, 1);
      const double a2 = kPlayerAcceleration * kPlayerAcceleration;
      Eigen::Matrix2d p;
      p(0, 0) = (fc00 + fc01 * dt) + a2 * dt * dt * dt / 3;
      p(0, 1) = (0.0 * fc00 + fc01) + a2 * dt * dt / 2;
      p(1, 0) = (fc10 + fc11 * dt) + a2 * dt * dt / 2;
      p(1, 1) = (0.0 * fc10 + fc11) + a2 * dt;
      const Eigen::Vector2d predicted = e.position + e.velocity * dt;
      const double s = p(0, 0) + variance;
      const Eigen::Vector2d gain(p(0, 0) / s, p(1, 0) / s);
      const Eigen::Vector2d innovation = measured - predicted;
      e.position = predicted + gain.x() * innovation;
      e.velocity += gain.y() * innovation;
      e.covariance = p - gain * p.row(0);
    }
    e.seen_at = t;
    e.known = true;
  }
  PlayerEstimate& self = teammates_[game_.unum - 1];
  self.known = true;
  self.seen_at = t;
  self.position = self_state_.head<2>();
  self.velocity = self_state_.tail<2>();
}

}  // namespace teamtune::agent
