// The ODE implementation of the physics interface (the only file including ODE).
#include <ode/ode.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/text.h"
#include "simcore/physics.h"

namespace teamtune::simcore {
namespace {

void init_ode_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (dInitODE2(0) == 0) throw std::runtime_error("ODE failed to initialise");
  });
}

Eigen::Vector3d to_eigen(const dReal* v) { return {v[0], v[1], v[2]}; }

// An axis-aligned box of the goal structure, with its bounds for the cheap pre-check.
struct StaticBox {
  dGeomID geom = nullptr;
  Eigen::Vector3d lo;
  Eigen::Vector3d hi;
};

}  // namespace

struct Physics::Impl {
  dWorldID world = nullptr;
  dSpaceID dynamic_space = nullptr;  // the ball and the players
  dJointGroupID contacts = nullptr;
  dGeomID ground = nullptr;
  std::array<dGeomID, 4> walls{};
  std::array<double, 4> wall_limit{};  // |x| or |y| from which a sphere may touch the wall
  std::vector<StaticBox> goal_parts;   // side walls and crossbars of both goals
  std::array<dGeomID, 2> goal_sensors{};
  std::vector<dBodyID> bodies;
  std::vector<dGeomID> geoms;
  std::vector<double> radii;
  std::vector<double> drag;
  std::vector<double> angular_drag;
  double max_player_speed = 10;
  bool ball_held = false;
  std::uint32_t ball_touches = 0;

  // Every contact starts as a copy of `blank`: the surface (set in the constructor) and
  // zeros elsewhere. GCC zeroes a `dContact contact{}` (248 bytes) with `rep stos`, whose
  // start-up cost made it a quarter of the time of step() itself; a copy is plain moves.
  dContact blank{};

  void add_contact(dGeomID a, dGeomID b, dBodyID body_a, dBodyID body_b) {
    dContact contact = blank;
    if (dCollide(a, b, 1, &contact.geom, sizeof(dContact)) == 0) return;
    dJointAttach(dJointCreateContact(world, contacts, &contact), body_a, body_b);
  }

  static void near_callback(void* data, dGeomID a, dGeomID b) {
    auto* self = static_cast<Impl*>(data);
    dContact contact = self->blank;
    if (dCollide(a, b, 1, &contact.geom, sizeof(dContact)) == 0) return;
    const dBodyID body_a = dGeomGetBody(a);
    const dBodyID body_b = dGeomGetBody(b);
    const dBodyID ball = self->bodies[kBallBody];
    if (body_a == ball || body_b == ball) {
      const auto other = reinterpret_cast<std::uintptr_t>(dGeomGetData(body_a == ball ? b : a));
      self->ball_touches |= std::uint32_t{1} << (other - 1);
    }
    dJointAttach(dJointCreateContact(self->world, self->contacts, &contact), body_a, body_b);
  }

  void collide_with_statics(int body) {
    const dGeomID geom = geoms[body];
    const dBodyID b = bodies[body];
    const dReal* p = dBodyGetPosition(b);
    const double r = radii[body];
    if (p[2] - r < 0.01) add_contact(geom, ground, b, nullptr);
    if (p[0] > wall_limit[0] - r) add_contact(geom, walls[0], b, nullptr);
    if (-p[0] > wall_limit[1] - r) add_contact(geom, walls[1], b, nullptr);
    if (p[1] > wall_limit[2] - r) add_contact(geom, walls[2], b, nullptr);
    if (-p[1] > wall_limit[3] - r) add_contact(geom, walls[3], b, nullptr);
    for (const StaticBox& box : goal_parts) {
      if (p[0] + r < box.lo.x() || p[0] - r > box.hi.x() || p[1] + r < box.lo.y() || p[1] - r > box.hi.y() ||
          p[2] + r < box.lo.z() || p[2] - r > box.hi.z()) {
        continue;
      }
      add_contact(geom, box.geom, b, nullptr);
    }
  }
};

