#include "spatial/scene.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "common/error.h"
#include "spatial/scene_impl.h"
#include "spatial/pose.h"

namespace cogbaxter::spatial {

using detail::body_of;
using Body = detail::Body;
using Gripper = detail::Gripper;
using Role = detail::Role;

namespace {

const char* role_name(Role role) {
  switch (role) {
    case Role::kTable: return "a table";
    case Role::kBlock: return "a block";
    case Role::kRobot: return "a robot body";
    case Role::kGripperPart: return "a gripper part";
  }
  return "a body";
}

// The code point of a one-character UTF-8 string, or 0 if `text` is not exactly one
// well-formed character: the default glyph of a block named by its letter.
std::int32_t single_code_point(const std::string& text) {
  if (text.empty()) return 0;
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const unsigned char lead = byte(0);
  std::size_t length = 0;
  std::int32_t code = 0;
  if (lead < 0x80) {
    length = 1, code = lead;
  } else if ((lead & 0xE0) == 0xC0) {
    length = 2, code = lead & 0x1F;
  } else if ((lead & 0xF0) == 0xE0) {
    length = 3, code = lead & 0x0F;
  } else if ((lead & 0xF8) == 0xF0) {
    length = 4, code = lead & 0x07;
  } else {
    return 0;
  }
  if (text.size() != length) return 0;
  for (std::size_t i = 1; i < length; ++i) {
    if ((byte(i) & 0xC0) != 0x80) return 0;
    code = (code << 6) | (byte(i) & 0x3F);
  }
  return code <= 0x10FFFF ? code : 0;
}

void require_id(const std::string& id, const char* what) {
  if (id.empty()) throw std::invalid_argument(std::string(what) + ": id must not be empty");
}

bool same_pose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return a.matrix() == b.matrix();
}

// Collision groups: blocks meet everything; tables meet blocks and grippers; robot bodies
// (arm links, the hand) meet blocks only, so an arm never fights its own gripper; a gripper's
// anchor meets nothing.
constexpr int kBlockGroup = btBroadphaseProxy::DefaultFilter;
constexpr int kTableGroup = btBroadphaseProxy::StaticFilter;
constexpr int kRobotGroup = btBroadphaseProxy::KinematicFilter;
constexpr int kGripperGroup = 1 << 6;
constexpr int kBlockMask = btBroadphaseProxy::AllFilter;
constexpr int kTableMask = kBlockGroup | kGripperGroup;
constexpr int kRobotMask = kBlockGroup;
constexpr int kGripperMask = kBlockGroup | kTableGroup | kGripperGroup;

void zero_velocity(btRigidBody& rb) {
  rb.setLinearVelocity(btVector3(0, 0, 0));
  rb.setAngularVelocity(btVector3(0, 0, 0));
  rb.setInterpolationLinearVelocity(btVector3(0, 0, 0));
  rb.setInterpolationAngularVelocity(btVector3(0, 0, 0));
}

}  // namespace

Scene::Impl::Impl(const SceneConfig& c) : config(c) {
  config.validate();
  dt = 1.0 / config.substep_rate;
  collision_config = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
  // Sweep and prune over a 20 m box rather than Bullet's default dynamic AABB tree: the tree
  // pads every box by 5 cm, which joins blocks a hand's breadth apart into one simulation
  // island, so one wobbling block would keep a whole table of blocks awake.
  broadphase = std::make_unique<btAxisSweep3>(btVector3(-10, -10, -10), btVector3(10, 10, 10));
  solver = std::make_unique<btSequentialImpulseConstraintSolver>();
  world = std::make_unique<btDiscreteDynamicsWorld>(dispatcher.get(), broadphase.get(),
                                                    solver.get(), collision_config.get());
  world->setGravity(btVector3(0, 0, static_cast<btScalar>(-config.gravity)));
  btContactSolverInfo& info = world->getSolverInfo();
  info.m_numIterations = config.solver_iterations;
  if (config.stacking_solver) {
    info.m_solverMode |=
        SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_ENABLE_FRICTION_DIRECTION_CACHING;
  }
}

