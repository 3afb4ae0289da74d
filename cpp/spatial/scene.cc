#include "spatial/scene.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "common/error.h"
#include "spatial/pose.h"
#include "spatial/scene_impl.h"

namespace cogbaxter::spatial {

using detail::body_of;
using detail::require_id;
using Body = detail::Body;
using Gripper = detail::Gripper;
using Role = detail::Role;
using detail::kBlockGroup;
using detail::kBlockMask;
using detail::kRobotGroup;
using detail::kRobotMask;
using detail::kTableGroup;
using detail::kTableMask;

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

bool same_pose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return a.matrix() == b.matrix();
}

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
  throw Error("spatial scene: no body named '" + id +
              "' (bodies: " + (known.empty() ? "none" : known) + ")");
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
  throw Error("spatial scene: no gripper on arm '" + arm +
              "' (grippers: " + (known.empty() ? "none" : known) + ")");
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

Body& Scene::Impl::insert_table(const std::string& id, const Eigen::Isometry3d& X_WorldTable,
                                const TableSpec& spec) {
  auto body = std::make_unique<Body>();
  body->id = id;
  body->role = Role::kTable;
  body->kind = BodyKind::kTable;
  body->size = spec.size;
  body->color = spec.color;
  body->shape = std::make_unique<btBoxShape>(to_bullet(Eigen::Vector3d(spec.size / 2)));
  btRigidBody& rb = make_rigid_body(*body, 0, X_WorldTable, spec.friction);
  world->addRigidBody(&rb, kTableGroup, kTableMask);
  return insert(std::move(body));
}

Body& Scene::Impl::insert_block(const std::string& id, const Eigen::Isometry3d& X_WorldBlock,
                                const BlockSpec& spec, const Glyphs& glyphs) {
  auto body = std::make_unique<Body>();
  body->id = id;
  body->role = Role::kBlock;
  body->kind = BodyKind::kBlock;
  body->size = Eigen::Vector3d::Constant(spec.size);
  body->color = spec.color;
  body->glyphs = glyphs;
  body->shape = std::make_unique<btBoxShape>(to_bullet(Eigen::Vector3d(body->size / 2)));
  btRigidBody& rb =
      make_rigid_body(*body, static_cast<btScalar>(spec.mass), X_WorldBlock, spec.friction);
  rb.setSleepingThresholds(static_cast<btScalar>(config.sleep_linear_velocity),
                           static_cast<btScalar>(config.sleep_angular_velocity));
  enable_sleep(rb);
  world->addRigidBody(&rb, kBlockGroup, kBlockMask);
  return insert(std::move(body));
}

void Scene::Impl::erase(Body& body) {
  for (auto& gripper : grippers) {
    if (gripper->held == &body) release(*gripper);
  }
  wake_around(*body.body);
  world->removeRigidBody(body.body.get());
  robot_bodies.erase(std::remove(robot_bodies.begin(), robot_bodies.end(), &body),
                     robot_bodies.end());
  by_id.erase(body.id);
  bodies.erase(
      std::find_if(bodies.begin(), bodies.end(), [&](const auto& b) { return b.get() == &body; }));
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
  impl_->insert_table(id, X, spec);
}

void Scene::add_block(const std::string& id, const Eigen::Matrix4d& X_WorldBlock,
                      const BlockSpec& spec) {
  std::lock_guard lock(impl_->mutex);
  require_id(id, "add_block");
  const Eigen::Isometry3d X = checked_pose(X_WorldBlock, "add_block: X_WorldBlock");
  spec.validate();
  impl_->require_free(id);
  Glyphs glyphs{};
  if (spec.glyphs) {
    glyphs = *spec.glyphs;
  } else {
    glyphs.fill(single_code_point(id));
  }
  impl_->insert_block(id, X, spec, glyphs);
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
  impl_->erase(body);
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
    const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 16, Eigen::RowMajor>>& X_WorldBody,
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