Physics::Physics(const MatchConfig& config, const Field& field, std::uint64_t engine_seed)
    : impl_(std::make_unique<Impl>()) {
  init_ode_once();
  // ODE's generator is process-global; dWorldStep does not draw from it, but anything
  // in ODE that might (e.g. dWorldQuickStep's constraint reordering) then repeats.
  dRandSetSeed(static_cast<unsigned long>(engine_seed));
  Impl& m = *impl_;
  m.world = dWorldCreate();
  dWorldSetGravity(m.world, 0, 0, -config.physics.gravity);
  m.dynamic_space = dSimpleSpaceCreate(nullptr);
  m.contacts = dJointGroupCreate(0);
  m.max_player_speed = config.player.max_speed;

  m.blank.surface.mode = dContactBounce;
  m.blank.surface.mu = dInfinity;
  m.blank.surface.bounce = config.contact.bounce;
  m.blank.surface.bounce_vel = config.contact.bounce_velocity;

  // ground and the walls `border` outside the lines (static geoms in no space: their
  // few candidate pairs are found by the cheap pre-checks in collide_with_statics)
  m.ground = dCreatePlane(nullptr, 0, 0, 1, 0);
  const double wall_x = field.half_length() + config.field.border;
  const double wall_y = field.half_width() + config.field.border;
  m.walls = {dCreatePlane(nullptr, -1, 0, 0, -wall_x), dCreatePlane(nullptr, 1, 0, 0, -wall_x),
             dCreatePlane(nullptr, 0, -1, 0, -wall_y), dCreatePlane(nullptr, 0, 1, 0, -wall_y)};
  m.wall_limit = {wall_x - 0.01, wall_x - 0.01, wall_y - 0.01, wall_y - 0.01};

  // goals: two side walls and a crossbar each (docs/SIMULATOR.md), and the goal-box sensor
  const double depth = config.field.goal_depth;
  const double line = config.field.line_width;
  const double height = config.field.goal_height;
  const double half_goal = config.field.goal_width / 2;
  auto add_box = [&](double cx, double cy, double cz, double sx, double sy, double sz) {
    StaticBox box;
    box.geom = dCreateBox(nullptr, sx, sy, sz);
    dGeomSetPosition(box.geom, cx, cy, cz);
    box.lo = {cx - sx / 2, cy - sy / 2, cz - sz / 2};
    box.hi = {cx + sx / 2, cy + sy / 2, cz + sz / 2};
    m.goal_parts.push_back(box);
  };
  for (const double sign : {-1.0, 1.0}) {
    const double cx = sign * (field.half_length() + depth / 2);
    add_box(cx, half_goal + line / 2, line / 2 + height / 2, depth, line, height);
    add_box(cx, -(half_goal + line / 2), line / 2 + height / 2, depth, line, height);
    add_box(cx, 0, height + line / 2, depth, 2 * half_goal, line);
  }
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const double sign = side == Side::kLeft ? -1.0 : 1.0;
    dGeomID sensor = dCreateBox(nullptr, depth, 2 * half_goal, height);
    dGeomSetPosition(sensor, sign * (field.half_length() + depth / 2), 0, height / 2);
    m.goal_sensors[index_of(side)] = sensor;
  }

  // ball, then the players of both teams
  const int players = 2 * config.player.per_team;
  auto add_sphere = [&](double radius, double mass, double linear_drag, double rotational_drag) {
    const dBodyID body = dBodyCreate(m.world);
    dMass body_mass;
    dMassSetSphereTotal(&body_mass, mass, radius);
    dBodySetMass(body, &body_mass);
    dBodySetPosition(body, 0, 0, radius);
    const dGeomID geom = dCreateSphere(m.dynamic_space, radius);
    dGeomSetBody(geom, body);
    dGeomSetData(geom, reinterpret_cast<void*>(static_cast<std::uintptr_t>(m.bodies.size())));
    m.bodies.push_back(body);
    m.geoms.push_back(geom);
    m.radii.push_back(radius);
    m.drag.push_back(linear_drag);
    m.angular_drag.push_back(rotational_drag);
  };
  add_sphere(config.ball.radius, field.ball_mass, config.ball.drag, config.ball.angular_drag);
  for (int i = 0; i < players; ++i) {
    add_sphere(config.player.radius, config.player.mass, config.player.drag, config.player.angular_drag);
    dBodySetPosition(m.bodies.back(), -2.0 * players / 2 + 2.0 * i, -(field.half_width() + 2), config.player.radius);
  }
}