Scene::Impl::~Impl() {
  // Bullet's world touches its objects when destroyed: take everything out first.
  for (auto& gripper : grippers) {
    release(*gripper);
    world->removeConstraint(gripper->mount.get());
    world->removeRigidBody(gripper->body.get());
    world->removeRigidBody(gripper->anchor.get());
  }
  for (auto& body : bodies) {
    if (body->body) world->removeRigidBody(body->body.get());
  }
}

// ---- lookup -------------------------------------------------------------------------------

Body& Scene::Impl::find(const std::string& id) const {
  const auto it = by_id.find(id);
  if (it != by_id.end()) return *it->second;
  std::string known;
  std::size_t listed = 0;
  for (const auto& body : bodies) {
    if (listed == 12) {
      known += ", ...";
      break;
    }
    known += (listed++ ? ", " : "") + body->id;
  }
  throw Error("spatial scene: no body named '" + id + "' (bodies: " +
              (known.empty() ? "none" : known) + ")");
}

Body& Scene::Impl::find(const std::string& id, Role role) const {
  Body& body = find(id);
  if (body.role != role) {
    throw Error("spatial scene: '" + id + "' is " + role_name(body.role) + ", not " +
                role_name(role));
  }
  return body;
}

Gripper& Scene::Impl::find_gripper(const std::string& arm) const {
  for (const auto& gripper : grippers) {
    if (gripper->arm == arm) return *gripper;
  }
  std::string known;
  for (const auto& gripper : grippers) known += (known.empty() ? "" : ", ") + gripper->arm;
  throw Error("spatial scene: no gripper on arm '" + arm + "' (grippers: " +
              (known.empty() ? "none" : known) + ")");
}

void Scene::Impl::require_free(const std::string& id) const {
  if (by_id.count(id)) throw Error("spatial scene: a body named '" + id + "' already exists");
}

std::vector<const btCollisionObject*> Scene::Impl::objects_of(
    const std::vector<std::string>& ids) const {
  std::vector<const btCollisionObject*> objects;
  objects.reserve(ids.size());
  for (const auto& id : ids) {
    const Body& body = find(id);
    // Ignoring any part of a gripper ignores the whole gripper (one rigid body).
    objects.push_back(body.gripper ? body.gripper->body.get() : body.body.get());
  }
  return objects;
}

Eigen::Isometry3d Scene::Impl::pose_of(const Body& body) const {
  if (!body.gripper) return from_bullet(body.body->getWorldTransform());
  const Gripper& gripper = *body.gripper;
  return from_bullet(gripper.body->getWorldTransform() *
                     gripper.shape->getChildTransform(body.part));
}

// ---- bodies -------------------------------------------------------------------------------

Body& Scene::Impl::insert(std::unique_ptr<Body> body) {
  Body& ref = *body;
  by_id.emplace(body->id, body.get());
  bodies.push_back(std::move(body));
  return ref;
}

btRigidBody& Scene::Impl::make_rigid_body(Body& body, btScalar mass,
                                          const Eigen::Isometry3d& X_WorldBody, double friction) {
  btVector3 inertia(0, 0, 0);
  if (mass > 0) body.shape->calculateLocalInertia(mass, inertia);
  btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, body.shape.get(), inertia);
  info.m_startWorldTransform = to_bullet(X_WorldBody);
  info.m_friction = static_cast<btScalar>(friction);
  info.m_restitution = 0;
  body.body = std::make_unique<btRigidBody>(info);
  body.body->setUserPointer(&body);
  body.X_start = body.X_target = X_WorldBody;
  return *body.body;
}

void Scene::Impl::enable_sleep(btRigidBody& rb) const {
  if (config.sleeping) {
    rb.forceActivationState(ACTIVE_TAG);
    rb.setDeactivationTime(0);
  } else {
    rb.forceActivationState(DISABLE_DEACTIVATION);
  }
}

// Wakes every block whose bounding box comes within a few millimetres of `object`'s: what
// rested on it, or what it now rests on.
void Scene::Impl::wake_around(const btCollisionObject& object) {
  btVector3 lo, hi;
  object.getCollisionShape()->getAabb(object.getWorldTransform(), lo, hi);
  const btVector3 pad(0.005f, 0.005f, 0.005f);
  lo -= pad;
  hi += pad;
  for (const auto& body : bodies) {
    if (body->role != Role::kBlock || body->body.get() == &object) continue;
    btVector3 blo, bhi;
    body->body->getAabb(blo, bhi);
    if (TestAabbAgainstAabb2(lo, hi, blo, bhi)) body->body->activate(true);
  }
}

void Scene::Impl::teleport(btRigidBody& rb, const Eigen::Isometry3d& X_WorldBody) {
  const btTransform X = to_bullet(X_WorldBody);
  rb.setWorldTransform(X);
  rb.setInterpolationWorldTransform(X);
  zero_velocity(rb);
  rb.clearForces();
  world->updateSingleAabb(&rb);
}

// ---- grippers -----------------------------------------------------------------------------

void Scene::Impl::release(Gripper& gripper) {
  if (gripper.grip) {
    world->removeConstraint(gripper.grip.get());
    gripper.grip.reset();
  }
  if (gripper.held) {
    enable_sleep(*gripper.held->body);
    gripper.held = nullptr;
  }
}

void Scene::Impl::grasp(Gripper& gripper, Body& block) {
  release(gripper);
  btRigidBody& rb = *block.body;
  const btTransform X_GripperBlock =
      gripper.body->getWorldTransform().inverse() * rb.getWorldTransform();
  gripper.grip = std::make_unique<btFixedConstraint>(rb, *gripper.body,
                                                     btTransform::getIdentity(), X_GripperBlock);
  // Beyond what the fingers' friction can hold the block slips: the constraint breaks and is
  // made again at the slipped pose while both fingers still press on the block.
  gripper.grip->setBreakingImpulseThreshold(
      static_cast<btScalar>(gripper.spec.grip_force_limit * dt));
  // The fingers keep touching the held block: that contact is how the grip is sensed.
  world->addConstraint(gripper.grip.get(), /*disableCollisionsBetweenLinkedBodies=*/false);
  // A held block must move with the hand even when the hand pauses.
  rb.forceActivationState(DISABLE_DEACTIVATION);
  gripper.held = &block;
}

void Scene::Impl::set_finger_travel(Gripper& gripper, double travel) {
  if (travel == gripper.travel) return;
  gripper.travel = travel;
  const GripperSpec& spec = gripper.spec;
  gripper.shape->updateChildTransform(detail::kLFinger,
                                      to_bullet(spec.X_GripperFinger(+1, travel)), false);
  gripper.shape->updateChildTransform(detail::kRFinger,
                                      to_bullet(spec.X_GripperFinger(-1, travel)), true);
}

void Scene::Impl::gripper_before_substep(Gripper& gripper, double s) {
  const GripperSpec& spec = gripper.spec;
  const double stroke = spec.finger_speed * dt;
  if (!gripper.closing) {
    if (gripper.held) release(gripper);
    set_finger_travel(gripper, std::min(spec.max_travel, gripper.travel + stroke));
  } else if (!gripper.held) {
    set_finger_travel(gripper, std::max(0.0, gripper.travel - stroke));
  }
  gripper.anchor->setWorldTransform(to_bullet(interpolate(gripper.X_start, gripper.X_target, s)));
}