Physics::~Physics() {
  Impl& m = *impl_;
  for (const StaticBox& box : m.goal_parts) dGeomDestroy(box.geom);
  for (dGeomID sensor : m.goal_sensors) dGeomDestroy(sensor);
  for (dGeomID wall : m.walls) dGeomDestroy(wall);
  dGeomDestroy(m.ground);
  dJointGroupDestroy(m.contacts);
  dSpaceDestroy(m.dynamic_space);  // destroys the sphere geoms it holds
  dWorldDestroy(m.world);
}

int Physics::body_count() const { return static_cast<int>(impl_->bodies.size()); }

Eigen::Vector3d Physics::position(int body) const { return to_eigen(dBodyGetPosition(impl_->bodies[body])); }
Eigen::Vector3d Physics::velocity(int body) const { return to_eigen(dBodyGetLinearVel(impl_->bodies[body])); }
Eigen::Vector3d Physics::angular_velocity(int body) const {
  return to_eigen(dBodyGetAngularVel(impl_->bodies[body]));
}

void Physics::set_position(int body, const Eigen::Vector3d& p) {
  dBodySetPosition(impl_->bodies[body], p.x(), p.y(), p.z());
}

void Physics::set_velocity(int body, const Eigen::Vector3d& v, const Eigen::Vector3d& w) {
  dBodySetLinearVel(impl_->bodies[body], v.x(), v.y(), v.z());
  dBodySetAngularVel(impl_->bodies[body], w.x(), w.y(), w.z());
}

void Physics::add_force(int body, const Eigen::Vector3d& f) { dBodyAddForce(impl_->bodies[body], f.x(), f.y(), f.z()); }
void Physics::add_torque(int body, const Eigen::Vector3d& t) {
  dBodyAddTorque(impl_->bodies[body], t.x(), t.y(), t.z());
}

void Physics::set_ball_held(bool held) {
  Impl& m = *impl_;
  if (held == m.ball_held) return;
  m.ball_held = held;
  const dBodyID ball = m.bodies[kBallBody];
  if (held) {
    dBodySetKinematic(ball);
    dBodySetLinearVel(ball, 0, 0, 0);
    dBodySetAngularVel(ball, 0, 0, 0);
  } else {
    dBodySetDynamic(ball);
  }
}

bool Physics::ball_held() const { return impl_->ball_held; }

namespace {

std::string body_name(int body) { return body == kBallBody ? "the ball" : "player " + std::to_string(body - 1); }

// |v|, or infinity when a component is not finite (NaN compares false)
double magnitude(const dReal* v) {
  const double square = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  return square >= 0 && std::isfinite(square) ? std::sqrt(square) : std::numeric_limits<double>::infinity();
}

// @throws PhysicsDiverged when `body` moves or spins faster than a match can.
void check_motion(int body, const dReal* velocity, const dReal* angular_velocity) {
  const double speed = magnitude(velocity);
  const double spin = magnitude(angular_velocity);
  if (speed <= kMaxBodySpeed && spin <= kMaxBodySpin) return;
  const std::string how = speed > kMaxBodySpeed ? " moves at " + base::exact_text(speed) + " m/s"
                                                : " spins at " + base::exact_text(spin) + " rad/s";
  throw PhysicsDiverged("the physics diverged: " + body_name(body) + how +
                        "; the match config asks for more than the integration can follow "
                        "(docs/FILE-FORMATS.md, \"Limits of the physics\")");
}

}  // namespace

std::uint32_t Physics::step(double dt) {
  Impl& m = *impl_;
  const int n = body_count();
  // drag (the server's DragController): -c v and -k w, every step; a held ball is at rest
  for (int i = m.ball_held ? 1 : 0; i < n; ++i) {
    const dBodyID b = m.bodies[i];
    const dReal* v = dBodyGetLinearVel(b);
    const dReal* w = dBodyGetAngularVel(b);
    check_motion(i, v, w);
    dBodyAddForce(b, -m.drag[i] * v[0], -m.drag[i] * v[1], -m.drag[i] * v[2]);
    dBodyAddTorque(b, -m.angular_drag[i] * w[0], -m.angular_drag[i] * w[1], -m.angular_drag[i] * w[2]);
  }
  m.ball_touches = 0;
  dSpaceCollide(m.dynamic_space, &m, &Impl::near_callback);
  for (int i = m.ball_held ? 1 : 0; i < n; ++i) m.collide_with_statics(i);
  if (dWorldStep(m.world, dt) == 0) throw std::runtime_error("ODE dWorldStep ran out of memory");
  dJointGroupEmpty(m.contacts);
  // the server's VelocityController caps the players' speed
  const double cap2 = m.max_player_speed * m.max_player_speed;
  for (int i = 1; i < n; ++i) {
    const dBodyID b = m.bodies[i];
    const dReal* v = dBodyGetLinearVel(b);
    const double speed2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    if (speed2 > cap2) {
      const double scale = m.max_player_speed / std::sqrt(speed2);
      dBodySetLinearVel(b, v[0] * scale, v[1] * scale, v[2] * scale);
    }
  }
  return m.ball_touches;
}