// One pass over the contact manifolds of the substep just solved gives, per gripper, the net
// force from outside on its palm, fingers and held block, and the blocks each finger presses
// on with its inner face.
void Scene::Impl::scan_gripper_contacts(std::vector<GripperContacts>& out) const {
  // An inner-face press has its normal within 45 degrees of the closing axis.
  const double min_alignment = std::sqrt(0.5);
  const int manifolds = dispatcher->getNumManifolds();
  for (int m = 0; m < manifolds; ++m) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
    const int points = manifold->getNumContacts();
    if (points == 0) continue;
    Body* a = body_of(manifold->getBody0());
    Body* b = body_of(manifold->getBody1());
    if (!a || !b) continue;
    for (std::size_t i = 0; i < grippers.size(); ++i) {
      const Gripper& gripper = *grippers[i];
      const bool owns_a = gripper.owns(a);
      const bool owns_b = gripper.owns(b);
      if (owns_a != owns_b) {
        // Bullet applies +normal * impulse (and the friction impulses along their
        // directions) to body 0 and the opposite to body 1.
        const double to_gripper = owns_a ? 1.0 : -1.0;
        for (int p = 0; p < points; ++p) {
          const btManifoldPoint& point = manifold->getContactPoint(p);
          const btVector3 impulse =
              point.m_normalWorldOnB * point.m_appliedImpulse +
              point.m_lateralFrictionDir1 * point.m_appliedImpulseLateral1 +
              point.m_lateralFrictionDir2 * point.m_appliedImpulseLateral2;
          out[i].force += to_gripper * from_bullet(impulse) / dt;
        }
      }
      // Finger presses: the gripper's body against a block (held or not).
      const bool gripper_is_a = a->gripper == &gripper;
      if (!gripper_is_a && b->gripper != &gripper) continue;
      Body* block = gripper_is_a ? b : a;
      if (block->role != Role::kBlock) continue;
      const Eigen::Vector3d y_World =
          from_bullet(gripper.body->getWorldTransform().getBasis().getColumn(1));
      for (int p = 0; p < points; ++p) {
        const btManifoldPoint& point = manifold->getContactPoint(p);
        if (point.getDistance() > config.contact_tolerance) continue;
        const int child = gripper_is_a ? point.m_index0 : point.m_index1;
        if (child != detail::kLFinger && child != detail::kRFinger) continue;
        // The normal on body 1 points from body 1 to body 0.
        const Eigen::Vector3d n_BlockFinger =
            (gripper_is_a ? 1.0 : -1.0) * from_bullet(point.m_normalWorldOnB);
        const double side = child == detail::kLFinger ? 1.0 : -1.0;
        if (side * n_BlockFinger.dot(y_World) < min_alignment) continue;
        auto& pressed = out[i].pressed[child - detail::kLFinger];
        if (std::find(pressed.begin(), pressed.end(), block) == pressed.end()) {
          pressed.push_back(block);
        }
      }
    }
  }
}

void Scene::Impl::gripper_after_substep(Gripper& gripper, const GripperContacts& contacts) {
  gripper.effort_sum += contacts.force;
  ++gripper.effort_samples;
  if (!gripper.closing) return;
  Body* both = nullptr;
  for (Body* block : contacts.pressed[0]) {
    const auto& other = contacts.pressed[1];
    if (std::find(other.begin(), other.end(), block) != other.end()) {
      if (!both || block == gripper.held) both = block;
    }
  }
  if (!both) {
    // The block left the fingers (taken, or slipped out): the fingers close on.
    if (gripper.held) release(gripper);
    return;
  }
  if (both != gripper.held || !gripper.grip || !gripper.grip->isEnabled()) grasp(gripper, *both);
}

// ---- stepping -----------------------------------------------------------------------------

void Scene::Impl::step(int substeps) {
  if (substeps < 0) {
    throw std::invalid_argument("step: substeps must be >= 0, got " + std::to_string(substeps));
  }
  if (substeps == 0) return;
  for (auto& gripper : grippers) {
    gripper->effort_sum.setZero();
    gripper->effort_samples = 0;
  }
  std::vector<Body*>& moving = moving_scratch;
  moving.clear();
  for (Body* body : robot_bodies) {
    if (!same_pose(body->X_start, body->X_target)) moving.push_back(body);
  }
  std::vector<GripperContacts>& contacts = contacts_scratch;
  contacts.resize(grippers.size());
  for (int k = 1; k <= substeps; ++k) {
    const double s = static_cast<double>(k) / substeps;
    for (Body* body : moving) {
      body->body->setWorldTransform(to_bullet(interpolate(body->X_start, body->X_target, s)));
    }
    for (auto& gripper : grippers) gripper_before_substep(*gripper, s);
    world->stepSimulation(static_cast<btScalar>(dt), 0, static_cast<btScalar>(dt));
    time += dt;
    for (const auto& body : bodies) {
      btRigidBody* rb = body->body.get();
      if (body->role == Role::kBlock && rb->isActive() &&
          rb->getWorldTransform().getOrigin().z() < config.fall_limit) {
        zero_velocity(*rb);
        rb->forceActivationState(DISABLE_SIMULATION);
      }
    }
    if (grippers.empty()) continue;
    for (auto& c : contacts) {
      c.pressed[0].clear();
      c.pressed[1].clear();
      c.force.setZero();
    }
    scan_gripper_contacts(contacts);
    for (std::size_t i = 0; i < grippers.size(); ++i) {
      gripper_after_substep(*grippers[i], contacts[i]);
    }
  }
  for (Body* body : moving) body->X_start = body->X_target;
  for (auto& gripper : grippers) {
    gripper->X_start = gripper->X_target;
    gripper->effort = gripper->effort_sum / gripper->effort_samples;
  }
}

// ---- Scene ------------------------------------------------------------------------------------

Scene::Scene(const SceneConfig& config) : impl_(std::make_unique<Impl>(config)) {}
Scene::~Scene() = default;

const SceneConfig& Scene::config() const { return impl_->config; }

double Scene::time() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->time;
}

double Scene::substep() const { return impl_->dt; }

void Scene::add_table(const std::string& id, const Eigen::Matrix4d& X_WorldTable,
                      const TableSpec& spec) {
  std::lock_guard lock(impl_->mutex);
  require_id(id, "add_table");
  const Eigen::Isometry3d X = checked_pose(X_WorldTable, "add_table: X_WorldTable");
  spec.validate();
  impl_->require_free(id);
  auto body = std::make_unique<Body>();
  body->id = id;
  body->role = Role::kTable;
  body->kind = BodyKind::kTable;
  body->size = spec.size;
  body->color = spec.color;
  body->shape = std::make_unique<btBoxShape>(to_bullet(Eigen::Vector3d(spec.size / 2)));
  btRigidBody& rb = impl_->make_rigid_body(*body, 0, X, spec.friction);
  impl_->world->addRigidBody(&rb, kTableGroup, kTableMask);
  impl_->insert(std::move(body));
}

void Scene::add_block(const std::string& id, const Eigen::Matrix4d& X_WorldBlock,
                      const BlockSpec& spec) {
  std::lock_guard lock(impl_->mutex);
  require_id(id, "add_block");
  const Eigen::Isometry3d X = checked_pose(X_WorldBlock, "add_block: X_WorldBlock");
  spec.validate();
  impl_->require_free(id);
  auto body = std::make_unique<Body>();
  body->id = id;
  body->role = Role::kBlock;
  body->kind = BodyKind::kBlock;
  body->size = Eigen::Vector3d::Constant(spec.size);
  body->color = spec.color;
  if (spec.glyphs) {
    body->glyphs = *spec.glyphs;
  } else {
    body->glyphs.fill(single_code_point(id));
  }
  body->shape = std::make_unique<btBoxShape>(to_bullet(Eigen::Vector3d(body->size / 2)));
  btRigidBody& rb =
      impl_->make_rigid_body(*body, static_cast<btScalar>(spec.mass), X, spec.friction);
  rb.setSleepingThresholds(static_cast<btScalar>(impl_->config.sleep_linear_velocity),
                           static_cast<btScalar>(impl_->config.sleep_angular_velocity));
  impl_->enable_sleep(rb);
  impl_->world->addRigidBody(&rb, kBlockGroup, kBlockMask);
  impl_->insert(std::move(body));
}

void Scene::move_block(const std::string& id, const Eigen::Matrix4d& X_WorldBlock) {
  std::lock_guard lock(impl_->mutex);
  Body& block = impl_->find(id, Role::kBlock);
  const Eigen::Isometry3d X = checked_pose(X_WorldBlock, "move_block: X_WorldBlock");
  for (auto& gripper : impl_->grippers) {
    if (gripper->held == &block) impl_->release(*gripper);
  }
  btRigidBody& rb = *block.body;
  impl_->wake_around(rb);
  impl_->teleport(rb, X);
  impl_->enable_sleep(rb);  // also revives a block parked below the fall limit
  impl_->wake_around(rb);
}