PhysicsState Physics::save() const {
  const Impl& m = *impl_;
  PhysicsState state;
  state.ball_held = m.ball_held;
  for (const dBodyID body : m.bodies) {
    PhysicsState::Body& saved = state.bodies.emplace_back();
    std::copy_n(dBodyGetPosition(body), 3, saved.position.begin());
    std::copy_n(dBodyGetQuaternion(body), 4, saved.quaternion.begin());
    std::copy_n(dBodyGetRotation(body), 12, saved.rotation.begin());
    std::copy_n(dBodyGetLinearVel(body), 3, saved.velocity.begin());
    std::copy_n(dBodyGetAngularVel(body), 3, saved.angular_velocity.begin());
  }
  const int count = dSpaceGetNumGeoms(m.dynamic_space);
  for (int i = 0; i < count; ++i) {
    state.collision_order.push_back(
        static_cast<int>(reinterpret_cast<std::uintptr_t>(dGeomGetData(dSpaceGetGeom(m.dynamic_space, i)))));
  }
  return state;
}

void Physics::restore(const PhysicsState& state) {
  Impl& m = *impl_;
  if (state.bodies.size() != m.bodies.size() || state.collision_order.size() != m.geoms.size()) {
    throw std::invalid_argument("physics: the saved state is of another world");
  }
  set_ball_held(state.ball_held);
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    const dBodyID body = m.bodies[i];
    const PhysicsState::Body& saved = state.bodies[i];
    dBodySetPosition(body, saved.position[0], saved.position[1], saved.position[2]);
    dBodySetQuaternion(body, saved.quaternion.data());
    // dBodySetQuaternion normalises, which moves the last bits of an already normal
    // quaternion in about 40 % of the cases; the getters return the body's own arrays
    // (ODE documents them as pointers to its internal data), so the exact values are
    // written back through them
    std::copy(saved.quaternion.begin(), saved.quaternion.end(), const_cast<dReal*>(dBodyGetQuaternion(body)));
    std::copy(saved.rotation.begin(), saved.rotation.end(), const_cast<dReal*>(dBodyGetRotation(body)));
    dBodySetLinearVel(body, saved.velocity[0], saved.velocity[1], saved.velocity[2]);
    dBodySetAngularVel(body, saved.angular_velocity[0], saved.angular_velocity[1], saved.angular_velocity[2]);
  }
  // the space puts a geom it takes in first: adding them in reverse rebuilds the order
  for (auto it = state.collision_order.rbegin(); it != state.collision_order.rend(); ++it) {
    const dGeomID geom = m.geoms.at(static_cast<std::size_t>(*it));
    dSpaceRemove(m.dynamic_space, geom);
    dSpaceAdd(m.dynamic_space, geom);
  }
  for (std::size_t i = 0; i < state.collision_order.size(); ++i) {
    const auto listed = reinterpret_cast<std::uintptr_t>(dGeomGetData(dSpaceGetGeom(m.dynamic_space, static_cast<int>(i))));
    if (static_cast<int>(listed) != state.collision_order[i]) {
      throw std::logic_error("physics: the collision space did not take the saved order");
    }
  }
}

bool Physics::ball_in_goal(Side goal_of) const {
  const Impl& m = *impl_;
  dContactGeom contact;
  return dCollide(m.geoms[kBallBody], m.goal_sensors[index_of(goal_of)], 1, &contact, sizeof(dContactGeom)) > 0;
}

}  // namespace teamtune::simcore