void Scene::remove(const std::string& id) {
  std::lock_guard lock(impl_->mutex);
  Body& body = impl_->find(id);
  if (body.role == Role::kGripperPart) {
    throw Error("spatial scene: '" + id + "' is part of the " + body.gripper->arm +
                " gripper and cannot be removed on its own");
  }
  for (auto& gripper : impl_->grippers) {
    if (gripper->held == &body) impl_->release(*gripper);
  }
  impl_->wake_around(*body.body);
  impl_->world->removeRigidBody(body.body.get());
  auto& robots = impl_->robot_bodies;
  robots.erase(std::remove(robots.begin(), robots.end(), &body), robots.end());
  impl_->by_id.erase(id);
  auto& bodies = impl_->bodies;
  bodies.erase(std::find_if(bodies.begin(), bodies.end(),
                            [&](const auto& b) { return b.get() == &body; }));
}

void Scene::add_robot_body(const std::string& id, const Eigen::Matrix4d& X_WorldBody,
                           const RobotBodySpec& spec) {
  std::lock_guard lock(impl_->mutex);
  require_id(id, "add_robot_body");
  const Eigen::Isometry3d X = checked_pose(X_WorldBody, "add_robot_body: X_WorldBody");
  spec.validate();
  impl_->require_free(id);
  auto body = std::make_unique<Body>();
  body->id = id;
  body->role = Role::kRobot;
  body->kind = spec.kind;
  body->size = spec.size;
  body->color = spec.color;
  if (spec.shape == Shape::kCylinder) {
    body->shape = std::make_unique<btCylinderShapeZ>(to_bullet(Eigen::Vector3d(spec.size / 2)));
  } else {
    body->shape = std::make_unique<btBoxShape>(to_bullet(Eigen::Vector3d(spec.size / 2)));
  }
  btRigidBody& rb = impl_->make_rigid_body(*body, 0, X, spec.friction);
  int flags = rb.getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT;
  if (!spec.solid) flags |= btCollisionObject::CF_NO_CONTACT_RESPONSE;
  rb.setCollisionFlags(flags);
  // A kinematic body must stay active for Bullet to derive its velocity each substep.
  rb.setActivationState(DISABLE_DEACTIVATION);
  impl_->world->addRigidBody(&rb, kRobotGroup, kRobotMask);
  impl_->robot_bodies.push_back(&impl_->insert(std::move(body)));
}

void Scene::set_robot_body_poses(
    const std::vector<std::string>& ids,
    const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 16, Eigen::RowMajor>>&
        X_WorldBody,
    bool teleport) {
  std::lock_guard lock(impl_->mutex);
  if (static_cast<Eigen::Index>(ids.size()) != X_WorldBody.rows()) {
    throw std::invalid_argument("set_robot_body_poses: " + std::to_string(ids.size()) +
                                " ids but " + std::to_string(X_WorldBody.rows()) + " poses");
  }
  // Check everything before changing anything, so a bad entry leaves the scene as it was.
  std::vector<std::pair<Body*, Eigen::Isometry3d>> updates;
  updates.reserve(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    Body& body = impl_->find(ids[i]);
    if (body.role == Role::kGripperPart) {
      throw Error("spatial scene: '" + ids[i] + "' is part of the " + body.gripper->arm +
                  " gripper: pose it with set_gripper_pose");
    }
    if (body.role != Role::kRobot) {
      throw Error("spatial scene: '" + ids[i] + "' is " + role_name(body.role) +
                  ", not a robot body");
    }
    const Eigen::Matrix<double, 4, 4, Eigen::RowMajor> X =
        Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(
            X_WorldBody.row(static_cast<Eigen::Index>(i)).data());
    const std::string name = "set_robot_body_poses: X_WorldBody[" + std::to_string(i) + "]";
    updates.emplace_back(&body, checked_pose(X, name.c_str()));
  }
  for (auto& [body, X] : updates) {
    body->X_target = X;
    if (teleport) {
      body->X_start = X;
      impl_->teleport(*body->body, X);
    }
  }
}

void Scene::add_gripper(const std::string& arm, const Eigen::Matrix4d& X_WorldGripper,
                        const GripperSpec& spec) {
  std::lock_guard lock(impl_->mutex);
  require_id(arm, "add_gripper");
  const Eigen::Isometry3d X = checked_pose(X_WorldGripper, "add_gripper: X_WorldGripper");
  spec.validate();
  // Bullet silently softens a spring it cannot step stably (natural frequency above a quarter
  // of the substep rate); say so instead.
  const double max_stiffness = spec.mass * std::pow(impl_->config.substep_rate / 4, 2);
  if (spec.mount_stiffness > max_stiffness) {
    throw std::invalid_argument(
        "add_gripper: mount_stiffness " + std::to_string(spec.mount_stiffness) +
        " N/m is too stiff to step at " + std::to_string(impl_->config.substep_rate) +
        " Hz with mass " + std::to_string(spec.mass) + " kg (at most " +
        std::to_string(max_stiffness) + " N/m: raise the mass or the substep rate)");
  }
  for (const auto& gripper : impl_->grippers) {
    if (gripper->arm == arm) throw Error("spatial scene: arm '" + arm + "' already has a gripper");
  }
  const std::string ids[3] = {arm + "_gripper_palm", arm + "_gripper_l_finger",
                              arm + "_gripper_r_finger"};
  for (const auto& id : ids) impl_->require_free(id);

  auto gripper = std::make_unique<Gripper>();
  gripper->arm = arm;
  gripper->spec = spec;
  gripper->travel = spec.max_travel;
  gripper->X_start = gripper->X_target = X;
  const Eigen::Vector3d sizes[3] = {spec.palm_size, spec.finger_size, spec.finger_size};
  const Eigen::Isometry3d X_GripperPart[3] = {spec.X_GripperPalm(),
                                              spec.X_GripperFinger(+1, spec.max_travel),
                                              spec.X_GripperFinger(-1, spec.max_travel)};
  gripper->shape = std::make_unique<btCompoundShape>();
  for (int i = 0; i < 3; ++i) {
    gripper->part_shapes[i] = std::make_unique<btBoxShape>(to_bullet(Eigen::Vector3d(sizes[i] / 2)));
    gripper->shape->addChildShape(to_bullet(X_GripperPart[i]), gripper->part_shapes[i].get());
  }
  std::unique_ptr<Body> parts[3];
  for (int i = 0; i < 3; ++i) {
    parts[i] = std::make_unique<Body>();
    parts[i]->id = ids[i];
    parts[i]->role = Role::kGripperPart;
    parts[i]->kind = BodyKind::kRobot;
    parts[i]->size = sizes[i];
    parts[i]->color = spec.color;
    parts[i]->gripper = gripper.get();
    parts[i]->part = i;
    gripper->parts[i] = parts[i].get();
  }

  // The moving gripper: no gravity (the arm carries its own weight), never asleep.
  const auto mass = static_cast<btScalar>(spec.mass);
  btVector3 inertia;
  gripper->shape->calculateLocalInertia(mass, inertia);
  btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, gripper->shape.get(), inertia);
  info.m_startWorldTransform = to_bullet(X);
  info.m_friction = static_cast<btScalar>(spec.finger_friction);
  info.m_restitution = 0;
  gripper->body = std::make_unique<btRigidBody>(info);
  gripper->body->setUserPointer(gripper->parts[detail::kPalm]);
  gripper->body->setFlags(gripper->body->getFlags() | BT_DISABLE_WORLD_GRAVITY);
  gripper->body->setGravity(btVector3(0, 0, 0));
  gripper->body->setActivationState(DISABLE_DEACTIVATION);

  // The anchor: where the arm puts the tip, touching nothing.
  gripper->anchor_shape = std::make_unique<btSphereShape>(0.005f);
  btRigidBody::btRigidBodyConstructionInfo anchor_info(0, nullptr, gripper->anchor_shape.get());
  anchor_info.m_startWorldTransform = to_bullet(X);
  gripper->anchor = std::make_unique<btRigidBody>(anchor_info);
  gripper->anchor->setCollisionFlags(gripper->anchor->getCollisionFlags() |
                                     btCollisionObject::CF_KINEMATIC_OBJECT |
                                     btCollisionObject::CF_NO_CONTACT_RESPONSE);
  gripper->anchor->setActivationState(DISABLE_DEACTIVATION);

  // The mount: linear springs on the three axes, rotation locked.
  gripper->mount = std::make_unique<btGeneric6DofSpring2Constraint>(
      *gripper->anchor, *gripper->body, btTransform::getIdentity(), btTransform::getIdentity());
  gripper->mount->setLinearLowerLimit(btVector3(1, 1, 1));  // lower > upper: free
  gripper->mount->setLinearUpperLimit(btVector3(-1, -1, -1));
  gripper->mount->setAngularLowerLimit(btVector3(0, 0, 0));
  gripper->mount->setAngularUpperLimit(btVector3(0, 0, 0));
  for (int axis = 0; axis < 3; ++axis) {
    gripper->mount->enableSpring(axis, true);
    gripper->mount->setStiffness(axis, static_cast<btScalar>(spec.mount_stiffness));
    gripper->mount->setDamping(axis, static_cast<btScalar>(spec.mount_damping));
    gripper->mount->setEquilibriumPoint(axis, 0);
  }

  btDiscreteDynamicsWorld& world = *impl_->world;
  world.addRigidBody(gripper->body.get(), kGripperGroup, kGripperMask);
  world.addRigidBody(gripper->anchor.get(), 0, 0);
  world.addConstraint(gripper->mount.get(), /*disableCollisionsBetweenLinkedBodies=*/true);
  for (auto& part : parts) impl_->insert(std::move(part));
  impl_->grippers.push_back(std::move(gripper));
}

void Scene::set_gripper_pose(const std::string& arm, const Eigen::Matrix4d& X_WorldGripper,
                             bool teleport) {
  std::lock_guard lock(impl_->mutex);
  Gripper& gripper = impl_->find_gripper(arm);
  const Eigen::Isometry3d X = checked_pose(X_WorldGripper, "set_gripper_pose: X_WorldGripper");
  gripper.X_target = X;
  if (!teleport) return;
  gripper.X_start = X;
  impl_->teleport(*gripper.anchor, X);
  impl_->teleport(*gripper.body, X);
  if (gripper.held) {
    // The held block goes with the hand, where the grip holds it.
    impl_->teleport(*gripper.held->body,
                    from_bullet(gripper.body->getWorldTransform() * gripper.grip->getFrameOffsetB()));
  }
}

void Scene::command_gripper(const std::string& arm, bool close) {
  std::lock_guard lock(impl_->mutex);
  impl_->find_gripper(arm).closing = close;
}

GripperReading Scene::gripper(const std::string& arm) const {
  std::lock_guard lock(impl_->mutex);
  const Gripper& gripper = impl_->find_gripper(arm);
  const GripperSpec& spec = gripper.spec;
  GripperReading reading;
  reading.closing = gripper.closing;
  reading.travel = gripper.travel;
  reading.gap = spec.gap(gripper.travel);
  reading.effort = gripper.effort;
  reading.X_WorldGripper = from_bullet(gripper.body->getWorldTransform()).matrix();
  if (gripper.held) {
    reading.state = GripperState::kHolding;
    reading.held = gripper.held->id;
  } else if (gripper.closing && gripper.travel <= 0) {
    reading.state = GripperState::kClosedEmpty;
  } else if (!gripper.closing && gripper.travel >= spec.max_travel) {
    reading.state = GripperState::kOpen;
  } else {
    reading.state = GripperState::kMoving;
  }
  return reading;
}

void Scene::step(int substeps) {
  std::lock_guard lock(impl_->mutex);
  impl_->step(substeps);
}

bool Scene::has(const std::string& id) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->by_id.count(id) > 0;
}

std::vector<std::string> Scene::ids() const {
  std::lock_guard lock(impl_->mutex);
  std::vector<std::string> ids;
  ids.reserve(impl_->bodies.size());
  for (const auto& body : impl_->bodies) ids.push_back(body->id);
  return ids;
}

std::vector<std::string> Scene::block_ids() const {
  std::lock_guard lock(impl_->mutex);
  std::vector<std::string> ids;
  for (const auto& body : impl_->bodies) {
    if (body->role == Role::kBlock) ids.push_back(body->id);
  }
  return ids;
}

Eigen::Matrix4d Scene::pose(const std::string& id) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->pose_of(impl_->find(id)).matrix();
}

bool Scene::is_awake(const std::string& id) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->find(id, Role::kBlock).body->isActive();
}

}  // namespace cogbaxter::spatial
